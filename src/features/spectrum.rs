//! Windowed one-sided amplitude spectrum, amplitude-correct: a sine of
//! amplitude a reads a at its bin (exactly on a bin centre, or anywhere after
//! [`Spectrum::peak`]'s window correction); the DC bin reads the mean.
//! Band power uses the same FFT with power scaling, so a sine of amplitude a
//! wholly inside a band contributes a²/2 (unit²).

use std::ops::Range;

use super::error::{FeatureError, Result, check_positive, check_signal};
use super::window::Window;
use crate::fft::real_spectrum;

/// A closed frequency interval [low, high] in Hz, checked against a sample rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyBand {
    pub low_hz: f64,
    pub high_hz: f64,
}

impl FrequencyBand {
    /// A band with 0 ≤ low < high ≤ Nyquist; `name` names it in the error.
    pub fn new(name: &str, low_hz: f64, high_hz: f64, sample_rate_hz: f64) -> Result<Self> {
        check_positive("sample_rate_hz", sample_rate_hz)?;
        let nyquist_hz = 0.5 * sample_rate_hz;
        // Written so that NaN edges fail too.
        let valid = low_hz >= 0.0 && high_hz > low_hz && high_hz <= nyquist_hz;
        if valid {
            Ok(Self { low_hz, high_hz })
        } else {
            Err(FeatureError::InvalidBand {
                name: name.to_string(),
                low_hz,
                high_hz,
                nyquist_hz,
            })
        }
    }

    /// The band [centre − half_width, centre + half_width].
    pub fn centred(
        name: &str,
        centre_hz: f64,
        half_width_hz: f64,
        sample_rate_hz: f64,
    ) -> Result<Self> {
        check_positive("half_width_hz", half_width_hz)?;
        Self::new(
            name,
            centre_hz - half_width_hz,
            centre_hz + half_width_hz,
            sample_rate_hz,
        )
    }

    pub fn centre_hz(&self) -> f64 {
        0.5 * (self.low_hz + self.high_hz)
    }

    pub fn width_hz(&self) -> f64 {
        self.high_hz - self.low_hz
    }
}

/// 2 for a one-sided bin k of a length-`len` FFT whose negative-frequency
/// image folds onto it; 1 for DC and (even `len`) Nyquist.
pub(crate) fn sides(k: usize, len: usize) -> f64 {
    if k == 0 || 2 * k == len { 1.0 } else { 2.0 }
}

/// Bins k < `bins` whose centre k · resolution lies in `band`.
pub(crate) fn bin_range(band: &FrequencyBand, resolution_hz: f64, bins: usize) -> Range<usize> {
    let start = (band.low_hz / resolution_hz).ceil() as usize;
    let end = ((band.high_hz / resolution_hz).floor() as usize + 1).min(bins);
    start.min(end)..end
}

/// A spectral line: frequency (Hz) and amplitude (signal unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    pub frequency_hz: f64,
    pub amplitude: f64,
}

/// One-sided amplitude spectrum of a windowed record.
#[derive(Debug, Clone)]
pub struct Spectrum {
    resolution_hz: f64,
    window: Window,
    /// Peak amplitude per bin, signal unit.
    amplitudes: Vec<f64>,
    /// Equivalent noise bandwidth of the window in bins, N Σw² / (Σw)².
    enbw_bins: f64,
    /// Record length (samples).
    len: usize,
}

impl Spectrum {
    /// Spectrum of the whole `signal` (no zero padding, no mean removal).
    pub fn new(signal: &[f64], sample_rate_hz: f64, window: Window) -> Result<Self> {
        check_positive("sample_rate_hz", sample_rate_hz)?;
        check_signal("signal", signal, 8)?;
        let n = signal.len();
        let w = window.samples(n);
        let mut buffer: Vec<f64> = signal.iter().zip(&w.values).map(|(x, w)| x * w).collect();
        let bins = real_spectrum(&mut buffer);
        let (coherent, energy) = (w.sum, w.sum_of_squares);
        let mut spectrum = Self {
            resolution_hz: sample_rate_hz / n as f64,
            window,
            amplitudes: Vec::with_capacity(bins.len()),
            enbw_bins: n as f64 * energy / (coherent * coherent),
            len: n,
        };
        spectrum.amplitudes = bins
            .iter()
            .enumerate()
            .map(|(k, c)| c.norm_sqr().sqrt() * spectrum.sides(k) / coherent)
            .collect();
        Ok(spectrum)
    }

    /// 2 for bins whose negative-frequency image folds onto them, else 1.
    fn sides(&self, k: usize) -> f64 {
        if k == 0 || 2 * k == self.len {
            1.0
        } else {
            2.0
        }
    }

    /// Bin spacing (Hz).
    pub fn resolution_hz(&self) -> f64 {
        self.resolution_hz
    }

    /// Sample rate (Hz) of the record it was computed from.
    pub fn sample_rate_hz(&self) -> f64 {
        self.resolution_hz * self.len as f64
    }

    pub fn window(&self) -> Window {
        self.window
    }

    /// Amplitude per bin (signal unit); bin k is at k · resolution.
    pub fn amplitudes(&self) -> &[f64] {
        &self.amplitudes
    }

    /// Bins whose centre lies in `band`, clipped to the spectrum.
    pub fn bins(&self, band: &FrequencyBand) -> Range<usize> {
        bin_range(band, self.resolution_hz, self.amplitudes.len())
    }

    /// Power (unit², mean square) in `band`: Σ A_k² / (2 · ENBW) over its bins.
    pub fn band_power(&self, band: &FrequencyBand) -> f64 {
        self.bins(band)
            .map(|k| self.amplitudes[k] * self.amplitudes[k] / self.sides(k))
            .sum::<f64>()
            / self.enbw_bins
    }

    /// Largest line in `band`, with frequency and amplitude corrected between
    /// bins from the window's own transform: the offset δ solves
    /// |W(1−δ)|/|W(δ)| = A_neighbour/A_max (exact for one tone), and the
    /// amplitude is A_max/|W(δ)|. A band narrower than a bin reads the bin
    /// nearest its centre.
    pub fn peak(&self, band: &FrequencyBand) -> Peak {
        let range = self.bins(band);
        let k = if range.is_empty() {
            ((band.centre_hz() / self.resolution_hz).round() as usize)
                .min(self.amplitudes.len() - 1)
        } else {
            range
                .max_by(|&a, &b| self.amplitudes[a].total_cmp(&self.amplitudes[b]))
                .unwrap_or(0)
        };
        let a = &self.amplitudes;
        let delta = if k == 0 || k + 1 >= a.len() || a[k] <= 0.0 {
            0.0
        } else if a[k + 1] >= a[k - 1] {
            self.window.bin_offset(a[k + 1] / a[k])
        } else {
            -self.window.bin_offset(a[k - 1] / a[k])
        };
        Peak {
            frequency_hz: (k as f64 + delta) * self.resolution_hz,
            amplitude: a[k] / self.window.response(delta),
        }
    }
}
