//! File size and timing of the benchmark recording: 2 s at 25.6 kHz, 4
//! accelerometers + truth (4 clean accelerations, contact force x/y).
//! `cargo test --release --test integration record_size:: -- --nocapture` prints them.

use crate::record_support;

use std::fs;
use std::time::Instant;

use record_support::{scratch_dir, two_second_run};
use rubsim::record::{self, WriteOptions};

#[test]
fn two_second_recording_size() {
    let rec = two_second_run(1);
    let dir = scratch_dir("record_size");
    let path = dir.join("run.mcap");
    let started = Instant::now();
    record::write(&path, &rec).unwrap();
    let write_s = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let back = record::read(&path).unwrap();
    let read_s = started.elapsed().as_secs_f64();
    assert_eq!(back, rec);
    let size = fs::metadata(&path).unwrap().len();
    let samples: usize = rec
        .accel
        .iter()
        .chain(&rec.truth)
        .map(|s| s.samples.len())
        .sum();
    let raw = 4 * samples;
    let summary = record::summary(&path).unwrap();
    println!(
        "2 s x 25.6 kHz, {} accel + {} truth channels: file {size} B ({:.2} MB), raw float32 {raw} B, \
         {} messages; write {write_s:.3} s, read {read_s:.3} s",
        rec.accel.len(),
        rec.truth.len(),
        size as f64 / 1e6,
        summary.message_count,
    );
    assert!(
        size < 2 * raw as u64,
        "file {size} B is over twice the raw samples"
    );

    // What the envelopes and per-sample messages cost: the same data at
    // other envelope rates, and with every sample as a message.
    for (name, opts) in [
        (
            "envelope at 2 kHz",
            WriteOptions {
                envelope_rate_hz: 2000.0,
                ..WriteOptions::default()
            },
        ),
        (
            "envelope at 1 Hz",
            WriteOptions {
                envelope_rate_hz: 1.0,
                ..WriteOptions::default()
            },
        ),
        (
            "per-sample messages",
            WriteOptions {
                per_sample: true,
                ..WriteOptions::default()
            },
        ),
    ] {
        let other = dir.join(format!("{name}.mcap"));
        record::write_with(&other, &rec, &opts).unwrap();
        let size = fs::metadata(&other).unwrap().len();
        println!("  with {name}: {size} B ({:.2} MB)", size as f64 / 1e6);
    }
}
