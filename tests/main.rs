//! The integration tests in one binary: a file of `tests/` is a module
//! here (one link instead of one per file: the test build takes minutes
//! less, and the two test threads are never idle between files). One
//! file's tests: `cargo test --release --test integration FILE::`.

mod common;
mod dataset_support;
mod python_env;
mod record_support;

mod bad_models;
mod beam_closed_form;
mod benchmark_suite;
mod confusers;
mod dataset_determinism;
mod dataset_drift;
mod dataset_errors;
mod dataset_leaks;
mod dataset_lock;
mod dataset_python;
mod dataset_redraw;
mod dataset_resume;
mod dataset_split;
mod drbc_model;
mod engine_background;
mod features_bands;
mod features_cli;
mod features_extract;
mod features_generator;
mod features_impact;
mod features_octaves;
mod features_spectrum;
mod features_time;
mod gyroscopic;
mod hostile_inputs;
mod inspect_cli;
mod order_tracking;
mod properties;
mod record_envelope;
mod record_errors;
mod record_order;
mod record_python;
mod record_roundtrip;
mod record_size;
mod recording_scenarios;
mod reproduce;
mod rub_contact;
mod rub_onset;
mod rub_transient;
mod sensor_adc;
mod sensor_draws;
mod sensor_errors;
mod sensor_filters;
mod sensor_fir;
mod sensor_noise;
mod sensor_tach;
mod simulate_cli;
mod speed_profile;
mod start_from_rest;
mod waterfall;
mod waterfall_cli;

/// With `autotests` off a file of `tests/` runs only if it is a module
/// above: every one must be.
#[test]
fn every_file_of_tests_is_a_module_here() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let listed = include_str!("main.rs");
    let mut missing: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let path = e.unwrap().path();
            let stem = path.file_stem()?.to_str()?.to_string();
            let is_test = path.extension().is_some_and(|x| x == "rs") && stem != "main";
            (is_test && !listed.lines().any(|l| l == format!("mod {stem};"))).then_some(stem)
        })
        .collect();
    missing.sort();
    assert!(
        missing.is_empty(),
        "not modules of tests/main.rs: {missing:?}"
    );
}
