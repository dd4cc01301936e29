//! A simulation scenario file (TOML): operating point, unbalance, rub,
//! integration and outputs, all fixed values. SI units except where a field
//! name says otherwise (`_rpm`, `_deg`, `_hz`).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::excitation::{
    Background, BackgroundSpec, Bow, BowSpec, SpoolRef, Tone, ToneSpec, check_background,
    check_bows, check_tones,
};
use super::looseness::{LooseMount, LooseMountSpec, check_loose_mounts};
use super::scheme::SchemeSpec;
use super::speed::{ProfileSpec, SpeedProfile, SpoolSpeeds, check_profile};
use super::transient::{
    BearingDefectSpec, ImpactSpec, Transient, UnbalanceStepSpec, check_transients,
};
use crate::input::{Checker, InputError, load_toml};
use crate::limits::{MAX_BLADES, MAX_RUN_SAMPLES, MAX_STEPS};
use crate::model::{DOF_PER_NODE, Model};
use crate::rub::{Clearance, Closure, ContactLaw, DampingRate, Dent, DentProfile, TipGap};

/// The file as written.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name, used in messages and outputs.
    pub name: String,
    /// Model file, relative to the scenario file; absent: the built-in DRBC model.
    #[serde(default)]
    pub model: Option<PathBuf>,
    /// Speeds.
    pub operating: OperatingSpec,
    /// Unbalance masses.
    #[serde(default)]
    pub unbalance: Vec<UnbalanceSpec>,
    /// Harmonic forces locked to a spool's speed (engine tones).
    #[serde(default)]
    pub tones: Vec<ToneSpec>,
    /// Stationary random forces (engine background).
    #[serde(default)]
    pub background: Vec<BackgroundSpec>,
    /// Foreign-object impacts.
    #[serde(default)]
    pub impacts: Vec<ImpactSpec>,
    /// Sudden unbalance growth.
    #[serde(default)]
    pub unbalance_steps: Vec<UnbalanceStepSpec>,
    /// Rolling-element bearing defects.
    #[serde(default)]
    pub bearing_defects: Vec<BearingDefectSpec>,
    /// Engine mounts gone loose.
    #[serde(default)]
    pub loose_mounts: Vec<LooseMountSpec>,
    /// Bowed rotors.
    #[serde(default)]
    pub bows: Vec<BowSpec>,
    /// Blade-casing rub; absent: healthy.
    #[serde(default)]
    pub rub: Option<RubSpec>,
    /// Time integration and output.
    #[serde(default)]
    pub integration: IntegrationSpec,
    /// Signals to write; absent: casing node 44 acceleration and disk-1
    /// node 4 displacement, x and y.
    #[serde(default)]
    pub outputs: Vec<ProbeSpec>,
}

/// Operating point: a constant inner speed, or a speed profile.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingSpec {
    /// Inner-spool speed Ω1 (rpm): the constant speed, or the set point of
    /// a `drift` profile; not used (and may be left out) with a `ramp` or
    /// `table` profile.
    #[serde(default)]
    pub speed_rpm: Option<f64>,
    /// Speed ratio κ = Ω2/Ω1 (1): the outer spool's speed without an
    /// `outer_profile`; with one, the set point of its drift (κ ×
    /// `speed_rpm`) and not used by a ramp or table.
    pub ratio: f64,
    /// Inner-spool speed against time; absent: constant `speed_rpm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<ProfileSpec>,
    /// Outer-spool speed against time, its own (rpm; a drift around κ ×
    /// `speed_rpm`); absent: Ω2 = κ Ω1 at every instant.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_profile: Option<ProfileSpec>,
}

/// An unbalance on a disk: F = m_d e Ω² (cos(Ωt + φ), sin(Ωt + φ)).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct UnbalanceSpec {
    /// Disk name in the model; its spool gives Ω.
    pub disk: String,
    /// Eccentricity e (m).
    pub eccentricity: f64,
    /// Phase φ at t = 0 (degrees).
    #[serde(default)]
    pub phase_deg: f64,
}

