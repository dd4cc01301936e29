//! The model file as written by users (TOML, serde). Every quantity is SI:
//! lengths and diameters in m, moduli in Pa, densities in kg/m³, masses in
//! kg, stiffness in N/m, damping in N·s/m. Node numbers are 1-based and
//! global, as in the paper: components are numbered in file order, so the
//! first component's nodes are 1…n₁+1, the next start at n₁+2, and so on.
//!
//! These types only describe the text; [`super::validate`] turns them into
//! a checked [`super::Model`].

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::fe::beam::ShearCoefficient;

/// A whole model file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Short name of the system.
    pub name: String,
    /// Free text: where the numbers come from.
    #[serde(default)]
    pub description: String,
    /// Materials by name.
    pub materials: BTreeMap<String, MaterialSpec>,
    /// Beam chains: rotors and non-rotating structures, in node order.
    pub components: Vec<ComponentSpec>,
    /// Rigid disks at nodes.
    #[serde(default)]
    pub disks: Vec<DiskSpec>,
    /// Blade rows: N blades lumped as point masses on a node.
    #[serde(default)]
    pub blade_rows: Vec<BladeRowSpec>,
    /// Spring–damper supports between two nodes or a node and ground.
    #[serde(default)]
    pub supports: Vec<SupportSpec>,
    /// Structural damping of the beam components.
    pub damping: DampingSpec,
}

/// An isotropic linear-elastic material.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Poisson ratio ν (dimensionless); G = E / (2(1 + ν)).
    pub poisson_ratio: f64,
}

/// Whether a component spins, and at which spool's speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ComponentKind {
    /// Spins at the inner (low-pressure) spool speed Ω1.
    InnerRotor,
    /// Spins at the outer (high-pressure) spool speed Ω2 = κ Ω1.
    OuterRotor,
    /// Does not rotate (casing, frames).
    Static,
}

/// A chain of Timoshenko beam elements.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ComponentSpec {
    /// Name, used in messages and plots.
    pub name: String,
    /// Rotation: `inner_rotor`, `outer_rotor` or `static`.
    pub kind: ComponentKind,
    /// Default material of its sections (a key of `materials`).
    pub material: String,
    /// Axial position z of the first node (m).
    #[serde(default)]
    pub axial_start: f64,
    /// Sections from the first node on; each is split into equal elements.
    pub sections: Vec<SectionSpec>,
    /// Shear deformation in the beam elements (default true; false with
    /// `rotary_inertia = false` gives Euler–Bernoulli beams).
    #[serde(default = "yes")]
    pub shear_deformation: bool,
    /// Rotary inertia of the cross-sections (default true).
    #[serde(default = "yes")]
    pub rotary_inertia: bool,
    /// Shear coefficient of the sections: `paper` (default) or `cowper`.
    #[serde(default)]
    pub shear_coefficient: ShearCoefficient,
    /// Factor on the model's Rayleigh α and β for this component's beams,
    /// disks and blades (1, ≥ 0; default 1): the casing's and each rotor's
    /// structural damping calibrated apart (the supports keep their own
    /// dampers).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub damping_scale: f64,
}

fn yes() -> bool {
    true
}

fn one() -> f64 {
    1.0
}

fn is_one(v: &f64) -> bool {
    *v == 1.0
}

/// A run of identical beam elements.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    /// Number of equal elements the section is split into.
    pub elements: usize,
    /// Total section length (m).
    pub length: f64,
    /// Outer diameter (m).
    pub outer_diameter: f64,
    /// Inner diameter (m); 0 for a solid shaft.
    #[serde(default)]
    pub inner_diameter: f64,
    /// Material, if not the component's.
    #[serde(default)]
    pub material: Option<String>,
}

/// A rigid disk described by its geometry.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DiskSpec {
    /// Name, e.g. `disk1`.
    pub name: String,
    /// Node it sits on (1-based).
    pub node: usize,
    /// Outer diameter 2R (m).
    pub outer_diameter: f64,
    /// Bore diameter 2r (m).
    pub inner_diameter: f64,
    /// Axial thickness h (m).
    pub thickness: f64,
    /// Material (a key of `materials`).
    pub material: String,
}

/// N identical blades lumped as point masses at one radius (Wang et al. 2019, Section 2.4).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BladeRowSpec {
    /// Name.
    pub name: String,
    /// Node of the disk carrying the row (1-based).
    pub node: usize,
    /// Number of blades N.
    pub count: usize,
    /// Mass of one blade m_b (kg).
    pub blade_mass: f64,
    /// Radius of each blade's lumped mass r_b (m).
    pub radius: f64,
}

/// A translational spring–damper, isotropic unless the y values are given.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SupportSpec {
    /// Name, e.g. `bearing1`.
    pub name: String,
    /// First node (1-based).
    pub node: usize,
    /// Second node (1-based); absent means ground.
    #[serde(default)]
    pub to: Option<usize>,
    /// Stiffness in x (N/m), and in y unless `stiffness_y` is given.
    pub stiffness: f64,
    /// Viscous damping in x (N·s/m), and in y unless `damping_y` is given.
    pub damping: f64,
    /// Stiffness in y (N/m), for anisotropic supports.
    #[serde(default)]
    pub stiffness_y: Option<f64>,
    /// Damping in y (N·s/m), for anisotropic supports.
    #[serde(default)]
    pub damping_y: Option<f64>,
}

/// Structural damping of the beam components.
#[derive(Debug, Clone, Copy, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DampingSpec {
    /// C = α M + β K per component (beams, disks and blades; supports keep
    /// their own dampers). α in 1/s, β in s.
    Rayleigh {
        /// Mass coefficient α (1/s).
        alpha: f64,
        /// Stiffness coefficient β (s).
        beta: f64,
    },
    /// C = M Φ diag(2 ζ ω_r) Φᵀ M over the undamped modes of the whole
    /// supported system at rest, added to the support dampers.
    Modal {
        /// Damping ratio ζ of every mode (dimensionless).
        ratio: f64,
    },
}
