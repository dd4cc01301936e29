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
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
