//! From model-file text to a checked [`Model`]: parse with the field path
//! kept, then check every value against what is physically allowed.

use std::path::Path;

use super::file::{ComponentKind, DampingSpec, MaterialSpec, ModelFile};
use super::{BladeRow, Component, Model, ModelError, RigidMass, Spool, Support};
use crate::fe::beam::{BeamEffects, BeamSection};
use crate::input::Checker;
use crate::limits::{MAX_BLADES, MAX_DOF};

/// Ranges that keep the finite-element matrices and the modal solve in
/// floating-point range (beyond them the mass matrix loses definiteness or
/// the eigensolver stops converging), each far beyond any rotor (SI).
pub mod range {
    /// Lengths and diameters of beams and disks (m).
    pub const LENGTH: (f64, f64) = (1e-4, 1e3);
    /// Young's modulus (Pa): soft rubber to diamond, with margin.
    pub const MODULUS: (f64, f64) = (1e5, 1e13);
    /// Density (kg/m³): foams to the densest metals, with margin.
    pub const DENSITY: (f64, f64) = (1.0, 1e5);
    /// Axial position of a component's first node (m).
    pub const AXIAL: f64 = 1e4;
    /// Mass of one blade (kg).
    pub const BLADE_MASS: f64 = 1e4;
    /// Support stiffness (N/m).
    pub const STIFFNESS: f64 = 1e15;
    /// Support damping (N·s/m).
    pub const DAMPING: f64 = 1e12;
    /// Rayleigh α (1/s) and β (s).
    pub const ALPHA: f64 = 1e5;
    /// Rayleigh β (s): ζ = βω/2 is already 30 at 10 Hz.
    pub const BETA: f64 = 1.0;
}

/// "a finite number in [lo, hi] (unit)".
fn between(lo: f64, hi: f64, unit: &str) -> String {
    let bound = |v: f64| {
        if v == 0.0 {
            "0".to_owned()
        } else {
            format!("{v:e}")
        }
    };
    format!(
        "a finite number from {} to {} ({unit})",
        bound(lo),
        bound(hi)
    )
}