/// The rub: which blades, which casing node, clearance and contact law.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RubSpec {
    /// Blade row in the model (its node is the rotor contact node).
    pub blade_row: String,
    /// Casing node facing the blades (1-based).
    pub casing_node: usize,
    /// Nominal blade-tip clearance D (m).
    pub clearance: f64,
    /// Rubbing stiffness kc (N/m^1.5).
    pub stiffness: f64,
    /// Coefficient of restitution ce (0 < ce ≤ 1).
    pub restitution: f64,
    /// Coulomb friction coefficient μ (≥ 0).
    pub friction: f64,
    /// Floor of the onset penetration rate (m/s); see `rub::contact`.
    #[serde(default = "default_min_impact_velocity")]
    pub min_impact_velocity: f64,
    /// The rate in the damping term: `penetration` (default, δ̇) or
    /// `disk` (the disk's radial velocity, as the paper's eq. 3 reads).
    #[serde(default, skip_serializing_if = "is_penetration_rate")]
    pub damping_rate: DampingRate,
    /// Casing dents (multi-point rub: several).
    pub dents: Vec<DentSpec>,
    /// Tip offset of blade 1, 2, … (m; positive: longer, so closer to the
    /// casing); blades beyond the list have none.
    #[serde(default)]
    pub tip_offsets: Vec<f64>,
    /// Clearance closure over time: [t (s), closure (m)] points, times
    /// strictly increasing, linear between them and constant outside
    /// (thermal growth, manoeuvre loads); none: a constant clearance.
    #[serde(default)]
    pub closure: Vec<[f64; 2]>,
}

fn is_penetration_rate(r: &DampingRate) -> bool {
    *r == DampingRate::Penetration
}

/// 0.01 m/s: three decades below the ~40 m/s onset rate of the paper's
/// dent at 2400 rpm, so it only acts on true grazing contacts.
fn default_min_impact_velocity() -> f64 {
    0.01
}

/// One dent.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DentSpec {
    /// Centre angle θ0 (degrees).
    pub centre_deg: f64,
    /// Half-width β (degrees).
    pub half_width_deg: f64,
    /// Depth A (m).
    pub depth: f64,
    /// `cosine` (eq. 9) or `flat` (eq. 10).
    #[serde(default = "default_profile")]
    pub profile: DentProfile,
}

fn default_profile() -> DentProfile {
    DentProfile::Cosine
}

/// Time step, settling, duration and output rate.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct IntegrationSpec {
    /// Internal steps per blade passage through the narrowest dent (2β/Ω1).
    #[serde(default = "default_steps_per_dent")]
    pub steps_per_dent: usize,
    /// Fixed internal step (s), overriding the automatic one.
    #[serde(default)]
    pub time_step: Option<f64>,
    /// Integrated and discarded before the recording starts (s).
    #[serde(default = "default_settle")]
    pub settle: f64,
    /// Recorded duration (s).
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Output sample rate (Hz).
    #[serde(default = "default_output_rate")]
    pub output_rate_hz: f64,
    /// Modal basis: undamped modes up to this frequency (Hz); absent:
    /// 1.2 × the output Nyquist frequency.
    #[serde(default)]
    pub basis_cutoff_hz: Option<f64>,
    /// Largest ratio allowed between the RMS of any output over the last
    /// and over the first quarter of the recording (1): beyond it the rub
    /// response is growing (a friction-driven self-excited vibration) and
    /// the run is refused, not written.
    #[serde(default = "default_max_rms_growth")]
    pub max_rms_growth: f64,
    /// Under a changing speed: how far Ω1 may move from the speed the
    /// modes and the Newmark matrix were derived at before they are
    /// derived again, as a fraction of the run's top speed (1; absent:
    /// [`DEFAULT_SPEED_TOLERANCE`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_tolerance: Option<f64>,
    /// The state at t = −settle: on the steady orbit (default) or at rest.
    #[serde(default, skip_serializing_if = "InitialState::is_steady")]
    pub initial_state: InitialState,
    /// How the contact response is stepped: Newmark (default, the paper's)
    /// or generalised-α with numerical damping (`sim::scheme`).
    #[serde(default, skip_serializing_if = "SchemeSpec::is_newmark")]
    pub scheme: SchemeSpec,
}

