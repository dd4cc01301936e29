//! Checks of a whole dataset scenario that need more than one field: the
//! worst case over every draw the distributions allow, done on load so
//! that nothing is simulated, and no dataset folder created, for a
//! scenario whose Nth recording would fail. The field checks live in
//! `scenario::check`; this module adds:
//!
//! - the model holds every component to ground (no floating engine);
//! - the blade count is within [`MAX_BLADES`];
//! - the finest internal step any draw can take (fastest speed, narrowest
//!   dent) keeps a run within [`MAX_STEPS`] and [`MAX_RUN_SAMPLES`], and
//!   the anti-alias and resampling filters of every sensor chain can be
//!   designed at that rate (they are checked at the coarsest rate, 4 × the
//!   output rate, by `scenario::check`);
//! - the tachometer's fields, its pulse count and a jitter that cannot
//!   reorder pulses;
//! - the fastest speed of those checks is the worst any draw can reach: set
//!   points, per-recording offsets and drift peaks all at their bounds;
//! - a noise level set by SNR has a signal to refer to.

use std::collections::BTreeSet;
use std::path::Path;

use super::param::Param;
use super::scenario::{DatasetFile, Orientation};
use crate::input::{Checker, InputError};
use crate::limits::{MAX_BLADES, MAX_RUN_SAMPLES, MAX_STEPS};
use crate::model::Model;
use crate::sensor::tach::MAX_PULSES;
use crate::sim::output::output_decimator;
use crate::sim::speed::SpeedProfile;
use crate::units::rad_per_s_from_rpm;

/// Simulated time around a recording for the filters (s): the recorder's
/// 50 ms before and after it.
const FILTER_PADS_S: f64 = 0.1;

/// Largest tach jitter σ as a fraction of the shortest pulse period: two
/// neighbours then swap with probability Φ(−1/(√2 · 0.1)) ≈ 1e-12.
const MAX_JITTER_FRACTION: f64 = 0.1;

/// Checks `f` (already checked field by field) against its model.
pub(super) fn check(f: &DatasetFile, model: &Model, path: &Path) -> Result<(), InputError> {
    let c = Checker::new(path);
    model.require_grounded()?;
    let limit = |field: &str, value: &str| {
        let c = &c;
        let (field, value) = (field.to_owned(), value.to_owned());
        move |e: crate::limits::LimitError| c.fail(&field, &value, &e.to_string())
    };
    let blades = f.rub.blades.or_else(|| {
        (model.blade_rows.iter())
            .find(|b| b.name == f.rub.blade_row)
            .map(|b| b.count)
    });
    if let Some(n) = blades {
        MAX_BLADES
            .check("the rub", n as u64)
            .map_err(limit("rub.blades", &n.to_string()))?;
    }

    let g = &f.integration;
    let fs = g.output_rate_hz;
    let oversampling = finest_oversampling(f);
    let steps = (g.settle + g.duration + FILTER_PADS_S) * fs * oversampling;
    let grid = "the finest time step of any draw";
    MAX_STEPS
        .check_f64("the run at the fastest speed and narrowest dent", steps)
        .map_err(limit("integration.steps_per_dent", grid))?;
    // Probes and rub force at the internal rate, then a measured and a
    // truth series per sensor at the output rate.
    let samples = steps * (probe_count(f) + 2) as f64
        + 2.0 * f.sensors.len() as f64 * (g.duration * fs).round();
    MAX_RUN_SAMPLES
        .check_f64("the run's outputs at the internal rate", samples)
        .map_err(limit("sensors", grid))?;
    let k = oversampling as usize;
    output_decimator(fs, k).map_err(|e| c.fail("integration", grid, &e.to_string()))?;
    for (i, s) in f.sensors.iter().enumerate() {
        let at = format!("sensors[{i}].chain");
        let chain_error = |e: crate::sensor::SensorError| c.fail(&at, grid, &e.to_string());
        let factor = s.chain.validate(k as f64 * fs).map_err(chain_error)?;
        (s.chain.anti_alias)
            .decimator(k as f64 * fs, factor)
            .map_err(chain_error)?;
        let by_snr = (s.chain.noise.as_ref()).is_some_and(|n| n.snr_db.is_some());
        if by_snr && s.noise_density_ug_per_rthz.is_none() && may_be_silent(f) {
            return Err(c.fail(
                &format!("{at}.noise.snr_db"),
                "set",
                "density_ug_per_rthz: a healthy draw with zero unbalance is silent, and an SNR \
                 needs a signal",
            ));
        }
    }

    f.tach
        .validate()
        .map_err(|e| c.fail("tach", "rejected", &e.to_string()))?;
    let fastest_rpm = fastest_rpm(f).into_iter().fold(0.0, f64::max);
    let pulses = fastest_rpm / 60.0 * g.duration;
    if pulses > MAX_PULSES {
        return Err(c.fail(
            "integration.duration",
            &g.duration.to_string(),
            &format!(
                "at most {MAX_PULSES:e} tach pulses per spool (the fastest spool makes {pulses:.3e})"
            ),
        ));
    }
    let shortest_period = 60.0 / fastest_rpm;
    if f.tach.jitter_s > MAX_JITTER_FRACTION * shortest_period {
        return Err(c.fail(
            "tach.jitter_s",
            &f.tach.jitter_s.to_string(),
            &format!(
                "≤ {MAX_JITTER_FRACTION} × the shortest pulse period {shortest_period:.3e} s, so \
                 that pulses stay in order"
            ),
        ));
    }
    Ok(())
}

