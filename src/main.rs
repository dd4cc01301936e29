use clap::Parser;

/// mimalloc instead of the system allocator: glibc serves every buffer over
/// 128 KiB (a 2 s channel at 25.6 kHz is 400 KiB) with a fresh mmap, and the
/// page faults that zero it cost 13 % of `rubsim features` (BENCHMARKS.md).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    let cli = match rubsim::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(), // --help, --version
        Err(e) => {
            // clap's message on one line, without its "try --help" tip.
            let text = e.render().to_string();
            let text: Vec<&str> = (text.lines())
                .filter(|l| !l.starts_with("For more information"))
                .collect();
            eprintln!("{}", rubsim::input::one_line(&text.join(" "), 2000));
            return std::process::ExitCode::from(2);
        }
    };
    match cli.run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // One line, control characters removed: each cause said once,
            // never a multi-line or coloured dump of a dependency's error.
            eprintln!("error: {}", rubsim::input::one_line(&message(&e), 2000));
            std::process::ExitCode::FAILURE
        }
    }
}

/// The error and its causes, each said once: a cause already in the text
/// (as `RecordError` puts its I/O error there) is not repeated.
fn message(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1).map(ToString::to_string) {
        if !text.contains(&cause) {
            text = format!("{text}: {cause}");
        }
    }
    text
}
