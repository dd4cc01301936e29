//! Damped, gyroscopic modes at speed, solved in a basis of undamped modes.
//!
//! With u = Φ_r q (Φ_r the r lowest mass-normalised modes) the equations
//! become q̈ + D(Ω) q̇ + Λ q = 0, D = Φ_rᵀ (C + Ω1 G_inner + Ω2 G_outer) Φ_r.
//! The first-order state z = [S q, q̇], S = diag(max(ω_r, 1 rad/s)), keeps
//! both halves of the state matrix of the same magnitude, so the unbalanced
//! eigensolver stays accurate. With every mode retained the transform is a
//! similarity and the eigenvalues are those of the full 2n-state problem.

use faer::{Mat, c64};

use super::ModalError;
use super::undamped::UndampedModes;
use super::whirl::{Whirl, forward_fraction};
use crate::fe::assembly::SystemMatrices;

/// Modes damped more than this are not reported: in the full basis the
/// stiffness-proportional damping makes the modes above ~50 kHz nearly
/// critically damped, with small imaginary parts that would otherwise sort
/// among the low whirl modes. (Dimensionless.)
pub const MAX_DAMPING_RATIO: f64 = 0.5;

/// How many undamped modes span the reduced basis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Basis {
    /// Every mode: exact, the cost of the full problem.
    Full,
    /// The modes with natural frequency up to this value (Hz).
    Cutoff(f64),
    /// The r lowest modes.
    Modes(usize),
}

/// One damped mode at a given speed.
#[derive(Debug, Clone)]
pub struct Mode {
    /// Damped natural frequency ω_d / 2π (Hz).
    pub frequency_hz: f64,
    /// Damping ratio ζ = −Re λ / |λ| (dimensionless).
    pub damping_ratio: f64,
    /// Eigenvalue λ = −ζω_n + iω_d (rad/s).
    pub eigenvalue: c64,
    /// Whirl direction relative to the spin (+z).
    pub whirl: Whirl,
    /// Share of the forward circular component in the translations (0…1).
    pub forward_fraction: f64,
    /// Physical mode shape over all DOF, scaled so the largest translation
    /// is 1 with zero phase (dimensionless, relative).
    pub shape: Vec<c64>,
    /// The same mode in the reduced (modal) coordinates, for MAC tracking.
    pub coords: Vec<c64>,
}

/// The system projected on an undamped-mode basis, ready for any speed.
#[derive(Debug, Clone)]
pub struct ReducedSystem {
    basis: Mat<f64>,
    omega_squared: Vec<f64>,
    scale: Vec<f64>,
    damping: Mat<f64>,
    gyro_inner: Mat<f64>,
    gyro_outer: Mat<f64>,
}

impl ReducedSystem {
    /// Projects the system matrices on the chosen basis.
    pub fn new(system: &SystemMatrices, basis: Basis) -> Result<ReducedSystem, ModalError> {
        Self::with_attachments(system, basis, &[])
    }

    /// The basis of `basis`, augmented by the residual static response to
    /// unit loads at `load_dofs` (attachment modes: K⁻¹ e_j with the
    /// retained modes projected out), then re-diagonalised. A truncated
    /// basis then still has the exact static compliance at the loaded DOF,
    /// which a stiff contact needs: without it the local contact stiffness
    /// of the casing and rotor is overestimated by the missing high modes.
    /// A free structure (singular K) gets no attachment modes.
    pub fn with_attachments(
        system: &SystemMatrices,
        basis: Basis,
        load_dofs: &[usize],
    ) -> Result<ReducedSystem, ModalError> {
        let modes = UndampedModes::new(&system.mass, &system.stiffness)?;
        for (name, m) in [
            ("damping", &system.damping),
            ("gyroscopic", &system.gyro_inner),
            ("gyroscopic", &system.gyro_outer),
        ] {
            if !(0..m.ncols()).all(|j| (0..m.nrows()).all(|i| m[(i, j)].is_finite())) {
                return Err(ModalError::NotFinite(name));
            }
        }
        let n = modes.omega.len();
        let r = match basis {
            Basis::Full => n,
            Basis::Modes(r) => r.clamp(1, n),
            Basis::Cutoff(hz) => {
                let w = hz * std::f64::consts::TAU;
                modes.omega.iter().filter(|&&o| o <= w).count().max(1)
            }
        };
        let phi = modes.shapes.subcols(0, r).to_owned();
        match attachment_modes(system, &phi, load_dofs) {
            Some(psi) if r < n => {
                let v = Mat::from_fn(n, r + psi.ncols(), |i, j| {
                    if j < r { phi[(i, j)] } else { psi[(i, j - r)] }
                });
                let reduced = UndampedModes::new(
                    &(v.transpose() * &system.mass * &v),
                    &(v.transpose() * &system.stiffness * &v),
                )?;
                Ok(Self::from_basis(
                    system,
                    &v * &reduced.shapes,
                    reduced.omega_squared,
                ))
            }
            _ => Ok(Self::from_basis(
                system,
                phi,
                modes.omega_squared[..r].to_vec(),
            )),
        }
    }

