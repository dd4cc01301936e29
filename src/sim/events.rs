//! Per-blade contact bookkeeping: onset rates for the Hunt–Crossley law,
//! and the contact events (start, end, peaks) written as ground truth.

use serde::Serialize;

use super::scenario::Rub;
use crate::rub::BladeForce;

/// One contact of one blade with the casing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactEvent {
    /// Blade index, 1…N (blade i sits at 2πi/N + Ω1 t).
    pub blade: usize,
    /// Start of contact (s), interpolated between steps.
    pub start_s: f64,
    /// End of contact (s), interpolated between steps.
    pub end_s: f64,
    /// Largest normal force (N).
    pub peak_force_n: f64,
    /// Largest penetration (m).
    pub peak_penetration_m: f64,
}

#[derive(Debug, Clone, Copy, Default)]
struct BladeState {
    staged: BladeForce,
    previous_penetration: f64,
    onset_rate: Option<f64>,
    open: Option<ContactEvent>,
}

/// Contact state of every blade.
#[derive(Debug, Clone)]
pub struct ContactTracker {
    blades: Vec<BladeState>,
    events: Vec<ContactEvent>,
}

impl ContactTracker {
    /// N blades, none in contact.
    pub fn new(blades: usize) -> ContactTracker {
        ContactTracker {
            blades: vec![
                BladeState {
                    previous_penetration: f64::NEG_INFINITY,
                    ..BladeState::default()
                };
                blades
            ],
            events: Vec::new(),
        }
    }

    /// The onset rate δ̇* (m/s) of a blade in contact; `None` if it is not.
    pub fn onset_rate(&self, blade: usize) -> Option<f64> {
        self.blades[blade].onset_rate
    }

    /// Keeps the latest force evaluation of a blade (within Newton).
    pub fn stage(&mut self, blade: usize, force: BladeForce) {
        self.blades[blade].staged = force;
    }

    /// Commits the converged step ending at time t (s), step Δt (s).
    pub fn advance(&mut self, t: f64, dt: f64) {
        for (index, b) in self.blades.iter_mut().enumerate() {
            let pen = b.staged.penetration;
            let crossing = |prev: f64| t - dt * pen / (pen - prev);
            match (&mut b.open, pen > 0.0) {
                (None, true) => {
                    b.onset_rate = Some(b.staged.damping_rate);
                    let start = if b.previous_penetration.is_finite() {
                        crossing(b.previous_penetration)
                    } else {
                        t
                    };
                    b.open = Some(ContactEvent {
                        blade: index + 1,
                        start_s: start,
                        end_s: t,
                        peak_force_n: b.staged.normal,
                        peak_penetration_m: pen,
                    });
                }
                (Some(e), true) => {
                    e.end_s = t;
                    e.peak_force_n = e.peak_force_n.max(b.staged.normal);
                    e.peak_penetration_m = e.peak_penetration_m.max(pen);
                }
                (Some(e), false) => {
                    e.end_s = crossing(b.previous_penetration);
                    self.events.push(*e);
                    b.open = None;
                    b.onset_rate = None;
                }
                (None, false) => {}
            }
            b.previous_penetration = pen;
        }
    }

    /// Contact potential Σ (2/5) kc δ^{5/2} (J): the energy stored by the
    /// elastic part of the law.
    pub fn potential(&self, rub: Option<&Rub>) -> f64 {
        let kc = rub.map_or(0.0, |r| r.law.stiffness);
        self.blades
            .iter()
            .filter(|b| b.open.is_some())
            .map(|b| 0.4 * kc * b.staged.penetration.max(0.0).powf(2.5))
            .sum()
    }

    /// Closes open contacts and returns the events that overlap the
    /// recording [0, duration] (s), in order of start.
    pub fn finish(mut self, duration: f64) -> Vec<ContactEvent> {
        self.events
            .extend(self.blades.iter().filter_map(|b| b.open));
        self.events
            .retain(|e| e.end_s >= 0.0 && e.start_s <= duration);
        self.events
            .sort_by(|a, b| a.start_s.total_cmp(&b.start_s).then(a.blade.cmp(&b.blade)));
        self.events
    }
}
