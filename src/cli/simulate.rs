//! `rubsim simulate`: one scenario → plots and a JSON summary of the
//! spectral peaks, in an output folder.

use std::path::PathBuf;

use serde::Serialize;

use super::emit;
use crate::atomic;
use crate::features::peaks::{Line, strongest_lines};
use crate::features::spectrum::Spectrum;
use crate::features::window::Window;
use crate::plot::{LineFigure, Series, SpectrumFigure, WaterfallFigure, WaterfallInput, save};
use crate::sim::{Channel, ContactEvent, Response, Scenario, SpoolTrack, simulate};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Output folder (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Upper end of the full spectrum plot and of the peak search (Hz).
    #[arg(long, default_value_t = 1200.0, value_parser = super::values::positive_frequency_hz)]
    max_freq: f64,
    /// Zoom range of the spectrum plot (Hz), e.g. `--zoom 200 280`.
    #[arg(long, num_args = 2, default_values_t = [200.0, 280.0],
          value_parser = super::values::frequency_hz)]
    zoom: Vec<f64>,
    /// Spectral lines listed per channel.
    #[arg(long, default_value_t = 40, value_parser = super::values::listed)]
    peaks: usize,
}

/// The files written into the output folder.
const OUTPUT_FILES: [&str; 5] = [
    "summary.json",
    "spectrum.png",
    "waveform.png",
    "orbit.png",
    "waterfall.png",
];

#[derive(Serialize)]
struct ChannelPeaks {
    channel: String,
    unit: String,
    rms: f64,
    lines: Vec<Line>,
}

#[derive(Serialize)]
struct Summary<'a> {
    scenario: &'a str,
    sample_rate_hz: f64,
    duration_s: f64,
    resolution_hz: f64,
    time_step_s: f64,
    basis_modes: usize,
    basis_cutoff_hz: f64,
    window: &'static str,
    contact_events: usize,
    peak_contact_force_n: f64,
    channels: Vec<ChannelPeaks>,
    spools: Vec<SpoolSummary<'a>>,
    events: &'a [ContactEvent],
}

/// A spool's speed over the recording and its tach count.
#[derive(Serialize)]
struct SpoolSummary<'a> {
    spool: &'a str,
    speed_rpm_start: f64,
    speed_rpm_end: f64,
    speed_rpm_min: f64,
    speed_rpm_max: f64,
    revolutions: f64,
    tach_pulses: usize,
}

