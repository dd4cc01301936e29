//! Per-recording speed drift of a dataset scenario
//! (`operating.drift_percent`, `drift_bandwidth_hz`): drawn per recording
//! with its own seed, followed by the simulation, the speed channels and
//! the tach; a scenario without it keeps a constant speed and no drift
//! parameters.

use crate::dataset_support;

use std::f64::consts::TAU;
use std::fs;
use std::path::{Path, PathBuf};

use dataset_support::{DEFAULT_DRIFT, constant_speed_default, scratch_dir, with_drift};
use rubsim::dataset::{DatasetScenario, draw, record};
use rubsim::units::rpm_from_rad_per_s;

fn default_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/default.toml")
}

/// `scenarios/default.toml` with its drift lines replaced by `lines`.
fn with_drift_lines(dir: &Path, file: &str, lines: &str) -> PathBuf {
    let text = fs::read_to_string(default_path()).unwrap();
    let path = dir.join(file);
    fs::write(&path, with_drift(&text, lines)).unwrap();
    path
}

/// `scenarios/default.toml` with a drift of 0.2–0.8 % RMS up to 0.5–2 Hz.
fn drifting(dir: &Path) -> PathBuf {
    with_drift_lines(
        dir,
        "drifting.toml",
        "drift_percent = { uniform = [0.2, 0.8] }\n\
         drift_bandwidth_hz = { uniform = [0.5, 2.0] }\n",
    )
}

#[test]
fn the_default_scenario_drifts() {
    let d = DatasetScenario::load(&default_path()).unwrap();
    let dr = draw(&d, 0).unwrap();
    assert!(!dr.scenario.speeds().inner.is_constant());
    let percent: f64 = dr.parameters["operating.drift_percent"].parse().unwrap();
    assert!((0.05..=0.5).contains(&percent), "{percent}");
}

#[test]
fn a_constant_speed_scenario_draws_no_drift() {
    let dir = scratch_dir("dataset_no_drift");
    let d = DatasetScenario::load(&constant_speed_default(&dir)).unwrap();
    let dr = draw(&d, 0).unwrap();
    assert!(dr.scenario.profile.is_none());
    assert!(!dr.parameters.keys().any(|k| k.contains("drift")));
}

/// Recording 0 of the drifting scenario: its drawn drift lies in the
/// configured ranges, every `/speed/lp` sample is the profile's Ω1 at its
/// time (to rounding: 1e-9 relative), the speed moves by more than a
/// tenth of the drawn RMS over the 2 s, and the inner tach counts the
/// integrated revolutions ±1.
#[test]
fn a_drifting_recording_follows_its_drawn_profile() {
    let dir = scratch_dir("dataset_drift");
    let d = DatasetScenario::load(&drifting(&dir)).unwrap();
    let dr = draw(&d, 0).unwrap();
    let value = |k: &str| -> f64 { dr.parameters[k].parse().unwrap() };
    let percent = value("operating.drift_percent");
    let bandwidth = value("operating.drift_bandwidth_hz");
    assert!((0.2..=0.8).contains(&percent), "{percent}");
    assert!((0.5..=2.0).contains(&bandwidth), "{bandwidth}");
    let profile = dr.scenario.speeds().inner;
    assert!(!profile.is_constant());

    let rec = record(&d, 0).unwrap();
    let lp = rec.speeds.iter().find(|s| s.spool == "lp").unwrap();
    for (k, rpm) in lp.rpm.iter().enumerate() {
        let expected = rpm_from_rad_per_s(profile.speed(k as f64 / lp.sample_rate_hz));
        assert!(
            (rpm - expected).abs() <= 1e-9 * expected,
            "sample {k}: {rpm} vs {expected}"
        );
    }
    let (lo, hi) = (lp.rpm.iter()).fold((f64::INFINITY, 0.0_f64), |(lo, hi), &r| {
        (lo.min(r), hi.max(r))
    });
    let mean = lp.rpm.iter().sum::<f64>() / lp.rpm.len() as f64;
    println!(
        "drift {percent:.3} % to {bandwidth:.2} Hz: speed range {:.3} % of the mean",
        100.0 * (hi - lo) / mean
    );
    assert!((hi - lo) / mean > 0.1 * percent / 100.0);

    let duration = d.file.integration.duration;
    let tach = rec.tach.iter().find(|t| t.spool == "lp").unwrap();
    let turns = (profile.angle(duration) - profile.angle(0.0)) / TAU;
    println!(
        "{} inner pulses, {turns:.2} revolutions",
        tach.pulse_times_s.len()
    );
    assert!((tach.pulse_times_s.len() as f64 - turns).abs() <= 1.0 + 1e-9);
}

/// With `outer_drift_percent` the outer spool drifts on its own: recording
/// 0 carries both drifts' parameters, its `/speed/hp` samples are the
/// outer profile's Ω2 (1e-9 relative) and no longer κ × `/speed/lp`
/// (the ratio moves by more than a tenth of the drawn RMS), and the outer
/// tach counts the outer spool's integrated revolutions ±1. Without it
/// (every scenario so far) the ratio holds to rounding.
#[test]
fn an_outer_drift_moves_the_speed_ratio() {
    let dir = scratch_dir("dataset_outer_drift");
    let path = with_drift_lines(
        &dir,
        "outer.toml",
        &format!(
            "{DEFAULT_DRIFT}outer_drift_percent = {{ uniform = [0.3, 0.8] }}\n\
             outer_drift_bandwidth_hz = {{ uniform = [0.5, 2.0] }}\n"
        ),
    );
    let ratio_spread = |path: &Path| -> (f64, Option<f64>) {
        let d = DatasetScenario::load(path).unwrap();
        let dr = draw(&d, 0).unwrap();
        let rec = record(&d, 0).unwrap();
        let spool = |name: &str| rec.speeds.iter().find(|s| s.spool == name).unwrap();
        let (lp, hp) = (spool("lp"), spool("hp"));
        let ratios: Vec<f64> = (hp.rpm.iter().zip(&lp.rpm)).map(|(h, l)| h / l).collect();
        let (lo, hi) = (ratios.iter()).fold((f64::INFINITY, 0.0_f64), |(lo, hi), &r| {
            (lo.min(r), hi.max(r))
        });
        let speeds = dr.scenario.speeds();
        for (k, rpm) in hp.rpm.iter().enumerate() {
            let expected = rpm_from_rad_per_s(speeds.outer.speed(k as f64 / hp.sample_rate_hz));
            assert!((rpm - expected).abs() <= 1e-9 * expected, "sample {k}");
        }
        let duration = d.file.integration.duration;
        let tach = rec.tach.iter().find(|t| t.spool == "hp").unwrap();
        let turns = (speeds.outer.angle(duration) - speeds.outer.angle(0.0)) / TAU;
        assert!((tach.pulse_times_s.len() as f64 - turns).abs() <= 1.0 + 1e-9);
        let percent =
            (dr.parameters.get("operating.outer_drift_percent")).map(|p| p.parse::<f64>().unwrap());
        ((hi - lo) / lo, percent)
    };
    let (moved, percent) = ratio_spread(&path);
    let percent = percent.expect("the outer drift's parameter");
    println!("outer drift {percent:.3} %: κ spans {:.3} %", 100.0 * moved);
    assert!((0.3..=0.8).contains(&percent), "{percent}");
    assert!(moved > 0.1 * percent / 100.0, "{moved:e}");
    let (held, none) = ratio_spread(&default_path());
    println!("default: κ spans {held:.1e}");
    assert!(none.is_none());
    assert!(held < 1e-12, "{held:e}");
}
