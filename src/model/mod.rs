//! The checked rotor–casing model: nodes, beam elements, disks, blades,
//! supports and damping, with 0-based node indices and SI units.
//!
//! A model is read from a TOML model file ([`file::ModelFile`]) and checked
//! by [`validate`]; the rest of rubsim only sees [`Model`].

pub mod file;
mod grounding;
mod refine;
mod validate;

use std::path::Path;

/// Errors of model files are input errors.
pub use crate::input::InputError as ModelError;
pub use file::{ComponentKind, DampingSpec};
pub use grounding::{FreeMotion, free_motion};
pub use validate::range;

use crate::fe::beam::BeamSection;

/// Lateral DOF per node: `[x, y, θa, θb]`.
pub const DOF_PER_NODE: usize = 4;

/// Which speed a rotating part follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spool {
    /// Inner (low-pressure) spool, speed Ω1.
    Inner,
    /// Outer (high-pressure) spool, speed Ω2 = κ Ω1.
    Outer,
}

/// A chain of beam elements between consecutive nodes.
#[derive(Debug, Clone)]
pub struct Component {
    /// Name from the model file.
    pub name: String,
    /// The spool it spins with, or `None` for a non-rotating structure.
    pub spool: Option<Spool>,
    /// Index of its first node (0-based).
    pub first_node: usize,
    /// Its elements in order; element e joins nodes first_node+e and +e+1.
    pub elements: Vec<BeamSection>,
    /// Factor on the model's Rayleigh damping for its elements and rigid
    /// masses (1).
    pub damping_scale: f64,
}

impl Component {
    /// Number of nodes of the chain.
    pub fn node_count(&self) -> usize {
        self.elements.len() + 1
    }

    /// Node indices (0-based) of the chain.
    pub fn nodes(&self) -> std::ops::Range<usize> {
        self.first_node..self.first_node + self.node_count()
    }
}

/// Rigid inertia lumped at a node: a disk, or a blade row.
#[derive(Debug, Clone)]
pub struct RigidMass {
    /// Name from the model file.
    pub name: String,
    /// Node index (0-based).
    pub node: usize,
    /// Mass m (kg).
    pub mass: f64,
    /// Diametral moment of inertia I_d (kg·m²).
    pub diametral_inertia: f64,
    /// Polar moment of inertia I_p (kg·m²).
    pub polar_inertia: f64,
}

/// A blade row: the rub model needs its count; its inertia is a [`RigidMass`].
#[derive(Debug, Clone)]
pub struct BladeRow {
    /// Name from the model file.
    pub name: String,
    /// Node index (0-based).
    pub node: usize,
    /// Number of blades N.
    pub count: usize,
    /// Mass of one blade (kg).
    pub blade_mass: f64,
    /// Radius of the lumped blade masses (m).
    pub radius: f64,
}

/// A translational spring–damper.
#[derive(Debug, Clone)]
pub struct Support {
    /// Name from the model file.
    pub name: String,
    /// First node (0-based).
    pub node: usize,
    /// Second node (0-based), `None` for ground.
    pub to: Option<usize>,
    /// Stiffness in x and y (N/m).
    pub stiffness: [f64; 2],
    /// Damping in x and y (N·s/m).
    pub damping: [f64; 2],
}

/// A checked model.
#[derive(Debug, Clone)]
pub struct Model {
    /// Name from the model file.
    pub name: String,
    /// The file it was read from (named in errors).
    pub file: std::path::PathBuf,
    /// Axial position z of every node (m).
    pub node_z: Vec<f64>,
    /// Beam chains in node order.
    pub components: Vec<Component>,
    /// Rigid disks.
    pub disks: Vec<RigidMass>,
    /// Blade rows.
    pub blade_rows: Vec<BladeRow>,
    /// Supports.
    pub supports: Vec<Support>,
    /// Structural damping.
    pub damping: DampingSpec,
}

impl Model {
    /// Reads and checks a model file.
    pub fn load(path: &Path) -> Result<Model, ModelError> {
        let spec = crate::input::load_toml(path)?;
        validate::check(&spec, path)
    }

    /// Parses and checks model-file text; `path` only names it in errors.
    pub fn from_toml(text: &str, path: &Path) -> Result<Model, ModelError> {
        let spec = crate::input::parse_toml(text, path)?;
        validate::check(&spec, path)
    }

    /// The model a scenario file names (`model`, relative to the scenario
    /// file), or the built-in DRBC model when it names none.
    pub fn for_scenario(scenario: &Path, model: Option<&Path>) -> Result<Model, ModelError> {
        match model {
            Some(m) => Model::load(&scenario.parent().unwrap_or(Path::new(".")).join(m)),
            None => Model::from_toml(
                crate::cli::DEFAULT_MODEL,
                Path::new("scenarios/models/drbc.toml (built in)"),
            ),
        }
    }

    /// Refuses a model with a part free to move as a rigid body (see
    /// [`grounding`]): its stiffness matrix is singular, so it has no static
    /// equilibrium and a forced response of it is meaningless.
    pub fn require_grounded(&self) -> Result<(), ModelError> {
        match free_motion(self) {
            None => Ok(()),
            Some(free) => Err(crate::input::Checker::new(&self.file).fail(
                "supports",
                &format!(
                    "component \"{}\" free to move as a rigid body in {}",
                    free.component, free.plane
                ),
                "supports (stiffness > 0) that hold every component to ground, directly or \
                 through other components, at two or more axial positions in x and in y",
            )),
        }
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.node_z.len()
    }

    /// Number of lateral DOF (4 per node).
    pub fn dof_count(&self) -> usize {
        DOF_PER_NODE * self.node_count()
    }

    /// The component a node belongs to.
    pub fn component_of(&self, node: usize) -> &Component {
        self.components
            .iter()
            .find(|c| c.nodes().contains(&node))
            .expect("every node belongs to a component (checked on load)")
    }

    /// Disks and blade rows as rigid masses, in that order.
    pub fn rigid_masses(&self) -> impl Iterator<Item = RigidMass> + '_ {
        self.disks
            .iter()
            .cloned()
            .chain(self.blade_rows.iter().map(BladeRow::rigid_mass))
    }

    /// The same model with every beam element split into `factor` equal
    /// elements (for mesh-convergence studies); node references follow.
    pub fn refined(&self, factor: usize) -> Model {
        refine::refine(self, factor)
    }

    /// Where node `node` (0-based) of this model is in [`Self::refined`]
    /// by `factor`: the same position along its component.
    ///
    /// ```
    /// let m = rubsim::model::Model::from_toml(
    ///     rubsim::cli::DEFAULT_MODEL, std::path::Path::new("drbc.toml")).unwrap();
    /// let (node, fine) = (43, m.refined(2));
    /// assert_eq!(fine.node_z[m.refined_node(node, 2)], m.node_z[node]);
    /// ```
    pub fn refined_node(&self, node: usize, factor: usize) -> usize {
        refine::node_map(self, factor)[node]
    }
}

impl BladeRow {
    /// N point masses m_b at radius r_b: N m_b, I_p = N m_b r_b², I_d = I_p/2.
    pub fn rigid_mass(&self) -> RigidMass {
        let mass = self.count as f64 * self.blade_mass;
        let polar = mass * self.radius * self.radius;
        RigidMass {
            name: self.name.clone(),
            node: self.node,
            mass,
            diametral_inertia: polar / 2.0,
            polar_inertia: polar,
        }
    }
}
