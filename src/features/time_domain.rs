//! Time-domain condition indicators of a record x[0..n], signal units unless
//! said. Ratios of a constant (zero) signal are NaN: 0/0 has no value.

use super::error::{Result, check_signal};

/// Statistical and shape features of a record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeFeatures {
    /// μ = Σx / n.
    pub mean: f64,
    /// √(Σx² / n), mean included.
    pub rms: f64,
    /// max |x|.
    pub peak: f64,
    /// max x − min x.
    pub peak_to_peak: f64,
    /// peak / rms (a sine: √2).
    pub crest_factor: f64,
    /// m4 / m2² with central moments m_j = Σ(x−μ)^j / n; not excess:
    /// Gaussian 3, sine 1.5.
    pub kurtosis: f64,
    /// m3 / m2^{3/2}.
    pub skewness: f64,
    /// peak / (Σ|x| / n).
    pub impulse_factor: f64,
    /// rms / (Σ|x| / n).
    pub shape_factor: f64,
    /// peak / (Σ√|x| / n)².
    pub clearance_factor: f64,
}

impl TimeFeatures {
    /// Features of `signal` (at least 2 finite samples).
    pub fn new(signal: &[f64]) -> Result<Self> {
        check_signal("signal", signal, 2)?;
        let n = signal.len() as f64;
        let mean = signal.iter().sum::<f64>() / n;
        let (mut m2, mut m3, mut m4) = (0.0, 0.0, 0.0);
        let (mut square, mut abs, mut root) = (0.0, 0.0, 0.0);
        let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
        for &x in signal {
            let d = x - mean;
            let d2 = d * d;
            m2 += d2;
            m3 += d2 * d;
            m4 += d2 * d2;
            square += x * x;
            abs += x.abs();
            root += x.abs().sqrt();
            min = min.min(x);
            max = max.max(x);
        }
        let (m2, m3, m4) = (m2 / n, m3 / n, m4 / n);
        let (rms, mean_abs, mean_root) = ((square / n).sqrt(), abs / n, root / n);
        let peak = max.abs().max(min.abs());
        Ok(Self {
            mean,
            rms,
            peak,
            peak_to_peak: max - min,
            crest_factor: peak / rms,
            kurtosis: m4 / (m2 * m2),
            skewness: m3 / m2.powf(1.5),
            impulse_factor: peak / mean_abs,
            shape_factor: rms / mean_abs,
            clearance_factor: peak / (mean_root * mean_root),
        })
    }
}
