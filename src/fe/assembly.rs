//! Global matrices of a model (Wang et al. 2019, Section 2.4): mass M, stiffness K,
//! stationary damping C and one gyroscopic matrix per spool, so that
//!
//! `M ü + (C + Ω1 G_inner + Ω2 G_outer) u̇ + K u = f`.
//!
//! Dense storage: at 248 DOF a dense matrix is 0.5 MB and every consumer
//! (modal reduction, frequency response) works densely anyway.

use faer::Mat;

use super::beam::Mat8;
use crate::modal::UndampedModes;
use crate::model::{DOF_PER_NODE, DampingSpec, Model, RigidMass, Spool};

/// Global matrices, SI units (kg, N/m, N·s/m, kg·m²).
#[derive(Debug, Clone)]
pub struct SystemMatrices {
    /// Mass M.
    pub mass: Mat<f64>,
    /// Stiffness K (beams and supports).
    pub stiffness: Mat<f64>,
    /// Stationary damping C (structural damping and support dampers).
    pub damping: Mat<f64>,
    /// Gyroscopic matrix of the inner spool, multiplied by Ω1 (rad/s).
    pub gyro_inner: Mat<f64>,
    /// Gyroscopic matrix of the outer spool, multiplied by Ω2 (rad/s).
    pub gyro_outer: Mat<f64>,
}

impl SystemMatrices {
    /// Assembles the model.
    pub fn assemble(model: &Model) -> SystemMatrices {
        let n = model.dof_count();
        let mut s = SystemMatrices {
            mass: Mat::zeros(n, n),
            stiffness: Mat::zeros(n, n),
            damping: Mat::zeros(n, n),
            gyro_inner: Mat::zeros(n, n),
            gyro_outer: Mat::zeros(n, n),
        };
        let rayleigh = match model.damping {
            DampingSpec::Rayleigh { alpha, beta } => Some((alpha, beta)),
            DampingSpec::Modal { .. } => None,
        };
        for comp in &model.components {
            for (e, element) in comp.elements.iter().enumerate() {
                let first_dof = DOF_PER_NODE * (comp.first_node + e);
                let (me, ke) = (element.mass_matrix(), element.stiffness());
                add_element(&mut s.mass, first_dof, &me, 1.0);
                add_element(&mut s.stiffness, first_dof, &ke, 1.0);
                if let Some((alpha, beta)) = rayleigh {
                    let scale = comp.damping_scale;
                    add_element(&mut s.damping, first_dof, &me, scale * alpha);
                    add_element(&mut s.damping, first_dof, &ke, scale * beta);
                }
                if let Some(spool) = comp.spool {
                    add_element(s.gyro_mut(spool), first_dof, &element.gyroscopic(), 1.0);
                }
            }
        }
        for rigid in model.rigid_masses() {
            add_rigid_mass(&mut s.mass, &rigid, 1.0);
            if let Some((alpha, _)) = rayleigh {
                let scale = model.component_of(rigid.node).damping_scale;
                add_rigid_mass(&mut s.damping, &rigid, scale * alpha);
            }
            if let Some(spool) = model.component_of(rigid.node).spool {
                let g = s.gyro_mut(spool);
                let (a, b) = (DOF_PER_NODE * rigid.node + 2, DOF_PER_NODE * rigid.node + 3);
                g[(a, b)] += rigid.polar_inertia;
                g[(b, a)] -= rigid.polar_inertia;
            }
        }
        for sup in &model.supports {
            for dir in 0..2 {
                let i = DOF_PER_NODE * sup.node + dir;
                let j = sup.to.map(|t| DOF_PER_NODE * t + dir);
                add_spring(&mut s.stiffness, i, j, sup.stiffness[dir]);
                add_spring(&mut s.damping, i, j, sup.damping[dir]);
            }
        }
        if let DampingSpec::Modal { ratio } = model.damping {
            let modal = modal_damping(&s.mass, &s.stiffness, ratio);
            s.damping += modal;
        }
        s
    }

    /// Number of DOF.
    pub fn dof_count(&self) -> usize {
        self.mass.nrows()
    }

    /// C + Ω1 G_inner + Ω2 G_outer at inner speed Ω1 (rad/s), Ω2 = κ Ω1.
    pub fn damping_at(&self, omega_inner: f64, ratio: f64) -> Mat<f64> {
        &self.damping + omega_inner * &self.gyro_inner + (ratio * omega_inner) * &self.gyro_outer
    }

    fn gyro_mut(&mut self, spool: Spool) -> &mut Mat<f64> {
        match spool {
            Spool::Inner => &mut self.gyro_inner,
            Spool::Outer => &mut self.gyro_outer,
        }
    }
}

/// Adds `factor × element` at the 8 DOF starting at `first_dof`.
fn add_element(global: &mut Mat<f64>, first_dof: usize, element: &Mat8, factor: f64) {
    for i in 0..8 {
        for j in 0..8 {
            global[(first_dof + i, first_dof + j)] += factor * element[(i, j)];
        }
    }
}

/// Adds `factor × diag(m, m, I_d, I_d)` at the rigid mass's node.
fn add_rigid_mass(global: &mut Mat<f64>, rigid: &RigidMass, factor: f64) {
    let d = DOF_PER_NODE * rigid.node;
    let diag = [
        rigid.mass,
        rigid.mass,
        rigid.diametral_inertia,
        rigid.diametral_inertia,
    ];
    for (k, v) in diag.iter().enumerate() {
        global[(d + k, d + k)] += factor * v;
    }
}

/// A spring (or damper) k between DOF i and j, or from i to ground.
fn add_spring(global: &mut Mat<f64>, i: usize, j: Option<usize>, k: f64) {
    global[(i, i)] += k;
    if let Some(j) = j {
        global[(j, j)] += k;
        global[(i, j)] -= k;
        global[(j, i)] -= k;
    }
}

/// M Φ diag(2 ζ ω_r) Φᵀ M over all undamped modes (mass-normalised Φ).
/// Where (M, K) has no modes in floating point the damping is NaN: the
/// modal analysis of the same matrices then reports why (assembly itself
/// has no failure to report).
fn modal_damping(mass: &Mat<f64>, stiffness: &Mat<f64>, ratio: f64) -> Mat<f64> {
    let Ok(modes) = UndampedModes::new(mass, stiffness) else {
        return Mat::from_fn(mass.nrows(), mass.ncols(), |_, _| f64::NAN);
    };
    let mphi = mass * &modes.shapes;
    let n = modes.omega.len();
    let scaled = Mat::from_fn(mphi.nrows(), n, |i, r| {
        mphi[(i, r)] * 2.0 * ratio * modes.omega[r]
    });
    &scaled * mphi.transpose()
}
