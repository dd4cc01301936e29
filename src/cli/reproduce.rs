//! `rubsim reproduce --out DIR`: every case of the paper's Section 3, and
//! a report of each claim against rubsim's numbers (`crate::reproduce`).

use std::path::PathBuf;

use super::emit;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder (created if missing): report.md, numbers.json, PNGs.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    // Refused before the minute of simulation, and nothing written.
    if a.out.exists() && !a.out.is_dir() {
        anyhow::bail!(
            "--out {}: exists and is not a directory; allowed: a new or existing directory",
            a.out.display()
        );
    }
    for name in [
        crate::reproduce::report::REPORT,
        crate::reproduce::report::NUMBERS,
    ] {
        crate::atomic::check_target(&a.out.join(name))?;
    }
    let r = crate::reproduce::run()?;
    r.write(&a.out)?;
    let claims = r.sections.iter().map(|s| s.claims.len()).sum::<usize>();
    emit(&format!(
        "{claims} claims of the paper's Section 3; wrote {} files into {}\n",
        r.files().len(),
        a.out.display()
    ))
}
