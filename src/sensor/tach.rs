//! Once-per-revolution tachometer: the times (s) at which a key on the
//! shaft passes a fixed probe, with Gaussian edge jitter. One call per spool.
//!
//! Convention: the shaft angle φ(t) (rad) is measured from the probe in the
//! direction of rotation; the key sits at rotor-frame angle θ_k
//! (`key_angle_rad`), so it is at the probe when θ_k + φ(t) − φ(0) = 2π n.
//! Pulses are the n ≥ 1 such crossings with 0 < t ≤ T: their number is
//! ⌊(φ(T) − φ(0) + θ_k) / 2π⌋, the revolutions the key has completed past
//! the probe — with θ_k = 0 (key at the probe at t = 0) exactly the
//! completed shaft revolutions ⌊(φ(T) − φ(0)) / 2π⌋. A crossing within
//! rounding of T may fall either side of it.

use std::f64::consts::TAU;

use rand::{RngExt, SeedableRng, rngs::StdRng};
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use super::error::{Result, SensorError, require};
use crate::units::rad_per_s_from_rpm;

/// Most pulses one call may produce (memory guard: 8e8 bytes of times).
pub const MAX_PULSES: f64 = 1e8;

/// The tach channel of one spool.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TachSpec {
    /// Key position θ_k in the rotor frame, rad, in [0, 2π), measured from
    /// the probe at t = 0 in the direction of rotation: the shaft turns
    /// 2π − θ_k to the first pulse (a full turn for θ_k = 0).
    pub key_angle_rad: f64,
    /// Edge jitter σ, s (≥ 0): each pulse time gets an independent N(0, σ²)
    /// error, not truncated (a pulse within a few σ of 0 or T may be stamped
    /// just outside the record; the count stays that of the revolutions).
    pub jitter_s: f64,
}

impl TachSpec {
    /// Checks the fields (before any run: a scenario's tach is checked on
    /// load, not when the first recording is assembled).
    pub fn validate(&self) -> Result<()> {
        require(
            (0.0..TAU).contains(&self.key_angle_rad),
            "tach.key_angle_rad",
            self.key_angle_rad,
            "≥ 0 and < 2π (rad)",
        )?;
        require(
            self.jitter_s.is_finite() && self.jitter_s >= 0.0,
            "tach.jitter_s",
            self.jitter_s,
            "finite and ≥ 0 (s)",
        )
    }
}

/// Pulse times (s) over [0, `duration_s`] of a spool at constant
/// `speed_rpm` (≥ 0), from `StdRng::seed_from_u64(seed)`.
pub fn tach_pulses(
    speed_rpm: f64,
    duration_s: f64,
    spec: &TachSpec,
    seed: u64,
) -> Result<Vec<f64>> {
    require(
        speed_rpm.is_finite() && speed_rpm >= 0.0,
        "tach.speed_rpm",
        speed_rpm,
        "finite and ≥ 0 (rpm)",
    )?;
    let omega = rad_per_s_from_rpm(speed_rpm);
    tach_pulses_from_angle(|t| omega * t, duration_s, spec, seed)
}

/// Pulse times (s) over [0, `duration_s`] of a spool whose shaft angle is
/// `angle_rad(t)` (rad, t in s; non-decreasing, e.g. the integral of a
/// run-up speed profile). Each crossing is found by bisection to rounding.
pub fn tach_pulses_from_angle(
    angle_rad: impl Fn(f64) -> f64,
    duration_s: f64,
    spec: &TachSpec,
    seed: u64,
) -> Result<Vec<f64>> {
    require(
        duration_s.is_finite() && duration_s > 0.0,
        "tach.duration_s",
        duration_s,
        "finite and > 0 (s)",
    )?;
    spec.validate()?;
    let start = angle_rad(0.0);
    let turned = angle_rad(duration_s) - start;
    require(
        turned.is_finite() && turned >= 0.0,
        "tach.angle_rad(duration_s) − angle_rad(0)",
        turned,
        "finite and ≥ 0 (rad): the shaft angle must not decrease",
    )?;
    let count = ((turned + spec.key_angle_rad) / TAU).floor();
    require(
        count <= MAX_PULSES,
        "tach pulse count",
        count,
        "≤ 1e8 (shorten the record or split it)",
    )?;
    let mut rng = StdRng::seed_from_u64(seed);
    let mut times = Vec::with_capacity(count as usize);
    let mut low = 0.0;
    for n in 1..=count as usize {
        let target = TAU * n as f64 - spec.key_angle_rad;
        let t = crossing(&angle_rad, start + target, low, duration_s);
        low = t;
        times.push(t);
    }
    for t in times.iter_mut() {
        *t += spec.jitter_s * rng.sample::<f64, _>(StandardNormal);
    }
    if let Some(index) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(SensorError::JitterReordersPulses {
            jitter_s: spec.jitter_s,
            index: index + 1,
        });
    }
    Ok(times)
}

/// The earliest t in [low, high] (s) with angle(t) ≥ `target` (rad), by
/// bisection until the bracket cannot shrink.
fn crossing(angle_rad: &impl Fn(f64) -> f64, target: f64, mut low: f64, mut high: f64) -> f64 {
    loop {
        let mid = 0.5 * (low + high);
        if mid <= low || mid >= high {
            return high;
        }
        if angle_rad(mid) >= target {
            high = mid;
        } else {
            low = mid;
        }
    }
}