/// Where a run starts, at t = −settle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialState {
    /// On the steady orbit of the speed-locked forces (unbalance, tones,
    /// bows): no start-up transient, the speed-locked lines only.
    #[default]
    Steady,
    /// The structure at rest and undeformed: the free response that takes
    /// the steady orbit back to rest is added, so every lightly damped
    /// mode rings down at its damped natural frequency (the whirl lines of
    /// a transient integrated from rest, as in Wang et al. 2019, Section 3).
    /// The engine background stays its stationary steady state.
    Rest,
}

impl InitialState {
    fn is_steady(&self) -> bool {
        *self == InitialState::Steady
    }
}

/// Default of `integration.speed_tolerance` (1): docs/simulation.md has
/// the measured error against it.
pub const DEFAULT_SPEED_TOLERANCE: f64 = 5e-4;

impl IntegrationSpec {
    /// `speed_tolerance` or its default (1).
    pub fn speed_tolerance(&self) -> f64 {
        self.speed_tolerance.unwrap_or(DEFAULT_SPEED_TOLERANCE)
    }
}

/// The `[integration]` fields a simulation scenario and a dataset scenario
/// share.
pub(crate) struct TimeGrid {
    pub steps_per_dent: usize,
    /// s
    pub settle: f64,
    /// s
    pub duration: f64,
    /// Hz
    pub output_rate_hz: f64,
    /// 1
    pub max_rms_growth: f64,
}

/// Checks the shared `[integration]` fields, naming each as `integration.<field>`.
pub(crate) fn check_time_grid(c: &Checker, g: TimeGrid) -> Result<(), InputError> {
    if g.steps_per_dent < 8 {
        return Err(c.fail(
            "integration.steps_per_dent",
            &g.steps_per_dent.to_string(),
            "an integer ≥ 8",
        ));
    }
    c.non_negative("integration.settle", g.settle, "s")?;
    c.positive("integration.duration", g.duration, "s")?;
    c.positive("integration.output_rate_hz", g.output_rate_hz, "Hz")?;
    if (g.duration * g.output_rate_hz).round() < 1.0 {
        return Err(c.fail(
            "integration.duration",
            &crate::input::number(g.duration),
            &format!(
                "at least one output sample: ≥ 1/integration.output_rate_hz = {:e} s",
                1.0 / g.output_rate_hz
            ),
        ));
    }
    c.within(
        "integration.max_rms_growth",
        g.max_rms_growth,
        1.0,
        f64::MAX,
        "a finite number ≥ 1",
    )
}

/// Default of `integration.max_rms_growth` (1): 5 %, far above the
/// window-to-window RMS scatter of a steady rub response.
pub(crate) fn default_max_rms_growth() -> f64 {
    1.05
}
fn default_steps_per_dent() -> usize {
    64
}
fn default_settle() -> f64 {
    1.0
}
fn default_duration() -> f64 {
    4.0
}
fn default_output_rate() -> f64 {
    25600.0
}

impl Default for IntegrationSpec {
    fn default() -> Self {
        IntegrationSpec {
            steps_per_dent: default_steps_per_dent(),
            time_step: None,
            settle: default_settle(),
            duration: default_duration(),
            output_rate_hz: default_output_rate(),
            basis_cutoff_hz: None,
            max_rms_growth: default_max_rms_growth(),
            speed_tolerance: None,
            initial_state: InitialState::Steady,
            scheme: SchemeSpec::Newmark,
        }
    }
}

/// Which quantity a probe reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// m (or rad).
    Displacement,
    /// m/s (or rad/s).
    Velocity,
    /// m/s² (or rad/s²).
    Acceleration,
}

