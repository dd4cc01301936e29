//! `rubsim record` (one draw of a dataset scenario → one MCAP file) and
//! `rubsim inspect` (what a recording holds).

use std::fmt::Write as _;
use std::path::PathBuf;

use super::emit;
use crate::dataset::DatasetScenario;
use crate::features::peaks::strongest_lines;
use crate::features::spectrum::Spectrum;
use crate::features::window::Window;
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
    let rec = crate::dataset::record(&scenario, a.index)?;
    let opts = WriteOptions {
        per_sample: a.per_sample,
        ..WriteOptions::default()
    };
    if a.with_truth {
        crate::record::write_with(&a.out, &rec, &opts)?;
    } else {
        crate::record::write_split(&a.out, &rec, &opts)?;
    }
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
    let impact = impact_frequency_hz(&rec);
    writeln!(t, "strongest lines (Hann window, amplitude in m/s^2):")?;
    for s in &rec.accel {
        let x: Vec<f64> = s.samples.iter().map(|v| f64::from(*v)).collect();
        let spectrum = Spectrum::new(&x, s.sample_rate_hz, Window::Hann)?;
        let top = a.max_freq.min(0.5 * s.sample_rate_hz);
        let lines = strongest_lines(&spectrum, s.sample_rate_hz, 1.0, top, a.peaks)?;
        let list: Vec<String> = lines
            .iter()
            .map(|l| format!("{:.2} Hz {:.3e}", l.frequency_hz, l.amplitude))
            .collect();
        writeln!(t, "  {}: {}", s.name, list.join(", "))?;
        if let Some(f) = impact {
            let line = strongest_lines(&spectrum, s.sample_rate_hz, f - 2.0, f + 2.0, 1)?;
            if let Some(l) = line.first() {
                let above = 20.0 * (l.amplitude / median_amplitude(&spectrum, f, 20.0)).log10();
                writeln!(
                    t,
                    "    impact frequency N·f1 = {f:.2} Hz: line at {:.2} Hz, {:.3e} m/s^2, {above:+.1} dB re the median within ±20 Hz",
                    l.frequency_hz, l.amplitude
                )?;
            }
        }
    }
    emit(&t)
}

/// N·f1 (Hz) from what the measured recording holds: the blade count of
/// its recording record and the mean of its `/speed/lp` series.
fn impact_frequency_hz(rec: &crate::record::Recording) -> Option<f64> {
    let blades: f64 = rec.info.get("blades")?.parse().ok()?;
    let lp = rec
        .speeds
        .iter()
        .find(|s| s.spool == "lp" && !s.rpm.is_empty())?;
    let rpm = lp.rpm.iter().sum::<f64>() / lp.rpm.len() as f64;
    Some(blades * rpm / 60.0).filter(|f| *f > 0.0)
}

/// Median bin amplitude within ±half Hz of f: the local floor.
fn median_amplitude(s: &Spectrum, f: f64, half: f64) -> f64 {
    let df = s.resolution_hz();
    let a = s.amplitudes();
    let lo = ((f - half) / df).floor().max(0.0) as usize;
    let hi = (((f + half) / df).ceil() as usize).min(a.len() - 1);
    let mut v = a[lo..=hi].to_vec();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
