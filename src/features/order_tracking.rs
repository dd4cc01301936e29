//! Computed order tracking: the signal resampled at uniform shaft angle, so
//! a line at a fixed order stays on one bin however the speed moves
//! (Potter 1990; Fyfe & Munck 1997, MSSP 11(2)).
//!
//! 1. **Angle.** θ(t) (revolutions) is the monotone piecewise-cubic Hermite
//!    interpolant (PCHIP, Fritsch & Butland 1984) through (t_k, k) of the
//!    once-per-revolution pulses. Monotone because θ must increase: a
//!    cubic spline can overshoot between unevenly spaced pulses, and a
//!    decreasing θ would resample samples out of time order. Local: a
//!    jittered pulse moves two intervals, not the whole record. Its
//!    derivative is the instantaneous speed Ω(t) (Hz), second-order
//!    accurate in the pulse spacing for a smooth speed.
//! 2. **Anti-aliasing.** An order o is at o·Ω(t) Hz. The record is
//!    low-passed (zero phase, FFT) to pass `max_order`·Ω_max and stop at
//!    1.25 times that, and the angular rate is chosen so that the stop
//!    frequency at the slowest speed Ω_min stays below the angular Nyquist
//!    order with a 10 % margin: no content folds onto a kept order. The
//!    filtered record comes out at the lowest rate that keeps its stop
//!    frequency below 0.4 of it (one short inverse FFT: the order features
//!    of a 2 s, 25.6 kHz record need ~2400 samples, not 51200).
//! 3. **Resampling.** At the times where θ = j / S (S samples per
//!    revolution), by band-limited interpolation of the filtered record: a
//!    Blackman-windowed sinc of ±16 samples, tabulated every 1/512 sample
//!    (a unit sine is read within 5e-5 below 0.3 of the rate and 2.3e-4 at
//!    0.4; after step 2 the content is below 0.4 of it).
//! 4. **Order spectrum.** A windowed amplitude spectrum of a whole number
//!    of revolutions: its bins are 1/revolutions orders apart, so integer
//!    orders fall on bins.

use std::f64::consts::PI;
use std::sync::OnceLock;

use super::error::{FeatureError, Result, check_positive};
use super::filter_bank::FilterBank;
use super::orders::check_pulses;
use super::spectrum::{FrequencyBand, Spectrum};
use super::window::Window;

/// Taps on each side of the interpolation kernel.
const HALF_TAPS: usize = 16;
/// Kernel table points per sample (linear interpolation between them).
const KERNEL_PHASES: usize = 512;
/// Share of the sample rate below which the low-pass passes orders.
const MAX_PASS_FRACTION: f64 = 0.4;
/// Low-pass stop frequency over its pass frequency.
const STOP_OVER_PASS: f64 = 1.25;
/// Angular sample rate over twice the highest order left after the low-pass.
const ANGULAR_MARGIN: f64 = 1.1;

/// Shaft angle θ(t) of one spool from its once-per-revolution pulses:
/// revolution k at pulse k, PCHIP between pulses, straight lines at the
/// end speeds outside them.
///
/// ```
/// use rubsim::features::order_tracking::ShaftAngle;
/// // 40 Hz → 50 Hz: pulses where θ(t) = 40 t + 5 t² is a whole number.
/// let pulses: Vec<f64> = (0..60).map(|k| (-40.0 + (1600.0 + 20.0 * k as f64).sqrt()) / 10.0).collect();
/// let angle = ShaftAngle::from_pulses("tach", &pulses).unwrap();
/// assert!((angle.speed_hz(0.5) - 45.0).abs() < 1e-3);
/// assert!((angle.revolutions(0.5) - 21.25).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ShaftAngle {
    /// Pulse times (s); pulse k is at revolution k.
    times_s: Vec<f64>,
    /// dθ/dt at each pulse (rev/s = Hz).
    slopes_hz: Vec<f64>,
}