/// One DOF of a node, as named in the files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Translation x.
    X,
    /// Translation y.
    Y,
    /// Rotation about x.
    ThetaA,
    /// Rotation about y.
    ThetaB,
}

/// A signal to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    /// Node (1-based).
    pub node: usize,
    /// DOF.
    pub direction: Direction,
    /// Quantity.
    pub quantity: Quantity,
}

impl ProbeSpec {
    /// Global DOF index (0-based).
    pub fn dof(&self) -> usize {
        DOF_PER_NODE * (self.node - 1) + self.direction as usize
    }

    /// Channel name, e.g. `node44_x_acceleration`.
    pub fn name(&self) -> String {
        let dir = serde_json::to_value(self.direction)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string));
        let q = serde_json::to_value(self.quantity)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string));
        format!(
            "node{}_{}_{}",
            self.node,
            dir.unwrap_or_default(),
            q.unwrap_or_default()
        )
    }

    /// SI unit of the probe.
    pub fn unit(&self) -> &'static str {
        let rotation = matches!(self.direction, Direction::ThetaA | Direction::ThetaB);
        match (self.quantity, rotation) {
            (Quantity::Displacement, false) => "m",
            (Quantity::Velocity, false) => "m/s",
            (Quantity::Acceleration, false) => "m/s^2",
            (Quantity::Displacement, true) => "rad",
            (Quantity::Velocity, true) => "rad/s",
            (Quantity::Acceleration, true) => "rad/s^2",
        }
    }
}

/// A rub ready for the integrator.
#[derive(Debug, Clone)]
pub struct Rub {
    /// Rotor contact node (0-based): the blade row's node.
    pub rotor_node: usize,
    /// Casing contact node (0-based).
    pub casing_node: usize,
    /// Number of blades N.
    pub blades: usize,
    /// Clearance function.
    pub clearance: Clearance,
    /// Tip offset of each blade (m; positive: closer to the casing).
    pub tip_offsets: Vec<f64>,
    /// Clearance closure over time.
    pub closure: Closure,
    /// How far the rotor's steady orbit carries the tips towards each dent
    /// (m; see `linear::radial_reach`), where known: the interference and
    /// onset below count it. Empty: not counted.
    pub dent_reach: Vec<f64>,
    /// Contact law.
    pub law: ContactLaw,
}

impl Rub {
    /// The gap blade `blade` (0-based) sees at time t (s).
    pub fn tip_gap(&self, blade: usize, t: f64) -> TipGap<'_> {
        let (closure, rate) = self.closure.at(t);
        TipGap {
            clearance: &self.clearance,
            closing: self.tip_offsets.get(blade).copied().unwrap_or(0.0) + closure,
            closing_rate: rate,
        }
    }

    /// The first time in [from, to] (s) at which the longest blade's
    /// interference is positive: the onset of the rub, if any.
    pub fn onset_time(&self, from: f64, to: f64) -> Option<f64> {
        let short = self.interference(from) - self.closure.at(from).0;
        (self
            .closure
            .first_reaching(-short + f64::MIN_POSITIVE, from))
        .filter(|t| *t <= to)
    }

    /// The longest blade's interference at time t (s) (m): how deep its tip
    /// would reach into the dent it reaches deepest, with the rotor on its
    /// steady orbit where [`Rub::dent_reach`] is known (else at rest);
    /// contact needs nothing more once it is positive.
    pub fn interference(&self, t: f64) -> f64 {
        let longest = self.tip_offsets.iter().copied().fold(0.0, f64::max);
        let reach = |k: usize| self.dent_reach.get(k).copied().unwrap_or(0.0);
        let deepest = (self.clearance.dents.iter().enumerate())
            .map(|(k, d)| d.depth + reach(k))
            .fold(0.0, f64::max);
        deepest + longest + self.closure.at(t).0 - self.clearance.nominal
    }
}

