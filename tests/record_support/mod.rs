//! Shared by the `record_*` tests: synthetic recordings and scratch dirs.
// Each test binary uses a different part of this module.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::fs;
use std::path::PathBuf;

use rand::{RngExt, SeedableRng, rngs::StdRng};
use rubsim::record::{
    DEFAULT_START_TIME_NS, Recording, RubEvent, RubState, Signal, SpeedSeries, TachTrain,
};

/// A fresh, empty directory for one test under cargo's target tmp dir.
pub fn scratch_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(test);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

fn meta(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
    (pairs.iter())
        .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
        .collect()
}

fn signal(name: &str, unit: &str, rate: f64, samples: Vec<f32>) -> Signal {
    Signal {
        name: name.into(),
        unit: unit.into(),
        sample_rate_hz: rate,
        samples,
        metadata: meta(&[("position", "casing 12 o'clock"), ("direction", "radial")]),
    }
}

/// Random floats in ±scale, with -0.0, a subnormal and extremes mixed in.
fn random_samples(rng: &mut StdRng, n: usize, scale: f32) -> Vec<f32> {
    let mut v: Vec<f32> = (0..n).map(|_| rng.random_range(-scale..scale)).collect();
    let special = [-0.0, f32::MIN_POSITIVE / 3.0, f32::MAX, f32::MIN];
    for (slot, s) in v.iter_mut().step_by(97).zip(special.iter().cycle()) {
        *slot = *s;
    }
    v
}

/// Label, parameters, tach, speeds, events, rub state and scenario for a
/// run of `duration_s` at `rate_hz` with rotor speeds of 6000/12000 rpm.
fn recording(accel: Vec<Signal>, truth: Vec<Signal>, rate_hz: f64, duration_s: f64) -> Recording {
    let (lp, hp) = (6000.0, 12000.0);
    let pulses = |rpm: f64| -> Vec<f64> {
        let period = 60.0 / rpm;
        (0..)
            .map(|k| k as f64 * period)
            .take_while(|&t| t < duration_s)
            .collect()
    };
    let n = (rate_hz * duration_s).round() as usize;
    let in_contact: Vec<bool> = (0..n).map(|k| (k / 37) % 5 == 0).collect();
    Recording {
        start_time_ns: DEFAULT_START_TIME_NS,
        accel,
        truth,
        tach: vec![
            TachTrain {
                spool: "lp".into(),
                pulse_times_s: pulses(lp),
            },
            TachTrain {
                spool: "hp".into(),
                pulse_times_s: pulses(hp),
            },
        ],
        speeds: [("lp", lp), ("hp", hp)]
            .map(|(spool, rpm)| SpeedSeries {
                spool: spool.into(),
                sample_rate_hz: 10.0,
                rpm: vec![rpm; (10.0 * duration_s).ceil() as usize],
            })
            .into(),
        rub_events: (0..5)
            .map(|k| RubEvent {
                start_s: 0.0011 * k as f64 + 0.3 * duration_s,
                end_s: 0.0011 * k as f64 + 0.3 * duration_s + 0.000_37,
                blade: 3 * k,
                peak_force_n: 123.456 + k as f64,
                peak_penetration_m: 1.5e-5 * (k + 1) as f64,
            })
            .collect(),
        rub_state: RubState {
            sample_rate_hz: rate_hz,
            in_contact,
        },
        info: meta(&[("dataset", "synthetic"), ("index", "0"), ("blades", "6")]),
        label: meta(&[
            ("class", "rub"),
            ("severity", "moderate"),
            ("seed", "42"),
            ("rubsim_version", env!("CARGO_PKG_VERSION")),
        ]),
        parameters: meta(&[("clearance_m", "2e-4"), ("lp_speed_rpm", "6000")]),
        scenario_json:
            r#"{"rotor":{"lp_rpm":6000,"hp_rpm":12000},"casing":{"clearance_m":0.0002}}"#.into(),
    }
}