impl ShaftAngle {
    /// From pulse times (s), at least 3, finite and strictly increasing;
    /// `name` names the tach in errors.
    pub fn from_pulses(name: &'static str, pulses_s: &[f64]) -> Result<Self> {
        check_pulses(name, pulses_s)?;
        let h: Vec<f64> = pulses_s.windows(2).map(|w| w[1] - w[0]).collect();
        let secant: Vec<f64> = h.iter().map(|h| 1.0 / h).collect();
        let n = pulses_s.len();
        let mut slopes_hz = vec![0.0; n];
        for k in 1..n - 1 {
            let (h0, h1, d0, d1) = (h[k - 1], h[k], secant[k - 1], secant[k]);
            slopes_hz[k] = 3.0 * (h0 + h1) / ((2.0 * h1 + h0) / d0 + (h1 + 2.0 * h0) / d1);
        }
        slopes_hz[0] = end_slope(h[0], h[1], secant[0], secant[1]);
        slopes_hz[n - 1] = end_slope(h[n - 2], h[n - 3], secant[n - 2], secant[n - 3]);
        Ok(Self {
            times_s: pulses_s.to_vec(),
            slopes_hz,
        })
    }

    /// Whole revolutions between the first and the last pulse.
    pub fn revolution_count(&self) -> usize {
        self.times_s.len() - 1
    }

    /// Time of the first and of the last pulse (s).
    pub fn span_s(&self) -> (f64, f64) {
        (self.times_s[0], self.times_s[self.times_s.len() - 1])
    }

    /// Revolutions turned at `t_s` (s) since the first pulse.
    pub fn revolutions(&self, t_s: f64) -> f64 {
        let (first, last) = self.span_s();
        let n = self.times_s.len();
        if t_s <= first {
            return (t_s - first) * self.slopes_hz[0];
        }
        if t_s >= last {
            return (n - 1) as f64 + (t_s - last) * self.slopes_hz[n - 1];
        }
        let k = self.interval(t_s);
        let (h, a, b) = self.scaled_slopes(k);
        k as f64 + hermite(((t_s - self.times_s[k]) / h).clamp(0.0, 1.0), a, b)
    }

    /// Instantaneous speed dθ/dt at `t_s` (rev/s = Hz); the end speeds
    /// outside the pulses.
    pub fn speed_hz(&self, t_s: f64) -> f64 {
        let (first, last) = self.span_s();
        if t_s <= first {
            return self.slopes_hz[0];
        }
        if t_s >= last {
            return self.slopes_hz[self.slopes_hz.len() - 1];
        }
        let k = self.interval(t_s);
        let (h, a, b) = self.scaled_slopes(k);
        hermite_slope((t_s - self.times_s[k]) / h, a, b) / h
    }

    /// The time (s) at which the shaft has turned `revolutions` since the
    /// first pulse (inverse of [`ShaftAngle::revolutions`]).
    pub fn time_at(&self, revolutions: f64) -> f64 {
        let last = self.revolution_count();
        if revolutions <= 0.0 {
            return self.times_s[0] + revolutions / self.slopes_hz[0];
        }
        if revolutions >= last as f64 {
            return self.times_s[last] + (revolutions - last as f64) / self.slopes_hz[last];
        }
        let k = revolutions.floor() as usize;
        self.time_in(k, revolutions - k as f64)
    }

    /// Fastest speed change |dΩ/dt| (Hz/s), from the speed at 33 points
    /// evenly over the pulses: the sweep rate of a run-up or a drift, not
    /// the revolution-to-revolution scatter of the pulse timing.
    pub fn sweep_rate_hz_per_s(&self) -> f64 {
        let (first, last) = self.span_s();
        let step = (last - first) / 32.0;
        (0..32)
            .map(|i| {
                let t = first + i as f64 * step;
                (self.speed_hz(t + step) - self.speed_hz(t)).abs() / step
            })
            .fold(0.0, f64::max)
    }

    /// Slowest and fastest speed (Hz) at the pulses and between them.
    pub fn speed_range_hz(&self) -> (f64, f64) {
        let secants = (self.times_s.windows(2)).map(|w| 1.0 / (w[1] - w[0]));
        (secants.chain(self.slopes_hz.iter().copied()))
            .fold((f64::INFINITY, 0.0), |(lo, hi), s| (lo.min(s), hi.max(s)))
    }

