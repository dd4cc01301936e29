//! The confuser classes of a dataset (`[confusers.*]`): faults that a
//! classifier trained on healthy-vs-rub alone would take for a rub, each
//! drawn per recording into a physical model of the simulator —
//! unbalance change (`sim::transient`), misalignment (2× forcing and a
//! bowed rotor, `sim::excitation`), mount looseness (`sim::looseness`),
//! bearing defect and foreign-object impact (`sim::transient`).

use std::collections::BTreeMap;

use rand::RngExt;
use rand::rngs::StdRng;
use serde::{Deserialize, Serialize};

use super::param::Param;
use crate::input::{Checker, InputError};
use crate::model::Model;
use crate::sim::excitation::{BowSpec, SpoolRef, ToneDirection, ToneSpec};
use crate::sim::looseness::LooseMountSpec;
use crate::sim::scenario::ScenarioFile;
use crate::sim::transient::{BearingDefectSpec, ImpactSpec, Race, UnbalanceStepSpec};

/// `[confusers]`: one table per confuser class the scenario draws.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ConfuserDraws {
    /// A grown unbalance.
    #[serde(default)]
    pub unbalance_change: Option<UnbalanceChangeDraw>,
    /// A misaligned, bowed rotor.
    #[serde(default)]
    pub misalignment: Option<MisalignmentDraw>,
    /// A loose engine mount.
    #[serde(default)]
    pub mount_looseness: Option<MountLoosenessDraw>,
    /// A rolling-element bearing defect.
    #[serde(default)]
    pub bearing_defect: Option<BearingDefectDraw>,
    /// A foreign-object impact.
    #[serde(default)]
    pub foreign_object: Option<ForeignObjectDraw>,
}

/// An unbalance that grows (blade loss, debris, a shifted part): `disk`
/// gains `added_eccentricity_m` at `time_s` (before the recording: a large
/// unbalance all along) over `rise_s`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct UnbalanceChangeDraw {
    /// Disk name.
    pub disk: String,
    /// Added eccentricity (m).
    pub added_eccentricity_m: Param,
    /// When it appears (s, recording time).
    pub time_s: Param,
    /// Rise time (s).
    pub rise_s: Param,
}

/// Misalignment: a forward 2× force on `node` (of `spool`'s speed), with a
/// bow of the rotor `bow_component`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MisalignmentDraw {
    /// Node of the 2× force (1-based: a coupling or bearing station).
    pub node: usize,
    /// Spool whose 2× it is.
    pub spool: SpoolRef,
    /// Peak 2× force (N).
    pub force_2x_n: Param,
    /// Rotor that bows.
    pub bow_component: String,
    /// Peak bow (m).
    pub bow_m: Param,
}

/// A loose engine mount (`sim::looseness`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MountLoosenessDraw {
    /// The mount (a support to ground).
    pub support: String,
    /// Radial gap (m).
    pub gap_m: Param,
    /// Linear stiffness left inside the gap (fraction of the mount's).
    pub residual: Param,
    /// The engine's weight on the mount (N, downwards).
    pub preload_n: Param,
}

/// One bearing's geometry.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BearingGeometry {
    /// Support name of the model.
    pub name: String,
    /// Rolling elements.
    pub elements: usize,
    /// Element diameter (m).
    pub element_diameter: f64,
    /// Pitch diameter (m).
    pub pitch_diameter: f64,
    /// Contact angle (degrees).
    #[serde(default)]
    pub contact_angle_deg: f64,
}

/// A bearing defect on one of `bearings` (chosen uniformly), on the outer
/// or inner race by weight.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BearingDefectDraw {
    /// The candidate bearings.
    pub bearings: Vec<BearingGeometry>,
    /// Weight of an outer-race defect.
    pub outer: f64,
    /// Weight of an inner-race defect.
    pub inner: f64,
    /// Impulse peak in the load zone (N).
    pub impulse_n: Param,
    /// Impulse duration (s).
    pub impulse_duration_s: Param,
    /// Defect angle (degrees): fixed (outer) or at t = 0 (inner).
    pub defect_angle_deg: Param,
}

