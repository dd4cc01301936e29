//! The reduced system at one speed in complex state-space modes, for
//! frequency responses at many frequencies: with ż = A z + [0, f] and
//! A = V diag(λ) V⁻¹ (the scaled state of [`ReducedSystem::state_matrix`]),
//! the modal displacement response to a modal force F̂ e^{iωt} is
//! q̂ = S⁻¹ V_top diag(1/(iω − λ_k)) (V⁻¹)_{·,vel} F̂. An output c·q and an
//! input f then meet through 2r scalar terms per frequency,
//! Σ_k (c·S⁻¹V_top)_k ((V⁻¹)_{·,vel} f)_k / (iω − λ_k), instead of an
//! r × r complex solve.

use faer::diag::Diag;
use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, Par, c64};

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

impl StateSpaceError {
    /// The error of a decomposition at Ω1 = `speed_rad_s`, given why.
    fn at(speed_rad_s: f64) -> impl Fn(String) -> StateSpaceError {
        move |why| StateSpaceError { speed_rad_s, why }
    }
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
    /// V (2r × 2r): the complex modes in the scaled state z = [S q, q̇].
    vectors: Mat<c64>,
    /// V⁻¹ (2r × 2r).
    inverse: Mat<c64>,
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
        let fail = StateSpaceError::at(omega_inner);
        let evd = reduced
            .state_matrix(omega_inner, ratio)
            .eigen()
            .map_err(|e| fail(format!("{e:?}")))?;
        let eigenvalues: Vec<c64> = evd.S().column_vector().iter().copied().collect();
        Self::from_vectors(reduced, eigenvalues, evd.U().to_owned()).map_err(fail)
    }

    /// The same decomposition on one thread: for the many decompositions
    /// of a speed sweep, where at this size (≈ 170 states) faer's threaded
    /// solver spends more time synchronising than solving (measured 8–9 ms
    /// against 23–25 ms per decomposition of the 168-state default basis on
    /// 2 shared cores).
    ///
    /// ```
    /// use rubsim::fe::SystemMatrices;
    /// use rubsim::modal::{Basis, ComplexModes, ReducedSystem};
    /// let model = rubsim::model::Model::from_toml(
    ///     rubsim::cli::DEFAULT_MODEL, std::path::Path::new("drbc.toml")).unwrap();
    /// let reduced = ReducedSystem::new(&SystemMatrices::assemble(&model), Basis::Cutoff(500.0)).unwrap();
    /// let one = ComplexModes::new_sequential(&reduced, 251.3, 1.6).unwrap();
    /// let lowest = |m: &ComplexModes| m.eigenvalues().iter().map(|l| l.norm()).fold(f64::MAX, f64::min);
    /// let threaded = ComplexModes::new(&reduced, 251.3, 1.6).unwrap();
    /// assert!((lowest(&one) - lowest(&threaded)).abs() < 1e-9 * lowest(&threaded));
    /// ```
    pub fn new_sequential(
        reduced: &ReducedSystem,
        omega_inner: f64,
        ratio: f64,
    ) -> Result<ComplexModes, StateSpaceError> {
        Self::new_sequential_at_speeds(reduced, omega_inner, ratio * omega_inner)
    }

    /// [`Self::new_sequential`] at inner and outer speeds Ω1, Ω2 (rad/s)
    /// each its own.
    pub fn new_sequential_at_speeds(
        reduced: &ReducedSystem,
        omega_inner: f64,
        omega_outer: f64,
    ) -> Result<ComplexModes, StateSpaceError> {
        use faer::dyn_stack::{MemBuffer, MemStack};
        use faer::linalg::evd::{ComputeEigenvectors, evd_real, evd_scratch};
        let fail = StateSpaceError::at(omega_inner);
        let a = reduced.state_matrix_at_speeds(omega_inner, omega_outer);
        let n = a.nrows();
        let (mut u, mut re, mut im) = (Mat::<f64>::zeros(n, n), Diag::zeros(n), Diag::zeros(n));
        let scratch = evd_scratch::<f64>(
            n,
            ComputeEigenvectors::No,
            ComputeEigenvectors::Yes,
            Par::Seq,
            Default::default(),
        );
        evd_real(
            a.as_ref(),
            re.as_mut(),
            im.as_mut(),
            None,
            Some(u.as_mut()),
            Par::Seq,
            MemStack::new(&mut MemBuffer::new(scratch)),
            Default::default(),
        )
        .map_err(|e| fail(format!("{e:?}")))?;
        // A complex pair is stored as (Re v, Im v) in two real columns.
        let (mut eigenvalues, mut vectors) = (Vec::with_capacity(n), Mat::<c64>::zeros(n, n));
        let mut j = 0;
        while j < n {
            let (sr, si) = (re[j], im[j]);
            if si == 0.0 || j + 1 == n {
                eigenvalues.push(c64::new(sr, 0.0));
                (0..n).for_each(|i| vectors[(i, j)] = c64::new(u[(i, j)], 0.0));
                j += 1;
            } else {
                eigenvalues.extend([c64::new(sr, si), c64::new(sr, -si)]);
                for i in 0..n {
                    vectors[(i, j)] = c64::new(u[(i, j)], u[(i, j + 1)]);
                    vectors[(i, j + 1)] = c64::new(u[(i, j)], -u[(i, j + 1)]);
                }
                j += 2;
            }
        }
        Self::from_vectors(reduced, eigenvalues, vectors).map_err(fail)
    }

    /// The modes from their eigenvalues and state-space eigenvectors.
    fn from_vectors(
        reduced: &ReducedSystem,
        eigenvalues: Vec<c64>,
        vectors: Mat<c64>,
    ) -> Result<ComplexModes, String> {
        let r = reduced.size();
        let inverse = vectors.partial_piv_lu().inverse();
        if !(0..2 * r).all(|i| (0..2 * r).all(|j| inverse[(i, j)].norm().is_finite())) {
            return Err("singular eigenvector matrix".into());
        }
        let scale = reduced.state_scale();
        Ok(ComplexModes {
            displacement: Mat::from_fn(r, 2 * r, |i, k| vectors[(i, k)] / scale[i]),
            participation: Mat::from_fn(2 * r, r, |k, j| inverse[(k, r + j)]),
            eigenvalues,
            vectors,
            inverse,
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

    /// The observation c V_vel of a modal output row c (r): the output's
    /// share of each complex mode's velocity.
    pub fn velocity_observation_of(&self, modal_row: &[f64]) -> Vec<c64> {
        let r = modal_row.len();
        (0..self.eigenvalues.len())
            .map(|k| {
                (modal_row.iter().enumerate())
                    .map(|(i, c)| self.vectors[(r + i, k)] * *c)
                    .sum()
            })
            .collect()
    }

    /// V (2r × 2r): the modes in the scaled state z = [S q, q̇] (S from
    /// [`ReducedSystem::state_scale`]), so z = V η for modal amplitudes η.
    /// With [`Self::state_inverse`] it carries a state from the modes at one
    /// speed to those at another: η' = V'⁻¹ V η.
    ///
    /// ```
    /// use rubsim::fe::SystemMatrices;
    /// use rubsim::modal::{Basis, ComplexModes, ReducedSystem};
    /// let model = rubsim::model::Model::from_toml(
    ///     rubsim::cli::DEFAULT_MODEL, std::path::Path::new("drbc.toml")).unwrap();
    /// let reduced = ReducedSystem::new(&SystemMatrices::assemble(&model), Basis::Cutoff(500.0)).unwrap();
    /// let modes = ComplexModes::new(&reduced, 251.3, 1.6).unwrap();
    /// let (v, w) = (modes.state_vectors(), modes.state_inverse());
    /// let n = v.nrows();
    /// let vw00: faer::c64 = (0..n).map(|k| v[(0, k)] * w[(k, 0)]).sum();
    /// assert!((vw00.re - 1.0).abs() < 1e-9 && vw00.im.abs() < 1e-9);
    /// ```
    pub fn state_vectors(&self) -> &Mat<c64> {
        &self.vectors
    }

    /// V⁻¹ (2r × 2r): η = V⁻¹ z.
    pub fn state_inverse(&self) -> &Mat<c64> {
        &self.inverse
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
