//! Forces that are neither harmonic nor stationary, the physical sources of
//! the faults that look like rub: a foreign-object impact (one force
//! pulse), a sudden unbalance growth (blade loss, debris: a rotating force
//! switched on), a rolling-element bearing defect (an impulse train at the
//! defect frequency, modulated by the load zone). Each is a force history
//! on some DOF, sampled on the run's periodic grid; its response is linear
//! and exact bin by bin like the background's (`sim::linear`).

use std::f64::consts::{PI, TAU};

use rand::SeedableRng;
use rand::rngs::StdRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::excitation::SpoolRef;
use super::speed::{SpeedProfile, SpoolSpeeds};
use crate::input::{Checker, InputError};
use crate::model::{DOF_PER_NODE, Model};

/// A single impact on a node: a half-sine force pulse.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ImpactSpec {
    /// Node hit (1-based).
    pub node: usize,
    /// Start of the pulse (s, recording time).
    pub time_s: f64,
    /// Peak force (N).
    pub peak_n: f64,
    /// Pulse duration (s).
    pub duration_s: f64,
    /// Direction of the force, from x towards y (degrees).
    #[serde(default)]
    pub direction_deg: f64,
}

/// An unbalance that appears: m_d Δe Ω² rotating with the disk's spool,
/// switched on over `rise_s` (a raised-cosine ramp) at `time_s`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct UnbalanceStepSpec {
    /// Disk name in the model.
    pub disk: String,
    /// When it starts (s, recording time).
    pub time_s: f64,
    /// Added eccentricity Δe (m).
    pub eccentricity: f64,
    /// Phase of the added unbalance at t = 0 (degrees).
    #[serde(default)]
    pub phase_deg: f64,
    /// Rise time (s).
    pub rise_s: f64,
}

/// Which race carries the defect.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Race {
    /// The stationary outer race: impulses at BPFO, each of the same size
    /// (a defect at a fixed angle in the load zone).
    Outer,
    /// The rotating inner race: impulses at BPFI, their size following the
    /// load zone as the defect turns with the shaft (sidebands at ± 1×).
    Inner,
}

/// A localised defect on a race of a rolling-element bearing between a
/// rotor node and a casing node: each rolling element passing it gives a
/// short impulse pair (+F on the rotor, −F on the casing, radial along the
/// defect), of size set by the Stribeck load distribution at the defect.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BearingDefectSpec {
    /// Support name in the model (a bearing from a rotor to the casing).
    pub bearing: String,
    /// The defective race.
    pub race: Race,
    /// Rolling elements (≥ 1).
    pub elements: usize,
    /// Rolling-element diameter d (m).
    pub element_diameter: f64,
    /// Pitch diameter D (m), > d.
    pub pitch_diameter: f64,
    /// Contact angle φ (degrees).
    #[serde(default)]
    pub contact_angle_deg: f64,
    /// Impulse peak at the centre of the load zone (N).
    pub impulse_n: f64,
    /// Impulse duration (s).
    pub impulse_duration_s: f64,
    /// Defect angle (degrees from x): fixed (outer race) or at t = 0
    /// (inner race).
    #[serde(default = "down")]
    pub defect_angle_deg: f64,
    /// Direction of the bearing's radial load (degrees; −y = 270°: weight).
    #[serde(default = "down")]
    pub load_angle_deg: f64,
    /// Stribeck load-distribution factor ε (0 < ε ≤ 1; 0.5: a 180° load
    /// zone).
    #[serde(default = "half")]
    pub load_zone: f64,
    /// Random spread of the impulse spacing (fraction of the period, std):
    /// rolling elements slip.
    #[serde(default = "percent")]
    pub slip: f64,
    /// Seed of the slip.
    #[serde(default)]
    pub seed: u64,
}

fn down() -> f64 {
    270.0
}

fn half() -> f64 {
    0.5
}

fn percent() -> f64 {
    0.01
}

