//! Feature rows of one recording: the analysis [`Context`] taken from what
//! the measured recording holds (blade count, speeds, tach), and one
//! [`FeatureRow`] per accelerometer channel (or per window of it).

use anyhow::{Context as _, anyhow, bail};

use super::extract::{Context, Settings, extract};
use super::feature_set::FeatureSet;
use super::framing::Framing;
use crate::record::{Recording, Signal};

/// Shortest frame the extractor accepts (samples).
const MIN_FRAME_SAMPLES: usize = 64;

/// Per-window analysis: frames of `length_s` every `hop_s` (s), the last
/// partial frame dropped; lengths are rounded to whole samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Windowing {
    pub length_s: f64,
    pub hop_s: f64,
}

/// What identifies a row: file, channel, window, and the file's label.
#[derive(Debug, Clone, PartialEq)]
pub struct RowKey {
    /// File name (no folder).
    pub file: String,
    /// Dataset split (`train`, …) from the manifest; empty without one.
    pub split: String,
    /// Engine build (group id), from the recording record; empty if absent.
    pub build: String,
    /// Recording index in its dataset, from the recording record; empty if absent.
    pub index: String,
    pub channel: String,
    /// Label `class` (healthy, rub_single_point, …).
    pub class: String,
    /// Label `severity_grade` (0 no contact … 4), as stored.
    pub severity_grade: String,
    /// 0 for the whole record.
    pub window_index: usize,
    /// Window start from the record's first sample (s).
    pub window_start_s: f64,
    /// Window length (s); the whole record's duration without windowing.
    pub window_duration_s: f64,
}

/// One CSV row: its key and its features.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureRow {
    pub key: RowKey,
    pub features: FeatureSet,
}

/// The analysis context of `rec`, from what the measured recording holds
/// whatever its class: N from the `rubsim.recording` record's `blades`,
/// f1 and f2 from the mean of the `/speed/lp` and `/speed/hp` series (rpm
/// / 60; per window, [`rows`] takes their time average over the window), the
/// tach pulses of spools `lp` (inner) and `hp` (outer). The signal unit is
/// left for the caller.
pub fn context(rec: &Recording) -> anyhow::Result<Context> {
    let blades = (rec.blade_count()?)
        .ok_or_else(|| anyhow!("the rubsim.recording record has no 'blades'"))?;
    let speed_hz = |spool: &str| -> anyhow::Result<f64> {
        (rec.speed_series(spool).and_then(|s| mean_hz(&s.rpm)))
            .ok_or_else(|| anyhow!("no /speed/{spool} series"))
    };
    let tach = |spool: &str| {
        rec.tach
            .iter()
            .find(|t| t.spool == spool)
            .map(|t| t.pulse_times_s.clone())
    };
    Ok(Context {
        blade_count: Some(blades),
        inner_spool_hz: Some(speed_hz("lp")?),
        outer_spool_hz: Some(speed_hz("hp")?),
        inner_tach_s: tach("lp"),
        outer_tach_s: tach("hp"),
        ..Context::default()
    })
}

/// Mean of speeds in rpm, in Hz; None for none.
fn mean_hz(rpm: &[f64]) -> Option<f64> {
    (!rpm.is_empty()).then(|| rpm.iter().sum::<f64>() / rpm.len() as f64 / 60.0)
}

/// Mean speed (Hz) of `spool` over [start, start + duration) (s): the
/// time average of its speed series (sample k at k / rate) joined by
/// straight lines and held beyond its ends, so a window's f1 or f2 follows
/// a run-up without the half-sample lag of a mean of the samples inside.
fn window_speed_hz(rec: &Recording, spool: &str, start_s: f64, duration_s: f64) -> Option<f64> {
    let s = rec.speed_series(spool)?;
    let rate = s.sample_rate_hz;
    let rpm_at = |t: f64| {
        let u = (t * rate).clamp(0.0, (s.rpm.len() - 1) as f64);
        let k = (u.floor() as usize).min(s.rpm.len().saturating_sub(2));
        let w = u - k as f64;
        s.rpm[k] * (1.0 - w) + s.rpm.get(k + 1).map_or(0.0, |next| next * w)
    };
    let end_s = start_s + duration_s;
    let inside = ((start_s * rate).floor() as usize + 1..)
        .map(|k| k as f64 / rate)
        .take_while(|&t| t < end_s);
    let knots: Vec<f64> = std::iter::once(start_s)
        .chain(inside)
        .chain(std::iter::once(end_s))
        .collect();
    let area: f64 = (knots.windows(2))
        .map(|w| 0.5 * (rpm_at(w[0]) + rpm_at(w[1])) * (w[1] - w[0]))
        .sum();
    Some(area / duration_s / 60.0)
}

