//! Shared builders for the integration tests.
#![allow(dead_code)]

use std::path::Path;

use rubsim::fe::SystemMatrices;
use rubsim::modal::UndampedModes;
use rubsim::model::Model;

/// Steel used by the closed-form cases (Pa, kg/m³, -).
pub const E: f64 = 2.0e11;
pub const RHO: f64 = 7800.0;
pub const NU: f64 = 0.3;

/// Parses model-file text, panicking with the error if it is refused.
pub fn model(text: &str) -> Model {
    Model::from_toml(text, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// A uniform solid steel beam of `elements` elements, undamped, as a
/// static (non-rotating) component, with the given extra TOML appended.
pub fn uniform_beam(length: f64, diameter: f64, elements: usize, extra: &str) -> Model {
    hollow_beam(length, diameter, 0.0, elements, "", extra)
}

/// The same beam as an Euler–Bernoulli beam: no shear, no rotary inertia.
pub fn euler_bernoulli_beam(length: f64, diameter: f64, elements: usize, extra: &str) -> Model {
    hollow_beam(
        length,
        diameter,
        0.0,
        elements,
        "shear_deformation = false\nrotary_inertia = false",
        extra,
    )
}

/// A uniform tube (`inner` 0: solid) with the component lines `effects`
/// (e.g. `shear_coefficient = "cowper"`) and `extra` TOML appended.
pub fn hollow_beam(
    length: f64,
    outer: f64,
    inner: f64,
    elements: usize,
    effects: &str,
    extra: &str,
) -> Model {
    model(&format!(
        r#"
name = "beam"
[materials.steel]
youngs_modulus = {E}
density = {RHO}
poisson_ratio = {NU}
[[components]]
name = "beam"
kind = "static"
material = "steel"
{effects}
[[components.sections]]
elements = {elements}
length = {length}
outer_diameter = {outer}
inner_diameter = {inner}
[damping]
kind = "rayleigh"
alpha = 0.0
beta = 0.0
{extra}
"#
    ))
}

/// Undamped natural frequencies (Hz), ascending.
pub fn undamped_hz(model: &Model) -> Vec<f64> {
    let s = SystemMatrices::assemble(model);
    UndampedModes::new(&s.mass, &s.stiffness)
        .unwrap()
        .frequencies_hz()
}

/// Relative difference a/b − 1.
pub fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

/// The synthetic run-up of the order-tracking tests: the inner spool
/// 24 → 56 Hz (0.6 → 1.4 × 40 Hz) over `duration_s`, the outer at κ = 1.6.
pub fn run_up_spools(
    duration_s: f64,
) -> (
    rubsim::features::synthetic::SpeedProfile,
    rubsim::features::synthetic::SpeedProfile,
) {
    let ramp = |f0: f64| rubsim::features::synthetic::SpeedProfile::Ramp {
        start_hz: f0,
        end_hz: f0 * 56.0 / 24.0,
        duration_s,
    };
    (ramp(24.0), ramp(38.4))
}