    /// Index k of the pulse interval [t_k, t_{k+1}) holding `t_s`.
    fn interval(&self, t_s: f64) -> usize {
        let k = self.times_s.partition_point(|&t| t <= t_s);
        k.saturating_sub(1).min(self.times_s.len() - 2)
    }

    /// Interval k's length h (s) and its end slopes in revolutions per
    /// interval (h·Ω).
    fn scaled_slopes(&self, k: usize) -> (f64, f64, f64) {
        let h = self.times_s[k + 1] - self.times_s[k];
        (h, h * self.slopes_hz[k], h * self.slopes_hz[k + 1])
    }

    /// Time at which the fraction `u` ∈ [0, 1) of revolution k is turned:
    /// Newton's method on the cubic, bisection when a step leaves the
    /// bracket (the cubic is monotone, so the root is unique).
    fn time_in(&self, k: usize, u: f64) -> f64 {
        let (h, a, b) = self.scaled_slopes(k);
        let (mut lo, mut hi, mut s) = (0.0, 1.0, u);
        for _ in 0..60 {
            let f = hermite(s, a, b) - u;
            if f.abs() < 1e-14 {
                break;
            }
            if f > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            let slope = hermite_slope(s, a, b);
            let next = s - f / slope;
            s = if slope > 0.0 && next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
        }
        self.times_s[k] + s * h
    }
}

/// PCHIP end slope (Hz): the three-point one-sided estimate, kept within
/// [d/3, 3 d] of the end interval's mean speed d, which keeps the end
/// cubic increasing (Fritsch & Carlson 1980) and the end speed > 0.
fn end_slope(h0: f64, h1: f64, d0: f64, d1: f64) -> f64 {
    (((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)).clamp(d0 / 3.0, 3.0 * d0)
}

/// Cubic Hermite on [0, 1] from 0 to 1 with end slopes a and b.
fn hermite(s: f64, a: f64, b: f64) -> f64 {
    let (s2, s3) = (s * s, s * s * s);
    3.0 * s2 - 2.0 * s3 + a * (s3 - 2.0 * s2 + s) + b * (s3 - s2)
}

/// d/ds of [`hermite`].
fn hermite_slope(s: f64, a: f64, b: f64) -> f64 {
    6.0 * s * (1.0 - s) + a * (3.0 * s * s - 4.0 * s + 1.0) + b * (3.0 * s * s - 2.0 * s)
}

/// A signal sampled at uniform shaft angle: `samples_per_revolution`
/// samples per revolution from the first tach pulse over the whole
/// revolutions to the last.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleSignal {
    /// Samples (signal unit, mean removed); sample j at j /
    /// `samples_per_revolution` revolutions from the first pulse.
    pub samples: Vec<f64>,
    /// Angular sample rate (samples per revolution).
    pub samples_per_revolution: usize,
    /// Highest order passed at full amplitude (cycles per revolution);
    /// below the one asked for when 0.4 f_s / Ω_max caps it.
    pub max_order: f64,
}

impl AngleSignal {
    /// `signal` (sampled at `sample_rate_hz`; the pulses' times count from
    /// its first sample) at uniform angle, keeping orders up to
    /// `max_order`. The pulses must lie inside the record
    /// (0 to its duration).
    ///
    /// ```
    /// use rubsim::features::order_tracking::{AngleSignal, ShaftAngle};
    /// use rubsim::features::window::Window;
    /// // 3rd order of a shaft turning 40 → 50 Hz in 1 s: θ(t) = 40 t + 5 t².
    /// let fs = 5000.0;
    /// let theta = |t: f64| 40.0 * t + 5.0 * t * t;
    /// let x: Vec<f64> = (0..5000).map(|i| (2.0 * std::f64::consts::PI * 3.0 * theta(i as f64 / fs)).sin()).collect();
    /// let pulses: Vec<f64> = (0..45).map(|k| (-40.0 + (1600.0 + 20.0 * k as f64).sqrt()) / 10.0).collect();
    /// let angle = ShaftAngle::from_pulses("tach", &pulses).unwrap();
    /// let resampled = AngleSignal::new(&x, fs, &angle, 5.0).unwrap();
    /// let line = resampled.order_spectrum(Window::Hann).unwrap().line(3.0, 0.5).unwrap();
    /// assert!((line.order - 3.0).abs() < 1e-3 && (line.amplitude - 1.0).abs() < 1e-2);
    /// ```
    pub fn new(
        signal: &[f64],
        sample_rate_hz: f64,
        angle: &ShaftAngle,
        max_order: f64,
    ) -> Result<Self> {
        Self::from_bank(&FilterBank::new(signal, sample_rate_hz)?, angle, max_order)
    }

