//! The per-sample preview of a signal: low-passed and resampled to a rate a
//! viewer's Plot panel draws as a waveform (one message per sample).
//!
//! The filter is a Blackman-windowed sinc evaluated at each output time
//! (so any input/output rate ratio works, e.g. 25.6 kHz → 1 kHz), its taps
//! normalised to unit DC gain. Cutoff (−6 dB) at 0.4 × the output rate,
//! kernel half-width 12 output periods: the Blackman transition band is
//! ±0.125 × the output rate, so the passband is flat to ~0.27 × and the
//! stopband (≥ 70 dB down) starts at ~0.53 × the output rate; only
//! 0.5–0.53 × folds back, and onto the transition band. Near both ends of
//! the signal the kernel is cut off and renormalised.

use std::f64::consts::PI;

/// Cutoff frequency as a fraction of the output rate.
const CUTOFF_FRACTION: f64 = 0.4;
/// Kernel half-width in output sample periods.
const HALF_WIDTH_PERIODS: f64 = 12.0;

/// How a preview was made, for the preview channel's metadata.
pub(crate) const FILTER: &str = "Blackman-windowed sinc low-pass, cutoff 0.4 x preview rate, \
     half-width 12 preview periods, unit DC gain; samples unchanged if the source rate is not \
     above the preview rate";

/// Rate in Hz of the preview of a signal at `rate_hz`: `preview_hz`, or
/// the signal's own rate when that is lower (its preview is then the
/// samples themselves).
pub(crate) fn preview_rate(rate_hz: f64, preview_hz: f64) -> f64 {
    rate_hz.min(preview_hz)
}

/// Number of preview samples of `n` samples at `rate_hz`: one every
/// 1/`out_hz` s from t = 0 up to the last input sample's time.
pub(crate) fn preview_len(n: usize, rate_hz: f64, out_hz: f64) -> usize {
    if n == 0 {
        return 0;
    }
    // The small margin keeps an exact multiple from rounding one short.
    ((n - 1) as f64 * out_hz / rate_hz + 1e-9).floor() as usize + 1
}

/// Preview values of `samples` (at `rate_hz`) at times k / `out_hz` s, for
/// `out_hz` from [`preview_rate`].
pub(crate) fn preview(
    samples: &[f32],
    rate_hz: f64,
    out_hz: f64,
) -> impl Iterator<Item = f32> + '_ {
    let ratio = rate_hz / out_hz; // input samples per output sample, ≥ 1
    let half = HALF_WIDTH_PERIODS * ratio;
    let sinc_step = 2.0 * PI * CUTOFF_FRACTION / ratio; // sinc phase per input sample
    let window_step = PI / half; // window phase per input sample
    (0..preview_len(samples.len(), rate_hz, out_hz)).map(move |k| {
        if ratio == 1.0 {
            return samples[k];
        }
        let centre = k as f64 * ratio;
        let first = (centre - half).ceil().max(0.0) as usize;
        let last = ((centre + half).floor() as usize).min(samples.len() - 1);
        // Phases advance by fixed steps from tap to tap: rotate, don't call
        // sin/cos per tap (error ~1e-13 over a kernel, far below f32).
        let d0 = first as f64 - centre;
        let mut sinc = Rotor::new(sinc_step * d0, sinc_step);
        let mut window = Rotor::new(window_step * d0, window_step);
        let (mut sum, mut weights) = (0.0, 0.0);
        for (i, &x) in samples[first..=last].iter().enumerate() {
            let phase = sinc_step * (d0 + i as f64);
            let s = if phase.abs() < 1e-12 {
                1.0
            } else {
                sinc.sin / phase
            };
            let c = window.cos;
            let w = s * (0.42 + 0.5 * c + 0.08 * (2.0 * c * c - 1.0)); // Blackman
            sum += w * f64::from(x);
            weights += w;
            sinc.advance();
            window.advance();
        }
        (sum / weights) as f32
    })
}

/// sin and cos of a phase that advances by a fixed step.
struct Rotor {
    sin: f64,
    cos: f64,
    step_sin: f64,
    step_cos: f64,
}

impl Rotor {
    fn new(phase: f64, step: f64) -> Self {
        Self {
            sin: phase.sin(),
            cos: phase.cos(),
            step_sin: step.sin(),
            step_cos: step.cos(),
        }
    }

    fn advance(&mut self) {
        (self.sin, self.cos) = (
            self.sin * self.step_cos + self.cos * self.step_sin,
            self.cos * self.step_cos - self.sin * self.step_sin,
        );
    }
}
