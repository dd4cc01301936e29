//! Uniform mesh refinement: every beam element split into equal parts, with
//! disks, blades and supports moved to the node at their old position.

use super::Model;

pub(super) fn refine(model: &Model, factor: usize) -> Model {
    assert!(factor >= 1, "refinement factor must be ≥ 1");
    let mut out = model.clone();
    let new_index = node_map(model, factor);
    let mut node_z = Vec::new();
    for (comp, new_comp) in model.components.iter().zip(out.components.iter_mut()) {
        new_comp.first_node = node_z.len();
        node_z.push(model.node_z[comp.first_node]);
        new_comp.elements.clear();
        for (e, element) in comp.elements.iter().enumerate() {
            let mut part = *element;
            part.length = element.length / factor as f64;
            let z0 = model.node_z[comp.first_node + e];
            for k in 1..=factor {
                new_comp.elements.push(part);
                node_z.push(z0 + part.length * k as f64);
            }
        }
    }
    out.node_z = node_z;
    for d in &mut out.disks {
        d.node = new_index[d.node];
    }
    for b in &mut out.blade_rows {
        b.node = new_index[b.node];
    }
    for s in &mut out.supports {
        s.node = new_index[s.node];
        s.to = s.to.map(|t| new_index[t]);
    }
    out
}

/// The index (0-based) each node of `model` has in the model refined by
/// `factor`: a component's first node follows the refined components
/// before it, and its node k lands on k × `factor` after that.
pub(super) fn node_map(model: &Model, factor: usize) -> Vec<usize> {
    let mut map = vec![0; model.node_count()];
    let mut first = 0;
    for comp in &model.components {
        for (k, node) in comp.nodes().enumerate() {
            map[node] = first + k * factor;
        }
        first += comp.elements.len() * factor + 1;
    }
    map
}
