//! Timoshenko beam element with 4 DOF per node (Wang et al. 2019, Section 2.4).
//!
//! Element DOF order `[x1, y1, θa1, θb1, x2, y2, θa2, θb2]`, where θa is the
//! rotation about x (θa = −∂y/∂z, it pairs with y) and θb the rotation about
//! y (θb = ∂x/∂z, it pairs with x). All matrices are built for the x–θb plane
//! and mapped to the y–θa plane by the sign flip `S = diag(1, −1, 1, −1)`,
//! which is exactly how the two planes of the paper's element matrices differ.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// 8×8 element matrix.
pub type Mat8 = SMatrix<f64, 8, 8>;
/// 4×4 matrix of one bending plane `[w1, θ1, w2, θ2]`.
pub type Mat4 = SMatrix<f64, 4, 4>;

/// Element-local indices of the x–θb plane and the y–θa plane.
const XB: [usize; 4] = [0, 3, 4, 7];
const YA: [usize; 4] = [1, 2, 5, 6];

/// Geometry and material of one beam element, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSection {
    /// Element length l (m).
    pub length: f64,
    /// Outer diameter D (m).
    pub outer_diameter: f64,
    /// Inner diameter d (m); 0 for a solid shaft.
    pub inner_diameter: f64,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Shear modulus G (Pa).
    pub shear_modulus: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Which effects beyond Euler–Bernoulli bending the element carries.
    pub effects: BeamEffects,
}

/// The Timoshenko effects of an element; both off is the Euler–Bernoulli
/// beam (the polar inertia of the gyroscopic matrix is kept either way).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BeamEffects {
    /// Shear deformation (Φ ≠ 0).
    pub shear_deformation: bool,
    /// Rotary inertia of the cross-sections (M_R).
    pub rotary_inertia: bool,
    /// Which shear coefficient A_s/A the shear deformation uses.
    pub shear_coefficient: ShearCoefficient,
}

impl BeamEffects {
    /// The full Timoshenko beam, with the paper's shear coefficient.
    pub const TIMOSHENKO: BeamEffects = BeamEffects {
        shear_deformation: true,
        rotary_inertia: true,
        shear_coefficient: ShearCoefficient::Paper,
    };
}

/// The shear coefficient κ = A_s/A of a hollow circular section.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ShearCoefficient {
    /// The paper's shear area A_s = A / [10/9 (1 + 1.6 D d / (D² + d²))]
    /// (Wang et al. 2019, §2.4; independent of ν): 0.9 solid, → 0.5 for a
    /// thin tube.
    #[default]
    Paper,
    /// Cowper's (1966) κ = 6(1+ν)(1+m²)² / [(7+6ν)(1+m²)² + (20+12ν)m²],
    /// m = d/D, ν from E and G: the common open rotordynamics codes' choice
    /// (0.886 solid at ν = 0.3, → 2(1+ν)/(4+3ν) for a thin tube).
    Cowper,
}

impl BeamSection {
    /// Cross-section area A (m²).
    pub fn area(&self) -> f64 {
        let (d_o, d_i) = (self.outer_diameter, self.inner_diameter);
        std::f64::consts::PI * (d_o * d_o - d_i * d_i) / 4.0
    }

    /// Diametral second moment of area I (m⁴).
    pub fn second_moment(&self) -> f64 {
        let (d_o, d_i) = (self.outer_diameter, self.inner_diameter);
        std::f64::consts::PI * (d_o.powi(4) - d_i.powi(4)) / 64.0
    }

    /// Shear coefficient A_s/A of the section, by [`ShearCoefficient`].
    pub fn shear_coefficient(&self) -> f64 {
        let (d_o, d_i) = (self.outer_diameter, self.inner_diameter);
        match self.effects.shear_coefficient {
            ShearCoefficient::Paper => {
                1.0 / ((10.0 / 9.0) * (1.0 + 1.6 * d_o * d_i / (d_o * d_o + d_i * d_i)))
            }
            ShearCoefficient::Cowper => {
                let nu = self.youngs_modulus / (2.0 * self.shear_modulus) - 1.0;
                let m2 = (d_i / d_o).powi(2);
                let p = (1.0 + m2).powi(2);
                6.0 * (1.0 + nu) * p / ((7.0 + 6.0 * nu) * p + (20.0 + 12.0 * nu) * m2)
            }
        }
    }

    /// Shear deformation parameter Φ = 12 E I / (G A_s l²) (dimensionless);
    /// 0 without shear deformation.
    pub fn shear_parameter(&self) -> f64 {
        if !self.effects.shear_deformation {
            return 0.0;
        }
        let a_s = self.shear_coefficient() * self.area();
        12.0 * self.youngs_modulus * self.second_moment()
            / (self.shear_modulus * a_s * self.length * self.length)
    }

    /// Element mass ρ A l (kg).
    pub fn mass(&self) -> f64 {
        self.density * self.area() * self.length
    }

    /// Stiffness matrix K (N/m, N, N·m per the DOF pair).
    pub fn stiffness(&self) -> Mat8 {
        let l = self.length;
        let phi = self.shear_parameter();
        let f = self.youngs_modulus * self.second_moment() / (l.powi(3) * (1.0 + phi));
        let (a, b) = ((4.0 + phi) * l * l, (2.0 - phi) * l * l);
        let s = 6.0 * l;
        let plane = Mat4::new(
            12.0, s, -12.0, s, //
            s, a, -s, b, //
            -12.0, -s, 12.0, -s, //
            s, b, -s, a,
        ) * f;
        both_planes(&plane)
    }

