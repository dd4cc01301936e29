//! One draw → one labelled recording: simulate, pass every casing
//! acceleration through its sensor chain, add tachometers, truth and the
//! label, and write the MCAP file.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::path::Path;

use super::draw::{Class, Draw, draw_attempt};
use super::scenario::{DatasetScenario, Orientation};
use crate::record::{
    DEFAULT_START_TIME_NS, Recording, RubEvent, RubState, Signal, SpeedSeries, TachTrain,
};
use crate::sensor::{acquire_seeded, tach_pulses};
use crate::sim::output::output_decimator;
use crate::sim::scenario::{Direction, Quantity};
use crate::sim::{ContactEvent, RawOutput, SimError, run_raw};

/// Simulated time kept before the recording for the filters to settle
/// (s): 50 ms, far beyond the anti-alias filters' half-lengths (~1 ms).
const PAD_S: f64 = 0.05;
/// Sample rate of the rotor-speed series (Hz).
const SPEED_RATE_HZ: f64 = 10.0;

/// Fault draws tried per recording before the run fails.
const MAX_FAULT_DRAWS: u64 = 8;

/// Draws, simulates and assembles recording `index`.
pub fn record(d: &DatasetScenario, index: u64) -> anyhow::Result<Recording> {
    let fs = d.file.integration.output_rate_hz;
    let pad_samples = (PAD_S * fs).round() as usize;
    let (dr, raw) = simulate_steady(d, index, pad_samples as f64 / fs)?;
    let s = &dr.scenario;
    let fs_in = 1.0 / raw.plan.time_step;
    let n = (s.integration.duration * fs).round() as usize;
    let keep = |x: Vec<f64>| -> Vec<f32> {
        x.into_iter()
            .skip(pad_samples)
            .take(n)
            .map(|v| v as f32)
            .collect()
    };
    let probe = |node: usize, direction: Direction| -> &[f64] {
        let k = s
            .outputs
            .iter()
            .position(|p| {
                p.node == node && p.direction == direction && p.quantity == Quantity::Acceleration
            })
            .expect("the draw asks for every sensor's probes");
        &raw.probes[k]
    };
    let (mut accel, mut truth) = (Vec::new(), Vec::new());
    for (k, placement) in d.file.sensors.iter().enumerate() {
        let clean: Vec<f64> = match placement.orientation {
            Orientation::X => probe(placement.node, Direction::X).to_vec(),
            Orientation::Y => probe(placement.node, Direction::Y).to_vec(),
            Orientation::RadialDeg(deg) => {
                let (c, sn) = (deg.to_radians().cos(), deg.to_radians().sin());
                probe(placement.node, Direction::X)
                    .iter()
                    .zip(probe(placement.node, Direction::Y))
                    .map(|(x, y)| c * x + sn * y)
                    .collect()
            }
        };
        let chain = &dr.chains[k];
        let acq = acquire_seeded(&clean, fs_in, chain, dr.sensor_seeds[k], dr.noise_seeds[k])?;
        let mut metadata = BTreeMap::new();
        metadata.insert("node".into(), placement.node.to_string());
        metadata.insert(
            "orientation".into(),
            serde_json::to_string(&placement.orientation)?,
        );
        metadata.insert("chain".into(), serde_json::to_string(chain)?);
        metadata.insert(
            "realisation".into(),
            serde_json::to_string(&acq.realisation)?,
        );
        metadata.insert("clipped_samples".into(), acq.clipped.to_string());
        accel.push(Signal {
            name: placement.name.clone(),
            unit: "m/s^2".into(),
            sample_rate_hz: fs,
            samples: keep(acq.samples),
            metadata: metadata.clone(),
        });
        truth.push(Signal {
            name: format!("{}_clean", placement.name),
            unit: "m/s^2".into(),
            sample_rate_hz: fs,
            samples: keep(acq.truth),
            metadata,
        });
    }
    let decimator = output_decimator(fs, raw.plan.oversampling)?;
    for (axis, series) in ["x", "y"].iter().zip(&raw.rub_force) {
        truth.push(Signal {
            name: format!("rub_force_{axis}"),
            unit: "N".into(),
            sample_rate_hz: fs,
            samples: keep(decimator.process(series)),
            metadata: BTreeMap::from([(
                "meaning".into(),
                "total blade-casing force on the rotor".into(),
            )]),
        });
    }
    let duration = s.integration.duration;
    let spools = [
        ("lp", s.spin * 60.0 / TAU),
        ("hp", s.ratio * s.spin * 60.0 / TAU),
    ];
    let tach = spools
        .iter()
        .zip(dr.tach_seeds)
        .map(|((name, rpm), seed)| {
            Ok(TachTrain {
                spool: name.to_string(),
                pulse_times_s: tach_pulses(*rpm, duration, &d.file.tach, seed)?,
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let speeds = spools
        .iter()
        .map(|(name, rpm)| SpeedSeries {
            spool: name.to_string(),
            sample_rate_hz: SPEED_RATE_HZ,
            rpm: vec![*rpm; (duration * SPEED_RATE_HZ).round() as usize],
        })
        .collect();
    let state = contact_state(&raw.events, fs, n);
    let label = label(&dr, &raw.events, &state, s.spin, duration);
    let mut parameters = dr.parameters.clone();
    parameters.insert("index".into(), index.to_string());
    Ok(Recording {
        start_time_ns: DEFAULT_START_TIME_NS,
        accel,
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
        label,
        parameters,
        scenario_json: serde_json::to_string_pretty(&serde_json::json!({
            "dataset": d.file,
            "dataset_file": d.path.file_name().map(|n| n.to_string_lossy().into_owned()),
            "index": index,
            "simulation": dr.scenario.file,
        }))?,
    })
}

/// The draw of recording `index` and its response. A rub draw that is no
/// steady, valid contact — its response diverges or grows (a friction-driven
/// self-excited vibration), or a blade penetrates deeper than
/// `rub.max_penetration_ratio` × D — has its fault parameters drawn again
/// from the next redraw stream, deterministically, so the dataset holds
/// steady responses only (its fault distribution is the configured one
/// conditioned on that; the label's `fault_draw` says which draw was kept).
fn simulate_steady(d: &DatasetScenario, index: u64, pad: f64) -> anyhow::Result<(Draw, RawOutput)> {
    let mut last = String::new();
    for attempt in 0..MAX_FAULT_DRAWS {
        let dr = draw_attempt(d, index, attempt)?;
        last = match run_raw(&dr.scenario, pad, false) {
            Err(e @ (SimError::SelfExcited { .. } | SimError::BlowUp { .. }))
                if dr.class != Class::Healthy =>
            {
                e.to_string()
            }
            result => {
                let raw = result?;
                match too_deep(d, &dr, &raw.events) {
                    Some(why) => why,
                    None => return Ok((dr, raw)),
                }
            }
        };
    }
    anyhow::bail!(
        "recording {index}: {MAX_FAULT_DRAWS} fault draws in a row gave no steady, valid rub \
         response (the last: {last}); narrow the rub stiffness, friction or dent depth ranges"
    )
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

/// Draws, simulates and writes recording `index` to `out`.
pub fn record_to(d: &DatasetScenario, index: u64, out: &Path) -> anyhow::Result<Recording> {
    let rec = record(d, index)?;
    crate::record::write(out, &rec)?;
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

/// Ordinal severity from the peak contact force (N): 0 no contact,
/// 1 < 100 N, 2 < 1 kN, 3 < 5 kN, 4 ≥ 5 kN.
pub fn severity_grade(peak_force_n: f64) -> u8 {
    match peak_force_n {
        f if f <= 0.0 => 0,
        f if f < 100.0 => 1,
        f if f < 1000.0 => 2,
        f if f < 5000.0 => 3,
        _ => 4,
    }
}

fn label(
    dr: &Draw,
    events: &[ContactEvent],
    state: &[bool],
    spin: f64,
    duration: f64,
) -> BTreeMap<String, String> {
    let peak_force = events.iter().map(|e| e.peak_force_n).fold(0.0, f64::max);
    let peak_pen = events
        .iter()
        .map(|e| e.peak_penetration_m)
        .fold(0.0, f64::max);
    let duty = state.iter().filter(|s| **s).count() as f64 / state.len().max(1) as f64;
    let revolutions = duration * spin / TAU;
    let mut l = BTreeMap::new();
    l.insert("class".into(), dr.class.name().to_string());
    l.insert("rub".into(), (dr.class != Class::Healthy).to_string());
    l.insert(
        "severity_grade".into(),
        severity_grade(peak_force).to_string(),
    );
    l.insert("peak_contact_force_n".into(), format!("{peak_force}"));
    l.insert("peak_penetration_m".into(), format!("{peak_pen}"));
    l.insert("contact_duty_fraction".into(), format!("{duty}"));
    l.insert(
        "impacts_per_revolution".into(),
        format!("{}", events.len() as f64 / revolutions),
    );
    l.insert("index".into(), dr.index.to_string());
    l.insert("fault_draw".into(), dr.fault_draw.to_string());
    l.insert("build".into(), dr.build.to_string());
    l.insert("rubsim_version".into(), env!("CARGO_PKG_VERSION").into());
    for (k, v) in &dr.parameters {
        l.insert(format!("param.{k}"), v.clone());
    }
    l
}
