//! Independent readers: `tools/validate_mcap.py` (Python mcap with CRC
//! checks, mcap-protobuf-support decoding, pymcap-cli doctor) reads a
//! written file and its decoded arrays equal the Rust ones bit for bit.
//! Needs the environment of `tools/python_env.sh` at `$RUBSIM_PYTHON` or
//! `.venv/bin/python`; fails without it.

use crate::record_support;

use crate::python_env;
use python_env::python;
use std::fs;
use std::path::Path;
use std::process::Command;

use record_support::{scratch_dir, synthetic};
use rubsim::record::{self, Recording};

fn little_endian<T: Copy, const N: usize>(values: &[T], bytes: fn(T) -> [u8; N]) -> Vec<u8> {
    values.iter().flat_map(|&v| bytes(v)).collect()
}

fn assert_file(dir: &Path, name: &str, expected: Vec<u8>) {
    let found = fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(found == expected, "{name}: Python decoded different bytes");
}

fn expected_events(rec: &Recording) -> Vec<f64> {
    (rec.rub_events.iter())
        .flat_map(|e| {
            [
                e.start_s,
                e.end_s,
                f64::from(e.blade),
                e.peak_force_n,
                e.peak_penetration_m,
            ]
        })
        .collect()
}

#[test]
fn python_readers_decode_the_same_values() {
    let python = python();
    let dir = scratch_dir("record_python");
    let path = dir.join("run.mcap");
    let rec = synthetic(21);
    record::write(&path, &rec).unwrap();
    let out = dir.join("decoded");
    let tool = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/validate_mcap.py");
    let run = Command::new(&python)
        .arg(&tool)
        .arg("--out")
        .arg(&out)
        .arg(&path)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    println!("{stdout}{}", String::from_utf8_lossy(&run.stderr));
    assert!(run.status.success(), "validate_mcap.py failed");
    assert!(stdout.contains("1 passed, 0 failed"));

    let decoded = out.join("run");
    for (role, group) in [("accel", &rec.accel), ("truth", &rec.truth)] {
        for s in group {
            assert_file(
                &decoded,
                &format!("{role}__{}.f32", s.name),
                little_endian(&s.samples, f32::to_le_bytes),
            );
        }
    }
    for t in &rec.tach {
        assert_file(
            &decoded,
            &format!("tach__{}.f64", t.spool),
            little_endian(&t.pulse_times_s, f64::to_le_bytes),
        );
    }
    for s in &rec.speeds {
        assert_file(
            &decoded,
            &format!("speed__{}.f64", s.spool),
            little_endian(&s.rpm, f64::to_le_bytes),
        );
    }
    let flags: Vec<u8> = rec
        .rub_state
        .in_contact
        .iter()
        .map(|&c| u8::from(c))
        .collect();
    assert_file(&decoded, "rub_state.u8", flags);
    assert_file(
        &decoded,
        "rub_events.f64",
        little_endian(&expected_events(&rec), f64::to_le_bytes),
    );

    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(decoded.join("decoded.json")).unwrap()).unwrap();
    let map = |v: &serde_json::Value| -> std::collections::BTreeMap<String, String> {
        serde_json::from_value(v.clone()).unwrap()
    };
    assert_eq!(map(&json["label"]), rec.label);
    assert_eq!(map(&json["parameters"]), rec.parameters);
    assert_eq!(json["start_time_ns"].as_u64(), Some(rec.start_time_ns));
    let scenario: serde_json::Value = serde_json::from_str(&rec.scenario_json).unwrap();
    assert_eq!(json["scenario"], scenario);
    assert_eq!(
        map(&json["channels"]["/accel/a1"])["sensor.position"],
        "casing 12 o'clock"
    );
}