/// The label value of `key`, or empty when the recording has no label
/// (a measured file read without its truth sidecar).
fn label_or_empty(rec: &Recording, key: &str) -> String {
    rec.label.get(key).cloned().unwrap_or_default()
}

/// A fact of the measured file's `rubsim.recording` record, else of the
/// label, else empty.
fn info_or_label(rec: &Recording, key: &str) -> String {
    (rec.info.get(key).or_else(|| rec.label.get(key)))
        .cloned()
        .unwrap_or_default()
}

/// Rows of every accelerometer channel of `rec` (named `file`), in channel
/// order, then window order, analysed with `settings`.
pub fn rows(
    file: &str,
    rec: &Recording,
    windowing: Option<Windowing>,
    settings: &Settings,
) -> anyhow::Result<Vec<FeatureRow>> {
    if rec.accel.is_empty() {
        bail!("no accelerometer channel");
    }
    let ctx = Context {
        settings: settings.clone(),
        ..context(rec)?
    };
    let class = label_or_empty(rec, "class");
    let severity_grade = label_or_empty(rec, "severity_grade");
    let (build, index) = (info_or_label(rec, "build"), info_or_label(rec, "index"));
    let mut out = Vec::new();
    for signal in &rec.accel {
        let key = RowKey {
            file: file.to_owned(),
            split: String::new(),
            build: build.clone(),
            index: index.clone(),
            channel: signal.name.clone(),
            class: class.clone(),
            severity_grade: severity_grade.clone(),
            window_index: 0,
            window_start_s: 0.0,
            window_duration_s: signal.samples.len() as f64 / signal.sample_rate_hz,
        };
        channel_rows(rec, signal, &ctx, key, windowing, &mut out)
            .with_context(|| format!("channel {}", signal.name))?;
    }
    Ok(out)
}

fn channel_rows(
    rec: &Recording,
    signal: &Signal,
    ctx: &Context,
    key: RowKey,
    windowing: Option<Windowing>,
    out: &mut Vec<FeatureRow>,
) -> anyhow::Result<()> {
    let fs = signal.sample_rate_hz;
    let x: Vec<f64> = signal.samples.iter().map(|&v| f64::from(v)).collect();
    let ctx = Context {
        signal_unit: signal.unit.clone(),
        ..ctx.clone()
    };
    let Some(w) = windowing else {
        out.push(FeatureRow {
            key,
            features: extract(&x, fs, &ctx)?,
        });
        return Ok(());
    };
    let framing = framing(w, fs, x.len())?;
    for (index, frame) in framing.frames(&x)?.enumerate() {
        let start_s = (index * framing.hop) as f64 / fs;
        let duration_s = framing.frame_len as f64 / fs;
        let window_ctx = Context {
            inner_spool_hz: window_speed_hz(rec, "lp", start_s, duration_s).or(ctx.inner_spool_hz),
            outer_spool_hz: window_speed_hz(rec, "hp", start_s, duration_s).or(ctx.outer_spool_hz),
            inner_tach_s: ctx
                .inner_tach_s
                .as_deref()
                .map(|p| within(p, start_s, duration_s)),
            outer_tach_s: ctx
                .outer_tach_s
                .as_deref()
                .map(|p| within(p, start_s, duration_s)),
            ..ctx.clone()
        };
        let features = extract(frame, fs, &window_ctx)
            .with_context(|| format!("window {index} at {start_s} s"))?;
        out.push(FeatureRow {
            key: RowKey {
                window_index: index,
                window_start_s: start_s,
                window_duration_s: duration_s,
                ..key.clone()
            },
            features,
        });
    }
    Ok(())
}

/// Frames in samples of `w` at `fs` Hz for a record of `len` samples.
fn framing(w: Windowing, fs: f64, len: usize) -> anyhow::Result<Framing> {
    let frame_len = (w.length_s * fs).round() as usize;
    let hop = (w.hop_s * fs).round() as usize;
    let record_s = len as f64 / fs;
    if frame_len < MIN_FRAME_SAMPLES {
        bail!(
            "--per-window {} s is {frame_len} samples at {fs} Hz: allowed: ≥ {MIN_FRAME_SAMPLES} samples",
            w.length_s
        );
    }
    if frame_len > len {
        bail!(
            "--per-window {} s is longer than the record ({record_s} s)",
            w.length_s
        );
    }
    if hop == 0 {
        bail!(
            "--hop {} s is under one sample at {fs} Hz: allowed: ≥ 1 sample",
            w.hop_s
        );
    }
    Ok(Framing::new(frame_len, hop)?)
}

/// Pulses in [start, start + duration) (s), as times from `start_s`.
fn within(pulses_s: &[f64], start_s: f64, duration_s: f64) -> Vec<f64> {
    pulses_s
        .iter()
        .filter(|&&t| t >= start_s && t < start_s + duration_s)
        .map(|t| t - start_s)
        .collect()
}