    fn from_basis(
        system: &SystemMatrices,
        phi: Mat<f64>,
        omega_squared: Vec<f64>,
    ) -> ReducedSystem {
        let project = |a: &Mat<f64>| phi.transpose() * a * &phi;
        ReducedSystem {
            damping: project(&system.damping),
            gyro_inner: project(&system.gyro_inner),
            gyro_outer: project(&system.gyro_outer),
            scale: omega_squared
                .iter()
                .map(|w2| w2.max(0.0).sqrt().max(1.0))
                .collect(),
            omega_squared,
            basis: phi,
        }
    }

    /// The basis Φ_r (n × r), mass-normalised undamped modes as columns.
    pub fn basis(&self) -> &Mat<f64> {
        &self.basis
    }

    /// ω_r² of the retained modes ((rad/s)²).
    pub fn omega_squared(&self) -> &[f64] {
        &self.omega_squared
    }

    /// Projected damping Φ_rᵀ (C + Ω1 G_inner + Ω2 G_outer) Φ_r at inner
    /// speed Ω1 (rad/s) and ratio κ (1/s, mass-normalised).
    pub fn damping_at(&self, omega_inner: f64, ratio: f64) -> Mat<f64> {
        self.damping_at_speeds(omega_inner, ratio * omega_inner)
    }

    /// Projected damping at inner and outer speeds Ω1, Ω2 (rad/s) each
    /// its own (1/s, mass-normalised).
    pub fn damping_at_speeds(&self, omega_inner: f64, omega_outer: f64) -> Mat<f64> {
        &self.damping + omega_inner * &self.gyro_inner + omega_outer * &self.gyro_outer
    }

    /// The projected gyroscopic matrices Φ_rᵀ G_inner Φ_r and Φ_rᵀ G_outer
    /// Φ_r (per rad/s of each spool's speed, mass-normalised).
    pub fn gyroscopic_per_spool(&self) -> [&Mat<f64>; 2] {
        [&self.gyro_inner, &self.gyro_outer]
    }

    /// Projected gyroscopic matrix Φ_rᵀ (G_inner + κ G_outer) Φ_r per rad/s
    /// of inner speed at ratio κ (mass-normalised): the damping's change
    /// with Ω1, [`Self::damping_at`] = damping + Ω1 × this (up to rounding:
    /// `damping_at` keeps its own order of sums, so its results stay as
    /// they were).
    pub fn gyroscopic(&self, ratio: f64) -> Mat<f64> {
        &self.gyro_inner + ratio * &self.gyro_outer
    }

    /// Number of retained modes r.
    pub fn size(&self) -> usize {
        self.omega_squared.len()
    }

    /// Highest retained undamped natural frequency (Hz).
    pub fn highest_frequency_hz(&self) -> f64 {
        self.omega_squared
            .last()
            .map_or(0.0, |w2| w2.max(0.0).sqrt())
            / std::f64::consts::TAU
    }

    /// The `count` lowest damped modes (positive ω_d) at inner speed Ω1
    /// (rad/s) and speed ratio κ (Ω2 = κ Ω1), ascending in frequency.
    /// Overdamped (real) eigenvalues, and modes damped above
    /// [`MAX_DAMPING_RATIO`], are left out.
    pub fn modes_at(
        &self,
        omega_inner: f64,
        ratio: f64,
        count: usize,
    ) -> Result<Vec<Mode>, ModalError> {
        let r = self.size();
        let a = self.state_matrix(omega_inner, ratio);
        if !(0..2 * r).all(|j| (0..2 * r).all(|i| a[(i, j)].is_finite())) {
            return Err(ModalError::NotFinite("state"));
        }
        let evd = a.eigen().map_err(|_| ModalError::NoConvergence("damped"))?;
        let values = evd.S().column_vector();
        let vectors = evd.U();
        let mut order: Vec<usize> = (0..2 * r)
            .filter(|&k| values[k].im > 0.0 && -values[k].re < MAX_DAMPING_RATIO * values[k].norm())
            .collect();
        order.sort_by(|&p, &q| values[p].im.total_cmp(&values[q].im));
        order.truncate(count);
        Ok(order
            .into_iter()
            .map(|k| {
                let coords: Vec<c64> = (0..r).map(|i| vectors[(i, k)] / self.scale[i]).collect();
                self.mode(values[k], coords)
            })
            .collect())
    }

