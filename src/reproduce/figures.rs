//! The report's figures, built from simulated responses in the paper's
//! layout: waveforms over the paper's 1.9–2.0 s window, orbits in mm,
//! spectra over the full range and the paper's enlargements, trends.
//! Values are converted from SI to the plotted unit here, nowhere else.

use std::path::Path;

use crate::modal::Campbell;
use crate::plot::{
    CampbellFigure, LineFigure, Series, SpectrumFigure, TrendFigure, TrendSeries, save,
};
use crate::sim::Response;

use super::measure::{Lines, channel};

/// One figure of the report, ready to save.
pub enum Plot {
    /// Waveforms and orbits.
    Line(LineFigure),
    /// Spectra.
    Spectrum(SpectrumFigure),
    /// Parameter trends.
    Trend(TrendFigure),
    /// The Campbell diagram (with its title).
    Campbell(Box<Campbell>, String),
}

impl Plot {
    /// Writes the figure to `path` (PNG or SVG by extension), atomically.
    pub fn save(&self, path: &Path) -> anyhow::Result<()> {
        match self {
            Plot::Line(f) => save(path, f),
            Plot::Spectrum(f) => save(path, f),
            Plot::Trend(f) => save(path, f),
            Plot::Campbell(c, title) => save(
                path,
                &CampbellFigure {
                    campbell: c,
                    title: title.clone(),
                },
            ),
        }
    }
}

/// The paper's waveform window (Figs. 9–14, 17): 1.9–2.0 s after the
/// start of the run (s).
pub const WAVEFORM_WINDOW_S: (f64, f64) = (1.9, 2.0);
/// Orbits: the last half second of the waveform window's run time, two
/// beat periods at κ = 1.1 (s).
pub const ORBIT_WINDOW_S: (f64, f64) = (1.5, 2.0);
/// The full spectrum range of Figs. 9(d)–14(d) (Hz).
pub const FULL_HZ: (f64, f64) = (0.0, 1200.0);
/// Enlargement A of Figs. 11 and 15: the rotor lines, whirl lines and
/// combinations up to Table 3's 148 Hz (Hz).
pub const ZOOM_A_HZ: (f64, f64) = (0.0, 160.0);
/// Enlargement B of Figs. 11 and 15: the sideband family around 240 Hz (Hz).
pub const ZOOM_B_HZ: (f64, f64) = (200.0, 280.0);

/// A channel of a response to draw, with its legend label.
pub struct Trace<'a> {
    /// The run.
    pub response: &'a Response,
    /// Channel name (`node44_y_acceleration`).
    pub channel: &'a str,
    /// Legend label.
    pub label: String,
    /// Time of the recording's first sample after the start of the run:
    /// the settling time (s).
    pub settle_s: f64,
}

/// Samples of `t` between run times `window` (s), as (run time, value × scale).
fn window(t: &Trace, window: (f64, f64), scale: f64) -> anyhow::Result<Vec<(f64, f64)>> {
    let c = channel(t.response, t.channel)?;
    let fs = t.response.sample_rate_hz;
    Ok(c.samples
        .iter()
        .enumerate()
        .map(|(k, v)| (t.settle_s + k as f64 / fs, v * scale))
        .filter(|(time, _)| *time >= window.0 && *time <= window.1)
        .collect())
}

/// Acceleration waveforms (m/s²) over the paper's window.
pub fn waveforms(title: &str, traces: &[Trace]) -> anyhow::Result<Plot> {
    let series = traces
        .iter()
        .map(|t| {
            Ok(Series {
                label: t.label.clone(),
                points: window(t, WAVEFORM_WINDOW_S, 1.0)?,
            })
        })
        .collect::<anyhow::Result<_>>()?;
    Ok(Plot::Line(LineFigure {
        title: title.into(),
        x_label: "time from the start of the run (s)".into(),
        y_label: "y acceleration (m/s²)".into(),
        series,
        square: false,
    }))
}

/// Orbits (mm): each pair is the x and the y displacement trace of a node.
pub fn orbits(title: &str, pairs: &[(Trace, &str)]) -> anyhow::Result<Plot> {
    let series = pairs
        .iter()
        .map(|(x, y_channel)| {
            let y = Trace {
                channel: y_channel,
                label: String::new(),
                ..*x
            };
            let (xs, ys) = (
                window(x, ORBIT_WINDOW_S, 1e3)?,
                window(&y, ORBIT_WINDOW_S, 1e3)?,
            );
            Ok(Series {
                label: x.label.clone(),
                points: xs.iter().zip(&ys).map(|(a, b)| (a.1, b.1)).collect(),
            })
        })
        .collect::<anyhow::Result<_>>()?;
    Ok(Plot::Line(LineFigure {
        title: title.into(),
        x_label: "x displacement (mm)".into(),
        y_label: "y displacement (mm)".into(),
        series,
        square: true,
    }))
}

/// Amplitude spectra (dB re 1 m/s²) of the traces, one panel per range.
pub fn spectra(
    title: &str,
    traces: &[Trace],
    panels: &[(&str, (f64, f64))],
) -> anyhow::Result<Plot> {
    let top = panels.iter().map(|p| p.1.1).fold(0.0, f64::max);
    let series = traces
        .iter()
        .map(|t| {
            let lines = Lines::of(t.response, t.channel)?;
            let s = lines.spectrum();
            let df = s.resolution_hz();
            let points = (s.amplitudes().iter().enumerate())
                .map(|(k, a)| (k as f64 * df, *a))
                .take_while(|(f, _)| *f <= top)
                .collect();
            Ok((t.label.clone(), points))
        })
        .collect::<anyhow::Result<_>>()?;
    Ok(Plot::Spectrum(SpectrumFigure {
        title: title.into(),
        unit: "m/s²".into(),
        series,
        panels: panels
            .iter()
            .map(|(name, range)| (name.to_string(), *range))
            .collect(),
    }))
}

/// A trend figure of `series` (label, points in the axis units).
pub fn trend(
    title: &str,
    axes: (&str, &str),
    log: (bool, bool),
    series: Vec<(String, Vec<(f64, f64)>)>,
) -> Plot {
    Plot::Trend(TrendFigure {
        title: title.into(),
        x_label: axes.0.into(),
        y_label: axes.1.into(),
        log,
        series: series
            .into_iter()
            .map(|(label, points)| TrendSeries { label, points })
            .collect(),
    })
}
