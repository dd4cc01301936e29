//! Unit conversions at the edges (users speak rpm and Hz, the code rad/s)
//! and unit names.

use std::f64::consts::TAU;

/// rpm → rad/s.
pub fn rad_per_s_from_rpm(rpm: f64) -> f64 {
    rpm * TAU / 60.0
}

/// rad/s → rpm.
pub fn rpm_from_rad_per_s(omega: f64) -> f64 {
    omega * 60.0 / TAU
}

/// rpm → rotation frequency in Hz.
pub fn hz_from_rpm(rpm: f64) -> f64 {
    rpm / 60.0
}

/// The name of `unit` squared: `N` → `N^2`, `m/s^2` → `(m/s^2)^2` (a
/// compound unit in parentheses, so the power applies to all of it).
///
/// ```
/// assert_eq!(rubsim::units::squared("m/s^2"), "(m/s^2)^2");
/// assert_eq!(rubsim::units::squared("N"), "N^2");
/// ```
pub fn squared(unit: &str) -> String {
    if unit.chars().all(char::is_alphanumeric) {
        format!("{unit}^2")
    } else {
        format!("({unit})^2")
    }
}
