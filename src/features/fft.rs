//! FFT plans, made once per length and thread and reused: a planner per
//! thread keeps its plans cached, so rayon workers never contend on a lock.

use std::cell::RefCell;
use std::sync::Arc;

use realfft::{RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

thread_local! {
    static REAL: RefCell<RealFftPlanner<f64>> = RefCell::new(RealFftPlanner::new());
    static COMPLEX: RefCell<FftPlanner<f64>> = RefCell::new(FftPlanner::new());
}

/// The cached real-to-complex forward plan for `len` samples.
pub(crate) fn real_forward(len: usize) -> Arc<dyn RealToComplex<f64>> {
    REAL.with(|p| p.borrow_mut().plan_fft_forward(len))
}

/// The cached complex inverse plan (unnormalised) for `len` points.
pub(crate) fn complex_inverse(len: usize) -> Arc<dyn Fft<f64>> {
    COMPLEX.with(|p| p.borrow_mut().plan_fft_inverse(len))
}

/// One-sided spectrum (len/2 + 1 bins) of `input`, which is used as scratch.
pub(crate) fn real_spectrum(input: &mut [f64]) -> Vec<Complex<f64>> {
    let plan = real_forward(input.len());
    let mut output = plan.make_output_vec();
    plan.process(input, &mut output)
        .expect("buffers are sized by the plan itself");
    output
}