/// An unbalance ready for the integrator.
#[derive(Debug, Clone, Copy)]
pub struct Unbalance {
    /// Node (0-based).
    pub node: usize,
    /// m_d e (kg·m).
    pub moment: f64,
    /// The spool the disk turns with.
    pub spool: SpoolRef,
    /// Phase (rad).
    pub phase: f64,
}

/// A checked scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// The model.
    pub model: Model,
    /// Inner-spool speed Ω1 (rad/s); under a speed profile, Ω1 at the
    /// start of the recording (t = 0).
    pub spin: f64,
    /// Speed ratio κ (1).
    pub ratio: f64,
    /// The inner spool's speed against time; `None`: constant `spin`.
    pub profile: Option<SpeedProfile>,
    /// The outer spool's own speed against time; `None`: κ Ω1.
    pub outer_profile: Option<SpeedProfile>,
    /// Unbalances.
    pub unbalance: Vec<Unbalance>,
    /// Engine tones.
    pub tones: Vec<Tone>,
    /// Engine background sources.
    pub background: Vec<Background>,
    /// Transient forces (impacts, unbalance steps, bearing defects).
    pub transients: Vec<Transient>,
    /// Loose engine mounts (their linear stiffness in `model` is cut to
    /// the residual).
    pub loose_mounts: Vec<LooseMount>,
    /// Bowed rotors.
    pub bows: Vec<Bow>,
    /// The rub, if any.
    pub rub: Option<Rub>,
    /// Integration settings.
    pub integration: IntegrationSpec,
    /// Probes.
    pub outputs: Vec<ProbeSpec>,
    /// The file as read, for the record.
    pub file: ScenarioFile,
}

impl Scenario {
    /// Reads and checks a scenario file; its model path is relative to it.
    pub fn load(path: &Path) -> Result<Scenario, InputError> {
        let file: ScenarioFile = load_toml(path)?;
        let model = Model::for_scenario(path, file.model.as_deref())?;
        Self::check(file, model, path)
    }

    /// Checks a parsed scenario against its model; `path` names it in errors.
    pub fn check(
        file: ScenarioFile,
        mut model: Model,
        path: &Path,
    ) -> Result<Scenario, InputError> {
        let c = Checker::new(path);
        let loose_mounts = check_loose_mounts(&c, &file.loose_mounts, &mut model)?;
        model.require_grounded()?;
        let op = file.operating.clone();
        c.positive("operating.ratio", op.ratio, "κ = Ω2/Ω1")?;
        let inner = check_speeds(&c, &op)?;
        let outer = (op.outer_profile.as_ref())
            .map(|p| check_outer_speeds(&c, &op, p))
            .transpose()?;
        let mut unbalance = Vec::new();
        for (i, u) in file.unbalance.iter().enumerate() {
            let at = format!("unbalance[{i}]");
            let disk = c.named(
                &format!("{at}.disk"),
                &u.disk,
                &model.disks,
                |d| &d.name,
                "one of the disks",
            )?;
            c.non_negative(&format!("{at}.eccentricity"), u.eccentricity, "m")?;
            c.finite(&format!("{at}.phase_deg"), u.phase_deg)?;
            let spool = SpoolRef::of_node(&model, disk.node)
                .ok_or_else(|| c.fail(&format!("{at}.disk"), &u.disk, "a disk on a rotor"))?;
            unbalance.push(Unbalance {
                node: disk.node,
                moment: disk.mass * u.eccentricity,
                spool,
                phase: u.phase_deg.to_radians(),
            });
        }
        let rub = file
            .rub
            .as_ref()
            .map(|r| check_rub(&c, r, &model))
            .transpose()?;
        let g = &file.integration;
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
        if let Some(dt) = g.time_step {
            c.positive("integration.time_step", dt, "s")?;
        }
        if let Some(f) = g.basis_cutoff_hz {
            c.positive("integration.basis_cutoff_hz", f, "Hz")?;
        }
        if let SchemeSpec::GeneralizedAlpha { rho_infinity } = g.scheme {
            c.within(
                "integration.scheme.rho_infinity",
                rho_infinity,
                0.0,
                1.0,
                "0 to 1 (the spectral radius at ωΔt → ∞)",
            )?;
        }
        let tones = check_tones(&c, &file.tones, &model, op.ratio)?;
        let background = check_background(&c, &file.background, &model, 0.5 * g.output_rate_hz)?;
        let bows = check_bows(&c, &file.bows, &model)?;
        let transients = check_transients(
            &c,
            &file.impacts,
            &file.unbalance_steps,
            &file.bearing_defects,
            &model,
        )?;
        let outputs = if file.outputs.is_empty() {
            default_probes(rub.as_ref())
        } else {
            file.outputs.clone()
        };
        for (i, p) in outputs.iter().enumerate() {
            c.node(&format!("outputs[{i}].node"), p.node, model.node_count())?;
        }
        let scenario = Scenario {
            name: file.name.clone(),
            spin: inner.speed(0.0),
            ratio: op.ratio,
            profile: (!inner.is_constant()).then_some(inner),
            outer_profile: outer,
            unbalance,
            tones,
            background,
            transients,
            loose_mounts,
            bows,
            rub,
            integration: g.clone(),
            outputs,
            model,
            file,
        };
        check_work(&c, &scenario)?;
        if !scenario.speeds().is_constant() {
            check_profile_run(&c, &scenario)?;
        }
        Ok(scenario)
    }
}

