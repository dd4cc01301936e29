//! The normal distribution truncated to a window, drawn exactly by its
//! inverse CDF from one uniform number: no redrawing, so a window far in a
//! tail costs the same as any other (redrawing until a value lands in a
//! window 5σ away took millions of draws, and one of negligible probability
//! never ended), and every draw consumes exactly one random number.
//!
//! The window is mapped through the tail function Q(x) = ½ erfc(x/√2) on
//! the side where it lies, so probabilities like Q(5) = 2.9e-7 keep their
//! digits (1 − Φ(5) would keep only 9), and inverted by Newton's method on
//! ln Q from the Abramowitz–Stegun 26.2.23 start (error < 4.5e-4, so three
//! or four steps reach rounding). erfc is the pure-Rust `libm` port, the
//! same bits on every machine.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Q(x) = P(Z > x) for a standard normal Z.
fn tail(x: f64) -> f64 {
    0.5 * libm::erfc(x * FRAC_1_SQRT_2)
}

/// The standard normal density φ(x).
fn density(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * PI).sqrt()
}

/// x with Q(x) = q, for 0 < q < 1.
fn inverse_tail(q: f64) -> f64 {
    if q > 0.5 {
        return -inverse_tail(1.0 - q);
    }
    // Abramowitz & Stegun 26.2.23.
    let t = (-2.0 * q.ln()).sqrt();
    let mut x = t
        - (2.515517 + 0.802853 * t + 0.010328 * t * t)
            / (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
    // Newton on ln Q(x) − ln q (concave, decreasing): quadratic from here.
    for _ in 0..20 {
        let qx = tail(x);
        let step = (qx.ln() - q.ln()) * qx / density(x);
        x += step;
        if step.abs() <= 1e-15 * (1.0 + x.abs()) {
            break;
        }
    }
    x
}

/// Probability that N(mean, std²) falls in [low, high] (std > 0).
pub fn window_probability(mean: f64, std: f64, low: f64, high: f64) -> f64 {
    let (a, b) = ((low - mean) / std, (high - mean) / std);
    if a >= 0.0 {
        tail(a) - tail(b)
    } else if b <= 0.0 {
        tail(-b) - tail(-a)
    } else {
        1.0 - tail(b) - tail(-a)
    }
}

/// N(mean, std²) conditioned on [low, high].
#[derive(Debug, Clone, Copy)]
pub struct TruncatedNormal {
    mean: f64,
    std: f64,
    low: f64,
    high: f64,
}

impl TruncatedNormal {
    /// The distribution; std > 0 and a window of positive probability are
    /// the caller's checks (`Param::check`).
    pub fn new(mean: f64, std: f64, low: f64, high: f64) -> Self {
        TruncatedNormal {
            mean,
            std,
            low,
            high,
        }
    }

    /// The value at uniform number u ∈ [0, 1) (increasing in u when the
    /// window lies above the mean or straddles it).
    pub fn draw(&self, u: f64) -> f64 {
        let (a, b) = (
            (self.low - self.mean) / self.std,
            (self.high - self.mean) / self.std,
        );
        let x = if a >= 0.0 {
            // Upper tail: Q from Q(a) down to Q(b).
            let (qa, qb) = (tail(a), tail(b));
            inverse_tail(qb + (1.0 - u) * (qa - qb))
        } else if b <= 0.0 {
            // Lower tail, by symmetry: −x lies in [−b, −a].
            let (qa, qb) = (tail(-b), tail(-a));
            -inverse_tail(qb + (1.0 - u) * (qa - qb))
        } else {
            // Straddling the mean: Φ(x) = Q(−x) from Φ(a) to Φ(b).
            let (pa, pb) = (tail(-a), 1.0 - tail(b));
            -inverse_tail(pa + u * (pb - pa))
        };
        (self.mean + self.std * x).clamp(self.low, self.high)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mean of N(0, 1) truncated to [a, b]: (φ(a) − φ(b)) / P.
    fn exact_mean(a: f64, b: f64) -> f64 {
        (density(a) - density(b)) / window_probability(0.0, 1.0, a, b)
    }

    /// The mean over a midpoint grid of u (a quadrature of the inverse
    /// CDF, so it converges to the exact mean like 1/n²).
    fn grid_mean(d: &TruncatedNormal, n: usize) -> f64 {
        (0..n)
            .map(|k| d.draw((k as f64 + 0.5) / n as f64))
            .sum::<f64>()
            / n as f64
    }

    #[test]
    fn the_inverse_tail_inverts_the_tail_to_rounding() {
        // Below the mean only where Q(x) is not within rounding of 1.
        for x in [-3.0, -0.5, 0.0, 0.7, 2.0, 5.0, 9.0, 20.0] {
            let back = inverse_tail(tail(x));
            assert!((back - x).abs() < 1e-12 * (1.0 + x.abs()), "{x}: {back}");
        }
    }

    #[test]
    fn draws_have_the_truncated_mean_in_every_position_of_the_window() {
        // Straddling, above and below the mean, and a window 5σ out whose
        // probability (2.9e-7) redrawing needed 3.5 million draws for.
        for (a, b) in [
            (-1.0, 2.0),
            (0.5, 1.5),
            (-3.0, -2.0),
            (5.0, 6.0),
            (5.0, 5.001),
        ] {
            let d = TruncatedNormal::new(0.0, 1.0, a, b);
            let mean = grid_mean(&d, 20_000);
            // Midpoint quadrature error ~ (b − a)/n² ≪ 1e-8.
            assert!((mean - exact_mean(a, b)).abs() < 1e-8, "[{a}, {b}]: {mean}");
            for u in [0.0, 0.3, 0.999_999] {
                assert!((a..=b).contains(&d.draw(u)));
            }
        }
        assert!((window_probability(0.0, 1.0, 5.0, f64::INFINITY) - 2.866_515_7e-7).abs() < 1e-13);
    }

    #[test]
    fn scale_and_shift_follow_mean_and_std() {
        let standard = TruncatedNormal::new(0.0, 1.0, -0.8, 1.9);
        let scaled = TruncatedNormal::new(0.9, 0.05, 0.9 - 0.04, 0.9 + 0.095);
        for u in [0.1, 0.5, 0.93] {
            let expected = 0.9 + 0.05 * standard.draw(u);
            assert!((scaled.draw(u) - expected).abs() < 1e-12);
        }
    }
}
