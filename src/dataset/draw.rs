//! One concrete run of a dataset scenario: (file, index) → class, every
//! sampled parameter and a simulation scenario.
//!
//! Recording `index` belongs to engine build `index / recordings_per_build`.
//! The build's streams draw what an engine build fixes: its nominal
//! operating point, unbalance, tones, sensors (transducer, mount, noise
//! density) and tachometers. The recording's own streams draw its operating
//! point around the build's, its engine background (level and
//! realisation), its class and fault, and its sensor noise, so no two
//! recordings share their clean signals.

use std::collections::BTreeMap;

use rand::RngExt;
use rand::rngs::StdRng;

use super::confusers::Confuser;
use super::engine;
use super::param::Param;
use super::scenario::{CHAIN_RATE_FACTOR, DatasetScenario, Orientation, RubDraw, SensorPlacement};
use super::seeds::{Stream, rng, seed};
use crate::input::InputError;
use crate::sim::Scenario;
use crate::sim::scenario::{
    DentSpec, Direction, IntegrationSpec, OperatingSpec, ProbeSpec, Quantity, RubSpec,
    ScenarioFile, UnbalanceSpec,
};
use crate::sim::speed::ProfileSpec;

/// Health class of a recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// No fault.
    Healthy,
    /// Rub at one casing dent.
    RubSinglePoint,
    /// Rub at several dents.
    RubMultiPoint,
    /// A fault that looks like rub.
    Confuser(Confuser),
}

impl Class {
    /// The label string.
    pub fn name(self) -> &'static str {
        match self {
            Class::Healthy => "healthy",
            Class::RubSinglePoint => "rub_single_point",
            Class::RubMultiPoint => "rub_multi_point",
            Class::Confuser(c) => c.name(),
        }
    }

    /// Whether blades rub the casing in this class.
    pub fn is_rub(self) -> bool {
        matches!(self, Class::RubSinglePoint | Class::RubMultiPoint)
    }
}

/// A drawn recording.
#[derive(Debug, Clone)]
pub struct Draw {
    /// Recording index in the dataset.
    pub index: u64,
    /// Engine build (group) it belongs to.
    pub build: u64,
    /// Health class.
    pub class: Class,
    /// Which fault draw this is: 0 first, k ≥ 1 the k-th redraw.
    pub fault_draw: u64,
    /// Every sampled parameter, flat, units in the names.
    pub parameters: BTreeMap<String, String>,
    /// The simulation scenario.
    pub scenario: Scenario,
    /// Seed of each sensor channel's sensitivity, per build.
    pub sensor_seeds: Vec<u64>,
    /// Seed of each sensor channel's noise, per recording.
    pub noise_seeds: Vec<u64>,
    /// Seed of the inner and outer tachometers, per build.
    pub tach_seeds: [u64; 2],
    /// The sensor chains, with drawn noise densities applied.
    pub chains: Vec<crate::sensor::SensorSpec>,
    /// Target incursion of each dent (m) when the scenario draws
    /// `rub.incursion_m`: the recorder sets the dents' depths to reach it.
    pub incursion_targets: Vec<f64>,
}

/// Value of a parameter that does not apply to a recording's class (e.g.
/// the rub stiffness of a healthy one): every recording carries the same
/// parameter keys, so their number and names never tell the class.
pub const NOT_APPLICABLE: &str = "none";

/// A recording's speed drift (`percent` and `bandwidth`, named
/// `operating.{prefix}drift_percent` and `…_bandwidth_hz`), from its
/// operating stream: `None` (and no parameter) when the scenario holds the
/// speed constant (a fixed 0 %), `None` for a drawn 0 %, else a drift
/// profile with its own seed.
fn drift(
    (prefix, percent, bandwidth): (&str, &Param, &Param),
    op: &mut StdRng,
    put: &mut impl FnMut(&str, f64) -> f64,
) -> Option<ProfileSpec> {
    if *percent == Param::Fixed(0.0) {
        return None;
    }
    let percent = put(
        &format!("operating.{prefix}drift_percent"),
        percent.draw(op),
    );
    let bandwidth_hz = put(
        &format!("operating.{prefix}drift_bandwidth_hz"),
        bandwidth.draw(op),
    );
    let seed: u64 = op.random();
    (percent > 0.0).then_some(ProfileSpec::Drift {
        percent,
        bandwidth_hz,
        seed,
    })
}

/// Draws recording `index` of a dataset scenario (its first fault draw).
pub fn draw(d: &DatasetScenario, index: u64) -> Result<Draw, InputError> {
    draw_attempt(d, index, 0)
}

