//! The dot product the hot loops share.

/// Dot product with eight independent partial sums: the hot loop of the
/// integrator's steps and of the FIR filters, written so the compiler can
/// keep it in vector registers (a single running sum is one long
/// dependency chain). Deterministic: the summation order depends only on
/// the length.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    acc.iter().sum::<f64>() + tail
}
