//! One draw → one labelled recording: simulate, bring every casing
//! acceleration to the sensor chains' rate and pass it through its chain,
//! add tachometers, truth and the label.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::path::Path;

use super::draw::{Class, Draw, NOT_APPLICABLE, blade_count, draw_attempt};
use super::scenario::{CHAIN_RATE_FACTOR, DatasetScenario, Orientation};
use super::severity::Severity;
use crate::modal::ReducedSystem;
use crate::record::{
    DEFAULT_START_TIME_NS, Recording, RubEvent, RubState, Signal, SpeedSeries, TachTrain,
    WriteOptions,
};
use crate::sensor::tach::tach_pulses_from_angle;
use crate::sensor::{Acquired, acquire_seeded, tach_pulses};
use crate::sim::excitation::SpoolRef;
use crate::sim::linear::radial_reach;
use crate::sim::output::output_decimator;
use crate::sim::scenario::{Direction, Quantity};
use crate::sim::{ContactEvent, RawOutput, SimError, default_basis, run_reduced};

/// Simulated time kept before the recording for the filters to settle
/// (s): 50 ms, far beyond the anti-alias filters' half-lengths (~1 ms).
const PAD_S: f64 = 0.05;
/// Sample rate of the rotor-speed series (Hz).
const SPEED_RATE_HZ: f64 = 10.0;

/// How a dataset recording is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Layout {
    /// A measured file (accelerometers, tachometers, speeds; uncompressed,
    /// so its size never tells the class) and its truth sidecar.
    Split,
    /// One file with the measured channels, the truth and the label.
    WithTruth,
}

/// A recording's accelerometers before the ADC's verdict is read.
struct Acquisition {
    accel: Vec<Signal>,
    truth: Vec<Signal>,
    clipped: Vec<usize>,
}

/// Draws, simulates and assembles recording `index`. A rub draw that is no
/// steady, valid contact — its response diverges or grows (a
/// friction-driven self-excited vibration), no blade touches, a blade
/// penetrates deeper than
/// `rub.max_penetration_ratio` × D, or a channel clips more than
/// `max_clipped_fraction` of its samples — has its fault parameters drawn
/// again from the next redraw stream, deterministically, so the dataset
/// holds steady, unclipped responses only (its fault distribution is the
/// configured one conditioned on that; the label's `fault_draw` says which
/// draw was kept). A healthy draw that clips is an error.
pub fn record(d: &DatasetScenario, index: u64) -> anyhow::Result<Recording> {
    let fs = d.file.integration.output_rate_hz;
    let pad_samples = (PAD_S * fs).round() as usize;
    let mut last = String::new();
    let draws = d.file.max_fault_draws;
    for attempt in 0..draws {
        let mut dr = draw_attempt(d, index, attempt)?;
        let reduced = default_basis(&dr.scenario)?;
        set_dent_depths(&mut dr, &reduced);
        let raw = match run_reduced(&dr.scenario, &reduced, pad_samples as f64 / fs, false) {
            Err(e @ (SimError::SelfExcited { .. } | SimError::BlowUp { .. }))
                if dr.class != Class::Healthy =>
            {
                last = e.to_string();
                continue;
            }
            result => result?,
        };
        if let Some(why) = too_deep(d, &dr, &raw.events).or_else(|| no_contact(&dr, &raw.events)) {
            last = why;
            continue;
        }
        let acq = acquire(d, &dr, &raw, pad_samples)?;
        match clipping(d, &acq) {
            Some(why) if dr.class == Class::Healthy => anyhow::bail!(
                "recording {index} (healthy): {why}; widen the sensors' ADC range or lower the \
                 engine background and tone levels"
            ),
            Some(why) => last = why,
            None => return assemble(d, &dr, raw, acq),
        }
    }
    anyhow::bail!(
        "recording {index}: {draws} fault draws in a row (max_fault_draws) gave no steady, \
         valid fault response (the last: {last}); narrow the rub stiffness, friction or dent \
         depth ranges, or the confuser's"
    )
}

/// Sets each dent's depth A so that the longest blade reaches its drawn
/// incursion target ε into it, counting the rotor's steady orbit towards
/// the dent (`radial_reach`), the largest tip offset and the deepest
/// clearance closure: A = D + ε − reach − offset − closure (≥ 0). Records
/// A as `rub.dent<k>.depth_m`.
fn set_dent_depths(dr: &mut Draw, reduced: &ReducedSystem) {
    if dr.incursion_targets.is_empty() {
        return;
    }
    let reach: Vec<f64> = (dr.scenario.rub.iter())
        .flat_map(|r| r.clearance.dents.iter().map(|d| d.centre))
        .map(|angle| radial_reach(&dr.scenario, reduced, angle))
        .collect();
    let Some(rub) = dr.scenario.rub.as_mut() else {
        return;
    };
    let longest = rub.tip_offsets.iter().copied().fold(0.0, f64::max);
    let closure = rub.closure.points().iter().map(|p| p.1).fold(0.0, f64::max);
    for (k, (dent, target)) in rub
        .clearance
        .dents
        .iter_mut()
        .zip(&dr.incursion_targets)
        .enumerate()
    {
        dent.depth = (rub.clearance.nominal + target - reach[k] - longest - closure).max(0.0);
        dr.parameters
            .insert(format!("rub.dent{k}.depth_m"), format!("{}", dent.depth));
    }
    rub.dent_reach = reach;
}

