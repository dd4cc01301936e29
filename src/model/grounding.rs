//! Whether every component is held against rigid-body motion.
//!
//! Beams resist bending, so the only motions that strain no element are
//! the rigid-body motions of each component: in each lateral plane a
//! translation and a rotation, u_p(z) = a_p + b_p z. A support with a
//! stiffness above 0 in that plane strains unless its two ends move alike (one end is
//! fixed for a support to ground). The stiffness matrix is singular exactly
//! when some nonzero set of (a_p, b_p) moves every support's ends alike: a
//! structure that floats (no mounts) or a part that can pivot about a
//! single support. Such a model has no static equilibrium, so its forced
//! response (unbalance, rub) is meaningless; its free modes still exist
//! (rigid-body modes at 0 Hz), which `modes` and `campbell` may show.
//!
//! The check is exact and needs no matrix of the model: the null space of
//! the small constraint matrix over the 2 unknowns per component and
//! plane.

use nalgebra::DMatrix;

use super::Model;

/// A motion that strains no support.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeMotion {
    /// Name of the component that moves most in it.
    pub component: String,
    /// The plane: `x` or `y`.
    pub plane: &'static str,
}

/// The first free rigid-body motion of `model`, if there is one.
pub fn free_motion(model: &Model) -> Option<FreeMotion> {
    ["x", "y"]
        .into_iter()
        .enumerate()
        .find_map(|(axis, plane)| free_in_plane(model, axis, plane))
}

fn free_in_plane(model: &Model, axis: usize, plane: &'static str) -> Option<FreeMotion> {
    let p = model.components.len();
    // Column 2c: translation a_c; column 2c+1: rotation b_c, with z
    // measured from the component's middle in units of its length so that
    // both columns are of order 1.
    let frame: Vec<(f64, f64)> = (model.components.iter())
        .map(|c| {
            let (z0, z1) = (model.node_z[c.first_node], model.node_z[c.nodes().end - 1]);
            (0.5 * (z0 + z1), (z1 - z0).abs().max(f64::MIN_POSITIVE))
        })
        .collect();
    let end = |node: usize, sign: f64, row: &mut [f64]| {
        let c = (model.components.iter())
            .position(|c| c.nodes().contains(&node))
            .expect("every node belongs to a component");
        let (mid, length) = frame[c];
        row[2 * c] += sign;
        row[2 * c + 1] += sign * (model.node_z[node] - mid) / length;
    };
    let rows: Vec<Vec<f64>> = (model.supports.iter())
        .filter(|s| s.stiffness[axis] > 0.0)
        .map(|s| {
            let mut row = vec![0.0; 2 * p];
            end(s.node, 1.0, &mut row);
            if let Some(to) = s.to {
                end(to, -1.0, &mut row);
            }
            row
        })
        .collect();
    let a = DMatrix::from_fn(rows.len(), 2 * p, |i, j| rows[i][j]);
    let normal = a.transpose() * &a;
    let eigen = normal.symmetric_eigen();
    // Entries of A are O(1): an eigenvalue of AᵀA below 1e-9 of the unit
    // scale is a motion that no support resists.
    let free = (0..2 * p).find(|&k| eigen.eigenvalues[k] < 1e-9)?;
    let v = eigen.eigenvectors.column(free);
    let (component, _) = (0..p)
        .map(|c| (c, v[2 * c].hypot(v[2 * c + 1])))
        .fold((0, -1.0), |best, x| if x.1 > best.1 { x } else { best });
    Some(FreeMotion {
        component: model.components[component].name.clone(),
        plane,
    })
}
