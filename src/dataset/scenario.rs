//! A dataset scenario file: every parameter fixed or drawn, the class
//! mixture, the sensors and the seed. One file describes a whole family of
//! recordings; `draw` turns (file, index) into one concrete run.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::confusers::{self, ConfuserDraws};
use super::engine::{self, EngineDraw};
use super::param::Param;
use super::sensor_draw::SensorVariation;
use crate::input::{Checker, InputError, load_toml};
use crate::model::Model;
use crate::rub::DentProfile;
use crate::sensor::{SensorSpec, TachSpec};
use crate::sim::scenario::{TimeGrid, check_time_grid};

/// The file as written. SI units unless a field name says otherwise.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetFile {
    /// Name of the dataset family.
    pub name: String,
    /// Dataset seed: every draw derives from (seed, index).
    pub seed: u64,
    /// Model file relative to this file; absent: the built-in DRBC model.
    #[serde(default)]
    pub model: Option<PathBuf>,
    /// Relative weights of the health classes.
    pub classes: ClassWeights,
    /// Recordings per engine build (a build shares every nuisance
    /// parameter: speeds, unbalance, sensors; only the fault differs).
    #[serde(default = "default_per_build")]
    pub recordings_per_build: u64,
    /// Operating point.
    pub operating: OperatingDraw,
    /// Unbalances.
    pub unbalance: Vec<UnbalanceDraw>,
    /// The engine's tones and background.
    #[serde(default)]
    pub engine: EngineDraw,
    /// The confuser classes' faults.
    #[serde(default)]
    pub confusers: ConfuserDraws,
    /// The rub, used by the rub classes.
    pub rub: RubDraw,
    /// Time grid.
    #[serde(default)]
    pub integration: IntegrationDraw,
    /// Accelerometers.
    pub sensors: Vec<SensorPlacement>,
    /// Once-per-revolution tachometers (both spools).
    pub tach: TachSpec,
    /// Largest fraction of a channel's samples the ADC may clip (1): a rub
    /// draw beyond it is drawn again, a healthy one is an error (the
    /// sensor range is too small for the engine's levels).
    #[serde(default = "default_max_clipped_fraction")]
    pub max_clipped_fraction: f64,
    /// Fault draws tried per recording before the run fails (≥ 1): a fault
    /// draw whose response is not steady and valid is drawn again.
    #[serde(default = "default_max_fault_draws")]
    pub max_fault_draws: u64,
}

/// 1e-4: 5 samples of a 2 s, 25.6 kHz channel.
fn default_max_clipped_fraction() -> f64 {
    1e-4
}

/// 32: the default scenario redraws about a third of its rub and loose-mount
/// draws (105 redraws for 600 recordings); one recording of 1000 (759, a
/// loose mount) needed more than 8, and 0.36^32 ≈ 6e-15 leaves a run of
/// 10^5 recordings safe unless a build cannot respond steadily at all.
fn default_max_fault_draws() -> u64 {
    32
}

fn default_per_build() -> u64 {
    2
}

/// Class mixture (relative weights ≥ 0, not all 0).
#[derive(Debug, Clone, Copy, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ClassWeights {
    /// No fault.
    pub healthy: f64,
    /// Rub at one casing dent.
    pub rub_single_point: f64,
    /// Rub at several dents.
    pub rub_multi_point: f64,
    /// A grown unbalance (`[confusers.unbalance_change]`).
    #[serde(default)]
    pub unbalance_change: f64,
    /// Misalignment and a bowed rotor (`[confusers.misalignment]`).
    #[serde(default)]
    pub misalignment: f64,
    /// A loose engine mount (`[confusers.mount_looseness]`).
    #[serde(default)]
    pub mount_looseness: f64,
    /// A bearing defect (`[confusers.bearing_defect]`).
    #[serde(default)]
    pub bearing_defect: f64,
    /// A foreign-object impact (`[confusers.foreign_object]`).
    #[serde(default)]
    pub foreign_object: f64,
}

impl ClassWeights {
    /// The confusers' weights, in `Confuser::ALL` order.
    pub fn confusers(&self) -> [f64; 5] {
        [
            self.unbalance_change,
            self.misalignment,
            self.mount_looseness,
            self.bearing_defect,
            self.foreign_object,
        ]
    }

    /// Every class's weight: healthy, the two rubs, then the confusers.
    pub fn all(&self) -> [f64; 8] {
        let c = self.confusers();
        [
            self.healthy,
            self.rub_single_point,
            self.rub_multi_point,
            c[0],
            c[1],
            c[2],
            c[3],
            c[4],
        ]
    }
}