/// Checks values and resolves names and node numbers.
pub(super) fn check(spec: &ModelFile, path: &Path) -> Result<Model, ModelError> {
    let c = Checker::new(path);
    for (name, m) in &spec.materials {
        c.material(&format!("materials.{name}"), m)?;
    }
    if spec.components.is_empty() {
        return Err(c.fail("components", "[]", "at least one component"));
    }

    let mut components = Vec::new();
    let mut node_z = Vec::new();
    for (ci, comp) in spec.components.iter().enumerate() {
        let at = format!("components[{ci}]");
        c.within(
            &format!("{at}.damping_scale"),
            comp.damping_scale,
            0.0,
            100.0,
            "0 to 100 (a factor on the model's Rayleigh damping)",
        )?;
        c.within(
            &format!("{at}.axial_start"),
            comp.axial_start,
            -range::AXIAL,
            range::AXIAL,
            &between(-range::AXIAL, range::AXIAL, "m"),
        )?;
        if components.iter().any(|k: &Component| k.name == comp.name) {
            return Err(c.fail(
                &format!("{at}.name"),
                &comp.name,
                "a name no other component has",
            ));
        }
        if comp.sections.is_empty() {
            return Err(c.fail(&format!("{at}.sections"), "[]", "at least one section"));
        }
        let first_node = node_z.len();
        let mut z = comp.axial_start;
        node_z.push(z);
        let mut elements = Vec::new();
        for (si, s) in comp.sections.iter().enumerate() {
            let at = format!("{at}.sections[{si}]");
            if s.elements == 0 {
                return Err(c.fail(&format!("{at}.elements"), "0", "an integer ≥ 1"));
            }
            c.length(&format!("{at}.length"), s.length)?;
            c.length(&format!("{at}.outer_diameter"), s.outer_diameter)?;
            c.bore(&at, s.inner_diameter, s.outer_diameter)?;
            let element = s.length / s.elements as f64;
            if element < range::LENGTH.0 {
                return Err(c.fail(
                    &format!("{at}.elements"),
                    &s.elements.to_string(),
                    &format!(
                        "at most {} elements, so that each is ≥ {:e} m long",
                        (s.length / range::LENGTH.0).floor(),
                        range::LENGTH.0
                    ),
                ));
            }
            let nodes = node_z.len() as u64 + s.elements as u64;
            MAX_DOF
                .check(
                    "the model",
                    nodes.saturating_mul(super::DOF_PER_NODE as u64),
                )
                .map_err(|e| {
                    c.fail(
                        &format!("{at}.elements"),
                        &s.elements.to_string(),
                        &e.to_string(),
                    )
                })?;
            let material_name = s.material.as_deref().unwrap_or(&comp.material);
            let material_field = match &s.material {
                Some(_) => format!("{at}.material"),
                None => format!("components[{ci}].material"),
            };
            let m = c.lookup(spec, &material_field, material_name)?;
            let l = s.length / s.elements as f64;
            for _ in 0..s.elements {
                elements.push(BeamSection {
                    length: l,
                    outer_diameter: s.outer_diameter,
                    inner_diameter: s.inner_diameter,
                    youngs_modulus: m.youngs_modulus,
                    shear_modulus: m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio)),
                    density: m.density,
                    effects: BeamEffects {
                        shear_deformation: comp.shear_deformation,
                        rotary_inertia: comp.rotary_inertia,
                        shear_coefficient: comp.shear_coefficient,
                    },
                });
                z += l;
                node_z.push(z);
            }
        }
        components.push(Component {
            name: comp.name.clone(),
            spool: match comp.kind {
                ComponentKind::InnerRotor => Some(Spool::Inner),
                ComponentKind::OuterRotor => Some(Spool::Outer),
                ComponentKind::Static => None,
            },
            first_node,
            elements,
            damping_scale: comp.damping_scale,
        });
    }
    let nodes = node_z.len();

    let mut disks = Vec::new();
    for (i, d) in spec.disks.iter().enumerate() {
        let at = format!("disks[{i}]");
        c.unique(
            &format!("{at}.name"),
            &d.name,
            &spec.disks[..i],
            |o| &o.name,
            "disk",
        )?;
        let node = c.node(&format!("{at}.node"), d.node, nodes)?;
        c.length(&format!("{at}.outer_diameter"), d.outer_diameter)?;
        c.bore(&at, d.inner_diameter, d.outer_diameter)?;
        c.length(&format!("{at}.thickness"), d.thickness)?;
        let m = c.lookup(spec, &format!("{at}.material"), &d.material)?;
        disks.push(disk_inertia(
            &d.name,
            node,
            d.outer_diameter,
            d.inner_diameter,
            d.thickness,
            m,
        ));
    }

    let mut blade_rows = Vec::new();
    for (i, b) in spec.blade_rows.iter().enumerate() {
        let at = format!("blade_rows[{i}]");
        c.unique(
            &format!("{at}.name"),
            &b.name,
            &spec.blade_rows[..i],
            |o| &o.name,
            "blade row",
        )?;
        let node = c.node(&format!("{at}.node"), b.node, nodes)?;
        if b.count == 0 {
            return Err(c.fail(&format!("{at}.count"), "0", "an integer ≥ 1"));
        }
        MAX_BLADES
            .check("the row", b.count as u64)
            .map_err(|e| c.fail(&format!("{at}.count"), &b.count.to_string(), &e.to_string()))?;
        c.within(
            &format!("{at}.blade_mass"),
            b.blade_mass,
            0.0,
            range::BLADE_MASS,
            &between(0.0, range::BLADE_MASS, "kg"),
        )?;
        c.within(
            &format!("{at}.radius"),
            b.radius,
            0.0,
            range::LENGTH.1,
            &between(0.0, range::LENGTH.1, "m"),
        )?;
        blade_rows.push(BladeRow {
            name: b.name.clone(),
            node,
            count: b.count,
            blade_mass: b.blade_mass,
            radius: b.radius,
        });
    }

    let mut supports = Vec::new();
    for (i, s) in spec.supports.iter().enumerate() {
        let at = format!("supports[{i}]");
        c.unique(
            &format!("{at}.name"),
            &s.name,
            &spec.supports[..i],
            |o| &o.name,
            "support",
        )?;
        let node = c.node(&format!("{at}.node"), s.node, nodes)?;
        let to = match s.to {
            Some(t) if t == s.node => {
                return Err(c.fail(
                    &format!("{at}.to"),
                    &t.to_string(),
                    "a node other than `node` (omit `to` for a support to ground)",
                ));
            }
            Some(t) => Some(c.node(&format!("{at}.to"), t, nodes)?),
            None => None,
        };
        let kx = s.stiffness;
        let ky = s.stiffness_y.unwrap_or(kx);
        let cx = s.damping;
        let cy = s.damping_y.unwrap_or(cx);
        for (field, v, max, unit) in [
            ("stiffness", kx, range::STIFFNESS, "N/m"),
            ("stiffness_y", ky, range::STIFFNESS, "N/m"),
            ("damping", cx, range::DAMPING, "N·s/m"),
            ("damping_y", cy, range::DAMPING, "N·s/m"),
        ] {
            c.non_negative(&format!("{at}.{field}"), v, unit)?;
            c.within(
                &format!("{at}.{field}"),
                v,
                0.0,
                max,
                &between(0.0, max, unit),
            )?;
        }
        supports.push(Support {
            name: s.name.clone(),
            node,
            to,
            stiffness: [kx, ky],
            damping: [cx, cy],
        });
    }

    match spec.damping {
        DampingSpec::Rayleigh { alpha, beta } => {
            c.within(
                "damping.alpha",
                alpha,
                0.0,
                range::ALPHA,
                &between(0.0, range::ALPHA, "1/s"),
            )?;
            c.within(
                "damping.beta",
                beta,
                0.0,
                range::BETA,
                &between(0.0, range::BETA, "s"),
            )?;
        }
        DampingSpec::Modal { ratio } => {
            if let Some((i, comp)) =
                (spec.components.iter().enumerate()).find(|(_, comp)| comp.damping_scale != 1.0)
            {
                return Err(c.fail(
                    &format!("components[{i}].damping_scale"),
                    &crate::input::number(comp.damping_scale),
                    "1 with kind = \"modal\" damping (one ratio for every mode of the whole \
                     structure; per-component factors need kind = \"rayleigh\")",
                ));
            }
            c.finite("damping.ratio", ratio)?;
            if !(0.0..1.0).contains(&ratio) {
                return Err(c.fail(
                    "damping.ratio",
                    &crate::input::number(ratio),
                    "0 ≤ ratio < 1",
                ));
            }
        }
    }

    Ok(Model {
        name: spec.name.clone(),
        file: path.to_path_buf(),
        node_z,
        components,
        disks,
        blade_rows,
        supports,
        damping: spec.damping,
    })
}