    /// The first-order state matrix A of z = [S q, q̇] at inner speed Ω1
    /// (rad/s) and ratio κ: ż = A z + [0, f], with S = diag(max(ω_r, 1 rad/s))
    /// so both halves of the state have one magnitude (see the module doc).
    pub fn state_matrix(&self, omega_inner: f64, ratio: f64) -> Mat<f64> {
        self.state_matrix_at_speeds(omega_inner, ratio * omega_inner)
    }

    /// [`Self::state_matrix`] at inner and outer speeds Ω1, Ω2 (rad/s)
    /// each its own.
    pub fn state_matrix_at_speeds(&self, omega_inner: f64, omega_outer: f64) -> Mat<f64> {
        let r = self.size();
        let d = self.damping_at_speeds(omega_inner, omega_outer);
        Mat::from_fn(2 * r, 2 * r, |i, j| match (i < r, j < r) {
            (true, true) => 0.0,
            (true, false) => {
                if j - r == i {
                    self.scale[i]
                } else {
                    0.0
                }
            }
            (false, true) => {
                if i - r == j {
                    -self.omega_squared[j] / self.scale[j]
                } else {
                    0.0
                }
            }
            (false, false) => -d[(i - r, j - r)],
        })
    }

    /// The state scaling S = diag(max(ω_r, 1 rad/s)) of [`Self::state_matrix`].
    pub fn state_scale(&self) -> &[f64] {
        &self.scale
    }

    fn mode(&self, eigenvalue: c64, coords: Vec<c64>) -> Mode {
        let n = self.basis.nrows();
        let mut shape: Vec<c64> = (0..n)
            .map(|i| {
                coords
                    .iter()
                    .enumerate()
                    .fold(c64::new(0.0, 0.0), |acc, (j, q)| {
                        acc + *q * self.basis[(i, j)]
                    })
            })
            .collect();
        normalise(&mut shape);
        let fwd = forward_fraction(&shape);
        Mode {
            frequency_hz: eigenvalue.im / std::f64::consts::TAU,
            damping_ratio: -eigenvalue.re / eigenvalue.norm(),
            eigenvalue,
            whirl: Whirl::from_forward_fraction(fwd),
            forward_fraction: fwd,
            shape,
            coords,
        }
    }
}

/// Scales a shape so its largest translation is 1 with zero phase.
fn normalise(shape: &mut [c64]) {
    let peak = shape
        .chunks(crate::model::DOF_PER_NODE)
        .flat_map(|node| node[..2].iter().copied())
        .max_by(|a, b| a.norm().total_cmp(&b.norm()));
    if let Some(p) = peak.filter(|p| p.norm() > 0.0) {
        let inv = p.inv();
        shape.iter_mut().for_each(|v| *v *= inv);
    }
}

/// Modal assurance criterion |aᴴb|² / (aᴴa · bᴴb) of two complex vectors.
pub fn mac(a: &[c64], b: &[c64]) -> f64 {
    let dot = a
        .iter()
        .zip(b)
        .fold(c64::new(0.0, 0.0), |acc, (x, y)| acc + x.conj() * y);
    let na: f64 = a.iter().map(|x| x.norm_sqr()).sum();
    let nb: f64 = b.iter().map(|x| x.norm_sqr()).sum();
    dot.norm_sqr() / (na * nb)
}

/// Residual attachment modes ψ_j − Φ Φᵀ M ψ_j, ψ_j = K⁻¹ e_j, for the
/// loaded DOF; `None` when K is singular or no DOF is loaded.
fn attachment_modes(
    system: &SystemMatrices,
    phi: &Mat<f64>,
    load_dofs: &[usize],
) -> Option<Mat<f64>> {
    if load_dofs.is_empty() {
        return None;
    }
    let n = system.dof_count();
    let k = nalgebra::DMatrix::from_fn(n, n, |i, j| system.stiffness[(i, j)]);
    let chol = k.cholesky()?;
    let mut e = nalgebra::DMatrix::zeros(n, load_dofs.len());
    for (c, &dof) in load_dofs.iter().enumerate() {
        e[(dof, c)] = 1.0;
    }
    let psi = chol.solve(&e);
    let psi = Mat::from_fn(n, load_dofs.len(), |i, j| psi[(i, j)]);
    let mphi = &system.mass * phi;
    Some(&psi - phi * (mphi.transpose() * &psi))
}
