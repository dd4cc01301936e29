//! The peak-hold envelope of a signal: min, max and RMS of each window of
//! 1/`rate` s, what a waveform editor draws when zoomed out. A 1 kHz
//! low-pass keeps ~1 % of a rub's RMS (its energy is at kHz); the envelope
//! keeps every peak. Window k holds the samples at times in
//! [k / rate, (k + 1) / rate); the message count and size depend only on
//! the signal's length and rate, never on its values.

use std::ops::Range;

/// How an envelope is made, for its channel's metadata.
pub(crate) const WINDOW: &str = "min, max and RMS of the source samples at times in \
     [t, t + 1/rate) for the message's log time t; every sample its own window if the \
     source rate is not above the envelope rate";

/// Rate in Hz of the envelope of a signal at `rate_hz`: `envelope_hz`, or
/// the signal's own rate when that is lower (one window per sample).
pub(crate) fn envelope_rate(rate_hz: f64, envelope_hz: f64) -> f64 {
    rate_hz.min(envelope_hz)
}

/// Number of windows of `n` samples at `rate_hz`: one every 1/`out_hz` s
/// from t = 0 up to the last sample's time.
pub(crate) fn window_count(n: usize, rate_hz: f64, out_hz: f64) -> usize {
    if n == 0 {
        return 0;
    }
    // The small margin keeps an exact multiple from rounding one short.
    ((n - 1) as f64 * out_hz / rate_hz + 1e-9).floor() as usize + 1
}

/// First sample of window `k`: the first index i with i / rate ≥ k / out.
fn window_start(k: usize, rate_hz: f64, out_hz: f64) -> usize {
    (k as f64 * rate_hz / out_hz - 1e-9).ceil().max(0.0) as usize
}

/// One window's extremes and RMS, in the signal's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Window {
    pub min: f32,
    pub max: f32,
    pub rms: f32,
}

/// The sample ranges of the windows of `n` samples at `rate_hz`, at
/// `out_hz` from [`envelope_rate`]: each non-empty, together all samples.
pub(crate) fn windows(n: usize, rate_hz: f64, out_hz: f64) -> impl Iterator<Item = Range<usize>> {
    (0..window_count(n, rate_hz, out_hz)).map(move |k| {
        let first = window_start(k, rate_hz, out_hz);
        first..window_start(k + 1, rate_hz, out_hz).clamp(first + 1, n)
    })
}

/// The windows of `samples` (at `rate_hz`) at `out_hz` from [`envelope_rate`].
pub(crate) fn envelope(
    samples: &[f32],
    rate_hz: f64,
    out_hz: f64,
) -> impl Iterator<Item = Window> + '_ {
    windows(samples.len(), rate_hz, out_hz).map(|r| window(&samples[r]))
}

/// Min, max and RMS of a non-empty slice (sum of squares in f64).
pub(crate) fn window(x: &[f32]) -> Window {
    let (mut min, mut max, mut squares) = (f32::INFINITY, f32::NEG_INFINITY, 0.0f64);
    for &v in x {
        min = min.min(v);
        max = max.max(v);
        squares += f64::from(v) * f64::from(v);
    }
    Window {
        min,
        max,
        rms: (squares / x.len() as f64).sqrt() as f32,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_tile_the_signal_at_a_fractional_ratio() {
        // 25.6 samples per window: starts 0, 26, 52, 77, ...; 51200 samples
        // make exactly 2000 windows, the last ending at the last sample.
        assert_eq!(window_count(51_200, 25_600.0, 1000.0), 2000);
        let starts: Vec<usize> = (0..5).map(|k| window_start(k, 25_600.0, 1000.0)).collect();
        assert_eq!(starts, [0, 26, 52, 77, 103]);
        assert_eq!(window_start(2000, 25_600.0, 1000.0), 51_200);
        // A sample on a window edge (k / out exactly) starts that window.
        assert_eq!(window_start(5, 25_600.0, 1000.0), 128);
    }

    #[test]
    fn a_window_holds_its_extremes_and_rms() {
        let w = window(&[3.0, -4.0, 0.0, 0.0]);
        assert_eq!((w.min, w.max), (-4.0, 3.0));
        assert!((w.rms - 2.5).abs() < 1e-7);
        // Slower than the envelope rate: one window per sample.
        let samples = [1.0, -2.0, 5.0];
        let rate = envelope_rate(300.0, 1000.0);
        let all: Vec<Window> = envelope(&samples, 300.0, rate).collect();
        assert_eq!(all.len(), 3);
        assert_eq!((all[1].min, all[1].max, all[1].rms), (-2.0, -2.0, 2.0));
    }
}