/// Rigid disk of outer diameter D, bore d and thickness h (Wang et al. 2019, Section 2.4):
/// m = ρπ(R² − r²)h, I_p = m(R² + r²)/2, I_d = m(3(R² + r²) + h²)/12.
fn disk_inertia(
    name: &str,
    node: usize,
    d_o: f64,
    d_i: f64,
    h: f64,
    m: &MaterialSpec,
) -> RigidMass {
    let (r_o, r_i) = (d_o / 2.0, d_i / 2.0);
    let sum_sq = r_o * r_o + r_i * r_i;
    let mass = m.density * std::f64::consts::PI * (r_o * r_o - r_i * r_i) * h;
    RigidMass {
        name: name.to_string(),
        node,
        mass,
        diametral_inertia: mass * (3.0 * sum_sq + h * h) / 12.0,
        polar_inertia: mass * sum_sq / 2.0,
    }
}

/// Model-specific checks.
trait ModelChecks {
    /// A bore: 0 ≤ d < D.
    fn bore(&self, at: &str, inner: f64, outer: f64) -> Result<(), ModelError>;
    /// A length or diameter in [`range::LENGTH`].
    fn length(&self, at: &str, v: f64) -> Result<(), ModelError>;
    /// A name that none of `earlier` has.
    fn unique<T>(
        &self,
        at: &str,
        name: &str,
        earlier: &[T],
        name_of: impl Fn(&T) -> &String,
        kind: &str,
    ) -> Result<(), ModelError>;
    /// A material's constants.
    fn material(&self, at: &str, m: &MaterialSpec) -> Result<(), ModelError>;
    /// A material by name.
    fn lookup<'a>(
        &self,
        spec: &'a ModelFile,
        path: &str,
        name: &str,
    ) -> Result<&'a MaterialSpec, ModelError>;
}

