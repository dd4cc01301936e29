//! Whirl direction of a mode from its orbit.
//!
//! At each node the translations x = Re(X e^{iωt}), y = Re(Y e^{iωt}) trace
//! an ellipse, x + iy = F e^{iωt} + B e^{−iωt} with F = (X + iY)/2 turning
//! with the spin (+z) and B = (X̄ + iȲ)/2 against it. A mode whirls forward
//! where Σ|F|² over the nodes is at least three quarters of Σ|F|² + Σ|B|²,
//! backward where it is at most one quarter, and is mixed (near-planar or
//! strongly elliptical orbits, e.g. every degenerate pair at rest) between.

use faer::c64;
use serde::Serialize;

use crate::model::DOF_PER_NODE;

/// Whirl direction relative to the spin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Whirl {
    /// Orbits turn with the spin.
    Forward,
    /// Orbits turn against the spin.
    Backward,
    /// Neither circular component dominates.
    Mixed,
}

impl Whirl {
    /// Classifies by the forward share of the orbit energy (0…1).
    pub fn from_forward_fraction(forward: f64) -> Whirl {
        if forward >= 0.75 {
            Whirl::Forward
        } else if forward <= 0.25 {
            Whirl::Backward
        } else {
            Whirl::Mixed
        }
    }
}

/// Σ|F|² / (Σ|F|² + Σ|B|²) over the translations of every node (0…1).
pub fn forward_fraction(shape: &[c64]) -> f64 {
    let i = c64::new(0.0, 1.0);
    let (mut fwd, mut bwd) = (0.0, 0.0);
    for node in shape.chunks(DOF_PER_NODE) {
        let (x, y) = (node[0], node[1]);
        fwd += (x + i * y).norm_sqr();
        bwd += (x.conj() + i * y.conj()).norm_sqr();
    }
    if fwd + bwd > 0.0 {
        fwd / (fwd + bwd)
    } else {
        0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circular_orbits_are_classified() {
        // x = cos ωt, y = sin ωt: X = 1, Y = −i turns counter-clockwise.
        let fwd = [
            c64::new(1.0, 0.0),
            c64::new(0.0, -1.0),
            c64::new(0.0, 0.0),
            c64::new(0.0, 0.0),
        ];
        assert!((forward_fraction(&fwd) - 1.0).abs() < 1e-12);
        let bwd = [
            c64::new(1.0, 0.0),
            c64::new(0.0, 1.0),
            c64::new(0.0, 0.0),
            c64::new(0.0, 0.0),
        ];
        assert!(forward_fraction(&bwd).abs() < 1e-12);
    }
}