/// Every sensor's recorded and clean signal. The run's probes are brought
/// to the chains' rate (`CHAIN_RATE_FACTOR` × the output rate) first: a
/// rub run steps finer than a healthy one, and the chain must not show it.
fn acquire(
    d: &DatasetScenario,
    dr: &Draw,
    raw: &RawOutput,
    pad_samples: usize,
) -> anyhow::Result<Acquisition> {
    let s = &dr.scenario;
    let fs = d.file.integration.output_rate_hz;
    let n = (s.integration.duration * fs).round() as usize;
    let chain_rate = CHAIN_RATE_FACTOR * fs;
    let factor = (raw.plan.oversampling as f64 / CHAIN_RATE_FACTOR).round() as usize;
    let to_chain_rate = output_decimator(chain_rate, factor)?;
    let keep = |x: Vec<f64>| -> Vec<f32> {
        x.into_iter()
            .skip(pad_samples)
            .take(n)
            .map(|v| v as f32)
            .collect()
    };
    let probe = |node: usize, direction: Direction| -> Vec<f64> {
        let k = s
            .outputs
            .iter()
            .position(|p| {
                p.node == node && p.direction == direction && p.quantity == Quantity::Acceleration
            })
            .expect("the draw asks for every sensor's probes");
        if factor > 1 {
            to_chain_rate.process(&raw.probes[k])
        } else {
            raw.probes[k].clone()
        }
    };
    let mut out = Acquisition {
        accel: Vec::new(),
        truth: Vec::new(),
        clipped: Vec::new(),
    };
    for (k, placement) in d.file.sensors.iter().enumerate() {
        let clean: Vec<f64> = match placement.orientation {
            Orientation::X => probe(placement.node, Direction::X),
            Orientation::Y => probe(placement.node, Direction::Y),
            Orientation::RadialDeg(deg) => {
                let (c, sn) = (deg.to_radians().cos(), deg.to_radians().sin());
                let (x, y) = (
                    probe(placement.node, Direction::X),
                    probe(placement.node, Direction::Y),
                );
                x.iter().zip(&y).map(|(x, y)| c * x + sn * y).collect()
            }
        };
        let chain = &dr.chains[k];
        let acq: Acquired = acquire_seeded(
            &clean,
            chain_rate,
            chain,
            dr.sensor_seeds[k],
            dr.noise_seeds[k],
        )?;
        // The measured channel carries what the instrumentation engineer
        // knows (position, direction, the chain as specified); what was
        // drawn for this build and recording (actual resonance, mount,
        // gain, sensitivity, noise) is truth, and goes with the clean
        // signal: it differs from recording to recording and must not sit
        // in the measured file for a classifier to key on.
        let placed = [
            ("node".to_string(), placement.node.to_string()),
            (
                "orientation".to_string(),
                serde_json::to_string(&placement.orientation)?,
            ),
        ];
        let mut measured = BTreeMap::from(placed.clone());
        measured.insert("chain".into(), serde_json::to_string(&placement.chain)?);
        let mut drawn = BTreeMap::from(placed);
        drawn.insert("chain".into(), serde_json::to_string(chain)?);
        drawn.insert(
            "realisation".into(),
            serde_json::to_string(&acq.realisation)?,
        );
        out.clipped.push(at_end_codes(
            &acq.counts[pad_samples..pad_samples + n],
            chain,
        ));
        out.accel.push(Signal {
            name: placement.name.clone(),
            unit: "m/s^2".into(),
            sample_rate_hz: fs,
            samples: keep(acq.samples),
            metadata: measured,
        });
        out.truth.push(Signal {
            name: format!("{}_clean", placement.name),
            unit: "m/s^2".into(),
            sample_rate_hz: fs,
            samples: keep(acq.truth),
            metadata: drawn,
        });
    }
    Ok(out)
}

/// Samples of `counts` at either end code of the chain's ADC: the clipped
/// ones (and, rarely, one that rounded exactly onto an end code).
fn at_end_codes(counts: &[i32], chain: &crate::sensor::SensorSpec) -> usize {
    let top = (1i64 << (chain.adc.bits - 1)) - 1;
    let bottom = -(1i64 << (chain.adc.bits - 1));
    (counts.iter())
        .filter(|&&c| i64::from(c) >= top || i64::from(c) <= bottom)
        .count()
}