/// The inner speed profile of `[operating]`: constant `speed_rpm`, or its
/// `profile` (which needs `speed_rpm` only as a drift's set point).
fn check_speeds(c: &Checker, op: &OperatingSpec) -> Result<SpeedProfile, InputError> {
    let needs_set_point = !matches!(
        op.profile,
        Some(ProfileSpec::Ramp { .. } | ProfileSpec::Table { .. })
    );
    let set_rpm = match op.speed_rpm {
        Some(rpm) => {
            c.positive("operating.speed_rpm", rpm, "rpm")?;
            rpm
        }
        None if needs_set_point => {
            return Err(c.fail(
                "operating.speed_rpm",
                "(missing)",
                "a speed > 0 (rpm): required without a ramp or table operating.profile",
            ));
        }
        None => 0.0,
    };
    match &op.profile {
        None => Ok(SpeedProfile::Constant(crate::units::rad_per_s_from_rpm(
            set_rpm,
        ))),
        Some(p) => check_profile(c, "operating.profile", p, set_rpm),
    }
}

/// The outer spool's own profile (`operating.outer_profile`): a drift
/// varies around κ × `speed_rpm`.
fn check_outer_speeds(
    c: &Checker,
    op: &OperatingSpec,
    spec: &ProfileSpec,
) -> Result<SpeedProfile, InputError> {
    let set_rpm = match (spec, op.speed_rpm) {
        (ProfileSpec::Drift { .. }, None) => {
            return Err(c.fail(
                "operating.speed_rpm",
                "(missing)",
                "a speed > 0 (rpm): an outer_profile drift varies around ratio × speed_rpm",
            ));
        }
        (_, rpm) => op.ratio * rpm.unwrap_or(0.0),
    };
    check_profile(c, "operating.outer_profile", spec, set_rpm)
}

/// What a run under a changing speed needs beyond a constant one: a step
/// that resolves the acceleration of each spool (its speed may change by
/// at most the mode tolerance of its top speed per step).
fn check_profile_run(c: &Checker, s: &Scenario) -> Result<(), InputError> {
    let tolerance = s.integration.speed_tolerance();
    c.within(
        "integration.speed_tolerance",
        tolerance,
        1e-6,
        0.1,
        "1e-6 to 0.1 (fraction of the top speed)",
    )?;
    let plan = super::StepPlan::for_scenario(s, 0.0);
    let speeds = s.speeds();
    for (profile, field) in
        (speeds.independent().into_iter()).zip(["operating.profile", "operating.outer_profile"])
    {
        check_acceleration(c, &plan, tolerance, profile, field)?;
    }
    Ok(())
}

