//! Brick-wall band-pass filters applied in the frequency domain to one
//! unwindowed FFT of the record: the band's bins, doubled and inverse
//! transformed, give the band's analytic signal (its magnitude is the
//! Hilbert envelope). One forward FFT serves every band, so the kurtogram
//! and the envelope share it. The record is treated as periodic (the FFT's
//! circular convolution): a transient near one end leaks to the other.

use std::ops::Range;

use rustfft::num_complex::Complex;

use super::error::{Result, check_positive, check_signal};
use super::spectrum::{FrequencyBand, bin_range, sides};
use crate::fft::{inverse_in_place, real_spectrum};

/// The FFT of a mean-removed record, ready to be cut into bands.
#[derive(Debug, Clone)]
pub struct FilterBank {
    bins: Vec<Complex<f64>>,
    len: usize,
    sample_rate_hz: f64,
}

impl FilterBank {
    /// Transform `signal` (at least 16 finite samples), its mean removed.
    pub fn new(signal: &[f64], sample_rate_hz: f64) -> Result<Self> {
        check_positive("sample_rate_hz", sample_rate_hz)?;
        check_signal("signal", signal, 16)?;
        let mut buffer = signal.to_vec();
        let mut bins = real_spectrum(&mut buffer);
        bins[0] = Complex::new(0.0, 0.0);
        Ok(Self {
            bins,
            len: signal.len(),
            sample_rate_hz,
        })
    }

    /// Record length (samples).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a bank is built from at least 16 samples.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// Bin spacing (Hz).
    pub fn resolution_hz(&self) -> f64 {
        self.sample_rate_hz / self.len as f64
    }

    /// Number of one-sided bins (len/2 + 1).
    pub fn bin_count(&self) -> usize {
        self.bins.len()
    }

    /// Hilbert envelope |x_a(t)| (signal unit) of the record band-passed to
    /// `band`, and its sample rate (Hz): the record's rate divided by the
    /// largest power of two that keeps the rate above both 2 ×
    /// `max_frequency_hz` and twice the band's width. The band is shifted to
    /// baseband first (|x_a| does not change), so its inverse FFT can be that
    /// short; the samples are exactly every 2^j-th full-rate sample, and the
    /// squared envelope, band-limited to the band's width, is not aliased.
    pub fn envelope(&self, band: &FrequencyBand, max_frequency_hz: f64) -> (Vec<f64>, f64) {
        let bins = bin_range(band, self.resolution_hz(), self.bins.len());
        let needed = (2 * bins.len()).max((2.0 * max_frequency_hz / self.resolution_hz()) as usize);
        let mut len = self.len;
        while len.is_multiple_of(2) && len / 2 > needed {
            len /= 2;
        }
        let mut analytic = vec![Complex::new(0.0, 0.0); len];
        for (z, k) in analytic.iter_mut().zip(bins) {
            *z = self.bins[k] * sides(k, self.len);
        }
        inverse_in_place(&mut analytic);
        let scale = 1.0 / self.len as f64;
        let envelope = analytic
            .iter()
            .map(|z| z.norm_sqr().sqrt() * scale)
            .collect();
        (envelope, len as f64 * self.resolution_hz())
    }

    /// The record low-passed (signal unit, mean removed), and its sample
    /// rate (Hz): bins below `pass_hz` kept, bins above `stop_hz` zeroed, a
    /// raised-cosine taper between (zero phase; no ringing from a brick
    /// wall's sharp edge). The rate is the lowest 2^a 3^b 5^c multiple of
    /// the bin spacing that puts `stop_hz` at most at `max_fraction` of it
    /// (the full rate at most): the samples are exactly those of the
    /// filtered record at that rate, from an inverse FFT that short. The
    /// anti-alias step of computed order tracking.
    pub fn low_passed(&self, pass_hz: f64, stop_hz: f64, max_fraction: f64) -> (Vec<f64>, f64) {
        let df = self.resolution_hz();
        let len = next_smooth((stop_hz / (max_fraction * df)).ceil() as usize).min(self.len);
        let mut analytic = vec![Complex::new(0.0, 0.0); len];
        let kept = self.bins.len().min(len.div_ceil(2));
        for (k, (z, bin)) in analytic.iter_mut().zip(&self.bins[..kept]).enumerate() {
            let f = k as f64 * df;
            let gain = if f <= pass_hz {
                1.0
            } else if f >= stop_hz {
                0.0
            } else {
                0.5 * (1.0 + (std::f64::consts::PI * (f - pass_hz) / (stop_hz - pass_hz)).cos())
            };
            *z = bin * (gain * sides(k, self.len));
        }
        inverse_in_place(&mut analytic);
        let scale = 1.0 / self.len as f64;
        let samples = analytic.iter().map(|z| z.re * scale).collect();
        (samples, len as f64 * df)
    }

    /// The band of `bins` as a complex baseband signal (unscaled), written
    /// into `out`: one sample per bin, zero-padded to the next 2^a 3^b 5^c
    /// length (at most a few % more samples, slightly oversampled) so the
    /// FFT never falls back to slow prime-length algorithms.
    pub(crate) fn baseband(&self, bins: Range<usize>, out: &mut Vec<Complex<f64>>) {
        let len = next_smooth(bins.len());
        out.clear();
        out.extend_from_slice(&self.bins[bins]);
        out.resize(len, Complex::new(0.0, 0.0));
        inverse_in_place(out);
    }
}

/// Smallest n' ≥ n whose only prime factors are 2, 3 and 5.
fn next_smooth(n: usize) -> usize {
    (n.max(1)..)
        .find(|&m| {
            let mut r = m;
            for p in [2, 3, 5] {
                while r % p == 0 {
                    r /= p;
                }
            }
            r == 1
        })
        .unwrap_or(n)
}