impl ModelChecks for Checker {
    fn bore(&self, at: &str, inner: f64, outer: f64) -> Result<(), ModelError> {
        if inner.is_finite() && (0.0..outer).contains(&inner) {
            Ok(())
        } else {
            Err(self.fail(
                &format!("{at}.inner_diameter"),
                &crate::input::number(inner),
                &format!("0 ≤ inner_diameter < outer_diameter = {outer} (m)"),
            ))
        }
    }

    fn length(&self, at: &str, v: f64) -> Result<(), ModelError> {
        self.positive(at, v, "m")?;
        let (lo, hi) = range::LENGTH;
        self.within(at, v, lo, hi, &between(lo, hi, "m"))
    }

    fn unique<T>(
        &self,
        at: &str,
        name: &str,
        earlier: &[T],
        name_of: impl Fn(&T) -> &String,
        kind: &str,
    ) -> Result<(), ModelError> {
        match earlier.iter().position(|o| name_of(o) == name) {
            Some(k) => Err(self.fail(
                at,
                &format!("\"{name}\""),
                &format!("a name no other {kind} has (entry {k} has it too)"),
            )),
            None => Ok(()),
        }
    }

    fn material(&self, at: &str, m: &MaterialSpec) -> Result<(), ModelError> {
        self.positive(&format!("{at}.youngs_modulus"), m.youngs_modulus, "Pa")?;
        self.positive(&format!("{at}.density"), m.density, "kg/m³")?;
        let (lo, hi) = range::MODULUS;
        let modulus = &format!("{at}.youngs_modulus");
        self.within(modulus, m.youngs_modulus, lo, hi, &between(lo, hi, "Pa"))?;
        let (lo, hi) = range::DENSITY;
        let density = &format!("{at}.density");
        self.within(density, m.density, lo, hi, &between(lo, hi, "kg/m³"))?;
        let nu = m.poisson_ratio;
        if nu.is_finite() && nu > -1.0 && nu < 0.5 {
            Ok(())
        } else {
            Err(self.fail(
                &format!("{at}.poisson_ratio"),
                &crate::input::number(nu),
                "−1 < ν < 0.5",
            ))
        }
    }

    fn lookup<'a>(
        &self,
        spec: &'a ModelFile,
        path: &str,
        name: &str,
    ) -> Result<&'a MaterialSpec, ModelError> {
        spec.materials.get(name).ok_or_else(|| {
            let known: Vec<&str> = spec.materials.keys().map(String::as_str).collect();
            self.fail(
                path,
                &format!("\"{name}\""),
                &format!("one of the materials [{}]", known.join(", ")),
            )
        })
    }
}