/// Speeds: the build's operating point, and each recording's own point
/// around it.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingDraw {
    /// Inner-spool speed Ω1 of the build (rpm).
    pub speed_rpm: Param,
    /// Speed ratio κ = Ω2/Ω1 of the build.
    pub ratio: Param,
    /// Relative offset of a recording's Ω1 from the build's (1), drawn per
    /// recording: Ω1 = build Ω1 × (1 + offset). Default 0.
    #[serde(default = "zero")]
    pub speed_variation: Param,
    /// Relative offset of a recording's κ from the build's (1), drawn per
    /// recording. Default 0.
    #[serde(default = "zero")]
    pub ratio_variation: Param,
    /// RMS of the slow speed drift within a recording (percent of its
    /// speed, 0 to 10), drawn per recording: both spools follow a
    /// `drift` profile (`[operating.profile]` of a simulation scenario) at
    /// the recording's κ. Default 0: a constant speed.
    /// (Left out of the scenario's identity hash when at its default, so
    /// the datasets of scenarios without drift keep theirs.)
    #[serde(default = "zero", skip_serializing_if = "is_zero")]
    pub drift_percent: Param,
    /// Highest frequency of that drift (Hz, > 0), drawn per recording.
    /// Default 0.5 Hz.
    #[serde(
        default = "default_drift_bandwidth",
        skip_serializing_if = "is_default_drift_bandwidth"
    )]
    pub drift_bandwidth_hz: Param,
    /// RMS of the outer spool's own drift within a recording (percent of
    /// its speed, 0 to 10), drawn per recording: the outer spool then
    /// drifts around κ × Ω1 on its own (`[operating.outer_profile]`), so
    /// κ wanders too. Default 0: the outer spool locked to the inner at κ.
    #[serde(default = "zero", skip_serializing_if = "is_zero")]
    pub outer_drift_percent: Param,
    /// Highest frequency of the outer spool's drift (Hz, > 0), drawn per
    /// recording. Default 0.5 Hz.
    #[serde(
        default = "default_drift_bandwidth",
        skip_serializing_if = "is_default_drift_bandwidth"
    )]
    pub outer_drift_bandwidth_hz: Param,
}

impl OperatingDraw {
    /// Each spool's drift as (field prefix, RMS percent, bandwidth): the
    /// inner's (`drift_*`), then the outer's own (`outer_drift_*`).
    pub fn drifts(&self) -> [(&'static str, &Param, &Param); 2] {
        [
            ("", &self.drift_percent, &self.drift_bandwidth_hz),
            (
                "outer_",
                &self.outer_drift_percent,
                &self.outer_drift_bandwidth_hz,
            ),
        ]
    }
}

fn zero() -> Param {
    Param::Fixed(0.0)
}

fn default_drift_bandwidth() -> Param {
    Param::Fixed(0.5)
}

fn is_zero(p: &Param) -> bool {
    *p == zero()
}

fn is_default_drift_bandwidth(p: &Param) -> bool {
    *p == default_drift_bandwidth()
}

/// An unbalance.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct UnbalanceDraw {
    /// Disk name in the model.
    pub disk: String,
    /// Eccentricity e (m).
    pub eccentricity: Param,
    /// Phase at t = 0 (degrees).
    pub phase_deg: Param,
}

/// The rub of the rub classes.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RubDraw {
    /// Blade row in the model.
    pub blade_row: String,
    /// Number of blades N, if not the model's.
    #[serde(default)]
    pub blades: Option<usize>,
    /// Casing node facing the blades (1-based).
    pub casing_node: usize,
    /// Nominal clearance D (m).
    pub clearance: Param,
    /// Rubbing stiffness kc (N/m^1.5).
    pub stiffness: Param,
    /// Restitution ce.
    pub restitution: Param,
    /// Friction μ.
    pub friction: Param,
    /// Dent centre angle (degrees).
    pub dent_centre_deg: Param,
    /// Dent half-width β (degrees).
    pub dent_half_width_deg: Param,
    /// Dent depth relative to the clearance, A/D (> 1 for contact at
    /// rest); or `incursion_m`.
    #[serde(default)]
    pub dent_depth_ratio: Option<Param>,
    /// Target incursion of the longest blade into each dent (m), counting
    /// the rotor's steady orbit, the blade tip offsets and the clearance
    /// closure: the dent depth is set to reach it (`recorder`), so the
    /// drawn severity is the observed one. Or `dent_depth_ratio`.
    #[serde(default)]
    pub incursion_m: Option<Param>,
    /// Tip offset of each blade (m; positive: longer), drawn per build for
    /// every blade: the longest blade rubs first. Absent: none.
    #[serde(default)]
    pub blade_tip_offset_m: Option<Param>,
    /// Clearance closure events of the rub classes; absent: none.
    #[serde(default)]
    pub closure: Option<ClosureDraw>,
    /// Number of dents of the multi-point class (rounded, ≥ 2).
    pub multi_point_dents: Param,
    /// Dent profile.
    #[serde(default = "cosine")]
    pub dent_profile: DentProfile,
    /// Largest peak penetration a rub draw may reach, as a fraction of its
    /// clearance D (1): deeper, the blade tip has crossed more than the
    /// whole nominal gap, far outside a local contact law (Hunt–Crossley);
    /// such a draw is drawn again (see `recorder`).
    #[serde(default = "one")]
    pub max_penetration_ratio: f64,
}

