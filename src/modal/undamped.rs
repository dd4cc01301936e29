//! Undamped modes of (K, M): the reduction basis of every later solve.

use faer::Mat;
use nalgebra::DMatrix;

use super::ModalError;

/// Natural frequencies and mass-normalised mode shapes (Φᵀ M Φ = I).
#[derive(Debug, Clone)]
pub struct UndampedModes {
    /// Natural frequencies ω_r (rad/s), ascending; rigid-body modes ≈ 0.
    pub omega: Vec<f64>,
    /// Eigenvalues ω_r² ((rad/s)²), as computed (a rigid-body mode may be
    /// a tiny negative number).
    pub omega_squared: Vec<f64>,
    /// Mode shapes as columns, mass-normalised.
    pub shapes: Mat<f64>,
}

impl UndampedModes {
    /// Solves K φ = ω² M φ through the Cholesky factor M = L Lᵀ and the
    /// symmetric standard problem L⁻¹ K L⁻ᵀ v = ω² v, φ = L⁻ᵀ v.
    /// K may be singular (free structures); M must be positive definite.
    ///
    /// Translations and rotations carry masses of very different size
    /// (kg against kg·m²); both matrices are first scaled by
    /// D = diag(1/√M_ii), which keeps the triangular solves from amplifying
    /// rounding into the lowest modes. The symmetric eigensolver is
    /// nalgebra's: on a stubby free–free beam (eigenvalues spanning 16
    /// decades) faer 0.24's `self_adjoint_eigen` returned a spurious 8 Hz
    /// "rigid-body" mode and split degenerate pairs by 3e-6, where
    /// nalgebra kept the pairs equal to 1e-13.
    pub fn new(mass: &Mat<f64>, stiffness: &Mat<f64>) -> Result<UndampedModes, ModalError> {
        let n = mass.nrows();
        let finite = |a: &Mat<f64>| (0..n).all(|j| (0..n).all(|i| a[(i, j)].is_finite()));
        if !finite(mass) {
            return Err(ModalError::NotFinite("mass"));
        }
        if !finite(stiffness) {
            return Err(ModalError::NotFinite("stiffness"));
        }
        let d: Vec<f64> = (0..n).map(|i| 1.0 / mass[(i, i)].sqrt()).collect();
        if !d.iter().all(|v| v.is_finite()) {
            return Err(ModalError::MassNotDefinite);
        }
        let scaled = |a: &Mat<f64>| DMatrix::from_fn(n, n, |i, j| d[i] * a[(i, j)] * d[j]);
        let l = scaled(mass)
            .cholesky()
            .ok_or(ModalError::MassNotDefinite)?
            .l();
        // X = L⁻¹ K L⁻ᵀ, by two triangular solves.
        let triangular = |r: Option<DMatrix<f64>>| r.ok_or(ModalError::MassNotDefinite);
        let y = triangular(l.solve_lower_triangular(&scaled(stiffness)))?;
        let x = triangular(l.solve_lower_triangular(&y.transpose()))?;
        let sym = (&x + x.transpose()) * 0.5;
        if !sym.iter().all(|v| v.is_finite()) {
            return Err(ModalError::NotFinite("scaled stiffness"));
        }
        // nalgebra's default: ε tolerance, here with a bound on the sweeps
        // (its default, 0, never gives up); converged results are the same.
        let evd = sym
            .try_symmetric_eigen(f64::EPSILON, 1000 * n.max(1))
            .ok_or(ModalError::NoConvergence("undamped"))?;
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| evd.eigenvalues[a].total_cmp(&evd.eigenvalues[b]));
        let v = DMatrix::from_fn(n, n, |i, k| evd.eigenvectors[(i, order[k])]);
        let phi = triangular(l.transpose().solve_upper_triangular(&v))?;
        let omega_squared: Vec<f64> = order.iter().map(|&k| evd.eigenvalues[k]).collect();
        if !(omega_squared.iter().all(|v| v.is_finite()) && phi.iter().all(|v| v.is_finite())) {
            return Err(ModalError::NotFinite("mode shape"));
        }
        Ok(UndampedModes {
            omega: omega_squared.iter().map(|w2| w2.max(0.0).sqrt()).collect(),
            omega_squared,
            shapes: Mat::from_fn(n, n, |i, k| d[i] * phi[(i, k)]),
        })
    }

    /// Natural frequencies in Hz.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega
            .iter()
            .map(|w| w / std::f64::consts::TAU)
            .collect()
    }
}
