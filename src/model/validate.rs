//! From model-file text to a checked [`Model`]: parse with the field path
//! kept, then check every value against what is physically allowed.

use std::path::Path;

use super::file::{ComponentKind, DampingSpec, MaterialSpec, ModelFile};
use super::{BladeRow, Component, Model, ModelError, RigidMass, Spool, Support};
use crate::fe::beam::{BeamEffects, BeamSection};
use crate::input::Checker;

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
        if components.iter().any(|k: &Component| k.name == comp.name) {
            return Err(c.fail(
                &format!("{at}.name"),
                &comp.name,
                "a name no other component has",
            ));
        }
        c.finite(&format!("{at}.axial_start"), comp.axial_start)?;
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
            c.positive(&format!("{at}.length"), s.length, "m")?;
            c.positive(&format!("{at}.outer_diameter"), s.outer_diameter, "m")?;
            c.bore(&at, s.inner_diameter, s.outer_diameter)?;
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
        });
    }
    let nodes = node_z.len();

    let mut disks = Vec::new();
    for (i, d) in spec.disks.iter().enumerate() {
        let at = format!("disks[{i}]");
        let node = c.node(&format!("{at}.node"), d.node, nodes)?;
        c.positive(&format!("{at}.outer_diameter"), d.outer_diameter, "m")?;
        c.bore(&at, d.inner_diameter, d.outer_diameter)?;
        c.positive(&format!("{at}.thickness"), d.thickness, "m")?;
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
        let node = c.node(&format!("{at}.node"), b.node, nodes)?;
        if b.count == 0 {
            return Err(c.fail(&format!("{at}.count"), "0", "an integer ≥ 1"));
        }
        c.non_negative(&format!("{at}.blade_mass"), b.blade_mass, "kg")?;
        c.non_negative(&format!("{at}.radius"), b.radius, "m")?;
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
        c.non_negative(&format!("{at}.stiffness"), kx, "N/m")?;
        c.non_negative(&format!("{at}.stiffness_y"), ky, "N/m")?;
        c.non_negative(&format!("{at}.damping"), cx, "N·s/m")?;
        c.non_negative(&format!("{at}.damping_y"), cy, "N·s/m")?;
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
            c.non_negative("damping.alpha", alpha, "1/s")?;
            c.non_negative("damping.beta", beta, "s")?;
        }
        DampingSpec::Modal { ratio } => {
            c.finite("damping.ratio", ratio)?;
            if !(0.0..1.0).contains(&ratio) {
                return Err(c.fail("damping.ratio", &ratio.to_string(), "0 ≤ ratio < 1"));
            }
        }
    }

    Ok(Model {
        name: spec.name.clone(),
        node_z,
        components,
        disks,
        blade_rows,
        supports,
        damping: spec.damping,
    })
}

/// Rigid disk of outer diameter D, bore d and thickness h (MODEL.md §4):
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
                &inner.to_string(),
                &format!("0 ≤ inner_diameter < outer_diameter = {outer} (m)"),
            ))
        }
    }

    fn material(&self, at: &str, m: &MaterialSpec) -> Result<(), ModelError> {
        self.positive(&format!("{at}.youngs_modulus"), m.youngs_modulus, "Pa")?;
        self.positive(&format!("{at}.density"), m.density, "kg/m³")?;
        let nu = m.poisson_ratio;
        if nu.is_finite() && nu > -1.0 && nu < 0.5 {
            Ok(())
        } else {
            Err(self.fail(
                &format!("{at}.poisson_ratio"),
                &nu.to_string(),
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