/// One spool's `profile` (the file's `field`) against the step of `plan`
/// at speed `tolerance` (fraction of its top speed).
fn check_acceleration(
    c: &Checker,
    plan: &super::StepPlan,
    tolerance: f64,
    profile: &SpeedProfile,
    field: &str,
) -> Result<(), InputError> {
    let end = plan.start + plan.steps as f64 * plan.time_step;
    let (_, top) = profile.range(plan.start, end);
    let change = profile.max_acceleration() * plan.time_step;
    let limit = tolerance * top;
    if change > limit {
        return Err(c.fail(
            field,
            &format!(
                "a speed change of {change:.3e} rad/s in one {:.3e} s step",
                plan.time_step
            ),
            &format!(
                "at most {limit:.3e} rad/s per step (integration.speed_tolerance = \
                 {tolerance} × the top speed): a slower acceleration or a shorter \
                 integration.time_step"
            ),
        ));
    }
    Ok(())
}

/// Refuses a run beyond the step and memory limits before anything is
/// simulated (cheap: called for every dataset draw too).
fn check_work(c: &Checker, s: &Scenario) -> Result<(), InputError> {
    let plan = super::StepPlan::for_scenario(s, 0.0);
    let limit =
        |e: crate::limits::LimitError| c.fail("integration", "the time grid", &e.to_string());
    let steps = plan.steps as f64;
    MAX_STEPS
        .check_f64("the run (settle + duration at the internal step)", steps)
        .map_err(limit)?;
    let series = (s.outputs.len() + 2) as f64;
    MAX_RUN_SAMPLES
        .check_f64("the run's outputs at the internal rate", steps * series)
        .map_err(limit)?;
    if let Some(blades) = s.rub.as_ref().map(|r| r.blades) {
        MAX_BLADES
            .check("the rub", blades as u64)
            .map_err(|e| c.fail("rub.blade_row", "its blade count", &e.to_string()))?;
    }
    Ok(())
}

impl Scenario {
    /// Both spools' speeds against time: the `profile` (or the constant
    /// `spin`), the outer spool on its `outer_profile` or at κ = `ratio`
    /// times the inner.
    pub fn speeds(&self) -> SpoolSpeeds {
        let inner = (self.profile.clone()).unwrap_or(SpeedProfile::Constant(self.spin));
        match &self.outer_profile {
            Some(outer) => SpoolSpeeds::free(inner, outer.clone()),
            None => SpoolSpeeds::at_ratio(inner, self.ratio),
        }
    }

    /// Checks that the output resampling filter can be designed for the
    /// run's internal step (a step far finer than the output period needs
    /// more taps than the filter allows). Designing it costs milliseconds,
    /// so this is for a single run before it starts; a dataset checks its
    /// finest step once on load instead.
    pub fn check_resampling(&self, path: &Path) -> Result<(), InputError> {
        let plan = super::StepPlan::for_scenario(self, 0.0);
        super::output::output_decimator(self.integration.output_rate_hz, plan.oversampling)
            .map(drop)
            .map_err(|e| Checker::new(path).fail("integration", "the time grid", &e.to_string()))
    }
}