/// Draws recording `index` with fault draw `fault_draw` (0 first): the
/// build, class, operating point, background and noise stay, only the
/// fault parameters change.
pub fn draw_attempt(d: &DatasetScenario, index: u64, fault_draw: u64) -> Result<Draw, InputError> {
    let f = &d.file;
    let build = index / f.recordings_per_build;
    let mut params = BTreeMap::new();
    let mut put = |k: &str, v: f64| {
        params.insert(k.to_string(), format!("{v}"));
        v
    };
    let mut b = rng(f.seed, Stream::Build, build);
    let build_speed = put(
        "operating.build_speed_rpm",
        f.operating.speed_rpm.draw(&mut b),
    );
    let build_ratio = put("operating.build_ratio", f.operating.ratio.draw(&mut b));
    let unbalance: Vec<UnbalanceSpec> = f
        .unbalance
        .iter()
        .map(|u| UnbalanceSpec {
            disk: u.disk.clone(),
            eccentricity: put(
                &format!("unbalance.{}.eccentricity_m", u.disk),
                u.eccentricity.draw(&mut b),
            ),
            phase_deg: put(
                &format!("unbalance.{}.phase_deg", u.disk),
                u.phase_deg.draw(&mut b),
            ),
        })
        .collect();
    let mut op = rng(f.seed, Stream::Operating, index);
    let speed_rpm = put(
        "operating.speed_rpm",
        build_speed * (1.0 + f.operating.speed_variation.draw(&mut op)),
    );
    let ratio = put(
        "operating.ratio",
        build_ratio * (1.0 + f.operating.ratio_variation.draw(&mut op)),
    );
    // The inner spool's drift, then the outer's own, in this order.
    let [profile, outer_profile] = (f.operating.drifts()).map(|d| drift(d, &mut op, &mut put));
    let chains = (f.sensors.iter().enumerate())
        .map(|(k, s)| sensor_chain(f.seed, build, k as u64, s, &mut params))
        .collect();
    let tones = engine::draw_tones(
        &f.engine,
        &d.model,
        &mut rng(f.seed, Stream::Engine, build),
        &mut params,
    );
    let background = engine::draw_background(
        &f.engine,
        &mut rng(f.seed, Stream::Background, index),
        &mut params,
    );
    let class = draw_class(f, index);
    let offsets = tip_offsets(d, build, &mut params);
    let mut fault = match fault_draw {
        0 => rng(f.seed, Stream::Fault, index),
        k => rng(f.seed, Stream::FaultRedraw(k), index),
    };
    let (rub, incursion_targets) = if class.is_rub() {
        let (spec, targets) = draw_rub(&f.rub, class, offsets, &mut fault, &mut params);
        (Some(spec), targets)
    } else {
        (None, Vec::new())
    };
    let g = &f.integration;
    let chain_step = 1.0 / (CHAIN_RATE_FACTOR * g.output_rate_hz);
    let mut file = ScenarioFile {
        name: format!("{}_{index:06}", f.name),
        model: None,
        operating: OperatingSpec {
            speed_rpm: Some(speed_rpm),
            ratio,
            profile,
            outer_profile,
        },
        unbalance,
        tones,
        background,
        impacts: Vec::new(),
        unbalance_steps: Vec::new(),
        bearing_defects: Vec::new(),
        loose_mounts: Vec::new(),
        bows: Vec::new(),
        rub,
        integration: IntegrationSpec {
            steps_per_dent: g.steps_per_dent,
            time_step: Some(chain_step),
            settle: g.settle,
            duration: g.duration,
            output_rate_hz: g.output_rate_hz,
            basis_cutoff_hz: None,
            max_rms_growth: g.max_rms_growth,
            speed_tolerance: None,
            initial_state: Default::default(),
            scheme: Default::default(),
        },
        outputs: probes(d),
    };
    if let Class::Confuser(c) = class {
        c.draw(&f.confusers, &mut file, &mut fault, &mut params);
    }
    for key in fault_keys(f) {
        params
            .entry(key)
            .or_insert_with(|| NOT_APPLICABLE.to_string());
    }
    let mut scenario = Scenario::check(file, d.model.clone(), &d.path)?;
    if let Some(rb) = scenario.rub.as_mut() {
        if let Some(n) = f.rub.blades {
            rb.blades = n;
        }
        // The dent rule may ask for a finer step than the chain's: take an
        // integer fraction of it, so the run decimates to the chain's rate.
        if let Some(beta) = rb.clearance.narrowest_half_width() {
            let dent_step = 2.0 * beta / scenario.spin / g.steps_per_dent as f64;
            let fraction = (chain_step / dent_step).ceil().max(1.0);
            scenario.integration.time_step = Some(chain_step / fraction);
        }
    }
    // The blade count is recorded for every class: a healthy engine has
    // its blades too, and features need N to look for N·f1.
    params.insert("rub.blades".into(), blade_count(d).to_string());
    Ok(Draw {
        index,
        build,
        class,
        fault_draw,
        parameters: params,
        scenario,
        sensor_seeds: (0..f.sensors.len() as u64)
            .map(|k| seed(f.seed, Stream::Sensor(k), build))
            .collect(),
        noise_seeds: (0..f.sensors.len() as u64)
            .map(|k| seed(f.seed, Stream::Noise(k), index))
            .collect(),
        tach_seeds: [0, 1].map(|k| seed(f.seed, Stream::Tach(k), build)),
        chains,
        incursion_targets,
    })
}

