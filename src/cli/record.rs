//! `rubsim record` (one draw of a dataset scenario → one MCAP file) and
//! `rubsim inspect` (what a recording holds).

use std::fmt::Write as _;
use std::path::PathBuf;

use super::emit;
use crate::dataset::{DatasetScenario, record_to};
use crate::features::peaks::strongest_lines;
use crate::features::spectrum::Spectrum;
use crate::features::window::Window;

#[derive(Debug, clap::Args)]
pub struct RecordArgs {
    /// Dataset scenario file (TOML).
    scenario: PathBuf,
    /// Recording index (selects the draw; the same index gives the same file).
    #[arg(long, default_value_t = 0)]
    index: u64,
    /// Output file (.mcap).
    #[arg(long)]
    out: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct InspectArgs {
    /// Recording (.mcap).
    file: PathBuf,
    /// Spectral lines listed per accelerometer.
    #[arg(long, default_value_t = 12)]
    peaks: usize,
    /// Upper end of the peak search (Hz).
    #[arg(long, default_value_t = 1200.0)]
    max_freq: f64,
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
    let rec = record_to(&scenario, a.index, &a.out)?;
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

pub fn inspect(a: InspectArgs) -> anyhow::Result<()> {
    let rec = crate::record::read(&a.file)?;
    let mut t = String::new();
    writeln!(t, "{}", a.file.display())?;
    writeln!(t, "label:")?;
    for (k, v) in rec.label.iter().filter(|(k, _)| !k.starts_with("param.")) {
        writeln!(t, "  {k} = {v}")?;
    }
    writeln!(t, "parameters:")?;
    for (k, v) in &rec.parameters {
        writeln!(t, "  {k} = {v}")?;
    }
    writeln!(t, "channels:")?;
    for s in rec.accel.iter().chain(&rec.truth) {
        writeln!(
            t,
            "  {:<22} {:>6} {:>9.1} Hz {:>8} samples {:>7.3} s",
            s.name,
            s.unit,
            s.sample_rate_hz,
            s.samples.len(),
            s.samples.len() as f64 / s.sample_rate_hz
        )?;
    }
    for tr in &rec.tach {
        writeln!(
            t,
            "  tach {:<17} {} pulses",
            tr.spool,
            tr.pulse_times_s.len()
        )?;
    }
    writeln!(t, "  rub events: {}", rec.rub_events.len())?;
    writeln!(t, "strongest lines (Hann window, amplitude in m/s^2):")?;
    for s in &rec.accel {
        let x: Vec<f64> = s.samples.iter().map(|v| f64::from(*v)).collect();
        let spectrum = Spectrum::new(&x, s.sample_rate_hz, Window::Hann)?;
        let lines = strongest_lines(
            &spectrum,
            s.sample_rate_hz,
            1.0,
            a.max_freq.min(0.5 * s.sample_rate_hz),
            a.peaks,
        )?;
        let list: Vec<String> = lines
            .iter()
            .map(|l| format!("{:.2} Hz {:.3e}", l.frequency_hz, l.amplitude))
            .collect();
        writeln!(t, "  {}: {}", s.name, list.join(", "))?;
    }
    emit(&t)
}