/// One impact on one of `nodes` (chosen uniformly).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ForeignObjectDraw {
    /// Candidate nodes (1-based).
    pub nodes: Vec<usize>,
    /// When (s, recording time).
    pub time_s: Param,
    /// Peak force (N).
    pub peak_n: Param,
    /// Pulse duration (s).
    pub duration_s: Param,
    /// Direction (degrees from x).
    pub direction_deg: Param,
}

/// A confuser class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Confuser {
    /// `unbalance_change`.
    UnbalanceChange,
    /// `misalignment`.
    Misalignment,
    /// `mount_looseness`.
    MountLooseness,
    /// `bearing_defect`.
    BearingDefect,
    /// `foreign_object`.
    ForeignObject,
}

impl Confuser {
    /// Every confuser, in label order.
    pub const ALL: [Confuser; 5] = [
        Confuser::UnbalanceChange,
        Confuser::Misalignment,
        Confuser::MountLooseness,
        Confuser::BearingDefect,
        Confuser::ForeignObject,
    ];

    /// The class label.
    pub fn name(self) -> &'static str {
        match self {
            Confuser::UnbalanceChange => "unbalance_change",
            Confuser::Misalignment => "misalignment",
            Confuser::MountLooseness => "mount_looseness",
            Confuser::BearingDefect => "bearing_defect",
            Confuser::ForeignObject => "foreign_object",
        }
    }

    /// Whether `draws` has this confuser's table.
    pub fn configured(self, draws: &ConfuserDraws) -> bool {
        match self {
            Confuser::UnbalanceChange => draws.unbalance_change.is_some(),
            Confuser::Misalignment => draws.misalignment.is_some(),
            Confuser::MountLooseness => draws.mount_looseness.is_some(),
            Confuser::BearingDefect => draws.bearing_defect.is_some(),
            Confuser::ForeignObject => draws.foreign_object.is_some(),
        }
    }

    /// Its parameter keys (`confuser.<class>.<name>`), for every recording.
    pub fn keys(self) -> Vec<String> {
        let names: &[&str] = match self {
            Confuser::UnbalanceChange => &["added_eccentricity_m", "time_s", "rise_s", "phase_deg"],
            Confuser::Misalignment => &["force_2x_n", "phase_deg", "bow_m", "bow_phase_deg"],
            Confuser::MountLooseness => &["gap_m", "residual", "preload_n"],
            Confuser::BearingDefect => &[
                "bearing",
                "race",
                "defect_order",
                "impulse_n",
                "impulse_duration_s",
                "defect_angle_deg",
            ],
            Confuser::ForeignObject => &["node", "time_s", "peak_n", "duration_s", "direction_deg"],
        };
        names
            .iter()
            .map(|n| format!("confuser.{}.{n}", self.name()))
            .collect()
    }

    /// Draws this confuser into `file` (the recording's simulation
    /// scenario), recording every value in `params`.
    pub(crate) fn draw(
        self,
        draws: &ConfuserDraws,
        file: &mut ScenarioFile,
        rng: &mut StdRng,
        params: &mut BTreeMap<String, String>,
    ) {
        let name = self.name();
        let mut put = |k: &str, v: f64| {
            params.insert(format!("confuser.{name}.{k}"), format!("{v}"));
            v
        };
        let angle = |rng: &mut StdRng| 360.0 * rng.random::<f64>();
        match self {
            Confuser::UnbalanceChange => {
                let d = draws.unbalance_change.as_ref().expect("configured");
                file.unbalance_steps.push(UnbalanceStepSpec {
                    disk: d.disk.clone(),
                    eccentricity: put("added_eccentricity_m", d.added_eccentricity_m.draw(rng)),
                    time_s: put("time_s", d.time_s.draw(rng)),
                    rise_s: put("rise_s", d.rise_s.draw(rng)),
                    phase_deg: put("phase_deg", angle(rng)),
                });
            }
            Confuser::Misalignment => {
                let d = draws.misalignment.as_ref().expect("configured");
                file.tones.push(ToneSpec {
                    name: "misalignment_2x".into(),
                    node: d.node,
                    spool: d.spool,
                    order: 2.0,
                    amplitude: put("force_2x_n", d.force_2x_n.draw(rng)),
                    phase_deg: put("phase_deg", angle(rng)),
                    direction: ToneDirection::Forward,
                    modulation: None,
                });
                file.bows.push(BowSpec {
                    component: d.bow_component.clone(),
                    amplitude: put("bow_m", d.bow_m.draw(rng)),
                    phase_deg: put("bow_phase_deg", angle(rng)),
                });
            }
            Confuser::MountLooseness => {
                let d = draws.mount_looseness.as_ref().expect("configured");
                file.loose_mounts.push(LooseMountSpec {
                    support: d.support.clone(),
                    gap: put("gap_m", d.gap_m.draw(rng)),
                    residual: put("residual", d.residual.draw(rng)),
                    preload_n: put("preload_n", d.preload_n.draw(rng)),
                    preload_angle_deg: 270.0,
                });
            }
            Confuser::BearingDefect => {
                let d = draws.bearing_defect.as_ref().expect("configured");
                let k = rng.random_range(0..d.bearings.len());
                let b = &d.bearings[k];
                put("bearing", k as f64);
                let race = if rng.random::<f64>() * (d.outer + d.inner) < d.outer {
                    Race::Outer
                } else {
                    Race::Inner
                };
                put("race", f64::from(u8::from(race == Race::Inner)));
                put(
                    "defect_order",
                    crate::sim::transient::defect_order(
                        race,
                        b.elements,
                        b.element_diameter,
                        b.pitch_diameter,
                        b.contact_angle_deg.to_radians(),
                    ),
                );
                file.bearing_defects.push(BearingDefectSpec {
                    bearing: b.name.clone(),
                    race,
                    elements: b.elements,
                    element_diameter: b.element_diameter,
                    pitch_diameter: b.pitch_diameter,
                    contact_angle_deg: b.contact_angle_deg,
                    impulse_n: put("impulse_n", d.impulse_n.draw(rng)),
                    impulse_duration_s: put("impulse_duration_s", d.impulse_duration_s.draw(rng)),
                    defect_angle_deg: put("defect_angle_deg", d.defect_angle_deg.draw(rng)),
                    load_angle_deg: 270.0,
                    load_zone: 0.5,
                    slip: 0.01,
                    seed: rng.random(),
                });
            }
            Confuser::ForeignObject => {
                let d = draws.foreign_object.as_ref().expect("configured");
                let node = d.nodes[rng.random_range(0..d.nodes.len())];
                put("node", node as f64);
                file.impacts.push(ImpactSpec {
                    node,
                    time_s: put("time_s", d.time_s.draw(rng)),
                    peak_n: put("peak_n", d.peak_n.draw(rng)),
                    duration_s: put("duration_s", d.duration_s.draw(rng)),
                    direction_deg: put("direction_deg", d.direction_deg.draw(rng)),
                });
            }
        }
    }
}

