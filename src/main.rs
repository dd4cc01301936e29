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
            // One line, control characters removed: the chain of causes,
            // never a multi-line or coloured dump of a dependency's error.
            eprintln!(
                "error: {}",
                rubsim::input::one_line(&format!("{e:#}"), 2000)
            );
            std::process::ExitCode::FAILURE
        }
    }
}