fn check_rub(c: &Checker, r: &RubSpec, model: &Model) -> Result<Rub, InputError> {
    let row = c.named(
        "rub.blade_row",
        &r.blade_row,
        &model.blade_rows,
        |b| &b.name,
        "one of the blade rows",
    )?;
    let casing_node = c.node("rub.casing_node", r.casing_node, model.node_count())?;
    if model.component_of(casing_node).spool.is_some() {
        return Err(c.fail(
            "rub.casing_node",
            &r.casing_node.to_string(),
            "a node of a static (non-rotating) component",
        ));
    }
    c.positive("rub.clearance", r.clearance, "m")?;
    c.positive("rub.stiffness", r.stiffness, "N/m^1.5")?;
    c.within(
        "rub.restitution",
        r.restitution,
        f64::MIN_POSITIVE,
        1.0,
        "0 < ce ≤ 1",
    )?;
    c.non_negative("rub.friction", r.friction, "dimensionless")?;
    c.positive("rub.min_impact_velocity", r.min_impact_velocity, "m/s")?;
    if r.dents.is_empty() {
        return Err(c.fail("rub.dents", "[]", "at least one dent"));
    }
    let mut dents = Vec::new();
    for (i, d) in r.dents.iter().enumerate() {
        let at = format!("rub.dents[{i}]");
        c.finite(&format!("{at}.centre_deg"), d.centre_deg)?;
        c.within(
            &format!("{at}.half_width_deg"),
            d.half_width_deg,
            f64::MIN_POSITIVE,
            180.0,
            "0 < β ≤ 180 (degrees)",
        )?;
        c.non_negative(&format!("{at}.depth"), d.depth, "m")?;
        dents.push(Dent {
            centre: d.centre_deg.to_radians(),
            half_width: d.half_width_deg.to_radians(),
            depth: d.depth,
            profile: d.profile,
        });
    }
    if r.tip_offsets.len() > row.count {
        return Err(c.fail(
            "rub.tip_offsets",
            &format!("{} offsets", r.tip_offsets.len()),
            &format!(
                "at most one per blade ({} blades in {})",
                row.count, row.name
            ),
        ));
    }
    for (i, o) in r.tip_offsets.iter().enumerate() {
        c.within(
            &format!("rub.tip_offsets[{i}]"),
            *o,
            -r.clearance,
            r.clearance,
            "|offset| ≤ rub.clearance (m)",
        )?;
    }
    let closure = check_closure(c, &r.closure, r.clearance)?;
    Ok(Rub {
        rotor_node: row.node,
        casing_node,
        blades: row.count,
        tip_offsets: r.tip_offsets.clone(),
        closure,
        dent_reach: Vec::new(),
        clearance: Clearance {
            nominal: r.clearance,
            dents,
        },
        law: ContactLaw {
            stiffness: r.stiffness,
            restitution: r.restitution,
            friction: r.friction,
            min_impact_velocity: r.min_impact_velocity,
            damping_rate: r.damping_rate,
        },
    })
}

/// Checks `rub.closure`: times finite and strictly increasing, closures
/// finite and within ±D.
fn check_closure(c: &Checker, points: &[[f64; 2]], clearance: f64) -> Result<Closure, InputError> {
    for (i, [t, v]) in points.iter().enumerate() {
        c.finite(&format!("rub.closure[{i}][0]"), *t)?;
        c.within(
            &format!("rub.closure[{i}][1]"),
            *v,
            -clearance,
            clearance,
            "|closure| ≤ rub.clearance (m)",
        )?;
        if i > 0 && *t <= points[i - 1][0] {
            return Err(c.fail(
                &format!("rub.closure[{i}][0]"),
                &t.to_string(),
                &format!(
                    "a time after the previous point's ({} s): the closure cannot end before it starts",
                    points[i - 1][0]
                ),
            ));
        }
    }
    Ok(Closure::new(points.iter().map(|[t, v]| (*t, *v)).collect()))
}

/// Casing acceleration and rotor displacement at the rub (or the paper's
/// nodes 44 and 4 for a healthy run).
fn default_probes(rub: Option<&Rub>) -> Vec<ProbeSpec> {
    let (casing, rotor) = rub.map_or((44, 4), |r| (r.casing_node + 1, r.rotor_node + 1));
    let probe = |node, direction, quantity| ProbeSpec {
        node,
        direction,
        quantity,
    };
    vec![
        probe(casing, Direction::X, Quantity::Acceleration),
        probe(casing, Direction::Y, Quantity::Acceleration),
        probe(rotor, Direction::X, Quantity::Displacement),
        probe(rotor, Direction::Y, Quantity::Displacement),
    ]
}
