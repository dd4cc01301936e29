//! `rubsim waterfall`: the waterfall of one accelerometer of a recording
//! (short-time spectra against time with the spool order lines and the
//! impact order N·f1, and the order-tracked map from the lp tach), as PNG
//! or SVG.

use std::path::PathBuf;

use anyhow::{Context as _, anyhow, bail};

use crate::plot::{self, WaterfallInput};
use crate::record::{self, Recording, Signal, Signals};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Recording (.mcap): a measured or a complete file.
    file: PathBuf,
    /// Figure file, .png or .svg (written whole or not at all).
    #[arg(long)]
    out: PathBuf,
    /// Accelerometer channel; default: the first one stored.
    #[arg(long)]
    channel: Option<String>,
    /// Top of the spectrogram (Hz); default: 2.5 × the fastest N·f1, at
    /// most the Nyquist frequency.
    #[arg(long, value_parser = super::values::positive_frequency_hz)]
    max_frequency: Option<f64>,
    /// Slice length (s); default: the longest that keeps the N·f1 line
    /// within one bin per slice at the recording's sweep rate.
    #[arg(long, value_parser = super::values::seconds)]
    slice: Option<f64>,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    plot::format_of(&a.out).context("--out")?;
    let rec = record::read_signals(&a.file, Signals::Measured)?;
    let file = a.file.display();
    let signal = channel(&rec, a.channel.as_deref()).with_context(|| file.to_string())?;
    let fs = signal.sample_rate_hz;
    if let Some(f) = a.max_frequency.filter(|&f| f > 0.5 * fs) {
        bail!(
            "{file}: --max-frequency {f} Hz: allowed: at most the Nyquist frequency of channel {}, {} Hz",
            signal.name,
            0.5 * fs
        );
    }
    let inner = rec.tach_pulses("lp").ok_or_else(|| {
        anyhow!("{file}: no tach pulses of the inner spool (/tach/lp): a waterfall needs them for the speed and the order tracking")
    })?;
    let blades = rec.blade_count().with_context(|| file.to_string())?;
    let x: Vec<f64> = signal.samples.iter().map(|&v| f64::from(v)).collect();
    let figure = WaterfallInput {
        signal: &x,
        sample_rate_hz: fs,
        channel: &signal.name,
        unit: &signal.unit,
        inner_tach_s: inner,
        outer_tach_s: rec.tach_pulses("hp"),
        blades,
        max_frequency_hz: a.max_frequency,
        slice_s: a.slice,
    }
    .figure()
    .with_context(|| format!("{file}: channel {}", signal.name))?;
    plot::save(&a.out, &figure)
}

/// The accelerometer `name`, or the first; an error lists the channels.
fn channel<'a>(rec: &'a Recording, name: Option<&str>) -> anyhow::Result<&'a Signal> {
    let names = || {
        (rec.accel.iter())
            .map(|s| s.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    match name {
        None => (rec.accel.first()).ok_or_else(|| anyhow!("no accelerometer channel")),
        Some(name) => (rec.accel.iter().find(|s| s.name == name)).ok_or_else(|| {
            anyhow!(
                "--channel {name}: no such accelerometer channel; allowed: {}",
                names()
            )
        }),
    }
}
