//! What was drawn for one channel ([`SensorRealisation`]), stored with the
//! recording next to its [`super::SensorSpec`] so the channel can be
//! regenerated or audited, and the draw of the sensitivity error.

use rand::{RngExt, rngs::StdRng};
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// The per-channel random draws and derived values of one acquisition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorRealisation {
    /// The caller's channel seed: everything below follows from it.
    pub seed: u64,
    /// Relative sensitivity error ε (dimensionless), |ε| ≤ 3 · tolerance.
    pub sensitivity_error: f64,
    /// Actual sensitivity nominal · (1 + ε), V/(m/s²).
    pub sensitivity_v_per_m_s2: f64,
    /// Seed of the noise stream (drawn from the channel seed after ε).
    pub noise_seed: u64,
    /// White density actually added, µg/√Hz one-sided over 0…fs_in/2 (set
    /// directly or derived from snr_db; 0 for a noiseless channel).
    pub white_density_ug_per_rthz: f64,
    /// Phase of each mains harmonic, rad (empty without mains).
    pub mains_phases_rad: Vec<f64>,
    /// Rate the chain ran at, Hz.
    pub input_rate_hz: f64,
    /// fs_in / fs_out.
    pub decimation_factor: usize,
    /// Length of the anti-alias FIR (1 = pass-through).
    pub anti_alias_taps: usize,
    /// ADC step 2 V_fs / 2^bits, V.
    pub quantisation_step_v: f64,
}

/// Draws ε ~ N(0, tolerance²) truncated to |ε| ≤ 3 · tolerance (by
/// rejection, so the bound carries no probability mass; 0.27 % of draws
/// are redrawn). `tolerance` is the relative σ, ≥ 0.
pub fn draw_sensitivity_error(rng: &mut StdRng, tolerance: f64) -> f64 {
    loop {
        let z: f64 = rng.sample(StandardNormal);
        if z.abs() <= 3.0 {
            return tolerance * z;
        }
    }
}
