//! Issue 4: recordings drawn from dataset scenarios — round trip,
//! independent readers, determinism, tachometers, `inspect`, and a corpus
//! of bad scenarios.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::dataset_support;
use crate::python_env;

use dataset_support::DEFAULT_DRIFT;
use python_env::python;
use rubsim::dataset::{DatasetScenario, Layout, record, record_to};
use rubsim::record;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rubsim-rec-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn rubsim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rubsim"))
        .args(args)
        .output()
        .unwrap()
}

/// `scenarios/default.toml` with edits, shortened for tests, in `dir`.
fn scenario(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string("scenarios/default.toml").unwrap();
    for (old, new) in edits {
        assert!(text.contains(old), "{old}");
        text = text.replace(old, new);
    }
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

const SHORT: [(&str, &str); 2] = [
    ("settle = 1.0", "settle = 0.2"),
    ("duration = 2.0", "duration = 0.5"),
];

fn class_only(class: &str) -> String {
    (rubsim::dataset::scenario::CLASS_NAMES.iter())
        .map(|c| format!("{c} = {}", if *c == class { "1.0" } else { "0.0" }))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The `[classes]` lines of `scenarios/default.toml`.
const WEIGHTS: &str = "healthy = 0.35\nrub_single_point = 0.2\nrub_multi_point = 0.15\n\
                       unbalance_change = 0.06\nmisalignment = 0.06\nmount_looseness = 0.06\n\
                       bearing_defect = 0.06\nforeign_object = 0.06";

#[test]
fn recordings_round_trip_and_pass_the_independent_readers() {
    let dir = tmp("readers");
    let mut files = Vec::new();
    let classes = [
        "healthy",
        "rub_single_point",
        "rub_multi_point",
        "mount_looseness",
        "bearing_defect",
    ];
    for class in classes {
        let weights = class_only(class);
        let path = scenario(&dir, class, &[SHORT[0], SHORT[1], (WEIGHTS, &weights)]);
        let s = DatasetScenario::load(&path).unwrap();
        let out = dir.join(format!("{class}.mcap"));
        let rec = record_to(&s, 3, &out, Layout::Split, &Default::default()).unwrap();
        assert_eq!(rec.label["class"], class);
        // Round trip, bit-exact for floats.
        let back = record::read(&out).unwrap();
        assert_eq!(back, rec, "{class}: read back differs");
        for (a, b) in rec.accel.iter().zip(&back.accel) {
            assert!(
                a.samples
                    .iter()
                    .zip(&b.samples)
                    .all(|(x, y)| x.to_bits() == y.to_bits())
            );
        }
        // One tach pulse per revolution of each spool: the count is the
        // speed's integral over the 0.5 s within 1 (`dataset_drift` checks
        // that against the drawn profile). Here the integral is the mean
        // of the 10 Hz speed series times 0.5 s, off under the default's
        // drift (≤ 0.5 % RMS, ≤ 2 Hz: the speed moves ≤ ~0.5 % in a 0.1 s
        // sample interval) by at most 0.5 % of the revolutions.
        for (tach, speed) in rec.tach.iter().zip(&rec.speeds) {
            let mean_rpm = speed.rpm.iter().sum::<f64>() / speed.rpm.len() as f64;
            let revolutions = mean_rpm / 60.0 * 0.5;
            let count = tach.pulse_times_s.len() as f64;
            assert!(
                (count - revolutions).abs() <= 1.0 + 0.005 * revolutions,
                "{class} {}: {count} pulses, {revolutions:.4} revolutions",
                tach.spool
            );
        }
        if class.starts_with("rub") {
            assert!(!rec.rub_events.is_empty() && rec.label["severity_grade"] != "0");
        }
        files.push(out);
    }
    let python = python();
    let run = Command::new(&python)
        .arg("tools/validate_mcap.py")
        .args(&files)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    println!("{stdout}{}", String::from_utf8_lossy(&run.stderr));
    assert!(run.status.success() && stdout.contains("5 passed, 0 failed"));
}

#[test]
fn the_same_draw_gives_byte_identical_files() {
    let dir = tmp("determinism");
    let path = scenario(&dir, "s", &SHORT);
    let s = DatasetScenario::load(&path).unwrap();
    for index in [0, 5] {
        let (a, b) = (
            dir.join(format!("a{index}.mcap")),
            dir.join(format!("b{index}.mcap")),
        );
        record_to(&s, index, &a, Layout::Split, &Default::default()).unwrap();
        record_to(&s, index, &b, Layout::Split, &Default::default()).unwrap();
        for (x, y) in [
            (a.clone(), b.clone()),
            (record::truth_path(&a), record::truth_path(&b)),
        ] {
            assert_eq!(
                std::fs::read(&x).unwrap(),
                std::fs::read(&y).unwrap(),
                "index {index}"
            );
        }
    }
    // A build's recordings share the build's nuisance (its nominal
    // operating point, unbalance, tones, sensors) but not their own
    // operating point, background or noise.
    let (r0, r1) = (record(&s, 0).unwrap(), record(&s, 1).unwrap());
    assert_eq!(r0.label["build"], r1.label["build"]);
    for shared in [
        "operating.build_speed_rpm",
        "unbalance.disk4.eccentricity_m",
    ] {
        assert_eq!(r0.parameters[shared], r1.parameters[shared], "{shared}");
    }
    assert_ne!(
        r0.parameters["operating.speed_rpm"],
        r1.parameters["operating.speed_rpm"]
    );
    assert_ne!(r0.truth[0].samples, r1.truth[0].samples);
}

#[test]
fn inspect_shows_the_impact_line_of_the_papers_case() {
    let dir = tmp("inspect");
    let weights = class_only("rub_single_point");
    let path = scenario(
        &dir,
        "fig10",
        &[
            (
                "speed_rpm = { uniform = [2100.0, 2700.0] }",
                "speed_rpm = 2400.0",
            ),
            (
                "speed_variation = { uniform = [-0.015, 0.015] }",
                "speed_variation = 0.0",
            ),
            ("ratio = { uniform = [1.1, 1.7] }", "ratio = 1.6"),
            (DEFAULT_DRIFT, ""), // the paper's constant speed
            (
                "clearance = { uniform = [6.0e-3, 9.0e-3] }",
                "clearance = 7.5e-3",
            ),
            (
                "stiffness = { log_uniform = [2.0e7, 2.0e8] }",
                "stiffness = 4.0e7",
            ),
            (
                "dent_centre_deg = { uniform = [0.0, 360.0] }",
                "dent_centre_deg = 90.0",
            ),
            (
                "dent_half_width_deg = { uniform = [4.0, 8.0] }",
                "dent_half_width_deg = 5.0",
            ),
            (
                "incursion_m = { log_uniform = [1.0e-4, 2.0e-3] }",
                "dent_depth_ratio = 1.3333333",
            ),
            (
                "none = 0.25\nramp = 0.1\npulse = 0.65",
                "none = 1.0\nramp = 0.0\npulse = 0.0",
            ),
            (WEIGHTS, &weights),
        ],
    );
    let out = dir.join("fig10.mcap");
    let rec = rubsim(&[
        "record",
        path.to_str().unwrap(),
        "--index",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        rec.status.success(),
        "{}",
        String::from_utf8_lossy(&rec.stderr)
    );
    let run = rubsim(&["inspect", out.to_str().unwrap(), "--json"]);
    assert!(run.status.success());
    let report: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    println!("{:#}", report["impact"]);
    assert_eq!(report["label"]["class"], "rub_single_point");
    let impact = &report["impact"];
    assert!((impact["frequency_hz"].as_f64().unwrap() - 240.0).abs() < 0.005);
    let at = impact["lines"][0]["frequency_hz"].as_f64().unwrap();
    assert!((at - 240.0).abs() <= 0.5, "line at {at} Hz");
}

#[test]
fn bad_scenarios_are_refused_and_write_nothing() {
    let dir = tmp("bad");
    let mut files: Vec<_> = std::fs::read_dir("tests/bad_scenarios")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 15);
    for file in &files {
        let out = dir.join("out.mcap");
        let run = rubsim(&[
            "record",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{}: {stderr}", file.display());
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(
            stderr.contains(file.to_str().unwrap()),
            "file not named: {stderr}"
        );
        for e in std::fs::read_to_string(file)
            .unwrap()
            .lines()
            .filter_map(|l| l.strip_prefix("# expect: "))
        {
            assert!(
                stderr.contains(e),
                "{}: lacks `{e}`: {stderr}",
                file.display()
            );
        }
        assert!(!out.exists(), "{}: wrote a file", file.display());
    }
}

#[test]
fn unwritable_outputs_are_errors_and_keep_what_exists() {
    let dir = tmp("unwritable");
    let path = scenario(&dir, "s", &SHORT);
    let missing = dir.join("no/such/dir/x.mcap");
    let run = rubsim(&[
        "record",
        path.to_str().unwrap(),
        "--out",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("does not exist"));
    // A directory in the way of the output file: refused, and left intact.
    let blocker = dir.join("taken.mcap");
    std::fs::create_dir_all(blocker.join("keep")).unwrap();
    let run = rubsim(&[
        "record",
        path.to_str().unwrap(),
        "--out",
        blocker.to_str().unwrap(),
    ]);
    assert_eq!(
        run.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(blocker.join("keep").is_dir());
    let partial: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".tmp")
        })
        .collect();
    assert!(partial.is_empty(), "temporary files left");
}

#[test]
fn contacts_under_way_at_the_start_are_clipped_to_the_recording() {
    // Regression: a contact that began in the filter pad before t = 0 kept
    // its negative start and the writer refused the recording (index 17
    // of the default scenario). Every event must lie within [0, duration].
    let dir = tmp("clip");
    let path = scenario(&dir, "s", &SHORT);
    let s = DatasetScenario::load(&path).unwrap();
    let mut with_events = 0;
    for index in 0..20 {
        let rec = record_to(
            &s,
            index,
            &dir.join(format!("r{index}.mcap")),
            Layout::Split,
            &Default::default(),
        )
        .unwrap_or_else(|e| panic!("index {index}: {e:#}"));
        assert!(
            rec.rub_events
                .iter()
                .all(|e| e.start_s >= 0.0 && e.end_s <= 0.5 && e.start_s <= e.end_s),
            "index {index}"
        );
        with_events += usize::from(!rec.rub_events.is_empty());
    }
    assert!(with_events >= 5, "only {with_events} of 20 draws rub");
}
