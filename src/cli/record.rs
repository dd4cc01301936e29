//! `rubsim record`: one draw of a dataset scenario → one MCAP file (or a
//! measured file and its truth sidecar).

use std::path::PathBuf;

use super::emit;
use crate::dataset::{DatasetScenario, Layout, record_to};
use crate::record::WriteOptions;

#[derive(Debug, clap::Args)]
pub struct RecordArgs {
    /// Dataset scenario file (TOML).
    scenario: PathBuf,
    /// Recording index (selects the draw; the same index gives the same file).
    #[arg(long, default_value_t = 0)]
    index: u64,
    /// Output file (.mcap); its truth sidecar is written beside it
    /// (`NAME.truth.mcap`) unless `--with-truth`.
    #[arg(long)]
    out: PathBuf,
    /// One file with the truth and label instead of a measured file and a
    /// truth sidecar.
    #[arg(long)]
    with_truth: bool,
    /// Also write every sample as its own message (`<signal>/sample`), for
    /// plot panels at full rate; ~36 bytes per sample, so for short runs.
    #[arg(long)]
    per_sample: bool,
}

pub fn record(a: RecordArgs) -> anyhow::Result<()> {
    let scenario = DatasetScenario::load(&a.scenario)?;
    if let Some(dir) = a
        .out
        .parent()
        .filter(|d| !d.as_os_str().is_empty() && !d.is_dir())
    {
        anyhow::bail!(
            "--out {}: folder {} does not exist",
            a.out.display(),
            dir.display()
        );
    }
    let layout = if a.with_truth {
        Layout::WithTruth
    } else {
        crate::atomic::check_target(&crate::record::truth_path(&a.out))?;
        Layout::Split
    };
    crate::atomic::check_target(&a.out)?;
    let rec = record_to(
        &scenario,
        a.index,
        &a.out,
        layout,
        &WriteOptions {
            per_sample: a.per_sample,
            ..WriteOptions::default()
        },
    )?;
    emit(&format!(
        "{}: index {} class {} severity {} ({} contact events); wrote {}\n",
        scenario.file.name,
        a.index,
        rec.label["class"],
        rec.label["severity_grade"],
        rec.rub_events.len(),
        a.out.display()
    ))
}
