//! How the blade-tip gap changes besides the casing profile: each blade's
//! own tip offset (a longer blade rubs first) and the clearance closure
//! over time (thermal growth of the rotor against the casing, manoeuvre
//! loads: a ramp that stays, or a closing that reopens).

/// Clearance closure against time: piecewise linear through (t (s),
/// closure (m)) points, constant before the first and after the last; no
/// points: no closure.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Closure {
    points: Vec<(f64, f64)>,
}

impl Closure {
    /// A closure through `points` (t (s) strictly increasing, closure (m)),
    /// checked by the scenario.
    pub fn new(points: Vec<(f64, f64)>) -> Closure {
        Closure { points }
    }

    /// Closure (m) and its rate (m/s) at time t (s).
    pub fn at(&self, t: f64) -> (f64, f64) {
        let p = &self.points;
        match p.iter().position(|q| q.0 > t) {
            None => (p.last().map_or(0.0, |q| q.1), 0.0),
            Some(0) => (p[0].1, 0.0),
            Some(k) => {
                let ((t0, c0), (t1, c1)) = (p[k - 1], p[k]);
                let rate = (c1 - c0) / (t1 - t0);
                (c0 + rate * (t - t0), rate)
            }
        }
    }

    /// The (t (s), closure (m)) points.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// Time of the last point (s): the clearance is constant after it.
    pub fn settled_from(&self) -> Option<f64> {
        self.points.last().map(|q| q.0)
    }

    /// The first time ≥ `from` (s) at which the closure reaches `level`
    /// (m) from below, if it does (closure is linear between points).
    pub fn first_reaching(&self, level: f64, from: f64) -> Option<f64> {
        if self.at(from).0 >= level {
            return Some(from);
        }
        (self.points.windows(2))
            .filter(|w| w[1].0 > from && w[1].1 >= level && w[0].1 < level)
            .map(|w| {
                let ((t0, c0), (t1, c1)) = (w[0], w[1]);
                (t0 + (level - c0) / (c1 - c0) * (t1 - t0)).max(from)
            })
            .next()
    }
}

#[cfg(test)]
mod tests {
    use super::Closure;

    #[test]
    fn a_ramp_and_a_pulse() {
        let ramp = Closure::new(vec![(0.5, 0.0), (1.0, 1e-4)]);
        assert_eq!(ramp.at(0.2), (0.0, 0.0));
        let (c, r) = ramp.at(0.75);
        assert!((c - 5e-5).abs() < 1e-18 && (r - 2e-4).abs() < 1e-15);
        assert_eq!(ramp.at(3.0), (1e-4, 0.0));
        assert_eq!(ramp.settled_from(), Some(1.0));
        assert!((ramp.first_reaching(2.5e-5, 0.0).unwrap() - 0.625).abs() < 1e-12);
        assert_eq!(ramp.first_reaching(2e-4, 0.0), None);
        let pulse = Closure::new(vec![(0.2, 0.0), (0.3, 1e-4), (0.4, 0.0)]);
        assert!((pulse.at(0.35).0 - 5e-5).abs() < 1e-18);
        assert_eq!(pulse.at(0.5), (0.0, 0.0));
        assert_eq!(Closure::default().at(1.0), (0.0, 0.0));
    }
}
