//! Issue 15: property tests of the model and scenario parsers and of the
//! MCAP reader. Whatever a file holds, they return a value or an error,
//! never panic; errors are one bounded line; every corruption of a
//! recording is detected.
//!
//! Reproducible and bounded: a fixed seed and a fixed number of cases per
//! property (`cargo test --release --test integration properties::`, about 20 s on one
//! core); a failure prints the case, which the same seed finds again.

use crate::record_support;

use std::path::Path;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use rubsim::dataset::{DatasetScenario, draw};
use rubsim::fe::SystemMatrices;
use rubsim::modal::{DEFAULT_BASIS, ReducedSystem};
use rubsim::model::Model;
use rubsim::record;

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(15),
        failure_persistence: None,
        max_shrink_iters: 256,
        ..Config::default()
    }
}

/// Numbers a hostile file would hold, as TOML text: the specials, the
/// extremes of f64 and ordinary values of every magnitude.
fn toml_number() -> impl Strategy<Value = String> {
    prop_oneof![
        // Positive values of every magnitude an input could plausibly
        // hold, across the edges of the allowed ranges (most cases).
        6 => (-8.0..16.0f64).prop_map(|e| format!("{:e}", 10f64.powf(e))),
        1 => prop_oneof![
            Just("nan".to_string()),
            Just("inf".to_string()),
            Just("-inf".to_string()),
            Just("0.0".to_string()),
            Just("-0.0".to_string()),
            Just("1e-300".to_string()),
            Just("1e300".to_string()),
            Just("1.7976931348623157e308".to_string()),
            Just("5e-324".to_string()),
        ],
        1 => any::<f64>().prop_map(|v| format!("{v:e}")),
        1 => (-1e3..1e3f64).prop_map(|v| format!("{v:e}")),
    ]
}

/// Whole numbers for counts and node numbers: small (so that an accepted
/// model stays quick to solve), zero, negative and huge.
fn toml_integer() -> impl Strategy<Value = String> {
    prop_oneof![
        (0u64..12).prop_map(|v| v.to_string()),
        Just("-1".to_string()),
        Just("18446744073709551615".to_string()),
        Just("9223372036854775807".to_string()),
        Just("4000000000".to_string()),
    ]
}

/// `text` with a few `key = value` lines given new values: each edit
/// picks the n-th line (modulo their number) whose key is in `keys`.
fn with_values(text: &str, keys: &[&str], edits: &[(usize, String)]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let slots: Vec<usize> = (0..lines.len())
        .filter(|&i| {
            let (key, _) = lines[i].split_once('=').unwrap_or(("", ""));
            keys.contains(&key.trim())
        })
        .collect();
    for (n, value) in edits {
        let i = slots[n % slots.len()];
        let key = lines[i].split_once('=').unwrap().0.trim().to_string();
        lines[i] = format!("{key} = {value}");
    }
    lines.join("\n") + "\n"
}

/// One to three edits: (which line, new value).
fn edits(value: impl Strategy<Value = String>) -> impl Strategy<Value = Vec<(usize, String)>> {
    proptest::collection::vec((any::<usize>(), value), 1..=3)
}

const MODEL_FLOATS: [&str; 12] = [
    "youngs_modulus",
    "density",
    "poisson_ratio",
    "length",
    "outer_diameter",
    "inner_diameter",
    "thickness",
    "stiffness",
    "damping",
    "alpha",
    "beta",
    "radius",
];
const MODEL_INTEGERS: [&str; 3] = ["elements", "node", "count"];

fn base_model() -> String {
    std::fs::read_to_string("tests/bad_models/valid_base.toml.txt").unwrap()
}

/// The error of an input must be one line and short.
fn one_bounded_line(e: &impl std::fmt::Display) -> Result<(), TestCaseError> {
    let text = e.to_string();
    prop_assert!(!text.contains('\n'), "multi-line: {text}");
    prop_assert!(text.len() < 2500, "{} bytes", text.len());
    Ok(())
}

/// Any numbers in a model: refused with one line, or accepted and then
/// solved (or refused by the modal analysis) without a panic. Counts how
/// many cases reach the modal solve, so the property cannot pass by
/// refusing everything.
#[test]
fn model_numbers_never_panic_the_parser_or_the_modal_solve() {
    let strategy = (edits(toml_number()), edits(toml_integer()), any::<bool>());
    let (accepted, solved) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    let mut runner = proptest::test_runner::TestRunner::new(config(1000));
    runner
        .run(&strategy, |(floats, integers, both)| {
            // Floats, or floats and integers.
            let mut text = with_values(&base_model(), &MODEL_FLOATS, &floats);
            if both {
                text = with_values(&text, &MODEL_INTEGERS, &integers);
            }
            match Model::from_toml(&text, Path::new("fuzz.toml")) {
                Err(e) => one_bounded_line(&e)?,
                Ok(model) => {
                    accepted.set(accepted.get() + 1);
                    let _ = rubsim::model::free_motion(&model);
                    let system = SystemMatrices::assemble(&model);
                    let reduced = ReducedSystem::new(&system, DEFAULT_BASIS);
                    if let Ok(modes) = reduced.and_then(|r| r.modes_at(300.0, 1.6, 4)) {
                        solved.set(solved.get() + 1);
                        prop_assert!(modes.iter().all(|m| m.frequency_hz.is_finite()));
                    }
                }
            }
            Ok(())
        })
        .unwrap();
    let (accepted, solved) = (accepted.get(), solved.get());
    println!("1000 models: {accepted} accepted, {solved} solved");
    assert!(
        solved >= 100,
        "only {solved} of 1000 cases reached the modal solve"
    );
}

