//! `rubsim inspect`: what a recording holds — label (when its truth is
//! there), topics with message counts, chunks and compression, the
//! strongest spectral lines of each accelerometer over the whole band and,
//! for a file labelled as a rub, the line at the impact frequency N·f1 —
//! as text or as one JSON document (`--json`).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::emit;
use crate::features::peaks::strongest_lines;
use crate::features::spectrum::Spectrum;
use crate::features::window::Window;
use crate::record::{self, ChannelSummary, ChunkSummary, Content, Recording, Signals, truth_path};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Recording (.mcap): a complete file, or a measured file (its truth
    /// sidecar NAME.truth.mcap is read too when it is there).
    file: PathBuf,
    /// Spectral lines listed per accelerometer.
    #[arg(long, default_value_t = 12, value_parser = super::values::listed)]
    peaks: usize,
    /// Upper end of the peak search (Hz); default: the Nyquist frequency.
    #[arg(long, value_parser = super::values::positive_frequency_hz)]
    max_freq: Option<f64>,
    /// One JSON document instead of text.
    #[arg(long)]
    json: bool,
}

/// Everything `inspect` reports; the `--json` document.
#[derive(Serialize)]
struct Report {
    file: PathBuf,
    content: &'static str,
    /// The truth sidecar read with a measured file, if any.
    truth_file: Option<PathBuf>,
    start_time_ns: u64,
    /// The `rubsim.recording` record.
    info: BTreeMap<String, String>,
    /// `None`: no truth, so no label.
    label: Option<BTreeMap<String, String>>,
    parameters: Option<BTreeMap<String, String>>,
    files: Vec<FileFacts>,
    lines: Vec<ChannelLines>,
    /// The line at N·f1, for files labelled as a rub.
    impact: Option<Impact>,
    /// Why `impact` is absent, in words.
    impact_note: Option<String>,
}

/// One MCAP file of the recording.
#[derive(Serialize)]
struct FileFacts {
    path: PathBuf,
    content: &'static str,
    bytes: u64,
    message_count: u64,
    chunks: ChunkSummary,
    topics: Vec<ChannelSummary>,
}

#[derive(Serialize)]
struct ChannelLines {
    channel: String,
    unit: String,
    /// `[frequency Hz, amplitude in the channel's unit]`, strongest first.
    lines: Vec<[f64; 2]>,
}

#[derive(Serialize)]
struct Impact {
    /// N·f1: blade count × mean lp speed (Hz).
    frequency_hz: f64,
    /// Per accelerometer: the strongest line within ±2 Hz of it.
    lines: Vec<ImpactLine>,
}

#[derive(Serialize)]
struct ImpactLine {
    channel: String,
    frequency_hz: f64,
    amplitude: f64,
    /// dB above the median amplitude within ±20 Hz.
    above_median_db: f64,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let report = report(&a)?;
    if a.json {
        emit(&(serde_json::to_string_pretty(&report)? + "\n"))
    } else {
        emit(&text(&report)?)
    }
}

fn report(a: &Args) -> anyhow::Result<Report> {
    let main = record::summary(&a.file)?;
    let sidecar = truth_path(&a.file);
    let truth = (main.content == Content::Measured && sidecar.exists())
        .then(|| record::summary(&sidecar))
        .transpose()?;
    let rec = record::read_signals(&a.file, Signals::Measured)?;
    let has_truth = main.content == Content::Complete || truth.is_some();
    let facts = |path: &Path, s: record::RecordingSummary| FileFacts {
        path: path.to_owned(),
        content: s.content.name(),
        bytes: s.file_bytes,
        message_count: s.message_count,
        chunks: s.chunks,
        topics: s.channels,
    };
    let mut report = Report {
        file: a.file.clone(),
        content: main.content.name(),
        truth_file: truth.as_ref().map(|_| sidecar.clone()),
        start_time_ns: main.start_time_ns,
        info: rec.info.clone(),
        label: has_truth.then(|| rec.label.clone()),
        parameters: has_truth.then(|| rec.parameters.clone()),
        files: std::iter::once(facts(&a.file, main))
            .chain(truth.map(|t| facts(&sidecar, t)))
            .collect(),
        lines: Vec::new(),
        impact: None,
        impact_note: None,
    };
    let mut spectra = Vec::new();
    for s in &rec.accel {
        let x: Vec<f64> = s.samples.iter().map(|v| f64::from(*v)).collect();
        let spectrum = Spectrum::new(&x, s.sample_rate_hz, Window::Hann)?;
        let nyquist = 0.5 * s.sample_rate_hz;
        let top = a.max_freq.map_or(nyquist, |f| f.min(nyquist));
        let lines = strongest_lines(&spectrum, s.sample_rate_hz, 1.0, top, a.peaks)?;
        report.lines.push(ChannelLines {
            channel: s.name.clone(),
            unit: s.unit.clone(),
            lines: lines
                .iter()
                .map(|l| [l.frequency_hz, l.amplitude])
                .collect(),
        });
        spectra.push(spectrum);
    }
    match report
        .label
        .as_ref()
        .map(|l| l.get("class").map(String::as_str))
    {
        None => report.impact_note = Some("no label (no truth sidecar): rub not known".into()),
        Some(Some(class)) if !class.starts_with("rub_") => {
            report.impact_note = Some(format!("labelled {class}: no rub, no impact"))
        }
        Some(_) => match impact_frequency_hz(&rec) {
            None => report.impact_note = Some("no blade count or lp speed".into()),
            Some(f) => report.impact = Some(impact(&rec, &spectra, f)?),
        },
    }
    Ok(report)
}

