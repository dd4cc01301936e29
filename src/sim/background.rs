//! The forces of a run that reach the structure as spectra on one periodic
//! grid of L samples at step Δt: the engine background — every source's x
//! and y forces, independent stationary Gaussian processes with the
//! source's PSD, drawn in the frequency domain — and transient force
//! histories (`sim::transient`), transformed.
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

use super::excitation::Background;
use crate::model::DOF_PER_NODE;

/// One force input: a DOF and its spectrum over [`ForceSpectra::bins`].
#[derive(Debug, Clone)]
pub struct ForceInput {
    /// Global DOF (0-based).
    pub dof: usize,
    /// Unnormalised DFT X_k of the force (N), k in the bins.
    pub spectrum: Vec<Complex<f64>>,
}

/// Forces of a run on one periodic grid, as spectra over a range of bins.
#[derive(Debug, Clone)]
pub struct ForceSpectra {
    /// Grid length L (samples).
    pub len: usize,
    /// Grid step Δt (s).
    pub dt: f64,
    /// The bins that carry force.
    pub bins: Range<usize>,
    /// The inputs, in the order added.
    pub inputs: Vec<ForceInput>,
}

impl ForceSpectra {
    /// No force yet, over `bins` of an L = `len` grid at step `dt` (s).
    pub fn new(len: usize, dt: f64, bins: Range<usize>) -> ForceSpectra {
        ForceSpectra {
            len,
            dt,
            bins,
            inputs: Vec::new(),
        }
    }

    /// The union of the sources' bands on an L-grid at step `dt` (s).
    pub fn band(sources: &[Background], len: usize, dt: f64) -> Range<usize> {
        sources
            .iter()
            .map(|b| bins_of(b, len, dt))
            .filter(|r| !r.is_empty())
            .reduce(|a, b| a.start.min(b.start)..a.end.max(b.end))
            .unwrap_or(0..0)
    }

    /// The background of `sources` alone, over their band.
    pub fn draw(sources: &[Background], len: usize, dt: f64) -> ForceSpectra {
        let mut s = ForceSpectra::new(len, dt, Self::band(sources, len, dt));
        s.add_background(sources);
        s
    }

    /// Draws the x and y forces of every source (two inputs each, in
    /// source order) within `bins`.
    pub fn add_background(&mut self, sources: &[Background]) {
        let (len, dt) = (self.len, self.dt);
        let df = 1.0 / (len as f64 * dt);
        for b in sources {
            let mut rng = StdRng::seed_from_u64(b.seed);
            let own = bins_of(b, len, dt);
            for direction in 0..2 {
                let mut spectrum = vec![Complex::new(0.0, 0.0); self.bins.len()];
                for k in own.clone() {
                    let sigma = (b.density(k as f64 * df) * len as f64 / (4.0 * dt)).sqrt();
                    let (re, im): (f64, f64) = (
                        StandardNormal.sample(&mut rng),
                        StandardNormal.sample(&mut rng),
                    );
                    if let Some(x) = spectrum.get_mut(k.wrapping_sub(self.bins.start)) {
                        *x = Complex::new(sigma * re, sigma * im);
                    }
                }
                self.inputs.push(ForceInput {
                    dof: DOF_PER_NODE * b.node + direction,
                    spectrum,
                });
            }
        }
    }

    /// A force history on `dof`, `series` on the L-grid (N): its spectrum
    /// within the bins (the rest is dropped: above them it would not reach
    /// the recording).
    pub fn add_series(&mut self, dof: usize, series: &[f64]) {
        let plan = crate::fft::real_forward(self.len);
        let mut input = plan.make_input_vec();
        input[..series.len().min(self.len)].copy_from_slice(&series[..series.len().min(self.len)]);
        let mut full = plan.make_output_vec();
        plan.process(&mut input, &mut full)
            .expect("buffers are sized by the plan");
        self.inputs.push(ForceInput {
            dof,
            spectrum: full[self.bins.clone()].to_vec(),
        });
    }

    /// Frequency of bin k (Hz).
    pub fn frequency_hz(&self, k: usize) -> f64 {
        k as f64 / (self.len as f64 * self.dt)
    }

    /// The time series (N) of a spectrum over the bins (e.g. an input's, or
    /// a response's), on the L-sample grid.
    pub fn series(&self, spectrum: &[Complex<f64>]) -> Vec<f64> {
        let mut buffers = InverseBuffers::default();
        self.series_in(spectrum, &mut buffers);
        buffers.out
    }

    /// [`ForceSpectra::series`] in `buffers`, kept across the series of a
    /// run: a run's several outputs then touch their long buffers once
    /// (fresh pages cost as much as the transform).
    pub fn series_in<'b>(
        &self,
        spectrum: &[Complex<f64>],
        buffers: &'b mut InverseBuffers,
    ) -> &'b [f64] {
        let plan = crate::fft::real_inverse(self.len);
        let zero = Complex::new(0.0, 0.0);
        let InverseBuffers { full, out, scratch } = buffers;
        full.clear();
        full.resize(self.len / 2 + 1, zero);
        full[self.bins.clone()].copy_from_slice(spectrum);
        out.resize(self.len, 0.0);
        scratch.resize(plan.get_scratch_len(), zero);
        plan.process_with_scratch(full, out, scratch)
            .expect("buffers are sized by the plan; DC and Nyquist bins are zero");
        let scale = 1.0 / self.len as f64;
        out.iter_mut().for_each(|x| *x *= scale);
        out
    }
}

/// The buffers of an inverse transform on the L-sample grid.
#[derive(Debug, Default)]
pub struct InverseBuffers {
    full: Vec<Complex<f64>>,
    out: Vec<f64>,
    scratch: Vec<Complex<f64>>,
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
