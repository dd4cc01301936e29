//! Welch power spectral density: the mean of windowed periodograms of
//! overlapping segments, one-sided, in unit²/Hz, scaled so that it
//! integrates (Σ P_k Δf) to the mean square of the signal. No detrending.
//! Each bin's estimate has a relative standard deviation of about
//! 1/√(segments) (a little more with overlap: 50 % Hann gives ≈ 1.03/√K).

use super::error::{Result, check_positive, check_signal};
use super::framing::Framing;
use super::spectrum::{FrequencyBand, bin_range, sides};
use super::window::Window;
use crate::fft::real_forward;

/// Segment framing and window of a Welch estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WelchConfig {
    pub segments: Framing,
    pub window: Window,
}

impl Default for WelchConfig {
    /// 4096-sample Hann segments with 50 % overlap.
    fn default() -> Self {
        Self {
            segments: Framing {
                frame_len: 4096,
                hop: 2048,
            },
            window: Window::Hann,
        }
    }
}

/// One-sided power spectral density (unit²/Hz).
#[derive(Debug, Clone)]
pub struct Psd {
    resolution_hz: f64,
    density: Vec<f64>,
    averages: usize,
}

impl Psd {
    /// Welch estimate of `signal` sampled at `sample_rate_hz`.
    pub fn welch(signal: &[f64], sample_rate_hz: f64, config: &WelchConfig) -> Result<Self> {
        check_positive("sample_rate_hz", sample_rate_hz)?;
        check_signal("signal", signal, 8)?;
        let len = config.segments.frame_len;
        let w = config.window.samples(len);
        let energy = w.sum_of_squares;
        let plan = real_forward(len);
        let (mut input, mut output, mut scratch) = (
            plan.make_input_vec(),
            plan.make_output_vec(),
            plan.make_scratch_vec(),
        );
        let mut density = vec![0.0; output.len()];
        let mut averages = 0;
        for segment in config.segments.frames(signal)? {
            for ((x, s), w) in input.iter_mut().zip(segment).zip(&w.values) {
                *x = s * w;
            }
            plan.process_with_scratch(&mut input, &mut output, &mut scratch)
                .expect("buffers are sized by the plan itself");
            for (d, c) in density.iter_mut().zip(&output) {
                *d += c.norm_sqr();
            }
            averages += 1;
        }
        for (k, d) in density.iter_mut().enumerate() {
            *d *= sides(k, len) / (sample_rate_hz * energy * averages as f64);
        }
        Ok(Self {
            resolution_hz: sample_rate_hz / len as f64,
            density,
            averages,
        })
    }

    /// Bin spacing (Hz).
    pub fn resolution_hz(&self) -> f64 {
        self.resolution_hz
    }

    /// Density per bin (unit²/Hz); bin k is at k · resolution.
    pub fn density(&self) -> &[f64] {
        &self.density
    }

    /// Number of segments averaged.
    pub fn averages(&self) -> usize {
        self.averages
    }

    /// Power (unit²) of the bins whose centre lies in `band`.
    pub fn band_power(&self, band: &FrequencyBand) -> f64 {
        let bins = bin_range(band, self.resolution_hz, self.density.len());
        self.density[bins].iter().sum::<f64>() * self.resolution_hz
    }

    /// Total power (unit²): the mean square of the signal, in expectation.
    pub fn total_power(&self) -> f64 {
        self.density.iter().sum::<f64>() * self.resolution_hz
    }
}