/// Checks the confuser tables; a confuser with weight > 0 in `weights`
/// (by [`Confuser::ALL`] order) needs its table. Models, nodes and disks
/// are checked again, field by field, when each draw's scenario is.
pub(crate) fn check(
    c: &Checker,
    draws: &ConfuserDraws,
    weights: &[f64; 5],
    model: &Model,
) -> Result<(), InputError> {
    for (k, confuser) in Confuser::ALL.iter().enumerate() {
        if weights[k] > 0.0 && !confuser.configured(draws) {
            return Err(c.fail(
                &format!("classes.{}", confuser.name()),
                &weights[k].to_string(),
                &format!(
                    "0, or a [confusers.{}] table to draw it from",
                    confuser.name()
                ),
            ));
        }
    }
    let p = |class: &str, name: &str| format!("confusers.{class}.{name}");
    if let Some(d) = &draws.unbalance_change {
        d.added_eccentricity_m.check(
            c,
            &p("unbalance_change", "added_eccentricity_m"),
            0.0,
            0.1,
            "0 to 0.1 (m)",
        )?;
        d.time_s
            .check(c, &p("unbalance_change", "time_s"), -1e3, 1e3, "a time (s)")?;
        d.rise_s.check(
            c,
            &p("unbalance_change", "rise_s"),
            1e-5,
            10.0,
            "10 µs to 10 s",
        )?;
    }
    if let Some(d) = &draws.misalignment {
        c.node(&p("misalignment", "node"), d.node, model.node_count())?;
        d.force_2x_n.check(
            c,
            &p("misalignment", "force_2x_n"),
            0.0,
            1e6,
            "0 to 1e6 (N)",
        )?;
        d.bow_m
            .check(c, &p("misalignment", "bow_m"), 0.0, 0.01, "0 to 0.01 (m)")?;
    }
    if let Some(d) = &draws.mount_looseness {
        d.gap_m.check(
            c,
            &p("mount_looseness", "gap_m"),
            0.0,
            0.01,
            "0 to 0.01 (m)",
        )?;
        d.residual.check(
            c,
            &p("mount_looseness", "residual"),
            1e-4,
            0.99,
            "1e-4 to 0.99",
        )?;
        d.preload_n.check(
            c,
            &p("mount_looseness", "preload_n"),
            0.0,
            1e7,
            "0 to 1e7 (N)",
        )?;
    }
    if let Some(d) = &draws.bearing_defect {
        if d.bearings.is_empty() {
            return Err(c.fail(
                &p("bearing_defect", "bearings"),
                "[]",
                "at least one bearing",
            ));
        }
        for (i, b) in d.bearings.iter().enumerate() {
            if b.elements == 0 {
                return Err(c.fail(
                    &p("bearing_defect", &format!("bearings[{i}].elements")),
                    "0",
                    "at least one rolling element",
                ));
            }
        }
        for (name, w) in [("outer", d.outer), ("inner", d.inner)] {
            c.non_negative(&p("bearing_defect", name), w, "relative weight")?;
        }
        if d.outer + d.inner <= 0.0 {
            return Err(c.fail(&p("bearing_defect", "outer"), "all 0", "a weight > 0"));
        }
        d.impulse_n.check(
            c,
            &p("bearing_defect", "impulse_n"),
            0.0,
            1e6,
            "0 to 1e6 (N)",
        )?;
        d.impulse_duration_s.check(
            c,
            &p("bearing_defect", "impulse_duration_s"),
            1e-6,
            0.01,
            "1 µs to 10 ms",
        )?;
        d.defect_angle_deg.check(
            c,
            &p("bearing_defect", "defect_angle_deg"),
            -3600.0,
            3600.0,
            "an angle",
        )?;
    }
    if let Some(d) = &draws.foreign_object {
        if d.nodes.is_empty() {
            return Err(c.fail(&p("foreign_object", "nodes"), "[]", "at least one node"));
        }
        for (i, n) in d.nodes.iter().enumerate() {
            c.node(
                &p("foreign_object", &format!("nodes[{i}]")),
                *n,
                model.node_count(),
            )?;
        }
        d.time_s
            .check(c, &p("foreign_object", "time_s"), -1e3, 1e3, "a time (s)")?;
        d.peak_n
            .check(c, &p("foreign_object", "peak_n"), 0.0, 1e7, "0 to 1e7 (N)")?;
        d.duration_s.check(
            c,
            &p("foreign_object", "duration_s"),
            1e-6,
            0.1,
            "1 µs to 0.1 s",
        )?;
        d.direction_deg.check(
            c,
            &p("foreign_object", "direction_deg"),
            -3600.0,
            3600.0,
            "an angle",
        )?;
    }
    Ok(())
}
