//! Waterfall data of one channel: short-time amplitude spectra against
//! time ([`Spectrogram`]), and their order-tracked counterpart, order
//! spectra of consecutive stretches of the angle-resampled signal
//! ([`OrderMap`]), where a line at a fixed order is a straight ridge
//! however the speed moves.

use super::error::{FeatureError, Result, check_positive};
use super::order_tracking::{AngleSignal, OrderSpectrum, ShaftAngle};
use super::spectrum::Spectrum;
use super::window::Window;

/// Slices overlap by 3/4: Hann slices weight every sample evenly from 1/2
/// on; 3/4 draws a line's time course without gaps between slices.
const HOP_DIVISOR: usize = 4;
/// Bins per slowest spool speed: 1×, 2× and ½× lines stand 4 bins apart.
const BINS_PER_SPEED: f64 = 4.0;
/// Longest slice (s), and the share of the record it may take at most.
const MAX_SLICE_S: f64 = 1.0;
const MAX_SLICE_SHARE: f64 = 0.25;
/// Fewest revolutions per order-map slice (resolution 1/4 order).
const MIN_SLICE_REVOLUTIONS: usize = 4;

/// Hann slice length (s) for a waterfall: the longest for which the
/// fastest-moving line drawn, sweeping at `line_sweep_hz_per_s` (order ×
/// dΩ/dt), moves less than one bin within a slice (T ≤ 1/√sweep), but at
/// least `BINS_PER_SPEED`/Ω_min so the orders of the slowest spool resolve,
/// and at most min(1 s, a quarter of the record) at steady speed.
///
/// ```
/// use rubsim::features::waterfall::slice_length_s;
/// // 6th order of a run-up at 3.2 Hz/s: 1/√19.2 = 0.228 s slices.
/// assert!((slice_length_s(24.0, 6.0 * 3.2, 10.0) - 0.2282).abs() < 1e-4);
/// // Steady 40 Hz over 2 s: a quarter of the record.
/// assert_eq!(slice_length_s(40.0, 0.0, 2.0), 0.5);
/// ```
pub fn slice_length_s(slowest_hz: f64, line_sweep_hz_per_s: f64, record_s: f64) -> f64 {
    let steady = MAX_SLICE_S.min(MAX_SLICE_SHARE * record_s);
    let unsmeared = if line_sweep_hz_per_s > 0.0 {
        line_sweep_hz_per_s.sqrt().recip().min(steady)
    } else {
        steady
    };
    unsmeared.max(BINS_PER_SPEED / slowest_hz)
}

/// Short-time amplitude spectra (Hann, amplitude-correct) of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrogram {
    /// Slice centres (s from the record's first sample).
    pub times_s: Vec<f64>,
    /// Slice length (s) and step between slices (s).
    pub slice_s: f64,
    pub hop_s: f64,
    /// Bin spacing (Hz); bin k at k · resolution.
    pub resolution_hz: f64,
    /// Amplitude (signal unit) per slice, bins 0 to `max_frequency_hz`.
    pub amplitudes: Vec<Vec<f64>>,
}

