//! Write → read gives the same recording, bit for bit; writing is
//! byte-deterministic; the summary lists what was written.

use crate::record_support;

use std::fs;

use record_support::{float_bits, scratch_dir, synthetic};
use rubsim::record::{self, layout};

#[test]
fn round_trip_is_bit_exact() {
    let dir = scratch_dir("record_round_trip");
    let rec = synthetic(7);
    let path = dir.join("run.mcap");
    record::write(&path, &rec).unwrap();
    let back = record::read(&path).unwrap();
    assert_eq!(back, rec);
    assert_eq!(
        float_bits(&back),
        float_bits(&rec),
        "floats differ in their bits"
    );
    let names: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["run.mcap"], "temporary files left behind");
}

/// Reading the measured signals only gives the same recording without its
/// truth signals.
#[test]
fn measured_read_is_the_recording_without_truth() {
    let dir = scratch_dir("record_measured_read");
    let mut rec = synthetic(3);
    let path = dir.join("run.mcap");
    record::write(&path, &rec).unwrap();
    let measured = record::read_signals(&path, record::Signals::Measured).unwrap();
    assert!(!rec.truth.is_empty());
    rec.truth.clear();
    assert_eq!(measured, rec);
    assert_eq!(float_bits(&measured), float_bits(&rec));
}

#[test]
fn same_recording_gives_identical_bytes() {
    let dir = scratch_dir("record_determinism");
    let rec = synthetic(11);
    let (a, b) = (dir.join("a.mcap"), dir.join("b.mcap"));
    record::write(&a, &rec).unwrap();
    record::write(&b, &rec).unwrap();
    let (a, b) = (fs::read(a).unwrap(), fs::read(b).unwrap());
    assert!(
        a == b,
        "two writes of one recording differ ({} vs {} bytes)",
        a.len(),
        b.len()
    );
    let other = dir.join("other.mcap");
    record::write(&other, &synthetic(12)).unwrap();
    assert_ne!(
        fs::read(other).unwrap(),
        a,
        "a different recording gave the same bytes"
    );
}

#[test]
fn summary_lists_label_channels_and_durations() {
    let dir = scratch_dir("record_summary");
    let rec = synthetic(3);
    let path = dir.join("run.mcap");
    record::write(&path, &rec).unwrap();
    let s = record::summary(&path).unwrap();
    assert_eq!(s.label, rec.label);
    assert_eq!(s.parameters, rec.parameters);
    assert_eq!(s.start_time_ns, rec.start_time_ns);
    assert_eq!(s.file_bytes, fs::metadata(&path).unwrap().len());
    let a1 = s.channels.iter().find(|c| c.topic == "/accel/a1").unwrap();
    assert_eq!(
        (a1.role.as_str(), a1.unit.as_str()),
        (layout::role::ACCEL, "m/s^2")
    );
    assert_eq!((a1.sample_rate_hz, a1.count), (Some(25_600.0), 12_345));
    assert_eq!(a1.duration_s, Some(12_345.0 / 25_600.0));
    assert_eq!(a1.messages, 12_345u64.div_ceil(256));
    let force = s
        .channels
        .iter()
        .find(|c| c.topic == "/truth/force_x")
        .unwrap();
    assert_eq!((force.unit.as_str(), force.count), ("N", 24_691));
    // accel + truth each with an envelope, 2 tach, 2 speeds, events, log,
    // state, contact
    assert_eq!(
        s.channels.len(),
        2 * (rec.accel.len() + rec.truth.len()) + 8
    );
    let total: u64 = s.channels.iter().map(|c| c.messages).sum();
    assert_eq!(total, s.message_count);
}