    /// The same from the record's FFT (shared with the envelope analysis).
    pub fn from_bank(bank: &FilterBank, angle: &ShaftAngle, max_order: f64) -> Result<Self> {
        check_positive("max_order", max_order)?;
        let fs = bank.sample_rate_hz();
        let end_s = bank.len() as f64 / fs;
        let (first, last) = angle.span_s();
        if first < 0.0 || last > end_s {
            return Err(FeatureError::InvalidParameter {
                name: "tach pulse times",
                value: if first < 0.0 { first } else { last },
                allowed: format!("must lie within the record, 0 to {end_s} s"),
            });
        }
        let (slowest, fastest) = angle.speed_range_hz();
        let pass_hz = (max_order * fastest).min(MAX_PASS_FRACTION * fs);
        let stop_hz = (STOP_OVER_PASS * pass_hz).min(0.5 * fs);
        let (x, rate_hz) = bank.low_passed(pass_hz, stop_hz, MAX_PASS_FRACTION);
        let per_rev = ((2.0 * ANGULAR_MARGIN * stop_hz / slowest).ceil() as usize).max(4);
        let per_rev = per_rev + per_rev % 2;
        let mut samples = Vec::with_capacity(angle.revolution_count() * per_rev);
        for k in 0..angle.revolution_count() {
            for i in 0..per_rev {
                let t = angle.time_in(k, i as f64 / per_rev as f64);
                samples.push(interpolate(&x, t * rate_hz));
            }
        }
        Ok(Self {
            samples,
            samples_per_revolution: per_rev,
            max_order: pass_hz / fastest,
        })
    }

    /// Order spectrum of the whole signal.
    pub fn order_spectrum(&self, window: Window) -> Result<OrderSpectrum> {
        OrderSpectrum::new(&self.samples, self.samples_per_revolution, window)
    }
}

/// Band-limited value of `x` at fractional sample index `u`: the sum of
/// x[n] · sinc(u − n) · Blackman(u − n) over the 2 × 16 nearest samples
/// (zero outside the record).
fn interpolate(x: &[f64], u: f64) -> f64 {
    let base = u.floor();
    let (phase, w) = kernel_phase(u - base);
    let (lo, hi) = (&kernel_table()[phase], &kernel_table()[phase + 1]);
    let first = base as i64 - (HALF_TAPS as i64 - 1);
    if first >= 0 && first as usize + TAPS <= x.len() {
        // Four partial sums: the taps are independent, one running sum
        // would wait on every addition.
        let x = &x[first as usize..first as usize + TAPS];
        let mut sums = [0.0; 4];
        for ((x, lo), hi) in (x.chunks_exact(4))
            .zip(lo.chunks_exact(4))
            .zip(hi.chunks_exact(4))
        {
            for i in 0..4 {
                sums[i] += x[i] * (lo[i] * (1.0 - w) + hi[i] * w);
            }
        }
        return (sums[0] + sums[1]) + (sums[2] + sums[3]);
    }
    (0..TAPS)
        .filter_map(|t| {
            let n = first + t as i64;
            (n >= 0 && (n as usize) < x.len())
                .then(|| x[n as usize] * (lo[t] * (1.0 - w) + hi[t] * w))
        })
        .sum()
}

/// Taps of the interpolation kernel.
const TAPS: usize = 2 * HALF_TAPS;