fn impact(rec: &Recording, spectra: &[Spectrum], f: f64) -> anyhow::Result<Impact> {
    let mut lines = Vec::new();
    for (s, spectrum) in rec.accel.iter().zip(spectra) {
        let found = strongest_lines(spectrum, s.sample_rate_hz, f - 2.0, f + 2.0, 1)?;
        if let Some(l) = found.first() {
            lines.push(ImpactLine {
                channel: s.name.clone(),
                frequency_hz: l.frequency_hz,
                amplitude: l.amplitude,
                above_median_db: 20.0 * (l.amplitude / median_amplitude(spectrum, f, 20.0)).log10(),
            });
        }
    }
    Ok(Impact {
        frequency_hz: f,
        lines,
    })
}

fn text(r: &Report) -> anyhow::Result<String> {
    let mut t = String::new();
    writeln!(t, "{} ({})", r.file.display(), r.content)?;
    match &r.label {
        None => writeln!(
            t,
            "label: none (no truth sidecar {})",
            truth_path(&r.file).display()
        )?,
        Some(label) => {
            writeln!(t, "label:")?;
            for (k, v) in label.iter().filter(|(k, _)| !k.starts_with("param.")) {
                writeln!(t, "  {k} = {v}")?;
            }
        }
    }
    if let Some(parameters) = &r.parameters {
        writeln!(t, "parameters: {} (--json lists them)", parameters.len())?;
    }
    for f in &r.files {
        let c = &f.chunks;
        let compression: Vec<&str> = (c.compressions.iter())
            .map(|s| if s.is_empty() { "none" } else { s.as_str() })
            .collect();
        writeln!(
            t,
            "{} ({}): {} B, {} messages, {} chunks ({}), {} B stored of {} B",
            f.path.display(),
            f.content,
            f.bytes,
            f.message_count,
            c.count,
            compression.join(", "),
            c.stored_bytes,
            c.uncompressed_bytes
        )?;
        for ch in &f.topics {
            let rate = ch
                .sample_rate_hz
                .map_or(String::new(), |r| format!("{r} Hz"));
            writeln!(
                t,
                "  {:<36} {:<11} {:>6} {:>10} {:>8} values {:>6} messages",
                ch.topic, ch.role, ch.unit, rate, ch.count, ch.messages
            )?;
        }
    }
    writeln!(t, "strongest lines (Hann window):")?;
    for c in &r.lines {
        let list: Vec<String> = (c.lines.iter())
            .map(|[f, a]| format!("{f:.2} Hz {a:.3e}"))
            .collect();
        writeln!(t, "  {} ({}): {}", c.channel, c.unit, list.join(", "))?;
    }
    match (&r.impact, &r.impact_note) {
        (Some(i), _) => {
            writeln!(
                t,
                "impact frequency N·f1 = {:.2} Hz (labelled rub):",
                i.frequency_hz
            )?;
            for l in &i.lines {
                writeln!(
                    t,
                    "  {}: line at {:.2} Hz, {:.3e}, {:+.1} dB re the median within ±20 Hz",
                    l.channel, l.frequency_hz, l.amplitude, l.above_median_db
                )?;
            }
        }
        (None, Some(note)) => writeln!(t, "impact line: none ({note})")?,
        (None, None) => {}
    }
    Ok(t)
}

/// N·f1 (Hz) from what the measured recording holds: the blade count of
/// its recording record and the mean of its `/speed/lp` series.
fn impact_frequency_hz(rec: &Recording) -> Option<f64> {
    let blades = rec.blade_count().ok().flatten()? as f64;
    let lp = rec.speed_series("lp")?;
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
