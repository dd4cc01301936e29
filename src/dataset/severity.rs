//! How severe a recording's rub is, from what the contact did — the
//! observables an engine-health engineer would grade by: incursion depth,
//! how many blades touched, on how many revolutions, over how much of the
//! casing, for how long — and the grade they give.

use std::collections::BTreeSet;
use std::f64::consts::TAU;

use crate::sim::ContactEvent;
use crate::sim::scenario::Rub;

/// Incursion below which a rub is incipient whatever else it does (m).
pub const INCIPIENT_INCURSION_M: f64 = 50e-6;
/// Share of revolutions with contact below which a rub is incipient (1).
pub const INCIPIENT_REVOLUTION_FRACTION: f64 = 0.1;
/// Incursion, as a fraction of the clearance D, below which a rub that is
/// not incipient is light (grade 2), and below which it is moderate (3).
pub const LIGHT_INCURSION_RATIO: f64 = 0.05;
/// See [`LIGHT_INCURSION_RATIO`].
pub const MODERATE_INCURSION_RATIO: f64 = 0.15;

/// What the contact of one recording did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Severity {
    /// Deepest blade-tip penetration (m).
    pub incursion_m: f64,
    /// Largest normal contact force (N).
    pub peak_force_n: f64,
    /// Distinct blades that touched (1).
    pub blades_touched: usize,
    /// Share of output samples with any blade in contact (1).
    pub duty_fraction: f64,
    /// Share of whole inner-spool revolutions with any contact (1).
    pub revolution_fraction: f64,
    /// Circumferential extent of the casing touched, to 1° (degrees).
    pub arc_deg: f64,
    /// Contact events per inner-spool revolution (1).
    pub impacts_per_revolution: f64,
    /// First contact in the recording (s).
    pub first_contact_s: Option<f64>,
    /// Ordinal grade, [`Severity::grade`].
    pub grade: u8,
}

impl Severity {
    /// The severity of `events` (in the recording [0, duration] s) and the
    /// per-sample contact `state`, for `rub` at inner speed Ω1 (rad/s).
    pub fn of(
        events: &[ContactEvent],
        state: &[bool],
        rub: Option<&Rub>,
        spin: f64,
        duration: f64,
    ) -> Severity {
        let revolution = TAU / spin;
        let revolutions = (duration / revolution).floor() as usize;
        let touched: BTreeSet<usize> = (0..revolutions)
            .filter(|&k| {
                let (a, b) = (k as f64 * revolution, (k + 1) as f64 * revolution);
                events.iter().any(|e| e.start_s < b && e.end_s >= a)
            })
            .collect();
        let incursion_m = events
            .iter()
            .map(|e| e.peak_penetration_m)
            .fold(0.0, f64::max);
        let blades_touched = events
            .iter()
            .map(|e| e.blade)
            .collect::<BTreeSet<_>>()
            .len();
        let revolution_fraction = touched.len() as f64 / revolutions.max(1) as f64;
        let mut s = Severity {
            incursion_m,
            peak_force_n: events.iter().map(|e| e.peak_force_n).fold(0.0, f64::max),
            blades_touched,
            duty_fraction: state.iter().filter(|s| **s).count() as f64 / state.len().max(1) as f64,
            revolution_fraction,
            arc_deg: rub.map_or(0.0, |r| arc_deg(events, r.blades, spin)),
            impacts_per_revolution: events.len() as f64 / (duration / revolution),
            first_contact_s: events.iter().map(|e| e.start_s).reduce(f64::min),
            grade: 0,
        };
        s.grade = s.grade(rub.map_or(f64::INFINITY, |r| r.clearance.nominal));
        s
    }

    /// 0 no contact; 1 incipient: one blade touched, or contact on fewer
    /// than 10 % of the revolutions, or an incursion under 50 µm; else by
    /// incursion over the clearance D: 2 light (< 5 % of D), 3 moderate
    /// (< 15 %), 4 severe.
    fn grade(&self, clearance: f64) -> u8 {
        if self.blades_touched == 0 {
            0
        } else if self.blades_touched == 1
            || self.revolution_fraction < INCIPIENT_REVOLUTION_FRACTION
            || self.incursion_m < INCIPIENT_INCURSION_M
        {
            1
        } else if self.incursion_m < LIGHT_INCURSION_RATIO * clearance {
            2
        } else if self.incursion_m < MODERATE_INCURSION_RATIO * clearance {
            3
        } else {
            4
        }
    }
}

/// The union, to 1°, of the casing angles swept by blades in contact:
/// blade b (1…N) is at 2π b/N + Ω1 t.
fn arc_deg(events: &[ContactEvent], blades: usize, spin: f64) -> f64 {
    let mut covered = [false; 360];
    for e in events {
        let angle = |t: f64| (TAU * e.blade as f64 / blades as f64 + spin * t).to_degrees();
        let (a, b) = (angle(e.start_s), angle(e.end_s));
        let sweep = (b - a).clamp(0.0, 360.0);
        let first = a.floor() as i64;
        for d in first..=(first + sweep.ceil() as i64) {
            covered[d.rem_euclid(360) as usize] = true;
        }
    }
    covered.iter().filter(|c| **c).count() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn event(blade: usize, start_s: f64, end_s: f64, pen: f64) -> ContactEvent {
        ContactEvent {
            blade,
            start_s,
            end_s,
            peak_force_n: 10.0,
            peak_penetration_m: pen,
        }
    }

    #[test]
    fn one_blade_once_per_revolution_is_incipient_over_a_narrow_arc() {
        // 40 Hz, 2 s: 80 revolutions; blade 3 touches in each for 0.5 ms
        // (7.2° of sweep), 30 µm deep.
        let spin = TAU * 40.0;
        let events: Vec<_> = (0..80)
            .map(|k| event(3, k as f64 / 40.0 + 0.01, k as f64 / 40.0 + 0.0105, 30e-6))
            .collect();
        let s = Severity::of(&events, &[false; 10], None, spin, 2.0);
        assert_eq!((s.blades_touched, s.grade), (1, 1));
        assert!((s.revolution_fraction - 1.0).abs() < 1e-12);
        assert!((s.impacts_per_revolution - 1.0).abs() < 1e-12);
        assert!((arc_deg(&events, 6, spin) - 9.0).abs() <= 1.0);
    }
}