/// A transient force, checked: nodes resolved, speeds as factors of Ω1.
#[derive(Debug, Clone, PartialEq)]
pub enum Transient {
    /// A half-sine pulse.
    Impact {
        /// Node (0-based).
        node: usize,
        /// Start (s).
        start: f64,
        /// Peak (N).
        peak: f64,
        /// Duration (s).
        duration: f64,
        /// Direction (rad).
        direction: f64,
    },
    /// A rotating force switched on.
    UnbalanceStep {
        /// Node (0-based).
        node: usize,
        /// m_d Δe (kg·m).
        moment: f64,
        /// The disk's spool.
        spool: SpoolRef,
        /// Phase (rad).
        phase: f64,
        /// Start (s).
        start: f64,
        /// Rise (s).
        rise: f64,
    },
    /// An impulse train of a bearing defect.
    BearingDefect {
        /// Rotor node (0-based).
        rotor_node: usize,
        /// Casing node (0-based).
        casing_node: usize,
        /// The shaft's spool.
        spool: SpoolRef,
        /// Race.
        race: Race,
        /// Defect frequency / shaft frequency (BPFO or BPFI order).
        order: f64,
        /// Peak (N).
        peak: f64,
        /// Impulse duration (s).
        duration: f64,
        /// Defect angle (rad).
        defect_angle: f64,
        /// Load angle (rad).
        load_angle: f64,
        /// ε.
        load_zone: f64,
        /// Slip (1).
        slip: f64,
        /// Seed.
        seed: u64,
    },
}

/// BPFO / f_r = (n/2)(1 − (d/D) cos φ) and BPFI / f_r = (n/2)(1 + (d/D) cos φ):
/// the defect frequency of `race` as an order of the shaft speed.
pub fn defect_order(race: Race, elements: usize, d: f64, pitch: f64, contact_angle: f64) -> f64 {
    let ratio = d / pitch * contact_angle.cos();
    0.5 * elements as f64
        * match race {
            Race::Outer => 1.0 - ratio,
            Race::Inner => 1.0 + ratio,
        }
}

/// Stribeck's load at angle ψ from the load direction, relative to the
/// peak: [1 − (1 − cos ψ)/(2ε)]^{3/2} inside the load zone, 0 outside.
fn load_factor(psi: f64, epsilon: f64) -> f64 {
    let q = 1.0 - (1.0 - psi.cos()) / (2.0 * epsilon);
    if q > 0.0 { q.powf(1.5) } else { 0.0 }
}

/// A half-sine pulse of unit peak over [0, duration], at τ (s) after its
/// start.
fn half_sine(tau: f64, duration: f64) -> f64 {
    if (0.0..=duration).contains(&tau) {
        (PI * tau / duration).sin()
    } else {
        0.0
    }
}