/// A clearance closure during a rub recording: none, a ramp that closes
/// the clearance by `depth_m` over `duration_s` from `start_s` and stays
/// (thermal growth), or a pulse that closes and reopens over `duration_s`
/// (a manoeuvre load), with relative weights.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ClosureDraw {
    /// Weight of a constant clearance.
    pub none: f64,
    /// Weight of a ramp.
    pub ramp: f64,
    /// Weight of a pulse.
    pub pulse: f64,
    /// Start (s, in the recording).
    pub start_s: Param,
    /// Duration of the closing (ramp) or of the whole pulse (s).
    pub duration_s: Param,
    /// Closure depth (m).
    pub depth_m: Param,
}

fn cosine() -> DentProfile {
    DentProfile::Cosine
}

fn one() -> f64 {
    1.0
}

/// Time grid (fixed values).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct IntegrationDraw {
    /// Discarded settling time (s).
    pub settle: f64,
    /// Recorded duration (s).
    pub duration: f64,
    /// Output sample rate (Hz), shared by every sensor.
    pub output_rate_hz: f64,
    /// Highest frequency the data must carry (Hz); the output rate must be
    /// at least twice it.
    pub bandwidth_hz: f64,
    /// Internal steps per blade passage through the narrowest dent.
    pub steps_per_dent: usize,
    /// Largest RMS growth of the rub response over the recording (1); a
    /// fault draw beyond it is redrawn (see `recorder`).
    #[serde(default = "crate::sim::scenario::default_max_rms_growth")]
    pub max_rms_growth: f64,
}

impl Default for IntegrationDraw {
    fn default() -> Self {
        IntegrationDraw {
            settle: 1.0,
            duration: 2.0,
            output_rate_hz: 25600.0,
            bandwidth_hz: 10000.0,
            steps_per_dent: 64,
            max_rms_growth: crate::sim::scenario::default_max_rms_growth(),
        }
    }
}

/// Where a sensor sits and what it measures.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Orientation {
    /// Along x.
    X,
    /// Along y.
    Y,
    /// Radial at this angle from x towards y (degrees).
    RadialDeg(f64),
}

/// One accelerometer.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SensorPlacement {
    /// Channel name (letters, digits, `_`).
    pub name: String,
    /// Casing node (1-based).
    pub node: usize,
    /// Measuring direction.
    pub orientation: Orientation,
    /// The sensor chain.
    pub chain: SensorSpec,
    /// Noise density drawn per engine build (µg/√Hz), replacing the
    /// chain's white density; absent: the chain's own noise.
    #[serde(default)]
    pub noise_density_ug_per_rthz: Option<Param>,
    /// Transducer and mount drawn per engine build.
    #[serde(default)]
    pub variation: SensorVariation,
}

/// A checked dataset scenario with its model.
#[derive(Debug, Clone)]
pub struct DatasetScenario {
    /// The file as read (recorded with every recording).
    pub file: DatasetFile,
    /// The model.
    pub model: Model,
    /// Where the file is (its name is recorded).
    pub path: PathBuf,
}

impl DatasetScenario {
    /// Reads and checks a dataset scenario file.
    pub fn load(path: &Path) -> Result<DatasetScenario, InputError> {
        let file: DatasetFile = load_toml(path)?;
        let model = Model::for_scenario(path, file.model.as_deref())?;
        check(&file, &model, path)?;
        super::preflight::check(&file, &model, path)?;
        Ok(DatasetScenario {
            file,
            model,
            path: path.to_path_buf(),
        })
    }
}

/// Every class name, in [`ClassWeights::all`] order.
pub const CLASS_NAMES: [&str; 8] = [
    "healthy",
    "rub_single_point",
    "rub_multi_point",
    "unbalance_change",
    "misalignment",
    "mount_looseness",
    "bearing_defect",
    "foreign_object",
];

