//! The dot product the hot loops share.

/// Dot product with eight independent partial sums: the hot loop of the
/// integrator's steps and of the FIR filters, written so the compiler can
/// keep it in vector registers (a single running sum is one long
/// dependency chain). Deterministic: the summation order depends only on
/// the length, and each product-sum is one `f64::mul_add` (IEEE fused,
/// correctly rounded), so every CPU gives the same bits: compiled for the
/// CPU's widest vectors and its FMA ([`pulp`]), in software where a CPU
/// has no FMA (slower, the same bits).
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    pulp::Arch::new().dispatch(Dot(a, b))
}

/// [`dot`] as dispatched code: a closure would not be inlined into the
/// CPU-specific function, and its `mul_add`s would become library calls.
struct Dot<'a>(&'a [f64], &'a [f64]);

impl pulp::WithSimd for Dot<'_> {
    type Output = f64;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> f64 {
        fused(self.0, self.1)
    }
}

/// [`dot`]'s arithmetic.
#[inline(always)]
fn fused(a: &[f64], b: &[f64]) -> f64 {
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
            acc[k] = x[k].mul_add(y[k], acc[k]);
        }
    }
    acc.iter().sum::<f64>() + tail
}
