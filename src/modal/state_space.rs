//! The reduced system at one speed in complex state-space modes, for
//! frequency responses at many frequencies: with ż = A z + [0, f] and
//! A = V diag(λ) V⁻¹ (the scaled state of [`ReducedSystem::state_matrix`]),
//! the modal displacement response to a modal force F̂ e^{iωt} is
//! q̂ = S⁻¹ V_top diag(1/(iω − λ_k)) (V⁻¹)_{·,vel} F̂. An output c·q and an
//! input f then meet through 2r scalar terms per frequency,
//! Σ_k (c·S⁻¹V_top)_k ((V⁻¹)_{·,vel} f)_k / (iω − λ_k), instead of an
//! r × r complex solve.

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, c64};

use super::ReducedSystem;

/// Why a decomposition could not be made.
#[derive(Debug, thiserror::Error)]
#[error("the state matrix at {speed_rad_s} rad/s has no usable eigendecomposition ({why})")]
pub struct StateSpaceError {
    /// Inner speed Ω1 (rad/s).
    pub speed_rad_s: f64,
    /// What failed.
    pub why: String,
}

/// The complex modes of a reduced system at one speed.
#[derive(Debug, Clone)]
pub struct ComplexModes {
    /// λ_k (rad/s), 2r of them.
    eigenvalues: Vec<c64>,
    /// S⁻¹ V_top (r × 2r): modal displacement of each complex mode.
    displacement: Mat<c64>,
    /// (V⁻¹)_{·,vel} (2r × r): participation of a modal force.
    participation: Mat<c64>,
}

impl ComplexModes {
    /// Decomposes `reduced` at inner speed Ω1 (rad/s) and ratio κ.
    ///
    /// ```
    /// use rubsim::fe::SystemMatrices;
    /// use rubsim::modal::{Basis, ComplexModes, ReducedSystem};
    /// let model = rubsim::model::Model::from_toml(
    ///     rubsim::cli::DEFAULT_MODEL, std::path::Path::new("drbc.toml")).unwrap();
    /// let reduced = ReducedSystem::new(&SystemMatrices::assemble(&model), Basis::Cutoff(2000.0)).unwrap();
    /// let modes = ComplexModes::new(&reduced, 251.3, 1.6).unwrap();
    /// assert_eq!(modes.eigenvalues().len(), 2 * reduced.size());
    /// // Every mode of a damped structure decays.
    /// assert!(modes.eigenvalues().iter().all(|l| l.re < 0.0));
    /// ```
    pub fn new(
        reduced: &ReducedSystem,
        omega_inner: f64,
        ratio: f64,
    ) -> Result<ComplexModes, StateSpaceError> {
        let fail = |why: String| StateSpaceError {
            speed_rad_s: omega_inner,
            why,
        };
        let r = reduced.size();
        let evd = reduced
            .state_matrix(omega_inner, ratio)
            .eigen()
            .map_err(|e| fail(format!("{e:?}")))?;
        let vectors = evd.U().to_owned();
        let eigenvalues: Vec<c64> = (0..2 * r).map(|k| evd.S().column_vector()[k]).collect();
        let inverse = vectors.partial_piv_lu().inverse();
        if !(0..2 * r).all(|i| (0..2 * r).all(|j| inverse[(i, j)].norm().is_finite())) {
            return Err(fail("singular eigenvector matrix".into()));
        }
        let scale = reduced.state_scale();
        Ok(ComplexModes {
            displacement: Mat::from_fn(r, 2 * r, |i, k| vectors[(i, k)] / scale[i]),
            participation: Mat::from_fn(2 * r, r, |k, j| inverse[(k, r + j)]),
            eigenvalues,
        })
    }

    /// λ_k (rad/s).
    pub fn eigenvalues(&self) -> &[c64] {
        &self.eigenvalues
    }

    /// The participation (V⁻¹)_{·,vel} f of a modal force vector f (r).
    pub fn participation_of(&self, modal_force: &[f64]) -> Vec<c64> {
        (0..self.eigenvalues.len())
            .map(|k| {
                (modal_force.iter().enumerate())
                    .map(|(j, f)| self.participation[(k, j)] * *f)
                    .sum()
            })
            .collect()
    }

    /// The observation c S⁻¹ V_top of a modal output row c (r): the output's
    /// share of each complex mode's displacement.
    pub fn observation_of(&self, modal_row: &[f64]) -> Vec<c64> {
        (0..self.eigenvalues.len())
            .map(|k| {
                (modal_row.iter().enumerate())
                    .map(|(i, c)| self.displacement[(i, k)] * *c)
                    .sum()
            })
            .collect()
    }

    /// Displacement response c·q̂ at ω (rad/s) of an output with observation
    /// `observation` to an input with participation `participation`.
    pub fn response(&self, observation: &[c64], participation: &[c64], omega: f64) -> c64 {
        let iw = c64::new(0.0, omega);
        (self.eigenvalues.iter().zip(observation).zip(participation))
            .map(|((l, o), p)| o * p / (iw - l))
            .sum()
    }
}