    /// Consistent mass matrix M = M_T + M_R (kg, kg·m, kg·m²); M_T alone
    /// without rotary inertia.
    pub fn mass_matrix(&self) -> Mat8 {
        if self.effects.rotary_inertia {
            both_planes(&(self.translational_mass() + self.rotary_inertia()))
        } else {
            both_planes(&self.translational_mass())
        }
    }

    /// Gyroscopic matrix G (kg·m²) for spin about +z, entering the equations
    /// of motion as `M ü + (C + Ω G) u̇ + K u = f`. Skew-symmetric; it couples
    /// θa with θb through the polar inertia 2ρI, with the same sign as a rigid
    /// disk's `G[θa, θb] = +I_p` (Nelson 1980; Friswell et al. 2010, §5).
    pub fn gyroscopic(&self) -> Mat8 {
        // Rotations θa(z) = −N_θ S q_y and θb(z) = N_θ q_x share the x-plane
        // slope shape functions N_θ, so G[y-plane, x-plane] = −2 S M_R.
        let block = -2.0 * sign_flip() * self.rotary_inertia();
        let mut g = Mat8::zeros();
        for (i, &ri) in YA.iter().enumerate() {
            for (j, &cj) in XB.iter().enumerate() {
                g[(ri, cj)] = block[(i, j)];
                g[(cj, ri)] = -block[(i, j)];
            }
        }
        g
    }

    /// Translational mass of the x–θb plane (Przemieniecki's Timoshenko form).
    fn translational_mass(&self) -> Mat4 {
        let l = self.length;
        let p = self.shear_parameter();
        let f = self.mass() / (840.0 * (1.0 + p).powi(2));
        let m1 = 312.0 + 588.0 * p + 280.0 * p * p;
        let m2 = (44.0 + 77.0 * p + 35.0 * p * p) * l;
        let m3 = 108.0 + 252.0 * p + 140.0 * p * p;
        let m4 = (26.0 + 63.0 * p + 35.0 * p * p) * l;
        let m5 = (8.0 + 14.0 * p + 7.0 * p * p) * l * l;
        let m6 = (6.0 + 14.0 * p + 7.0 * p * p) * l * l;
        Mat4::new(
            m1, m2, m3, -m4, //
            m2, m5, m4, -m6, //
            m3, m4, m1, -m2, //
            -m4, -m6, -m2, m5,
        ) * f
    }

    /// Rotary inertia of the x–θb plane.
    fn rotary_inertia(&self) -> Mat4 {
        let l = self.length;
        let p = self.shear_parameter();
        let f = self.density * self.second_moment() / (30.0 * l * (1.0 + p).powi(2));
        let r1 = 36.0;
        let r2 = (3.0 - 15.0 * p) * l;
        let r3 = (4.0 + 5.0 * p + 10.0 * p * p) * l * l;
        let r4 = (-1.0 - 5.0 * p + 5.0 * p * p) * l * l;
        Mat4::new(
            r1, r2, -r1, r2, //
            r2, r3, -r2, r4, //
            -r1, -r2, r1, -r2, //
            r2, r4, -r2, r3,
        ) * f
    }
}

/// `S = diag(1, −1, 1, −1)`: maps the x–θb plane form onto the y–θa plane.
fn sign_flip() -> Mat4 {
    Mat4::from_diagonal(&SVector::<f64, 4>::new(1.0, -1.0, 1.0, -1.0))
}

/// Places an x–θb plane matrix and its y–θa mirror `S P S` into an 8×8 matrix.
fn both_planes(plane: &Mat4) -> Mat8 {
    let s = sign_flip();
    let mirrored = s * plane * s;
    let mut out = Mat8::zeros();
    for i in 0..4 {
        for j in 0..4 {
            out[(XB[i], XB[j])] = plane[(i, j)];
            out[(YA[i], YA[j])] = mirrored[(i, j)];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tube() -> BeamSection {
        BeamSection {
            length: 0.05,
            outer_diameter: 0.03,
            inner_diameter: 0.02,
            youngs_modulus: 2.0e11,
            shear_modulus: 2.0e11 / 2.6,
            density: 7800.0,
            effects: BeamEffects::TIMOSHENKO,
        }
    }

    #[test]
    fn element_mass_sums_to_beam_mass() {
        // A rigid translation in x carries the whole element mass.
        let e = tube();
        let mut u = SVector::<f64, 8>::zeros();
        u[0] = 1.0;
        u[4] = 1.0;
        let m = (u.transpose() * e.mass_matrix() * u)[(0, 0)];
        assert!((m - e.mass()).abs() < 1e-12 * e.mass());
    }

    #[test]
    fn rigid_motions_are_strain_free() {
        // Translation and a small rigid rotation about y: x = z θ, θb = θ.
        let e = tube();
        let mut u = SVector::<f64, 8>::zeros();
        u[3] = 1.0;
        u[4] = e.length;
        u[7] = 1.0;
        let f = e.stiffness() * u;
        assert!(f.norm() < 1e-6 * e.stiffness().norm());
    }
}