/// Every sensor chain of a dataset runs at this multiple of the output rate
/// (1): the simulated acceleration is brought to it whatever the internal
/// step, so the chain — and everything it records about itself — is the
/// same for every class of recording.
pub const CHAIN_RATE_FACTOR: f64 = 4.0;

fn check(f: &DatasetFile, model: &Model, path: &Path) -> Result<(), InputError> {
    let c = Checker::new(path);
    let w = f.classes;
    for (name, v) in CLASS_NAMES.iter().zip(w.all()) {
        c.non_negative(&format!("classes.{name}"), v, "relative weight")?;
    }
    if w.all().iter().sum::<f64>() <= 0.0 {
        return Err(c.fail("classes", "all 0", "at least one weight > 0"));
    }
    confusers::check(&c, &f.confusers, &w.confusers(), model)?;
    if f.recordings_per_build == 0 {
        return Err(c.fail("recordings_per_build", "0", "an integer ≥ 1"));
    }
    f.operating.speed_rpm.check(
        &c,
        "operating.speed_rpm",
        f64::MIN_POSITIVE,
        1e6,
        "> 0 (rpm)",
    )?;
    f.operating
        .ratio
        .check(&c, "operating.ratio", f64::MIN_POSITIVE, 100.0, "κ > 0")?;
    for (name, p) in [
        ("operating.speed_variation", &f.operating.speed_variation),
        ("operating.ratio_variation", &f.operating.ratio_variation),
    ] {
        p.check(&c, name, -0.5, 0.5, "a relative offset from -0.5 to 0.5")?;
    }
    for (prefix, percent, bandwidth) in f.operating.drifts() {
        percent.check(
            &c,
            &format!("operating.{prefix}drift_percent"),
            0.0,
            10.0,
            "0 to 10 (percent of the speed)",
        )?;
        bandwidth.check(
            &c,
            &format!("operating.{prefix}drift_bandwidth_hz"),
            1e-3,
            100.0,
            "1e-3 to 100 (Hz)",
        )?;
    }
    c.within(
        "max_clipped_fraction",
        f.max_clipped_fraction,
        0.0,
        1.0,
        "0 ≤ fraction ≤ 1",
    )?;
    if f.max_fault_draws == 0 {
        return Err(c.fail("max_fault_draws", "0", "a whole number ≥ 1"));
    }
    for (i, u) in f.unbalance.iter().enumerate() {
        c.named(
            &format!("unbalance[{i}].disk"),
            &u.disk,
            &model.disks,
            |d| &d.name,
            "one of the disks",
        )?;
        u.eccentricity.check(
            &c,
            &format!("unbalance[{i}].eccentricity"),
            0.0,
            1.0,
            "0 ≤ e ≤ 1 (m)",
        )?;
        u.phase_deg.check(
            &c,
            &format!("unbalance[{i}].phase_deg"),
            -3600.0,
            3600.0,
            "a finite angle (degrees)",
        )?;
    }
    let r = &f.rub;
    c.named(
        "rub.blade_row",
        &r.blade_row,
        &model.blade_rows,
        |b| &b.name,
        "one of the blade rows",
    )?;
    let casing = c.node("rub.casing_node", r.casing_node, model.node_count())?;
    if model.component_of(casing).spool.is_some() {
        return Err(c.fail(
            "rub.casing_node",
            &r.casing_node.to_string(),
            "a node of a static (non-rotating) component",
        ));
    }
    if r.blades == Some(0) {
        return Err(c.fail("rub.blades", "0", "an integer ≥ 1"));
    }
    r.clearance
        .check(&c, "rub.clearance", f64::MIN_POSITIVE, 1.0, "> 0 (m)")?;
    r.stiffness.check(
        &c,
        "rub.stiffness",
        f64::MIN_POSITIVE,
        1e12,
        "0 < kc ≤ 1e12 (N/m^1.5)",
    )?;
    r.restitution
        .check(&c, "rub.restitution", f64::MIN_POSITIVE, 1.0, "0 < ce ≤ 1")?;
    r.friction
        .check(&c, "rub.friction", 0.0, 2.0, "0 ≤ μ ≤ 2")?;
    r.dent_centre_deg.check(
        &c,
        "rub.dent_centre_deg",
        -3600.0,
        3600.0,
        "a finite angle (degrees)",
    )?;
    r.dent_half_width_deg.check(
        &c,
        "rub.dent_half_width_deg",
        f64::MIN_POSITIVE,
        180.0,
        "0 < β ≤ 180 (degrees)",
    )?;
    match (&r.dent_depth_ratio, &r.incursion_m) {
        (Some(p), None) => p.check(&c, "rub.dent_depth_ratio", 0.0, 100.0, "0 ≤ A/D ≤ 100")?,
        (None, Some(p)) => p.check(&c, "rub.incursion_m", -0.1, 0.1, "-0.1 to 0.1 (m)")?,
        _ => {
            return Err(c.fail(
                "rub.dent_depth_ratio",
                "both or neither of dent_depth_ratio and incursion_m",
                "exactly one of dent_depth_ratio (A/D) and incursion_m (m)",
            ));
        }
    }
    if let Some(p) = &r.blade_tip_offset_m {
        p.check(
            &c,
            "rub.blade_tip_offset_m",
            -0.01,
            0.01,
            "-0.01 to 0.01 (m)",
        )?;
    }
    if let Some(k) = &r.closure {
        for (name, w) in [("none", k.none), ("ramp", k.ramp), ("pulse", k.pulse)] {
            c.non_negative(&format!("rub.closure.{name}"), w, "relative weight")?;
        }
        if k.none + k.ramp + k.pulse <= 0.0 {
            return Err(c.fail("rub.closure", "all weights 0", "at least one weight > 0"));
        }
        // A start after the recording's end is allowed: no closure in it.
        k.start_s
            .check(&c, "rub.closure.start_s", 0.0, 1e3, "0 to 1000 (s)")?;
        k.duration_s
            .check(&c, "rub.closure.duration_s", 1e-3, 1e3, "1 ms to 1000 s")?;
        k.depth_m
            .check(&c, "rub.closure.depth_m", 0.0, 0.01, "0 to 0.01 (m)")?;
    }
    r.multi_point_dents
        .check(&c, "rub.multi_point_dents", 2.0, 16.0, "2 to 16 dents")?;
    c.positive("rub.max_penetration_ratio", r.max_penetration_ratio, "× D")?;
    let g = &f.integration;
    check_time_grid(
        &c,
        TimeGrid {
            steps_per_dent: g.steps_per_dent,
            settle: g.settle,
            duration: g.duration,
            output_rate_hz: g.output_rate_hz,
            max_rms_growth: g.max_rms_growth,
        },
    )?;
    c.positive("integration.bandwidth_hz", g.bandwidth_hz, "Hz")?;
    if g.output_rate_hz < 2.0 * g.bandwidth_hz {
        return Err(c.fail(
            "integration.output_rate_hz",
            &g.output_rate_hz.to_string(),
            &format!(
                "≥ 2 × integration.bandwidth_hz = {} Hz",
                2.0 * g.bandwidth_hz
            ),
        ));
    }
    engine::check(&c, &f.engine, model, 0.5 * g.output_rate_hz)?;
    if f.sensors.is_empty() {
        return Err(c.fail("sensors", "[]", "at least one sensor"));
    }
    for (i, s) in f.sensors.iter().enumerate() {
        if s.name.is_empty()
            || !s
                .name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
        {
            return Err(c.fail(
                &format!("sensors[{i}].name"),
                &format!("\"{}\"", s.name),
                "letters, digits and _ only",
            ));
        }
        if f.sensors[..i].iter().any(|o| o.name == s.name) {
            return Err(c.fail(
                &format!("sensors[{i}].name"),
                &s.name,
                "a name no other sensor has",
            ));
        }
        let node = c.node(&format!("sensors[{i}].node"), s.node, model.node_count())?;
        if model.component_of(node).spool.is_some() {
            return Err(c.fail(
                &format!("sensors[{i}].node"),
                &s.node.to_string(),
                "a node of a static component (the casing)",
            ));
        }
        s.chain
            .validate(CHAIN_RATE_FACTOR * g.output_rate_hz)
            .map_err(|e| {
                c.fail(
                    &format!("sensors[{i}].chain"),
                    "rejected by the sensor chain",
                    &e.to_string(),
                )
            })?;
        if let Some(density) = &s.noise_density_ug_per_rthz {
            density.check(
                &c,
                &format!("sensors[{i}].noise_density_ug_per_rthz"),
                0.0,
                1e6,
                "≥ 0 (µg/√Hz)",
            )?;
        }
        s.variation.check(
            &c,
            &format!("sensors[{i}]"),
            &s.chain,
            CHAIN_RATE_FACTOR * g.output_rate_hz,
        )?;
        if s.chain.output_rate_hz != g.output_rate_hz {
            return Err(c.fail(
                &format!("sensors[{i}].chain.output_rate_hz"),
                &s.chain.output_rate_hz.to_string(),
                &format!("integration.output_rate_hz = {}", g.output_rate_hz),
            ));
        }
    }
    Ok(())
}