impl Transient {
    /// The force history on each DOF it loads: (global DOF, samples at
    /// `first_time + k dt`, k < `len`) (N), under the spools' speeds
    /// `speeds`: a rotating force turns with its spool's angle, a bearing
    /// defect's impulses come at equal steps of its shaft angle.
    pub fn forces(
        &self,
        speeds: &SpoolSpeeds,
        first_time: f64,
        dt: f64,
        len: usize,
    ) -> Vec<(usize, Vec<f64>)> {
        let time = |k: usize| first_time + k as f64 * dt;
        let pair = |node: usize, f: &dyn Fn(f64) -> [f64; 2]| -> Vec<(usize, Vec<f64>)> {
            let samples: Vec<[f64; 2]> = (0..len).map(|k| f(time(k))).collect();
            (0..2)
                .map(|d| {
                    (
                        DOF_PER_NODE * node + d,
                        samples.iter().map(|s| s[d]).collect(),
                    )
                })
                .collect()
        };
        match *self {
            Transient::Impact {
                node,
                start,
                peak,
                duration,
                direction,
            } => pair(node, &|t| {
                let f = peak * half_sine(t - start, duration);
                [f * direction.cos(), f * direction.sin()]
            }),
            Transient::UnbalanceStep {
                node,
                moment,
                spool,
                phase,
                start,
                rise,
            } => {
                let spool = speeds.of(spool);
                pair(node, &|t| {
                    let on = ((t - start) / rise).clamp(0.0, 1.0);
                    let (turned, w, a) = spool.state(t);
                    // The mass's reaction m e (Ω² e_r − Ω̇ e_θ), switched
                    // on (the Ω̇ part trails, as for `sim::propagate`'s
                    // unbalances); at a constant speed it is an exact 0.
                    let switch = 1.0 - (PI * on).cos();
                    let radial = moment * w * w * 0.5 * switch;
                    let tangential = moment * a * 0.5 * switch;
                    let angle = turned + phase;
                    let (cos, sin) = (angle.cos(), angle.sin());
                    [
                        radial * cos + tangential * sin,
                        radial * sin - tangential * cos,
                    ]
                })
            }
            Transient::BearingDefect {
                rotor_node,
                casing_node,
                spool,
                race,
                order,
                peak,
                duration,
                defect_angle,
                load_angle,
                load_zone,
                slip,
                seed,
            } => {
                let shaft = speeds.of(spool);
                // Shaft angle between impulses (rad): one defect period.
                let spacing = TAU / order;
                let mut rng = StdRng::seed_from_u64(seed);
                let (t_end, mut t) = (time(len), first_time);
                let mut impulses = Vec::new();
                while t < t_end {
                    let angle = match race {
                        Race::Outer => defect_angle,
                        Race::Inner => defect_angle + shaft.angle(t),
                    };
                    let size = peak * load_factor(angle - load_angle, load_zone);
                    impulses.push((t, size, angle));
                    let jitter: f64 = StandardNormal.sample(&mut rng);
                    let share = (1.0 + slip * jitter).max(0.1);
                    t = match shaft {
                        // A constant speed keeps its closed form: the bytes
                        // of every constant-speed dataset.
                        SpeedProfile::Constant(w) => t + TAU / (order * w) * share,
                        _ => shaft.time_after(t, spacing * share),
                    };
                }
                let mut x = vec![[0.0; 2]; len];
                for (t0, size, angle) in impulses {
                    let first = (((t0 - first_time) / dt).floor().max(0.0)) as usize;
                    let last = ((((t0 + duration) - first_time) / dt).ceil() as usize).min(len);
                    for (k, xk) in x.iter_mut().enumerate().take(last).skip(first) {
                        let f = size * half_sine(time(k) - t0, duration);
                        xk[0] += f * angle.cos();
                        xk[1] += f * angle.sin();
                    }
                }
                let rotor = (0..2).map(|d| {
                    (
                        DOF_PER_NODE * rotor_node + d,
                        x.iter().map(|s| s[d]).collect(),
                    )
                });
                let casing = (0..2).map(|d| {
                    (
                        DOF_PER_NODE * casing_node + d,
                        x.iter().map(|s| -s[d]).collect(),
                    )
                });
                rotor.chain(casing).collect()
            }
        }
    }

    /// The nodes it loads (0-based), for the basis's attachment modes.
    pub fn nodes(&self) -> Vec<usize> {
        match *self {
            Transient::Impact { node, .. } | Transient::UnbalanceStep { node, .. } => vec![node],
            Transient::BearingDefect {
                rotor_node,
                casing_node,
                ..
            } => vec![rotor_node, casing_node],
        }
    }
}

/// Checks the `[[impacts]]`, `[[unbalance_steps]]` and `[[bearing_defects]]`
/// of a scenario.
pub(crate) fn check_transients(
    c: &Checker,
    impacts: &[ImpactSpec],
    unbalance_steps: &[UnbalanceStepSpec],
    bearing_defects: &[BearingDefectSpec],
    model: &Model,
) -> Result<Vec<Transient>, InputError> {
    let mut out = Vec::new();
    for (i, p) in impacts.iter().enumerate() {
        let at = format!("impacts[{i}]");
        out.push(Transient::Impact {
            node: c.node(&format!("{at}.node"), p.node, model.node_count())?,
            start: finite(c, &format!("{at}.time_s"), p.time_s)?,
            peak: non_negative(c, &format!("{at}.peak_n"), p.peak_n, "N")?,
            duration: positive(c, &format!("{at}.duration_s"), p.duration_s, "s")?,
            direction: finite(c, &format!("{at}.direction_deg"), p.direction_deg)?.to_radians(),
        });
    }
    for (i, p) in unbalance_steps.iter().enumerate() {
        let at = format!("unbalance_steps[{i}]");
        let disk = c.named(
            &format!("{at}.disk"),
            &p.disk,
            &model.disks,
            |d| &d.name,
            "one of the disks",
        )?;
        out.push(Transient::UnbalanceStep {
            node: disk.node,
            moment: disk.mass
                * non_negative(c, &format!("{at}.eccentricity"), p.eccentricity, "m")?,
            spool: SpoolRef::of_node(model, disk.node)
                .ok_or_else(|| c.fail(&format!("{at}.disk"), &p.disk, "a disk on a rotor"))?,
            phase: finite(c, &format!("{at}.phase_deg"), p.phase_deg)?.to_radians(),
            start: finite(c, &format!("{at}.time_s"), p.time_s)?,
            rise: positive(c, &format!("{at}.rise_s"), p.rise_s, "s")?,
        });
    }
    for (i, p) in bearing_defects.iter().enumerate() {
        out.push(check_bearing_defect(
            c,
            &format!("bearing_defects[{i}]"),
            p,
            model,
        )?);
    }
    Ok(out)
}

