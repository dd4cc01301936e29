//! Undamped modes of (K, M): the reduction basis of every later solve.

use faer::Mat;
use nalgebra::DMatrix;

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
    pub fn new(mass: &Mat<f64>, stiffness: &Mat<f64>) -> UndampedModes {
        let n = mass.nrows();
        let d: Vec<f64> = (0..n).map(|i| 1.0 / mass[(i, i)].sqrt()).collect();
        let scaled = |a: &Mat<f64>| DMatrix::from_fn(n, n, |i, j| d[i] * a[(i, j)] * d[j]);
        let l = scaled(mass)
            .cholesky()
            .expect("the mass matrix of a checked model is positive definite")
            .l();
        // X = L⁻¹ K L⁻ᵀ, by two triangular solves.
        let y = l
            .solve_lower_triangular(&scaled(stiffness))
            .expect("Cholesky factor has a positive diagonal");
        let x = l
            .solve_lower_triangular(&y.transpose())
            .expect("Cholesky factor has a positive diagonal");
        let sym = (&x + x.transpose()) * 0.5;
        let evd = sym.symmetric_eigen();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| evd.eigenvalues[a].total_cmp(&evd.eigenvalues[b]));
        let v = DMatrix::from_fn(n, n, |i, k| evd.eigenvectors[(i, order[k])]);
        let phi = l
            .transpose()
            .solve_upper_triangular(&v)
            .expect("Cholesky factor has a positive diagonal");
        let omega_squared: Vec<f64> = order.iter().map(|&k| evd.eigenvalues[k]).collect();
        UndampedModes {
            omega: omega_squared.iter().map(|w2| w2.max(0.0).sqrt()).collect(),
            omega_squared,
            shapes: Mat::from_fn(n, n, |i, k| d[i] * phi[(i, k)]),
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
