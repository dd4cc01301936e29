//! Unit conversions at the edges: users speak rpm and Hz, the code rad/s.

use std::f64::consts::TAU;

/// rpm → rad/s.
pub fn rad_per_s_from_rpm(rpm: f64) -> f64 {
    rpm * TAU / 60.0
}

/// rpm → rotation frequency in Hz.
pub fn hz_from_rpm(rpm: f64) -> f64 {
    rpm / 60.0
}