fn check_bearing_defect(
    c: &Checker,
    at: &str,
    p: &BearingDefectSpec,
    model: &Model,
) -> Result<Transient, InputError> {
    let bearing = |why: &str| c.fail(&format!("{at}.bearing"), &format!("\"{}\"", p.bearing), why);
    let support = (model.supports.iter())
        .find(|s| s.name == p.bearing)
        .ok_or_else(|| bearing("a support of the model"))?;
    let to = support
        .to
        .ok_or_else(|| bearing("a bearing between two nodes, not a support to ground"))?;
    let (rotor_node, casing_node, spool) = match (
        SpoolRef::of_node(model, support.node),
        SpoolRef::of_node(model, to),
    ) {
        (Some(f), None) => (support.node, to, f),
        (None, Some(f)) => (to, support.node, f),
        _ => return Err(bearing("a bearing between a rotor and a static component")),
    };
    if p.elements == 0 {
        return Err(c.fail(
            &format!("{at}.elements"),
            "0",
            "at least one rolling element",
        ));
    }
    positive(
        c,
        &format!("{at}.element_diameter"),
        p.element_diameter,
        "m",
    )?;
    if !(p.pitch_diameter.is_finite() && p.pitch_diameter > p.element_diameter) {
        return Err(c.fail(
            &format!("{at}.pitch_diameter"),
            &p.pitch_diameter.to_string(),
            &format!(
                "a finite diameter above element_diameter = {} m",
                p.element_diameter
            ),
        ));
    }
    c.within(
        &format!("{at}.contact_angle_deg"),
        p.contact_angle_deg,
        0.0,
        60.0,
        "0 to 60 (degrees)",
    )?;
    c.within(
        &format!("{at}.load_zone"),
        p.load_zone,
        1e-3,
        1.0,
        "0 < ε ≤ 1",
    )?;
    c.within(
        &format!("{at}.slip"),
        p.slip,
        0.0,
        0.2,
        "0 to 0.2 (fraction of the period)",
    )?;
    Ok(Transient::BearingDefect {
        rotor_node,
        casing_node,
        spool,
        race: p.race,
        order: defect_order(
            p.race,
            p.elements,
            p.element_diameter,
            p.pitch_diameter,
            p.contact_angle_deg.to_radians(),
        ),
        peak: non_negative(c, &format!("{at}.impulse_n"), p.impulse_n, "N")?,
        duration: positive(
            c,
            &format!("{at}.impulse_duration_s"),
            p.impulse_duration_s,
            "s",
        )?,
        defect_angle: finite(c, &format!("{at}.defect_angle_deg"), p.defect_angle_deg)?
            .to_radians(),
        load_angle: finite(c, &format!("{at}.load_angle_deg"), p.load_angle_deg)?.to_radians(),
        load_zone: p.load_zone,
        slip: p.slip,
        seed: p.seed,
    })
}

fn finite(c: &Checker, field: &str, v: f64) -> Result<f64, InputError> {
    c.finite(field, v).map(|()| v)
}

fn positive(c: &Checker, field: &str, v: f64, unit: &str) -> Result<f64, InputError> {
    c.positive(field, v, unit).map(|()| v)
}