proptest! {
    #![proptest_config(config(1000))]

    /// Any bytes spliced into a model file: a one-line error or a model.
    #[test]
    fn model_text_edits_never_panic_the_parser(
        at in 0usize..600,
        remove in 0usize..40,
        insert in proptest::collection::vec(any::<u8>(), 0..40),
    ) {
        let base = base_model().into_bytes();
        let at = at.min(base.len());
        let end = (at + remove).min(base.len());
        let mut bytes = base[..at].to_vec();
        bytes.extend(&insert);
        bytes.extend(&base[end..]);
        let text = String::from_utf8_lossy(&bytes);
        if let Err(e) = Model::from_toml(&text, Path::new("fuzz.toml")) {
            one_bounded_line(&e)?;
        }
    }
}

const SCENARIO_FLOATS: [&str; 9] = [
    "settle",
    "duration",
    "output_rate_hz",
    "bandwidth_hz",
    "key_angle_rad",
    "jitter_s",
    "healthy",
    "sensitivity_tolerance",
    "max_penetration_ratio",
];
const SCENARIO_INTEGERS: [&str; 4] = [
    "seed",
    "recordings_per_build",
    "casing_node",
    "steps_per_dent",
];

/// Any numbers in a dataset scenario: refused with one line, or accepted
/// and then drawn (three recordings) without a panic; counts the accepted.
#[test]
fn scenario_numbers_never_panic_the_parser_or_the_draws() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("properties");
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string("scenarios/default.toml").unwrap();
    let strategy = (edits(toml_number()), edits(toml_integer()), any::<bool>());
    let accepted = std::cell::Cell::new(0);
    let mut runner = proptest::test_runner::TestRunner::new(config(300));
    runner
        .run(&strategy, |(floats, integers, both)| {
            let mut text = with_values(&base, &SCENARIO_FLOATS, &floats);
            if both {
                text = with_values(&text, &SCENARIO_INTEGERS, &integers);
            }
            let path = dir.join("fuzz.toml");
            std::fs::write(&path, &text).unwrap();
            match DatasetScenario::load(&path) {
                Err(e) => one_bounded_line(&e)?,
                Ok(d) => {
                    accepted.set(accepted.get() + 1);
                    for index in 0..3 {
                        if let Err(e) = draw(&d, index) {
                            one_bounded_line(&e)?;
                        }
                    }
                }
            }
            Ok(())
        })
        .unwrap();
    println!("300 scenarios: {} accepted", accepted.get());
    assert!(
        accepted.get() >= 20,
        "only {} of 300 accepted",
        accepted.get()
    );
}

/// A small valid recording's bytes, written once.
fn recording_bytes() -> &'static [u8] {
    static BYTES: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    BYTES.get_or_init(|| {
        let dir = record_support::scratch_dir("properties_recording");
        let path = dir.join("good.mcap");
        record::write(&path, &record_support::synthetic(3)).unwrap();
        std::fs::read(path).unwrap()
    })
}

/// Writes `bytes` to a scratch file for the reader; its path.
fn scratch(name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("properties");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

proptest! {
    #![proptest_config(config(2000))]

    /// Every single flipped byte of a recording is an error of the full
    /// reader (the data-section, chunk and summary CRCs cover every byte
    /// but the two magic strings, whose change is a bad magic); the
    /// summary reader returns without a panic.
    #[test]
    fn every_flipped_byte_of_a_recording_is_detected(
        at in any::<prop::sample::Index>(),
        flip in 1u8..=255,
    ) {
        let mut bytes = recording_bytes().to_vec();
        let at = at.index(bytes.len());
        bytes[at] ^= flip;
        let path = scratch("flipped.mcap", &bytes);
        let err = record::read(&path);
        prop_assert!(err.is_err(), "byte {at} ^ {flip:#04x} was read as a recording");
        one_bounded_line(&err.unwrap_err())?;
        if let Err(e) = record::summary(&path) {
            one_bounded_line(&e)?;
        }
    }

    /// A recording cut anywhere, or with bytes spliced in, is an error.
    #[test]
    fn cut_or_spliced_recordings_are_errors(
        cut in any::<prop::sample::Index>(),
        insert in proptest::collection::vec(any::<u8>(), 1..64),
        splice in any::<bool>(),
    ) {
        let good = recording_bytes();
        let at = cut.index(good.len());
        let bytes = if splice {
            [&good[..at], insert.as_slice(), &good[at..]].concat()
        } else {
            good[..at].to_vec()
        };
        let path = scratch("cut.mcap", &bytes);
        let err = record::read(&path);
        prop_assert!(err.is_err(), "{} bytes (splice {splice} at {at}) read as a recording", bytes.len());
        one_bounded_line(&err.unwrap_err())?;
        if let Err(e) = record::summary(&path) {
            one_bounded_line(&e)?;
        }
    }
}
