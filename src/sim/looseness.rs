//! An engine mount gone loose: its linear spring is cut to a small residual
//! stiffness (a worn bush, a bolt held by friction only), and past a radial
//! gap the mount's full stiffness acts again. Under the engine's weight
//! (a static preload) the casing sits on its stop; when the vibration
//! lifts it off, it rattles in the gap: a piecewise-linear support, whose
//! response carries sub- and super-harmonics of the running speeds.

use serde::{Deserialize, Serialize};

use crate::input::{Checker, InputError};
use crate::model::Model;

/// `[[loose_mounts]]` in a scenario file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LooseMountSpec {
    /// A support of the model to ground (an engine mount).
    pub support: String,
    /// Radial gap before the stop (m).
    pub gap: f64,
    /// The linear stiffness left inside the gap, as a fraction of the
    /// mount's (0 < fraction < 1; default 0.02).
    #[serde(default = "residual")]
    pub residual: f64,
    /// Static load on the mount's node (N; the engine's weight on it).
    #[serde(default)]
    pub preload_n: f64,
    /// Direction of that load (degrees from x; −y = 270°).
    #[serde(default = "down")]
    pub preload_angle_deg: f64,
}

fn residual() -> f64 {
    0.02
}

fn down() -> f64 {
    270.0
}

/// A loose mount, checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LooseMount {
    /// The mount's node (0-based).
    pub node: usize,
    /// Radial gap (m).
    pub gap: f64,
    /// Stiffness past the gap (N/m): the mount's, less the residual left
    /// in the linear model.
    pub stiffness: f64,
    /// Static load on the node (N), x and y.
    pub preload: [f64; 2],
}

impl LooseMount {
    /// Force on the node (N) for its displacement d (m), and ∂F/∂d (N/m):
    /// F = −k (|d| − g) d/|d| past the gap, 0 inside it.
    pub fn force(&self, d: [f64; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
        let r = d[0].hypot(d[1]);
        if r <= self.gap {
            return ([0.0; 2], [[0.0; 2]; 2]);
        }
        let e = [d[0] / r, d[1] / r];
        let f = self.stiffness * (r - self.gap);
        let jac = [0, 1].map(|i| {
            [0, 1].map(|j| {
                let identity = if i == j { 1.0 } else { 0.0 };
                -(self.stiffness * e[i] * e[j] + f * (identity - e[i] * e[j]) / r)
            })
        });
        ([-f * e[0], -f * e[1]], jac)
    }

    /// Energy stored past the gap (J): ½ k (|d| − g)².
    pub fn potential(&self, d: [f64; 2]) -> f64 {
        let over = (d[0].hypot(d[1]) - self.gap).max(0.0);
        0.5 * self.stiffness * over * over
    }
}

/// Checks the loose mounts and cuts each one's linear stiffness in `model`
/// to its residual.
pub(crate) fn check_loose_mounts(
    c: &Checker,
    specs: &[LooseMountSpec],
    model: &mut Model,
) -> Result<Vec<LooseMount>, InputError> {
    specs
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let at = format!("loose_mounts[{i}]");
            let names: Vec<String> = (model.supports.iter())
                .filter(|s| s.to.is_none())
                .map(|s| s.name.clone())
                .collect();
            let support = (model.supports.iter_mut())
                .find(|s| s.name == m.support && s.to.is_none())
                .ok_or_else(|| {
                    c.fail(
                        &format!("{at}.support"),
                        &format!("\"{}\"", m.support),
                        &format!("a support to ground of the model [{}]", names.join(", ")),
                    )
                })?;
            c.within(&format!("{at}.gap"), m.gap, 0.0, 0.01, "0 to 0.01 (m)")?;
            c.within(
                &format!("{at}.residual"),
                m.residual,
                1e-4,
                0.99,
                "a fraction from 1e-4 to 0.99",
            )?;
            c.within(
                &format!("{at}.preload_n"),
                m.preload_n,
                0.0,
                1e7,
                "0 to 1e7 (N)",
            )?;
            c.finite(&format!("{at}.preload_angle_deg"), m.preload_angle_deg)?;
            let full = 0.5 * (support.stiffness[0] + support.stiffness[1]);
            support.stiffness = support.stiffness.map(|k| k * m.residual);
            let angle = m.preload_angle_deg.to_radians();
            Ok(LooseMount {
                node: support.node,
                gap: m.gap,
                stiffness: full * (1.0 - m.residual),
                preload: [m.preload_n * angle.cos(), m.preload_n * angle.sin()],
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::LooseMount;

    #[test]
    fn the_stop_force_and_its_derivative() {
        let m = LooseMount {
            node: 0,
            gap: 1e-5,
            stiffness: 1e8,
            preload: [0.0; 2],
        };
        assert_eq!(m.force([5e-6, 0.0]).0, [0.0, 0.0]);
        let d = [2e-5, 1e-5];
        let (f, jac) = m.force(d);
        let r = d[0].hypot(d[1]);
        assert!((f[0].hypot(f[1]) - 1e8 * (r - 1e-5)).abs() < 1e-6);
        for j in 0..2 {
            let mut p = d;
            p[j] += 1e-12;
            let fp = m.force(p).0;
            for i in 0..2 {
                let numeric = (fp[i] - f[i]) / 1e-12;
                assert!(
                    (numeric - jac[i][j]).abs() < 1e-3 * 1e8,
                    "{i}{j}: {numeric} {}",
                    jac[i][j]
                );
            }
        }
        assert!((m.potential(d) - 0.5 * 1e8 * (r - 1e-5).powi(2)).abs() < 1e-15);
    }
}
