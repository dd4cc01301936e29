//! Realisations of the engine background: every source's x and y forces,
//! independent stationary Gaussian processes with the source's PSD, drawn
//! in the frequency domain on a periodic grid of L samples at step Δt.
//!
//! Bin k (frequency f_k = k / (L Δt)) gets X_k = σ_k (a + i b), a, b
//! standard normal, σ_k² = S(f_k) L / (4 Δt), so E|X_k|² = S(f_k) L / (2 Δt)
//! and the mean square of x_n = (1/L) Σ X_k e^{2πikn/L} is Σ S(f_k) Δf: the
//! one-sided PSD S. The realisation is periodic in L Δt, so the linear
//! response to it is exactly H(f_k) X_k bin by bin — a steady state with no
//! start-up transient. Draws come from the source's seed only, bin by bin
//! from the lowest, x before y.

use std::ops::Range;

use nalgebra::Complex;
use rand::SeedableRng;
use rand::rngs::StdRng;
use rand_distr::{Distribution, StandardNormal};
use realfft::RealFftPlanner;

use super::excitation::Background;

/// One force input: a DOF and its spectrum over [`ForceSpectra::bins`].
#[derive(Debug, Clone)]
pub struct ForceInput {
    /// Node (0-based).
    pub node: usize,
    /// 0 for x, 1 for y.
    pub direction: usize,
    /// Unnormalised DFT X_k of the force (N), k in the bins.
    pub spectrum: Vec<Complex<f64>>,
}

/// Every background force of a run on one periodic grid.
#[derive(Debug, Clone)]
pub struct ForceSpectra {
    /// Grid length L (samples).
    pub len: usize,
    /// Grid step Δt (s).
    pub dt: f64,
    /// The bins that carry force (the union of the sources' bands).
    pub bins: Range<usize>,
    /// Two inputs (x, y) per source, in source order.
    pub inputs: Vec<ForceInput>,
}

impl ForceSpectra {
    /// Draws the forces of `sources` on L = `len` samples at step `dt` (s).
    pub fn draw(sources: &[Background], len: usize, dt: f64) -> ForceSpectra {
        let band = |b: &Background| bins_of(b, len, dt);
        let bins = sources
            .iter()
            .map(band)
            .filter(|r| !r.is_empty())
            .reduce(|a, b| a.start.min(b.start)..a.end.max(b.end))
            .unwrap_or(0..0);
        let df = 1.0 / (len as f64 * dt);
        let mut inputs = Vec::with_capacity(2 * sources.len());
        for b in sources {
            let mut rng = StdRng::seed_from_u64(b.seed);
            let own = band(b);
            for direction in 0..2 {
                let mut spectrum = vec![Complex::new(0.0, 0.0); bins.len()];
                for k in own.clone() {
                    let sigma = (b.density(k as f64 * df) * len as f64 / (4.0 * dt)).sqrt();
                    let (re, im): (f64, f64) = (
                        StandardNormal.sample(&mut rng),
                        StandardNormal.sample(&mut rng),
                    );
                    spectrum[k - bins.start] = Complex::new(sigma * re, sigma * im);
                }
                inputs.push(ForceInput {
                    node: b.node,
                    direction,
                    spectrum,
                });
            }
        }
        ForceSpectra {
            len,
            dt,
            bins,
            inputs,
        }
    }

    /// Frequency of bin k (Hz).
    pub fn frequency_hz(&self, k: usize) -> f64 {
        k as f64 / (self.len as f64 * self.dt)
    }

    /// The time series (N) of a spectrum over the bins (e.g. an input's, or
    /// a response's), on the L-sample grid.
    pub fn series(&self, spectrum: &[Complex<f64>]) -> Vec<f64> {
        let plan = RealFftPlanner::<f64>::new().plan_fft_inverse(self.len);
        let mut full = plan.make_input_vec();
        full[self.bins.clone()].copy_from_slice(spectrum);
        let mut out = plan.make_output_vec();
        plan.process(&mut full, &mut out)
            .expect("buffers are sized by the plan; DC and Nyquist bins are zero");
        let scale = 1.0 / self.len as f64;
        out.iter_mut().for_each(|x| *x *= scale);
        out
    }
}

/// The bins of a source's band, excluding DC and Nyquist (kept zero so the
/// inverse real FFT is exact).
fn bins_of(b: &Background, len: usize, dt: f64) -> Range<usize> {
    let (lo, hi) = b.shape.band_hz();
    let span = len as f64 * dt;
    let first = ((lo * span).ceil() as usize).max(1);
    let last = ((hi * span).floor() as usize).min(len.saturating_sub(1) / 2);
    if b.rms == 0.0 || first > last {
        return 0..0;
    }
    first..last + 1
}