/// The kernel's table row at or below `frac` ∈ [0, 1) (in 1/512 sample)
/// and the weight of the next row.
fn kernel_phase(frac: f64) -> (usize, f64) {
    let pos = frac * KERNEL_PHASES as f64;
    let phase = (pos.floor() as usize).min(KERNEL_PHASES - 1);
    (phase, pos - phase as f64)
}

/// sinc(v) · Blackman window over |v| < 16, tabulated every 1/512 sample
/// by phase: row p holds the kernel of the 32 taps n − ⌊u⌋ = −15 … 16 for
/// u − ⌊u⌋ = p / 512 (rows 0 … 512), so one sample reads two contiguous
/// rows, not a sine and two cosines per tap.
fn kernel_table() -> &'static [[f64; TAPS]] {
    static TABLE: OnceLock<Vec<[f64; TAPS]>> = OnceLock::new();
    TABLE.get_or_init(|| {
        (0..=KERNEL_PHASES)
            .map(|p| {
                let frac = p as f64 / KERNEL_PHASES as f64;
                std::array::from_fn(|t| {
                    let v = frac - (t as f64 - (HALF_TAPS as f64 - 1.0));
                    let sinc = if v == 0.0 {
                        1.0
                    } else {
                        (PI * v).sin() / (PI * v)
                    };
                    let phase = PI * v / HALF_TAPS as f64;
                    sinc * (0.42 + 0.5 * phase.cos() + 0.08 * (2.0 * phase).cos())
                })
            })
            .collect()
    })
}

/// A line of an order spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderLine {
    /// Order (cycles per revolution), corrected between bins.
    pub order: f64,
    /// Amplitude (signal unit).
    pub amplitude: f64,
}

/// Amplitude against order of an angle-domain signal: the amplitude-
/// correct [`Spectrum`] with orders where it has hertz.
#[derive(Debug, Clone)]
pub struct OrderSpectrum {
    spectrum: Spectrum,
}

impl OrderSpectrum {
    /// Of `samples` taken `samples_per_revolution` per revolution.
    pub fn new(samples: &[f64], samples_per_revolution: usize, window: Window) -> Result<Self> {
        Ok(Self {
            spectrum: Spectrum::new(samples, samples_per_revolution as f64, window)?,
        })
    }

    /// Bin spacing (orders): 1 / revolutions analysed.
    pub fn resolution_orders(&self) -> f64 {
        self.spectrum.resolution_hz()
    }

    /// Amplitude per bin (signal unit); bin k is at order k · resolution.
    pub fn amplitudes(&self) -> &[f64] {
        self.spectrum.amplitudes()
    }

    /// The largest line within `order` ± `half_width` (orders), corrected
    /// between bins; a band narrower than a bin reads the nearest bin.
    pub fn line(&self, order: f64, half_width: f64) -> Result<OrderLine> {
        let band = FrequencyBand::centred(
            &format!("band of order {order}"),
            order,
            half_width,
            self.spectrum.sample_rate_hz(),
        )?;
        let peak = self.spectrum.peak(&band);
        Ok(OrderLine {
            order: peak.frequency_hz,
            amplitude: peak.amplitude,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interpolator's error on unit sines at 0.1–0.4 of the rate, at
    /// 997 fractional positions away from the ends (measured: 1.6e-5,
    /// 5.0e-5, 2.3e-4; the module doc quotes them).
    #[test]
    fn windowed_sinc_is_flat_below_0_4_of_the_rate() {
        for (fraction, bound) in [(0.1, 3e-5), (0.3, 1e-4), (0.4, 3e-4)] {
            let x: Vec<f64> = (0..400)
                .map(|n| (2.0 * PI * fraction * n as f64 + 0.3).sin())
                .collect();
            let worst = (0..997)
                .map(|i| {
                    let u = 100.0 + 200.0 * i as f64 / 997.0;
                    (interpolate(&x, u) - (2.0 * PI * fraction * u + 0.3).sin()).abs()
                })
                .fold(0.0, f64::max);
            println!("{fraction} of the rate: worst {worst:.2e}");
            assert!(worst < bound, "{fraction}: {worst}");
        }
    }
}
