//! Second-order IIR sections (transposed direct form II) from analog
//! prototypes by the bilinear transform, pre-warped at the design frequency
//! so the digital response at that frequency equals the analog one exactly.
//! Used for the accelerometer's mounted resonance, the mounting transfer
//! (peaking sections) and the AC-coupling high-pass. Coefficients are normalised (a0 = 1); a first-order section
//! has b2 = a2 = 0.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// A digital biquad H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    pub b: [f64; 3],
    pub a: [f64; 2],
}

/// tan(π f / fs): the pre-warped, normalised frequency of the bilinear map,
/// so that s/ω0 = (1/w) (1 − z⁻¹)/(1 + z⁻¹) puts f exactly at ω0.
fn prewarp(frequency_hz: f64, sample_rate_hz: f64) -> f64 {
    (PI * frequency_hz / sample_rate_hz).tan()
}

impl Biquad {
    /// Second-order analog prototype N(p)/D(p) in p = s/ω0, coefficients in
    /// ascending powers of p, mapped at ω0 = 2π `frequency_hz`.
    fn bilinear2(num: [f64; 3], den: [f64; 3], frequency_hz: f64, sample_rate_hz: f64) -> Self {
        let w = prewarp(frequency_hz, sample_rate_hz);
        // p^k · w²(1 + z⁻¹)² = w^(2−k) (1 − z⁻¹)^k (1 + z⁻¹)^(2−k).
        let map = |c: [f64; 3]| {
            [
                c[0] * w * w + c[1] * w + c[2],
                2.0 * (c[0] * w * w - c[2]),
                c[0] * w * w - c[1] * w + c[2],
            ]
        };
        let (n, d) = (map(num), map(den));
        Self {
            b: [n[0] / d[0], n[1] / d[0], n[2] / d[0]],
            a: [d[1] / d[0], d[2] / d[0]],
        }
    }

    /// Mounted accelerometer resonance: the second-order low-pass
    /// H(s) = ω_r² / (s² + (ω_r/Q) s + ω_r²), unit gain at DC, gain Q at the
    /// natural frequency f_r (Hz), peak gain Q/√(1 − 1/(4Q²)) just below it.
    /// Requires 0 < f_r < fs/2 and Q > 0 (checked by the spec).
    pub fn mounted_resonance(frequency_hz: f64, quality_factor: f64, sample_rate_hz: f64) -> Self {
        Self::bilinear2(
            [1.0, 0.0, 0.0],
            [1.0, 1.0 / quality_factor, 1.0],
            frequency_hz,
            sample_rate_hz,
        )
    }

    /// Peaking section: H(s) = (p² + (A/Q) p + 1) / (p² + p/(A Q) + 1),
    /// p = s/ω0, A = 10^(gain/40): unit gain at DC and far above, `gain_db`
    /// (dB) at `frequency_hz` (Hz), bandwidth set by Q — a smooth bump or dip
    /// of the kind a sensor mount and its bracket add to the transfer.
    pub fn peaking(
        frequency_hz: f64,
        gain_db: f64,
        quality_factor: f64,
        sample_rate_hz: f64,
    ) -> Self {
        let a = 10f64.powf(gain_db / 40.0);
        Self::bilinear2(
            [1.0, a / quality_factor, 1.0],
            [1.0, 1.0 / (a * quality_factor), 1.0],
            frequency_hz,
            sample_rate_hz,
        )
    }

    /// Butterworth high-pass of order 1 (H = p/(1 + p), an RC coupling) or
    /// 2 (H = p²/(1 + √2 p + p²)), −3 dB at `corner_hz` (Hz).
    pub fn high_pass(corner_hz: f64, order: u8, sample_rate_hz: f64) -> Self {
        if order == 1 {
            // p · w(1 + z⁻¹) = 1 − z⁻¹ and 1 · w(1 + z⁻¹): no cancelling pole at z = −1.
            let w = prewarp(corner_hz, sample_rate_hz);
            let g = 1.0 / (1.0 + w);
            Self {
                b: [g, -g, 0.0],
                a: [(w - 1.0) * g, 0.0],
            }
        } else {
            Self::bilinear2(
                [0.0, 0.0, 1.0],
                [1.0, 2.0 * FRAC_1_SQRT_2, 1.0],
                corner_hz,
                sample_rate_hz,
            )
        }
    }

    /// Filters `signal` in place, starting from rest (zero state).
    pub fn process_in_place(&self, signal: &mut [f64]) {
        let ([b0, b1, b2], [a1, a2]) = (self.b, self.a);
        let (mut s1, mut s2) = (0.0, 0.0);
        for x in signal.iter_mut() {
            let y = b0 * *x + s1;
            s1 = b1 * *x - a1 * y + s2;
            s2 = b2 * *x - a2 * y;
            *x = y;
        }
    }
}