impl Spectrogram {
    /// Slices of `slice_s` (rounded to whole samples) every quarter slice,
    /// up to `max_frequency_hz` (at most Nyquist).
    ///
    /// ```
    /// use rubsim::features::waterfall::Spectrogram;
    /// let fs = 1000.0;
    /// let x: Vec<f64> = (0..2000).map(|i| (2.0 * std::f64::consts::PI * 50.0 * i as f64 / fs).sin()).collect();
    /// let s = Spectrogram::new(&x, fs, 0.2, 100.0).unwrap();
    /// assert_eq!((s.times_s.len(), s.resolution_hz, s.amplitudes[0].len()), (37, 5.0, 21));
    /// assert!((s.amplitudes[3][10] - 1.0).abs() < 1e-9); // 50 Hz = bin 10
    /// ```
    pub fn new(
        signal: &[f64],
        sample_rate_hz: f64,
        slice_s: f64,
        max_frequency_hz: f64,
    ) -> Result<Self> {
        check_positive("sample_rate_hz", sample_rate_hz)?;
        check_positive("slice_s", slice_s)?;
        check_positive("max_frequency_hz", max_frequency_hz)?;
        let nyquist = 0.5 * sample_rate_hz;
        if max_frequency_hz > nyquist {
            return Err(FeatureError::InvalidParameter {
                name: "max_frequency_hz",
                value: max_frequency_hz,
                allowed: format!("must be at most the Nyquist frequency, {nyquist} Hz"),
            });
        }
        let len = (slice_s * sample_rate_hz).round() as usize;
        if len > signal.len() {
            return Err(FeatureError::TooShort {
                name: "signal (one waterfall slice)",
                len: signal.len(),
                min: len,
            });
        }
        let hop = (len / HOP_DIVISOR).max(1);
        let resolution_hz = sample_rate_hz / len as f64;
        let bins = (max_frequency_hz / resolution_hz).floor() as usize + 1;
        let mut times_s = Vec::new();
        let mut amplitudes = Vec::new();
        for start in (0..=signal.len() - len).step_by(hop) {
            let spectrum =
                Spectrum::new(&signal[start..start + len], sample_rate_hz, Window::Hann)?;
            times_s.push((start as f64 + 0.5 * len as f64) / sample_rate_hz);
            amplitudes.push(spectrum.amplitudes()[..bins].to_vec());
        }
        Ok(Self {
            times_s,
            slice_s: len as f64 / sample_rate_hz,
            hop_s: hop as f64 / sample_rate_hz,
            resolution_hz,
            amplitudes,
        })
    }
}

/// Order spectra (Hann) of consecutive stretches of whole revolutions of
/// an angle-resampled record, against time.
#[derive(Debug, Clone)]
pub struct OrderMap {
    /// Time (s) at the middle revolution of each slice.
    pub times_s: Vec<f64>,
    /// Revolutions per slice, and per step between slices.
    pub slice_revolutions: usize,
    pub hop_revolutions: usize,
    /// Bin spacing (orders) = 1 / `slice_revolutions`.
    pub resolution_orders: f64,
    /// Amplitude (signal unit) per slice, orders 0 to `max_order`.
    pub amplitudes: Vec<Vec<f64>>,
}

impl OrderMap {
    /// Slices of `slice_revolutions` (at least 4, at most the record's)
    /// every quarter slice, up to `max_order` (at most the resampling's).
    pub fn new(
        resampled: &AngleSignal,
        angle: &ShaftAngle,
        slice_revolutions: usize,
        max_order: f64,
    ) -> Result<Self> {
        check_positive("max_order", max_order)?;
        let revolutions = resampled.samples.len() / resampled.samples_per_revolution;
        if slice_revolutions < MIN_SLICE_REVOLUTIONS || slice_revolutions > revolutions {
            return Err(FeatureError::InvalidParameter {
                name: "slice_revolutions",
                value: slice_revolutions as f64,
                allowed: format!(
                    "must be from {MIN_SLICE_REVOLUTIONS} to the {revolutions} revolutions of the tach"
                ),
            });
        }
        let per_rev = resampled.samples_per_revolution;
        let hop_revolutions = (slice_revolutions / HOP_DIVISOR).max(1);
        let resolution_orders = 1.0 / slice_revolutions as f64;
        let top = max_order.min(resampled.max_order);
        let bins = (top / resolution_orders).floor() as usize + 1;
        let mut times_s = Vec::new();
        let mut amplitudes = Vec::new();
        for first in (0..=revolutions - slice_revolutions).step_by(hop_revolutions) {
            let samples =
                &resampled.samples[first * per_rev..(first + slice_revolutions) * per_rev];
            let spectrum = OrderSpectrum::new(samples, per_rev, Window::Hann)?;
            times_s.push(angle.time_at(first as f64 + 0.5 * slice_revolutions as f64));
            amplitudes.push(spectrum.amplitudes()[..bins].to_vec());
        }
        Ok(Self {
            times_s,
            slice_revolutions,
            hop_revolutions,
            resolution_orders,
            amplitudes,
        })
    }
}