impl<'a> SpoolSummary<'a> {
    fn of(t: &'a SpoolTrack) -> SpoolSummary<'a> {
        let (min, max) = (t.speed_rpm.iter())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        SpoolSummary {
            spool: &t.spool,
            speed_rpm_start: t.speed_rpm.first().copied().unwrap_or(f64::NAN),
            speed_rpm_end: t.speed_rpm.last().copied().unwrap_or(f64::NAN),
            speed_rpm_min: min,
            speed_rpm_max: max,
            revolutions: t.revolutions,
            tach_pulses: t.pulse_times_s.len(),
        }
    }
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let (zoom_lo, zoom_hi) = (a.zoom[0], a.zoom[1]);
    if !(zoom_lo >= 0.0 && zoom_hi > zoom_lo) {
        anyhow::bail!("--zoom = {zoom_lo} {zoom_hi}: allowed: 0 ≤ LOW < HIGH (Hz)");
    }
    let scenario = Scenario::load(&a.scenario)?;
    scenario.check_resampling(&a.scenario)?;
    let nyquist = 0.5 * scenario.integration.output_rate_hz;
    if !(a.max_freq > 0.0 && a.max_freq <= nyquist && zoom_hi <= nyquist) {
        anyhow::bail!(
            "--max-freq = {}, --zoom high = {zoom_hi}: allowed: > 0 and ≤ the output Nyquist frequency {nyquist} Hz",
            a.max_freq
        );
    }
    if a.out.exists() && !a.out.is_dir() {
        anyhow::bail!(
            "--out {}: exists and is not a directory; allowed: a new or existing directory",
            a.out.display()
        );
    }
    for name in OUTPUT_FILES {
        crate::atomic::check_target(&a.out.join(name))?;
    }
    let response = simulate(&scenario)?;
    std::fs::create_dir_all(&a.out)
        .map_err(|e| anyhow::anyhow!("{}: cannot create: {e}", a.out.display()))?;
    let fs = response.sample_rate_hz;
    let mut channels = Vec::new();
    let mut spectra = Vec::new();
    for c in response.channels.iter().chain(&response.rub_force) {
        let spectrum = Spectrum::new(&c.samples, fs, Window::Hann)?;
        let lines = strongest_lines(&spectrum, fs, 0.5, a.max_freq, a.peaks)?;
        let rms = (c.samples.iter().map(|x| x * x).sum::<f64>() / c.samples.len() as f64).sqrt();
        if c.unit == "m/s^2" {
            let df = spectrum.resolution_hz();
            spectra.push((
                c.name.clone(),
                spectrum
                    .amplitudes()
                    .iter()
                    .enumerate()
                    .map(|(k, v)| (k as f64 * df, *v))
                    .collect(),
            ));
        }
        channels.push(ChannelPeaks {
            channel: c.name.clone(),
            unit: c.unit.clone(),
            rms,
            lines,
        });
    }
    let summary = Summary {
        scenario: &response.scenario,
        sample_rate_hz: fs,
        duration_s: scenario.integration.duration,
        resolution_hz: 1.0 / scenario.integration.duration,
        time_step_s: response.time_step_s,
        basis_modes: response.basis_modes,
        basis_cutoff_hz: response.basis_cutoff_hz,
        window: "hann",
        contact_events: response.events.len(),
        peak_contact_force_n: response
            .events
            .iter()
            .map(|e| e.peak_force_n)
            .fold(0.0, f64::max),
        channels,
        spools: response.spools.iter().map(SpoolSummary::of).collect(),
        events: &response.events,
    };
    let out = |name: &str| a.out.join(name);
    atomic::write_bytes(
        &out("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    save(
        &out("spectrum.png"),
        &SpectrumFigure {
            title: format!("{}: acceleration spectra", response.scenario),
            unit: "m/s^2".into(),
            series: spectra,
            panels: vec![
                ("full range".into(), (0.0, a.max_freq)),
                ("zoom".into(), (zoom_lo, zoom_hi)),
            ],
        },
    )?;
    save(&out("waveform.png"), &waveform(&response, 0.2))?;
    if let Some(orbit) = orbit(&response) {
        save(&out("orbit.png"), &orbit)?;
    }
    if !scenario.speeds().is_constant() {
        save(&out("waterfall.png"), &waterfall(&scenario, &response)?)?;
    }
    emit(&format!(
        "{}: {} contact events, peak contact force {:.1} N; wrote {}\n",
        response.scenario,
        summary.contact_events,
        summary.peak_contact_force_n,
        a.out.display()
    ))
}

/// The waterfall of the first acceleration channel (else the first
/// channel) against both spools' true tach: a run whose speed changes.
fn waterfall(s: &Scenario, r: &Response) -> anyhow::Result<WaterfallFigure> {
    let c = (r.channels.iter().find(|c| c.unit == "m/s^2"))
        .or(r.channels.first())
        .ok_or_else(|| anyhow::anyhow!("scenario {}: no output channel to draw", r.scenario))?;
    WaterfallInput {
        signal: &c.samples,
        sample_rate_hz: r.sample_rate_hz,
        channel: &c.name,
        unit: &c.unit,
        inner_tach_s: &r.spools[0].pulse_times_s,
        outer_tach_s: Some(&r.spools[1].pulse_times_s),
        blades: s.rub.as_ref().map(|rub| rub.blades),
        max_frequency_hz: None,
        slice_s: None,
    }
    .figure()
}

/// The acceleration channels over the first `seconds` of the recording.
fn waveform(r: &Response, seconds: f64) -> LineFigure {
    let n = ((seconds * r.sample_rate_hz) as usize).max(2);
    let series = r
        .channels
        .iter()
        .filter(|c| c.unit == "m/s^2")
        .map(|c| Series {
            label: c.name.clone(),
            points: c
                .samples
                .iter()
                .take(n)
                .enumerate()
                .map(|(k, v)| (k as f64 / r.sample_rate_hz, *v))
                .collect(),
        })
        .collect();
    LineFigure {
        title: format!("{}: time waveform", r.scenario),
        x_label: "time (s)".into(),
        y_label: "acceleration (m/s²)".into(),
        series,
        square: false,
    }
}

/// The orbit of the first displacement x–y pair, over the whole recording.
fn orbit(r: &Response) -> Option<LineFigure> {
    let disp: Vec<&Channel> = r.channels.iter().filter(|c| c.unit == "m").collect();
    let x = disp.iter().find(|c| c.name.contains("_x_"))?;
    let y = disp
        .iter()
        .find(|c| c.name == x.name.replace("_x_", "_y_"))?;
    Some(LineFigure {
        title: format!(
            "{}: orbit of {}",
            r.scenario,
            x.name.trim_end_matches("_x_displacement")
        ),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        series: vec![Series {
            label: "orbit".into(),
            points: x
                .samples
                .iter()
                .zip(&y.samples)
                .map(|(a, b)| (*a, *b))
                .collect(),
        }],
        square: true,
    })
}
