//! Issue 2, check 2: gyroscopic whirl against an independently derived
//! overhung-rotor formula.
//!
//! A rigid disk (m, I_d, I_p) at the free end of a shaft pinned at z = 0 and
//! z = a, overhang b. With a massless Euler–Bernoulli shaft the tip
//! flexibility for a force F and a moment M is
//!   w = F b²(a+b)/(3EI) + M b(2a+3b)/(6EI),
//!   θ = F b(2a+3b)/(6EI) + M (a+3b)/(3EI),
//! and with K its inverse, circular whirl at ω (> 0) under spin Ω solves
//!   (k11 − mω²)(k22 − I_d ω² ± I_p Ω ω) − k12² = 0,
//! with the plus sign for forward and the minus sign for backward whirl.
//! The FE model uses a shaft of density 1 kg/m³ (shaft/disk mass 3e-5)
//! and slender spans (shear softening ~4e-4), so 0.5 % is a tolerance
//! with margin on both counts.

use crate::common;

use std::f64::consts::PI;

use common::{E, NU, RHO, model, rel};
use rubsim::fe::SystemMatrices;
use rubsim::modal::{Basis, ReducedSystem, Whirl};
use rubsim::units::rad_per_s_from_rpm;

const A: f64 = 0.6;
const B: f64 = 0.3;
const SHAFT_D: f64 = 0.02;
const DISK_D: f64 = 0.3;
const BORE: f64 = 0.02;
const THICK: f64 = 0.02;

fn overhung() -> String {
    let pin = 1e6 * 48.0 * E * PI * SHAFT_D.powi(4) / 64.0 / A.powi(3);
    format!(
        r#"
name = "overhung"
[materials.light]
youngs_modulus = {E}
density = 1.0
poisson_ratio = {NU}
[materials.steel]
youngs_modulus = {E}
density = {RHO}
poisson_ratio = {NU}
[[components]]
name = "shaft"
kind = "inner_rotor"
material = "light"
[[components.sections]]
elements = 24
length = {A}
outer_diameter = {SHAFT_D}
[[components.sections]]
elements = 12
length = {B}
outer_diameter = {SHAFT_D}
[[disks]]
name = "disk"
node = 37
outer_diameter = {DISK_D}
inner_diameter = {BORE}
thickness = {THICK}
material = "steel"
[[supports]]
name = "pin0"
node = 1
stiffness = {pin:e}
damping = 0.0
[[supports]]
name = "pin1"
node = 25
stiffness = {pin:e}
damping = 0.0
[damping]
kind = "rayleigh"
alpha = 0.0
beta = 0.0
"#
    )
}

/// The two lowest whirl frequencies (Hz) of the closed form.
fn closed_form_hz(spin: f64, forward: bool) -> [f64; 2] {
    let ei = E * PI * SHAFT_D.powi(4) / 64.0;
    let (r, ri) = (DISK_D / 2.0, BORE / 2.0);
    let m = RHO * PI * (r * r - ri * ri) * THICK;
    let ip = m * (r * r + ri * ri) / 2.0;
    let id = m * (3.0 * (r * r + ri * ri) + THICK * THICK) / 12.0;
    let f11 = B * B * (A + B) / (3.0 * ei);
    let f12 = B * (2.0 * A + 3.0 * B) / (6.0 * ei);
    let f22 = (A + 3.0 * B) / (3.0 * ei);
    let det = f11 * f22 - f12 * f12;
    let (k11, k12, k22) = (f22 / det, -f12 / det, f11 / det);
    let sign = if forward { 1.0 } else { -1.0 };
    let g = |w: f64| (k11 - m * w * w) * (k22 - id * w * w + sign * ip * spin * w) - k12 * k12;
    let mut roots = Vec::new();
    let (mut w, dw) = (1e-3, 0.01);
    while roots.len() < 2 {
        if g(w).signum() != g(w + dw).signum() {
            let (mut lo, mut hi) = (w, w + dw);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if g(mid).signum() == g(lo).signum() {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            roots.push(0.5 * (lo + hi) / (2.0 * PI));
        }
        w += dw;
    }
    [roots[0], roots[1]]
}

#[test]
fn overhung_disk_whirl_matches_closed_form() {
    let system = SystemMatrices::assemble(&model(&overhung()));
    let reduced = ReducedSystem::new(&system, Basis::Full).unwrap();
    for rpm in [0.0, 3000.0, 6000.0, 12000.0] {
        let spin = rad_per_s_from_rpm(rpm);
        let modes = reduced.modes_at(spin, 1.0, 4).unwrap();
        let (fe_fwd, fe_bwd): (Vec<f64>, Vec<f64>) = if rpm == 0.0 {
            // At rest each whirl pair is one degenerate planar pair.
            (
                vec![modes[0].frequency_hz, modes[2].frequency_hz],
                vec![modes[1].frequency_hz, modes[3].frequency_hz],
            )
        } else {
            let pick = |w| {
                modes
                    .iter()
                    .filter(|m| m.whirl == w)
                    .map(|m| m.frequency_hz)
                    .collect::<Vec<_>>()
            };
            (pick(Whirl::Forward), pick(Whirl::Backward))
        };
        let (cf_fwd, cf_bwd) = (closed_form_hz(spin, true), closed_form_hz(spin, false));
        for k in 0..2 {
            println!(
                "{rpm:>6} rpm mode {}: forward FE {:.4} / formula {:.4} Hz ({:+.3} %), backward FE {:.4} / {:.4} Hz ({:+.3} %)",
                k + 1,
                fe_fwd[k],
                cf_fwd[k],
                100.0 * rel(fe_fwd[k], cf_fwd[k]),
                fe_bwd[k],
                cf_bwd[k],
                100.0 * rel(fe_bwd[k], cf_bwd[k])
            );
            assert!(rel(fe_fwd[k], cf_fwd[k]).abs() < 5e-3);
            assert!(rel(fe_bwd[k], cf_bwd[k]).abs() < 5e-3);
        }
    }
}

#[test]
fn forward_whirl_rises_and_backward_falls_with_speed() {
    let system = SystemMatrices::assemble(&model(&overhung()));
    let reduced = ReducedSystem::new(&system, Basis::Full).unwrap();
    let at = |rpm: f64, w: Whirl| -> Vec<f64> {
        reduced
            .modes_at(rad_per_s_from_rpm(rpm), 1.0, 4)
            .unwrap()
            .iter()
            .filter(|m| m.whirl == w)
            .map(|m| m.frequency_hz)
            .collect()
    };
    let (f1, f2) = (at(3000.0, Whirl::Forward), at(9000.0, Whirl::Forward));
    let (b1, b2) = (at(3000.0, Whirl::Backward), at(9000.0, Whirl::Backward));
    for k in 0..2 {
        // The conical mode of this disk moves by tens of per cent.
        assert!(
            f2[k] > f1[k] * 1.001,
            "forward {k}: {} -> {} Hz",
            f1[k],
            f2[k]
        );
        assert!(
            b2[k] < b1[k] * 0.999,
            "backward {k}: {} -> {} Hz",
            b1[k],
            b2[k]
        );
    }
}
