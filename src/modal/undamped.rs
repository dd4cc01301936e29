//! Undamped modes of (K, M): the reduction basis of every later solve.

use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par, Side};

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
    pub fn new(mass: &Mat<f64>, stiffness: &Mat<f64>) -> UndampedModes {
        let llt = mass
            .llt(Side::Lower)
            .expect("the mass matrix of a checked model is positive definite");
        let l = llt.L();
        // Y = L⁻¹ K, then X = L⁻¹ Yᵀ = L⁻¹ K L⁻ᵀ (K symmetric).
        let mut y = stiffness.clone();
        solve_lower_triangular_in_place(l, y.as_mut(), Par::Seq);
        let mut x = y.transpose().to_owned();
        solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
        let sym = Mat::from_fn(x.nrows(), x.ncols(), |i, j| 0.5 * (x[(i, j)] + x[(j, i)]));
        let evd = sym
            .self_adjoint_eigen(Side::Lower)
            .expect("symmetric eigenproblem of a finite matrix converges");
        let mut shapes = evd.U().to_owned();
        solve_upper_triangular_in_place(l.transpose(), shapes.as_mut(), Par::Seq);
        let omega_squared: Vec<f64> = evd.S().column_vector().iter().copied().collect();
        let omega = omega_squared.iter().map(|w2| w2.max(0.0).sqrt()).collect();
        UndampedModes {
            omega,
            omega_squared,
            shapes,
        }
    }

    /// Natural frequencies in Hz.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega
            .iter()
            .map(|w| w / std::f64::consts::TAU)
            .collect()
    }
}