/// N of the rubbing blade row: the scenario's override or the model's.
pub fn blade_count(d: &DatasetScenario) -> usize {
    let model_blades = (d.model.blade_rows.iter())
        .find(|b| b.name == d.file.rub.blade_row)
        .map_or(0, |b| b.count);
    d.file.rub.blades.unwrap_or(model_blades)
}

/// Sensor `k`'s chain for `build`: its transducer and mount variation and
/// its noise density, drawn from the sensor's own stream.
fn sensor_chain(
    dataset_seed: u64,
    build: u64,
    k: u64,
    s: &SensorPlacement,
    params: &mut BTreeMap<String, String>,
) -> crate::sensor::SensorSpec {
    let mut r = rng(dataset_seed, Stream::Mounting(k), build);
    let mut chain = s.variation.apply(&s.name, &s.chain, &mut r, params);
    if let Some(density) = &s.noise_density_ug_per_rthz {
        let v = density.draw(&mut r);
        params.insert(
            format!("sensor.{}.noise_density_ug_per_rthz", s.name),
            format!("{v}"),
        );
        chain.noise = Some(crate::sensor::NoiseSpec {
            density_ug_per_rthz: Some(v),
            snr_db: None,
            ..chain.noise.unwrap_or_default()
        });
    }
    chain
}

/// The fault of a rub class, every value recorded in `params`, with the
/// build's blade tip offsets; the dents' incursion targets when the
/// scenario draws them (their depths are set by the recorder).
fn draw_rub(
    r: &RubDraw,
    class: Class,
    tip_offsets: Vec<f64>,
    fault: &mut StdRng,
    params: &mut BTreeMap<String, String>,
) -> (RubSpec, Vec<f64>) {
    let mut put = |k: &str, v: f64| {
        params.insert(k.to_string(), format!("{v}"));
        v
    };
    let clearance = put("rub.clearance_m", r.clearance.draw(fault));
    let count = match class {
        Class::RubMultiPoint => put("rub.dents", r.multi_point_dents.draw(fault).round()) as usize,
        _ => put("rub.dents", 1.0) as usize,
    };
    let stiffness = put("rub.stiffness_n_per_m1.5", r.stiffness.draw(fault));
    let restitution = put("rub.restitution", r.restitution.draw(fault));
    let friction = put("rub.friction", r.friction.draw(fault));
    let mut targets = Vec::new();
    let dents = (0..count)
        .map(|k| {
            let centre_deg = put(
                &format!("rub.dent{k}.centre_deg"),
                r.dent_centre_deg.draw(fault),
            );
            let half_width_deg = put(
                &format!("rub.dent{k}.half_width_deg"),
                r.dent_half_width_deg.draw(fault),
            );
            let depth = match (&r.dent_depth_ratio, &r.incursion_m) {
                (Some(ratio), _) => {
                    clearance * put(&format!("rub.dent{k}.depth_ratio"), ratio.draw(fault))
                }
                (None, Some(incursion)) => {
                    targets.push(put(
                        &format!("rub.dent{k}.incursion_m"),
                        incursion.draw(fault),
                    ));
                    clearance // until the recorder sets it
                }
                (None, None) => unreachable!("checked: one of the two"),
            };
            DentSpec {
                centre_deg,
                half_width_deg,
                depth,
                profile: r.dent_profile,
            }
        })
        .collect();
    let closure = r
        .closure
        .as_ref()
        .map_or_else(Vec::new, |k| draw_closure(k, fault, &mut put));
    let spec = RubSpec {
        blade_row: r.blade_row.clone(),
        casing_node: r.casing_node,
        clearance,
        stiffness,
        restitution,
        friction,
        min_impact_velocity: 0.01,
        damping_rate: Default::default(),
        dents,
        tip_offsets,
        closure,
    };
    (spec, targets)
}