/// Why the acquisition clips too much, if it does.
fn clipping(d: &DatasetScenario, acq: &Acquisition) -> Option<String> {
    let limit = d.file.max_clipped_fraction;
    (acq.accel.iter().zip(&acq.clipped))
        .find(|(s, c)| **c as f64 > limit * s.samples.len() as f64)
        .map(|(s, c)| {
            format!(
                "{}: {c} of {} samples clipped, more than max_clipped_fraction = {limit}",
                s.name,
                s.samples.len()
            )
        })
}

/// The recording of a kept draw.
fn assemble(
    d: &DatasetScenario,
    dr: &Draw,
    raw: RawOutput,
    acq: Acquisition,
) -> anyhow::Result<Recording> {
    let s = &dr.scenario;
    let fs = d.file.integration.output_rate_hz;
    let pad_samples = (PAD_S * fs).round() as usize;
    let n = (s.integration.duration * fs).round() as usize;
    let mut truth = acq.truth;
    let decimator = output_decimator(fs, raw.plan.oversampling)?;
    for (axis, series) in ["x", "y"].iter().zip(&raw.rub_force) {
        truth.push(Signal {
            name: format!("rub_force_{axis}"),
            unit: "N".into(),
            sample_rate_hz: fs,
            samples: (decimator.process(series).into_iter())
                .skip(pad_samples)
                .take(n)
                .map(|v| v as f32)
                .collect(),
            metadata: BTreeMap::from([(
                "meaning".into(),
                "total blade-casing force on the rotor".into(),
            )]),
        });
    }
    let duration = s.integration.duration;
    let spools = [
        ("lp", SpoolRef::Inner, s.spin * 60.0 / TAU),
        ("hp", SpoolRef::Outer, s.ratio * s.spin * 60.0 / TAU),
    ];
    let spool_speeds = s.speeds();
    // A constant speed keeps its closed form (the bytes of every existing
    // dataset); a profile's pulses come from its integrated angle.
    let tach = spools
        .iter()
        .zip(dr.tach_seeds)
        .map(|((name, spool, rpm), seed)| {
            let profile = spool_speeds.of(*spool);
            let pulse_times_s = if spool_speeds.is_constant() {
                tach_pulses(*rpm, duration, &d.file.tach, seed)?
            } else {
                tach_pulses_from_angle(|t| profile.angle(t), duration, &d.file.tach, seed)?
            };
            Ok(TachTrain {
                spool: name.to_string(),
                pulse_times_s,
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let speed_samples = (duration * SPEED_RATE_HZ).round() as usize;
    let speeds = spools
        .iter()
        .map(|(name, spool, _)| SpeedSeries {
            spool: name.to_string(),
            sample_rate_hz: SPEED_RATE_HZ,
            rpm: spool_speeds
                .of(*spool)
                .rpm_samples(SPEED_RATE_HZ, speed_samples),
        })
        .collect();
    let state = contact_state(&raw.events, fs, n);
    let mut label = label(dr, &raw.events, &state);
    for (signal, clipped) in acq.accel.iter().zip(&acq.clipped) {
        label.insert(
            format!("clipped_samples.{}", signal.name),
            clipped.to_string(),
        );
    }
    label.insert(
        "clipped_samples".into(),
        acq.clipped.iter().sum::<usize>().to_string(),
    );
    let mut parameters = dr.parameters.clone();
    parameters.insert("index".into(), dr.index.to_string());
    Ok(Recording {
        start_time_ns: DEFAULT_START_TIME_NS,
        accel: acq.accel,
        truth,
        tach,
        speeds,
        rub_events: raw
            .events
            .iter()
            .map(|e| RubEvent {
                // A contact under way when the recording starts (or ends) is
                // clipped to it: the recording holds only [0, duration].
                start_s: e.start_s.max(0.0),
                end_s: e.end_s.min(duration),
                blade: e.blade as u32,
                peak_force_n: e.peak_force_n,
                peak_penetration_m: e.peak_penetration_m,
            })
            .collect(),
        rub_state: RubState {
            sample_rate_hz: fs,
            in_contact: state,
        },
        info: info(d, dr)?,
        label,
        parameters,
        scenario_json: serde_json::to_string_pretty(&serde_json::json!({
            "dataset": d.file,
            "dataset_file": d.path.file_name().map(|n| n.to_string_lossy().into_owned()),
            "index": dr.index,
            "simulation": dr.scenario.file,
        }))?,
    })
}

/// The measured file's `rubsim.recording` record: what the monitoring
/// system knows whatever the engine's health.
fn info(d: &DatasetScenario, dr: &Draw) -> anyhow::Result<BTreeMap<String, String>> {
    Ok(BTreeMap::from([
        ("dataset".to_string(), d.file.name.clone()),
        ("index".to_string(), dr.index.to_string()),
        ("build".to_string(), dr.build.to_string()),
        ("blades".to_string(), blade_count(d).to_string()),
        ("seed".to_string(), d.file.seed.to_string()),
        (
            "scenario_sha256".to_string(),
            super::info::scenario_sha256(d)?,
        ),
        (
            "rubsim_version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
    ]))
}

/// Why the contact of `dr` is too deep for its clearance, if it is.
fn too_deep(d: &DatasetScenario, dr: &Draw, events: &[ContactEvent]) -> Option<String> {
    let clearance = dr.scenario.rub.as_ref()?.clearance.nominal;
    let ratio = d.file.rub.max_penetration_ratio;
    let deepest = events
        .iter()
        .map(|e| e.peak_penetration_m)
        .fold(0.0, f64::max);
    (deepest > ratio * clearance).then(|| {
        format!(
            "peak penetration {deepest:.3e} m > rub.max_penetration_ratio = {ratio} × D = {clearance:.3e} m"
        )
    })
}

/// Why a rub draw is no rub: no blade touched in the recording (the drawn
/// incursion was too small for the orbit's actual peaks, or a closure
/// pulse too short) — labelled a rub, it would be a healthy recording.
fn no_contact(dr: &Draw, events: &[ContactEvent]) -> Option<String> {
    (dr.class.is_rub() && events.is_empty()).then(|| "no contact in the recording".to_string())
}

/// Draws, simulates and writes recording `index` to `out` in `layout`.
pub fn record_to(
    d: &DatasetScenario,
    index: u64,
    out: &Path,
    layout: Layout,
    opts: &WriteOptions,
) -> anyhow::Result<Recording> {
    let rec = record(d, index)?;
    match layout {
        Layout::Split => crate::record::write_split(out, &rec, opts)?,
        Layout::WithTruth => crate::record::write_with(out, &rec, opts)?,
    }
    Ok(rec)
}

/// Whether any blade touches at sample k (t = k / fs).
fn contact_state(events: &[ContactEvent], fs: f64, n: usize) -> Vec<bool> {
    let mut state = vec![false; n];
    for e in events {
        let first = (e.start_s * fs).ceil().max(0.0) as usize;
        let last = ((e.end_s * fs).floor() as usize).min(n.saturating_sub(1));
        for s in state.iter_mut().take(last + 1).skip(first) {
            *s = true;
        }
    }
    state
}

fn label(dr: &Draw, events: &[ContactEvent], state: &[bool]) -> BTreeMap<String, String> {
    let s = &dr.scenario;
    let duration = s.integration.duration;
    let rub = s.rub.as_ref();
    let sev = Severity::of(events, state, rub, s.spin, duration);
    let optional = |v: Option<f64>| v.map_or(NOT_APPLICABLE.to_string(), |v| format!("{v}"));
    let onset = rub.and_then(|r| r.onset_time(0.0, duration));
    let mut l = BTreeMap::new();
    l.insert("class".into(), dr.class.name().to_string());
    l.insert("rub".into(), dr.class.is_rub().to_string());
    l.insert("severity_grade".into(), sev.grade.to_string());
    l.insert(
        "incursion_depth_um".into(),
        format!("{}", 1e6 * sev.incursion_m),
    );
    l.insert("peak_penetration_m".into(), format!("{}", sev.incursion_m));
    l.insert(
        "peak_contact_force_n".into(),
        format!("{}", sev.peak_force_n),
    );
    l.insert("blades_touched".into(), sev.blades_touched.to_string());
    l.insert(
        "contact_duty_fraction".into(),
        format!("{}", sev.duty_fraction),
    );
    l.insert(
        "revolution_fraction".into(),
        format!("{}", sev.revolution_fraction),
    );
    l.insert("contact_arc_deg".into(), format!("{}", sev.arc_deg));
    l.insert(
        "impacts_per_revolution".into(),
        format!("{}", sev.impacts_per_revolution),
    );
    l.insert("onset_time_s".into(), optional(onset));
    l.insert("first_contact_s".into(), optional(sev.first_contact_s));
    l.insert("index".into(), dr.index.to_string());
    l.insert("fault_draw".into(), dr.fault_draw.to_string());
    l.insert("build".into(), dr.build.to_string());
    l.insert("rubsim_version".into(), env!("CARGO_PKG_VERSION").into());
    for (k, v) in &dr.parameters {
        l.insert(format!("param.{k}"), v.clone());
    }
    l
}
