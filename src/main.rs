use clap::Parser;

/// mimalloc instead of the system allocator: glibc serves every buffer over
/// 128 KiB (a 2 s channel at 25.6 kHz is 400 KiB) with a fresh mmap, and the
/// page faults that zero it cost 13 % of `rubsim features` (BENCHMARKS.md).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    match rubsim::cli::Cli::parse().run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", message(&e));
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
