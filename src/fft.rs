//! FFT plans, made once per length and thread and reused: a planner per
//! thread keeps its plans cached, so rayon workers never contend on a lock.
//! The scratch buffer is kept per thread too: rustfft's and realfft's
//! `process` allocate and zero a fresh one on every call (measured: 7 % of
//! the feature table's instructions).

use std::cell::RefCell;
use std::sync::Arc;

use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

thread_local! {
    static REAL: RefCell<RealFftPlanner<f64>> = RefCell::new(RealFftPlanner::new());
    static COMPLEX: RefCell<FftPlanner<f64>> = RefCell::new(FftPlanner::new());
    static SCRATCH: RefCell<Vec<Complex<f64>>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` with this thread's scratch buffer, at least `len` long.
fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [Complex<f64>]) -> R) -> R {
    SCRATCH.with(|s| {
        let mut s = s.borrow_mut();
        if s.len() < len {
            s.resize(len, Complex::new(0.0, 0.0));
        }
        f(&mut s[..len])
    })
}

/// The cached real-to-complex forward plan for `len` samples.
pub(crate) fn real_forward(len: usize) -> Arc<dyn RealToComplex<f64>> {
    REAL.with(|p| p.borrow_mut().plan_fft_forward(len))
}

/// The cached complex-to-real inverse plan for `len` samples.
pub(crate) fn real_inverse(len: usize) -> Arc<dyn ComplexToReal<f64>> {
    REAL.with(|p| p.borrow_mut().plan_fft_inverse(len))
}

/// Inverse FFT (unnormalised) of `buffer`, in place.
pub(crate) fn inverse_in_place(buffer: &mut [Complex<f64>]) {
    let plan: Arc<dyn Fft<f64>> = COMPLEX.with(|p| p.borrow_mut().plan_fft_inverse(buffer.len()));
    with_scratch(plan.get_inplace_scratch_len(), |scratch| {
        plan.process_with_scratch(buffer, scratch)
    });
}

/// One-sided spectrum (len/2 + 1 bins) of `input`, which is used as scratch.
pub(crate) fn real_spectrum(input: &mut [f64]) -> Vec<Complex<f64>> {
    let plan = real_forward(input.len());
    let mut output = plan.make_output_vec();
    with_scratch(plan.get_scratch_len(), |scratch| {
        plan.process_with_scratch(input, &mut output, scratch)
    })
    .expect("buffers are sized by the plan itself");
    output
}