/// A clearance closure event: none (kind 0), a ramp (1) or a pulse (2);
/// its points as `rub.closure`.
fn draw_closure(
    k: &super::scenario::ClosureDraw,
    fault: &mut StdRng,
    put: &mut impl FnMut(&str, f64) -> f64,
) -> Vec<[f64; 2]> {
    let u = rand::RngExt::random::<f64>(fault) * (k.none + k.ramp + k.pulse);
    let kind = if u < k.none {
        0.0
    } else if u < k.none + k.ramp {
        1.0
    } else {
        2.0
    };
    put("rub.closure.kind", kind);
    if kind == 0.0 {
        return Vec::new();
    }
    let start = put("rub.closure.start_s", k.start_s.draw(fault));
    let duration = put("rub.closure.duration_s", k.duration_s.draw(fault));
    let depth = put("rub.closure.depth_m", k.depth_m.draw(fault));
    if kind == 1.0 {
        vec![[start, 0.0], [start + duration, depth]]
    } else {
        vec![
            [start, 0.0],
            [start + 0.5 * duration, depth],
            [start + duration, 0.0],
        ]
    }
}

/// Every fault parameter key any recording of `f` can carry.
fn fault_keys(f: &super::scenario::DatasetFile) -> Vec<String> {
    let dents = if f.classes.rub_multi_point > 0.0 {
        f.rub.multi_point_dents.largest().round().max(1.0) as usize
    } else {
        1
    };
    let mut keys: Vec<String> = [
        "rub.clearance_m",
        "rub.dents",
        "rub.stiffness_n_per_m1.5",
        "rub.restitution",
        "rub.friction",
    ]
    .map(String::from)
    .into();
    let per_dent: &[&str] = if f.rub.incursion_m.is_some() {
        &["centre_deg", "half_width_deg", "incursion_m", "depth_m"]
    } else {
        &["centre_deg", "half_width_deg", "depth_ratio"]
    };
    for k in 0..dents {
        for what in per_dent {
            keys.push(format!("rub.dent{k}.{what}"));
        }
    }
    if f.rub.closure.is_some() {
        for what in ["kind", "start_s", "duration_s", "depth_m"] {
            keys.push(format!("rub.closure.{what}"));
        }
    }
    for c in Confuser::ALL.iter().filter(|c| c.configured(&f.confusers)) {
        keys.extend(c.keys());
    }
    keys
}

/// The build's blade tip offsets (m), one per blade, recorded as
/// `rotor.blade<k>.tip_offset_m` (k from 1): the blades are there in
/// every class. Empty without `rub.blade_tip_offset_m`.
fn tip_offsets(d: &DatasetScenario, build: u64, params: &mut BTreeMap<String, String>) -> Vec<f64> {
    let Some(p) = &d.file.rub.blade_tip_offset_m else {
        return Vec::new();
    };
    let mut r = rng(d.file.seed, Stream::Blades, build);
    (1..=blade_count(d))
        .map(|k| {
            let v = p.draw(&mut r);
            params.insert(format!("rotor.blade{k}.tip_offset_m"), format!("{v}"));
            v
        })
        .collect()
}

fn draw_class(f: &super::scenario::DatasetFile, index: u64) -> Class {
    let weights = f.classes.all();
    let mut u = rand::RngExt::random::<f64>(&mut rng(f.seed, Stream::Class, index))
        * weights.iter().sum::<f64>();
    let classes = [Class::Healthy, Class::RubSinglePoint, Class::RubMultiPoint]
        .into_iter()
        .chain(Confuser::ALL.map(Class::Confuser));
    let mut last = Class::Healthy;
    for (class, w) in classes.zip(weights) {
        if w > 0.0 {
            last = class;
            if u < w {
                return class;
            }
        }
        u -= w;
    }
    last
}

/// x and y acceleration of every sensor node (a radial sensor is their
/// projection).
fn probes(d: &DatasetScenario) -> Vec<ProbeSpec> {
    let mut out: Vec<ProbeSpec> = Vec::new();
    for s in &d.file.sensors {
        let dirs: &[Direction] = match s.orientation {
            Orientation::X => &[Direction::X],
            Orientation::Y => &[Direction::Y],
            Orientation::RadialDeg(_) => &[Direction::X, Direction::Y],
        };
        for &direction in dirs {
            let p = ProbeSpec {
                node: s.node,
                direction,
                quantity: Quantity::Acceleration,
            };
            if !out.contains(&p) {
                out.push(p);
            }
        }
    }
    out
}
