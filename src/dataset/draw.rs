//! One concrete run of a dataset scenario: (file, index) → class, every
//! sampled parameter and a simulation scenario.
//!
//! Recording `index` belongs to engine build `index / recordings_per_build`.
//! The build's stream draws the nuisance (speeds, unbalance; sensors and
//! tachometers are seeded per build too), so every recording of a build
//! differs only by its class and fault parameters, drawn from streams of
//! the recording's own index, and by its sensor noise (its own stream too,
//! so no two recordings are copies).

use std::collections::BTreeMap;

use serde::Serialize;

use super::scenario::{DatasetScenario, Orientation};
use super::seeds::{Stream, rng, seed};
use crate::input::InputError;
use crate::sim::Scenario;
use crate::sim::scenario::{
    DentSpec, Direction, IntegrationSpec, OperatingSpec, ProbeSpec, Quantity, RubSpec,
    ScenarioFile, UnbalanceSpec,
};

/// Health class of a recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Class {
    /// No contact.
    Healthy,
    /// One casing dent.
    RubSinglePoint,
    /// Several dents.
    RubMultiPoint,
}

impl Class {
    /// The label string.
    pub fn name(self) -> &'static str {
        match self {
            Class::Healthy => "healthy",
            Class::RubSinglePoint => "rub_single_point",
            Class::RubMultiPoint => "rub_multi_point",
        }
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
}

/// Draws recording `index` of a dataset scenario (its first fault draw).
pub fn draw(d: &DatasetScenario, index: u64) -> Result<Draw, InputError> {
    draw_attempt(d, index, 0)
}

/// Draws recording `index` with fault draw `fault_draw` (0 first): the
/// build, class and noise stay, only the fault parameters change.
pub fn draw_attempt(d: &DatasetScenario, index: u64, fault_draw: u64) -> Result<Draw, InputError> {
    let f = &d.file;
    let build = index / f.recordings_per_build;
    let mut params = BTreeMap::new();
    let mut put = |k: &str, v: f64| {
        params.insert(k.to_string(), format!("{v}"));
        v
    };
    let mut b = rng(f.seed, Stream::Build, build);
    let speed_rpm = put("operating.speed_rpm", f.operating.speed_rpm.draw(&mut b));
    let ratio = put("operating.ratio", f.operating.ratio.draw(&mut b));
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

    let chains = f
        .sensors
        .iter()
        .map(|s| {
            let mut chain = s.chain.clone();
            if let Some(density) = &s.noise_density_ug_per_rthz {
                let v = put(
                    &format!("sensor.{}.noise_density_ug_per_rthz", s.name),
                    density.draw(&mut b),
                );
                chain.noise = Some(crate::sensor::NoiseSpec {
                    density_ug_per_rthz: Some(v),
                    snr_db: None,
                    ..chain.noise.unwrap_or_default()
                });
            }
            chain
        })
        .collect();
    let class = draw_class(f, index);
    let mut fault = match fault_draw {
        0 => rng(f.seed, Stream::Fault, index),
        k => rng(f.seed, Stream::FaultRedraw(k), index),
    };
    let r = &f.rub;
    let rub = match class {
        Class::Healthy => None,
        Class::RubSinglePoint | Class::RubMultiPoint => {
            let clearance = put("rub.clearance_m", r.clearance.draw(&mut fault));
            let count = match class {
                Class::RubMultiPoint => {
                    put("rub.dents", r.multi_point_dents.draw(&mut fault).round()) as usize
                }
                _ => put("rub.dents", 1.0) as usize,
            };
            let stiffness = put("rub.stiffness_n_per_m1.5", r.stiffness.draw(&mut fault));
            let restitution = put("rub.restitution", r.restitution.draw(&mut fault));
            let friction = put("rub.friction", r.friction.draw(&mut fault));
            let dents = (0..count)
                .map(|k| DentSpec {
                    centre_deg: put(
                        &format!("rub.dent{k}.centre_deg"),
                        r.dent_centre_deg.draw(&mut fault),
                    ),
                    half_width_deg: put(
                        &format!("rub.dent{k}.half_width_deg"),
                        r.dent_half_width_deg.draw(&mut fault),
                    ),
                    depth: clearance
                        * put(
                            &format!("rub.dent{k}.depth_ratio"),
                            r.dent_depth_ratio.draw(&mut fault),
                        ),
                    profile: r.dent_profile,
                })
                .collect();
            Some(RubSpec {
                blade_row: r.blade_row.clone(),
                casing_node: r.casing_node,
                clearance,
                stiffness,
                restitution,
                friction,
                min_impact_velocity: 0.01,
                dents,
            })
        }
    };
    let g = &f.integration;
    let file = ScenarioFile {
        name: format!("{}_{index:06}", f.name),
        model: None,
        operating: OperatingSpec { speed_rpm, ratio },
        unbalance,
        tones: Vec::new(),
        background: Vec::new(),
        rub,
        integration: IntegrationSpec {
            steps_per_dent: g.steps_per_dent,
            // At least 4 internal steps per output sample in every class, so a
            // healthy and a rub draw share the sensor chain's input rate.
            time_step: Some(0.25 / g.output_rate_hz),
            settle: g.settle,
            duration: g.duration,
            output_rate_hz: g.output_rate_hz,
            basis_cutoff_hz: None,
            max_rms_growth: g.max_rms_growth,
        },
        outputs: probes(d),
    };
    let mut scenario = Scenario::check(file, d.model.clone(), &d.path)?;
    if let Some(rb) = scenario.rub.as_mut() {
        if let Some(n) = r.blades {
            rb.blades = n;
        }
        // The dent rule may ask for a finer step than the 4× floor.
        let dent_step = rb
            .clearance
            .narrowest_half_width()
            .map(|beta| 2.0 * beta / scenario.spin / g.steps_per_dent as f64);
        scenario.integration.time_step = dent_step.map(|s| s.min(0.25 / g.output_rate_hz));
    }
    // The blade count is recorded for every class: a healthy engine has
    // its blades too, and features need N to look for N·f1.
    let model_blades = d
        .model
        .blade_rows
        .iter()
        .find(|b| b.name == r.blade_row)
        .map_or(0, |b| b.count);
    params.insert(
        "rub.blades".into(),
        r.blades.unwrap_or(model_blades).to_string(),
    );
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
    })
}

fn draw_class(f: &super::scenario::DatasetFile, index: u64) -> Class {
    let w = f.classes;
    let weights = [w.healthy, w.rub_single_point, w.rub_multi_point];
    let u = rand::RngExt::random::<f64>(&mut rng(f.seed, Stream::Class, index))
        * weights.iter().sum::<f64>();
    if u < weights[0] {
        Class::Healthy
    } else if u < weights[0] + weights[1] || weights[2] == 0.0 {
        Class::RubSinglePoint
    } else {
        Class::RubMultiPoint
    }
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
