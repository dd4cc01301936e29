//! Blade-tip clearance against blade angle: the nominal gap D minus the
//! local casing dents (paper eqs. 9 and 10).

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Shape of one dent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DentProfile {
    /// Eq. 9: c = D − A[½ + ½ cos(π x/β)] for |x| ≤ β.
    Cosine,
    /// Eq. 10: full depth A for |x| < β/2, a half-cosine flank to D at |x| = β.
    Flat,
}

/// A local inward deformation of the casing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dent {
    /// Centre angle θ0 (rad), measured like the blade angles.
    pub centre: f64,
    /// Half-width β (rad): the dent spans θ0 − β … θ0 + β.
    pub half_width: f64,
    /// Depth A (m) at the centre.
    pub depth: f64,
    /// Profile.
    pub profile: DentProfile,
}

/// Clearance function c(α) of a casing with dents.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// Nominal blade-tip clearance D (m).
    pub nominal: f64,
    /// The dents; where two overlap the deeper one counts.
    pub dents: Vec<Dent>,
}

impl Dent {
    /// Inward deformation (m) and its slope d/dα (m/rad) at blade angle α.
    fn depression(&self, angle: f64) -> (f64, f64) {
        let x = wrap(angle - self.centre);
        let (b, a) = (self.half_width, self.depth);
        if x.abs() > b {
            return (0.0, 0.0);
        }
        match self.profile {
            DentProfile::Cosine => {
                let k = PI / b;
                (
                    a * (0.5 + 0.5 * (k * x).cos()),
                    -a * 0.5 * k * (k * x).sin(),
                )
            }
            DentProfile::Flat if x.abs() < b / 2.0 => (a, 0.0),
            DentProfile::Flat => {
                let k = 2.0 * PI / b;
                (a * (0.5 - 0.5 * (k * x).cos()), a * 0.5 * k * (k * x).sin())
            }
        }
    }
}

impl Clearance {
    /// Clearance c (m) and its slope dc/dα (m/rad) at blade angle α (rad).
    pub fn at(&self, angle: f64) -> (f64, f64) {
        let (depth, slope) = self
            .dents
            .iter()
            .map(|d| d.depression(angle))
            .fold((0.0, 0.0), |best, d| if d.0 > best.0 { d } else { best });
        (self.nominal - depth, -slope)
    }

    /// Smallest dent half-width (rad), which sets the time step.
    pub fn narrowest_half_width(&self) -> Option<f64> {
        self.dents.iter().map(|d| d.half_width).reduce(f64::min)
    }
}

/// Wraps an angle into (−π, π].
fn wrap(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI { y - 2.0 * PI } else { y }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(profile: DentProfile) -> Clearance {
        Clearance {
            nominal: 7.5e-3,
            dents: vec![Dent {
                centre: PI / 2.0,
                half_width: 5f64.to_radians(),
                depth: 1e-2,
                profile,
            }],
        }
    }

    #[test]
    fn cosine_dent_of_the_paper() {
        let c = paper(DentProfile::Cosine);
        assert!((c.at(PI / 2.0).0 - (7.5e-3 - 1e-2)).abs() < 1e-15);
        assert_eq!(c.at(PI / 2.0 + 6f64.to_radians()).0, 7.5e-3);
        // Half depth at half width, and continuous at the edge.
        assert!((c.at(PI / 2.0 + 2.5f64.to_radians()).0 - 2.5e-3).abs() < 1e-12);
        assert!((c.at(PI / 2.0 + 5f64.to_radians() - 1e-9).0 - 7.5e-3).abs() < 1e-9);
        // Angles wrap: the same dent one turn later.
        assert!((c.at(PI / 2.0 + 2.0 * PI).0 - c.at(PI / 2.0).0).abs() < 1e-12);
    }

    #[test]
    fn flat_dent_keeps_full_depth_over_half_its_width() {
        let c = paper(DentProfile::Flat);
        assert!((c.at(PI / 2.0 + 2.4f64.to_radians()).0 - (7.5e-3 - 1e-2)).abs() < 1e-15);
        assert!((c.at(PI / 2.0 + 2.5f64.to_radians() + 1e-9).0 - (7.5e-3 - 1e-2)).abs() < 1e-9);
        assert_eq!(c.at(PI / 2.0 - 5.1f64.to_radians()).0, 7.5e-3);
    }

    #[test]
    fn slope_is_the_derivative() {
        for profile in [DentProfile::Cosine, DentProfile::Flat] {
            let c = paper(profile);
            for deg in [86.0, 87.0, 88.5, 91.0, 93.0, 94.5] {
                let a: f64 = f64::to_radians(deg);
                let h = 1e-7;
                let numeric = (c.at(a + h).0 - c.at(a - h).0) / (2.0 * h);
                assert!(
                    (c.at(a).1 - numeric).abs() < 1e-6 * (1.0 + numeric.abs()),
                    "{profile:?} at {deg}°"
                );
            }
        }
    }
}