fn non_negative(c: &Checker, field: &str, v: f64, unit: &str) -> Result<f64, InputError> {
    c.non_negative(field, v, unit).map(|()| v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defect_orders_and_the_load_zone() {
        // 9 balls, d/D = 0.2, φ = 0: BPFO = 3.6 f_r, BPFI = 5.4 f_r.
        assert!((defect_order(Race::Outer, 9, 0.008, 0.04, 0.0) - 3.6).abs() < 1e-12);
        assert!((defect_order(Race::Inner, 9, 0.008, 0.04, 0.0) - 5.4).abs() < 1e-12);
        assert_eq!(load_factor(0.0, 0.5), 1.0);
        assert_eq!(load_factor(PI / 2.0 + 1e-9, 0.5), 0.0);
        assert!((load_factor(PI / 3.0, 0.5) - 0.5_f64.powf(1.5)).abs() < 1e-12);
    }

    /// An unbalance step on the outer spool (κ = 1.5) under a 100 → 200
    /// rad/s ramp, fully switched on: along the mass's direction
    /// θ2(t) + φ the force on the rotor is m e Ω2², across it m e Ω̇2
    /// trailing (the reaction to the mass's tangential acceleration).
    #[test]
    fn an_unbalance_step_under_a_ramp_has_its_angular_acceleration_term() {
        let ramp = SpeedProfile::table(vec![(0.0, 100.0), (1.0, 200.0)]);
        let (moment, phase) = (2e-3, 0.4);
        let speeds = SpoolSpeeds::at_ratio(ramp, 1.5);
        let step = Transient::UnbalanceStep {
            node: 0,
            moment,
            spool: SpoolRef::Outer,
            phase,
            start: 0.0,
            rise: 1e-3,
        };
        let dt = 1e-3;
        let forces = step.forces(&speeds, 0.0, dt, 1000);
        let spool = &speeds.outer;
        for k in [10, 400, 900] {
            let t = k as f64 * dt;
            let angle = spool.angle(t) + phase;
            let (fx, fy) = (forces[0].1[k], forces[1].1[k]);
            let radial = fx * angle.cos() + fy * angle.sin();
            let tangential = -fx * angle.sin() + fy * angle.cos();
            let (w, a) = (spool.speed(t), spool.acceleration(t));
            assert!((radial / (moment * w * w) - 1.0).abs() < 1e-12, "t = {t}");
            assert!((tangential / (-moment * a) - 1.0).abs() < 1e-12, "t = {t}");
        }
    }

    /// Under a run-up (100 → 200 rad/s in 1 s) an outer-race defect of
    /// order 3.6 strikes at every 1/3.6 of a shaft turn: impulse k starts
    /// where θ(t) = 2πk / 3.6, found as its first non-zero sample (within
    /// one 10 µs step), and there are ⌈3.6 θ(1 s) / 2π⌉ of them (86).
    #[test]
    fn bearing_impulses_follow_the_shaft_angle_under_a_ramp() {
        let ramp = SpeedProfile::table(vec![(0.0, 100.0), (1.0, 200.0)]);
        let order = 3.6;
        let defect = Transient::BearingDefect {
            rotor_node: 0,
            casing_node: 1,
            spool: SpoolRef::Inner,
            race: Race::Outer,
            order,
            peak: 1.0,
            duration: 5e-5,
            defect_angle: 0.0,
            load_angle: 0.0,
            load_zone: 0.5,
            slip: 0.0,
            seed: 1,
        };
        let dt = 1e-5;
        let forces = defect.forces(&SpoolSpeeds::at_ratio(ramp.clone(), 1.6), 0.0, dt, 100_000);
        let x = &forces[0].1;
        let starts: Vec<f64> = (0..x.len())
            .filter(|&k| x[k] > 0.0 && (k == 0 || x[k - 1] == 0.0))
            .map(|k| k as f64 * dt)
            .collect();
        let expected = (order * ramp.angle(1.0) / TAU).ceil() as usize;
        assert_eq!(starts.len(), expected);
        for (k, t) in starts.iter().enumerate().skip(1) {
            let due = ramp.time_after(0.0, TAU * k as f64 / order);
            assert!(
                *t >= due && *t - due <= dt * (1.0 + 1e-9),
                "impulse {k}: {t} vs {due}"
            );
        }
    }
}
