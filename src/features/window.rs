//! Spectral windows as cosine sums in periodic (DFT-even) form,
//! w[n] = Σ_k (−1)^k a_k cos(2π k n / N), with the window's transform near
//! its main lobe, used to correct peak amplitude and frequency between bins.

use std::f64::consts::PI;

/// A spectral window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Window {
    /// No taper: best resolution, 36 % scalloping loss between bins.
    Rectangular,
    /// Hann: the general-purpose default (ENBW 1.5 bins).
    #[default]
    Hann,
    /// Flat-top HFT95 (Heinzel, Rüdiger & Schilling 2002): a tone reads
    /// within ±0.05 % anywhere between bins, sidelobes −95 dB, ENBW 3.81
    /// bins. (MATLAB's `flattopwin` scallops by 0.11 %.)
    FlatTop,
}

impl Window {
    /// Stable lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Window::Rectangular => "rectangular",
            Window::Hann => "hann",
            Window::FlatTop => "flattop",
        }
    }

    /// Cosine-sum coefficients a_k (all positive; only their ratios matter).
    fn cosine_terms(self) -> &'static [f64] {
        match self {
            Window::Rectangular => &[1.0],
            Window::Hann => &[0.5, 0.5],
            Window::FlatTop => &[1.0, 1.938_337_9, 1.304_520_2, 0.402_827_0, 0.035_066_5],
        }
    }

    /// The `n` window samples.
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        let terms = self.cosine_terms();
        (0..n)
            .map(|i| {
                let phase = 2.0 * PI * i as f64 / n as f64;
                terms
                    .iter()
                    .enumerate()
                    .map(|(k, a)| {
                        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                        sign * a * (k as f64 * phase).cos()
                    })
                    .sum()
            })
            .collect()
    }

    /// |W(δ)| / |W(0)|: the gain for a tone `offset_bins` bins away from a
    /// bin centre (large-N form, W(δ) ∝ Σ a_k [sinc(δ−k) + sinc(δ+k)] / 2;
    /// the relative error is O((δ/N)²)).
    pub fn response(self, offset_bins: f64) -> f64 {
        let terms = self.cosine_terms();
        let sum: f64 = terms
            .iter()
            .enumerate()
            .map(|(k, a)| {
                if k == 0 {
                    a * sinc(offset_bins)
                } else {
                    let k = k as f64;
                    0.5 * a * (sinc(offset_bins - k) + sinc(offset_bins + k))
                }
            })
            .sum();
        (sum / terms[0]).abs()
    }
}

/// Normalised sinc, sin(πx)/(πx).
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        1.0
    } else {
        (PI * x).sin() / (PI * x)
    }
}