/// Several signals of odd lengths and rates, random floats from `seed`.
pub fn synthetic(seed: u64) -> Recording {
    let mut rng = StdRng::seed_from_u64(seed);
    let accel = vec![
        signal(
            "a1",
            "m/s^2",
            25_600.0,
            random_samples(&mut rng, 12_345, 500.0),
        ),
        signal(
            "a2",
            "m/s^2",
            25_600.0,
            random_samples(&mut rng, 12_345, 500.0),
        ),
        signal(
            "odd",
            "m/s^2",
            7_777.7,
            random_samples(&mut rng, 3_001, 5.0),
        ),
    ];
    let truth = vec![
        signal(
            "clean_a1",
            "m/s^2",
            25_600.0,
            random_samples(&mut rng, 12_345, 500.0),
        ),
        signal(
            "force_x",
            "N",
            51_200.0,
            random_samples(&mut rng, 24_691, 2_000.0),
        ),
        signal("short", "N", 300.0, random_samples(&mut rng, 7, 1.0)),
    ];
    recording(accel, truth, 25_600.0, 12_345.0 / 25_600.0)
}

/// The size benchmark: 2 s at 25.6 kHz, 4 accelerometers and truth (4 clean
/// accelerations, contact force x/y); rotor harmonics, rub bursts and noise.
pub fn two_second_run(seed: u64) -> Recording {
    const RATE: f64 = 25_600.0;
    let mut rng = StdRng::seed_from_u64(seed);
    let n = 2 * RATE as usize;
    let t = |k: usize| k as f64 / RATE;
    let force: Vec<f64> = (0..n)
        .map(|k| {
            if (t(k) * 200.0).fract() < 0.05 {
                80.0 * (t(k) * 4000.0 * TAU).sin().abs()
            } else {
                0.0
            }
        })
        .collect();
    let clean = |phase: f64| -> Vec<f32> {
        (0..n)
            .map(|k| {
                let rotor =
                    20.0 * (TAU * 100.0 * t(k) + phase).sin() + 5.0 * (TAU * 200.0 * t(k)).sin();
                (rotor + 0.4 * force[k] * (TAU * 3100.0 * t(k) + phase).sin()) as f32
            })
            .collect()
    };
    let cleans: Vec<Vec<f32>> = (0..4).map(|i| clean(i as f64)).collect();
    let accel = (cleans.iter().enumerate())
        .map(|(i, c)| {
            let noisy = c
                .iter()
                .map(|&x| x + rng.random_range(-0.5f32..0.5))
                .collect();
            signal(&format!("a{}", i + 1), "m/s^2", RATE, noisy)
        })
        .collect();
    let mut truth: Vec<Signal> = (cleans.into_iter().enumerate())
        .map(|(i, c)| signal(&format!("clean_a{}", i + 1), "m/s^2", RATE, c))
        .collect();
    for (axis, phase) in [("x", 0.0), ("y", 1.0)] {
        let f = force
            .iter()
            .enumerate()
            .map(|(k, &f)| (f * (TAU * 100.0 * t(k) + phase).cos()) as f32);
        truth.push(signal(
            &format!("contact_force_{axis}"),
            "N",
            RATE,
            f.collect(),
        ));
    }
    recording(accel, truth, RATE, 2.0)
}

/// Every value of every float array of `rec` as raw bits, for bit-exact
/// comparison (`PartialEq` on floats says -0.0 == 0.0).
pub fn float_bits(rec: &Recording) -> Vec<Vec<u64>> {
    let signals = rec.accel.iter().chain(&rec.truth);
    let mut all: Vec<Vec<u64>> = signals
        .map(|s| s.samples.iter().map(|x| u64::from(x.to_bits())).collect())
        .collect();
    all.extend(
        rec.tach
            .iter()
            .map(|t| t.pulse_times_s.iter().map(|x| x.to_bits()).collect()),
    );
    all.extend(
        rec.speeds
            .iter()
            .map(|s| s.rpm.iter().map(|x| x.to_bits()).collect()),
    );
    all
}