/// The internal steps per output sample at the finest step any draw can
/// take (the recorder's rule: at least 4, and the narrowest dent crossed
/// at the fastest speed in `steps_per_dent` steps), as a float so that an
/// absurd input gives a huge number, not an overflow.
fn finest_oversampling(f: &DatasetFile) -> f64 {
    let g = &f.integration;
    let period = 1.0 / g.output_rate_hz;
    let w = f.classes;
    let mut step = 0.25 * period;
    if w.rub_single_point + w.rub_multi_point > 0.0 {
        let beta = f.rub.dent_half_width_deg.bounds().0.to_radians();
        let omega = rad_per_s_from_rpm(fastest_rpm(f)[0]);
        step = step.min(2.0 * beta / omega / g.steps_per_dent as f64);
    }
    (period / step).ceil()
}

/// The fastest inner and outer spool speeds (rpm) any draw can reach: the
/// build's set points at their upper bounds, the recording's offsets at
/// theirs, and the drifts at their peaks ([`SpeedProfile::drift_peak`]).
/// The outer spool follows κ Ω1(t), the inner drift included, or drifts on
/// its own around κ × the set point: the larger of the two peaks.
fn fastest_rpm(f: &DatasetFile) -> [f64; 2] {
    let o = &f.operating;
    let high = |p: &Param| p.bounds().1;
    let [inner, outer] = o
        .drifts()
        .map(|(_, percent, _)| 1.0 + SpeedProfile::drift_peak(high(percent).max(0.0) / 100.0));
    let set = high(&o.speed_rpm) * (1.0 + high(&o.speed_variation));
    let ratio = high(&o.ratio) * (1.0 + high(&o.ratio_variation));
    [set * inner, set * ratio * inner.max(outer)]
}

/// Probes a draw records: x and/or y of every sensor node.
fn probe_count(f: &DatasetFile) -> usize {
    let mut probes = BTreeSet::new();
    for s in &f.sensors {
        match s.orientation {
            Orientation::X => probes.insert((s.node, 0)),
            Orientation::Y => probes.insert((s.node, 1)),
            Orientation::RadialDeg(_) => probes.insert((s.node, 0)) | probes.insert((s.node, 1)),
        };
    }
    probes.len()
}

/// Whether a healthy draw can have no excitation at all.
fn may_be_silent(f: &DatasetFile) -> bool {
    f.classes.healthy > 0.0 && f.unbalance.iter().all(|u| u.eccentricity.bounds().0 <= 0.0)
}
