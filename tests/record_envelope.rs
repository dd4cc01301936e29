//! The envelopes keep the peaks a viewer must show, per-sample messages
//! keep every bit, every derived message has a fixed size, and a measured
//! file's size, topics and channel metadata do not depend on its signals.

use crate::dataset_support;
use crate::record_support;

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use mcap::MessageStream;
use rubsim::dataset::{DatasetScenario, record};
use rubsim::record::{self as rec_io, WriteOptions, summary};

/// `(topic, data)` of every message of one file, in file order.
fn messages(path: &Path) -> Vec<(String, Vec<u8>)> {
    let bytes = fs::read(path).unwrap();
    (MessageStream::new(&bytes).unwrap())
        .map(|m| {
            let m = m.unwrap();
            (m.channel.topic.clone(), m.data.into_owned())
        })
        .collect()
}

/// The float32 fields of a message of `n` `optional float` fields 1..=n,
/// decoded by hand: tag (field << 3 | 5), 4 little-endian bytes, each.
fn floats(data: &[u8], n: usize) -> Vec<f32> {
    assert_eq!(data.len(), 5 * n, "fixed-size message: {data:?}");
    (data.chunks(5).enumerate())
        .map(|(i, f)| {
            assert_eq!(f[0], ((i as u8 + 1) << 3) | 5, "field {}", i + 1);
            f32::from_le_bytes(f[1..].try_into().unwrap())
        })
        .collect()
}

/// `[min, max, rms]` of every window of `topic`.
fn envelope(all: &[(String, Vec<u8>)], topic: &str) -> Vec<Vec<f32>> {
    (all.iter())
        .filter(|(t, _)| t == topic)
        .map(|(_, d)| floats(d, 3))
        .collect()
}

#[test]
fn envelopes_keep_the_peak_and_rms_of_rub_recordings() {
    let dir = dataset_support::scratch_dir("record_envelope_rub");
    let scenario = DatasetScenario::load(&dataset_support::short_scenario(&dir)).unwrap();
    // Indices 5 (multi-point) and 11 (single-point rub) of the default seed.
    for index in [5, 11] {
        let rec = record(&scenario, index).unwrap();
        assert!(rec.label["class"].starts_with("rub_"), "index {index}");
        let path = dir.join(format!("rec_{index}.mcap"));
        rec_io::write_split(&path, &rec, &WriteOptions::default()).unwrap();
        let all = messages(&path);
        for s in &rec.accel {
            let windows = envelope(&all, &format!("/accel/{}/envelope", s.name));
            // 25.6 samples per 1 ms window: 25 or 26 in each.
            assert_eq!(windows.len(), s.samples.len() * 1000 / 25_600);
            let peak = |x: &mut dyn Iterator<Item = f32>| x.fold(0.0f32, |m, v| m.max(v.abs()));
            let full_peak = peak(&mut s.samples.iter().copied());
            let envelope_peak = peak(&mut windows.iter().flat_map(|w| [w[0], w[1]]));
            // Window k holds samples [ceil(25.6 k), ceil(25.6 (k + 1))).
            let edge = |k: usize| (k * 256).div_ceil(10);
            let power: f64 = (windows.iter().enumerate())
                .map(|(k, w)| f64::from(w[2]).powi(2) * (edge(k + 1) - edge(k)) as f64)
                .sum();
            let full_power: f64 = s.samples.iter().map(|&v| f64::from(v).powi(2)).sum();
            let rms_kept = (power / full_power).sqrt();
            println!(
                "index {index} {}: peak {full_peak:.3} m/s^2, envelope keeps {:.4} of it and {rms_kept:.6} of the RMS",
                s.name,
                envelope_peak / full_peak
            );
            // min and max are samples: the peak is kept exactly (the issue
            // asks for >= 90 %); the window RMS is rounded to f32 (1e-7).
            assert!(envelope_peak / full_peak >= 0.9);
            assert_eq!(envelope_peak, full_peak);
            assert!((rms_kept - 1.0).abs() < 1e-6, "{rms_kept}");
        }
        let contact = (all.iter()).filter(|(t, _)| t == "/rub/contact").count();
        assert_eq!(contact, 0, "contact windows belong in the truth sidecar");
        let truth = messages(&rec_io::truth_path(&path));
        let duty: f64 = (truth.iter())
            .filter(|(t, _)| t == "/rub/contact")
            .map(|(_, d)| f64::from(floats(d, 2)[0]))
            .sum::<f64>();
        let flags = &rec.rub_state.in_contact;
        let expected = flags.iter().filter(|&&c| c).count() as f64 / 25.6;
        assert!(
            (duty - expected).abs() < 1e-3 * expected.max(1.0),
            "{duty} vs {expected}"
        );
        let logs = (truth.iter()).filter(|(t, _)| t == "/rub/log").count();
        assert_eq!(logs, rec.rub_events.len());
        assert!(logs > 0);
    }
}

#[test]
fn per_sample_messages_keep_every_bit() {
    let dir = record_support::scratch_dir("record_per_sample");
    let path = dir.join("run.mcap");
    let rec = record_support::synthetic(8);
    let opts = WriteOptions {
        per_sample: true,
        ..WriteOptions::default()
    };
    rec_io::write_with(&path, &rec, &opts).unwrap();
    let all = messages(&path);
    for s in rec.accel.iter().chain(&rec.truth) {
        let role = if rec.accel.contains(s) {
            "accel"
        } else {
            "truth"
        };
        let values: Vec<u32> = (all.iter())
            .filter(|(t, _)| *t == format!("/{role}/{}/sample", s.name))
            .map(|(_, d)| floats(d, 1)[0].to_bits())
            .collect();
        let expected: Vec<u32> = s.samples.iter().map(|v| v.to_bits()).collect();
        assert!(
            values == expected,
            "{role}/{}: per-sample values differ",
            s.name
        );
    }
    // The reader still gives back the recording itself.
    assert_eq!(rec_io::read(&path).unwrap(), rec);
}

/// Topic → channel metadata of a file.
fn channels(path: &Path) -> BTreeMap<String, BTreeMap<String, String>> {
    let s = summary(path).unwrap();
    let bytes = fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert_eq!(s.channels.len(), summary.channels.len());
    (summary.channels.values())
        .map(|c| (c.topic.clone(), c.metadata.clone()))
        .collect()
}

#[test]
fn measured_file_does_not_depend_on_the_signals() {
    let dir = record_support::scratch_dir("record_measured_blind");
    let loud = record_support::two_second_run(3);
    let mut quiet = loud.clone();
    for s in &mut quiet.accel {
        s.samples.iter_mut().for_each(|v| *v = 0.0);
    }
    quiet.rub_events.clear();
    quiet
        .rub_state
        .in_contact
        .iter_mut()
        .for_each(|c| *c = false);
    let mut files = Vec::new();
    for (name, rec) in [("loud", &loud), ("quiet", &quiet)] {
        let path = dir.join(format!("{name}.mcap"));
        let opts = WriteOptions {
            per_sample: true,
            ..WriteOptions::default()
        };
        rec_io::write_split(&path, rec, &opts).unwrap();
        files.push(path);
    }
    let size = |p: &Path| fs::metadata(p).unwrap().len();
    println!(
        "measured files: {} B and {} B",
        size(&files[0]),
        size(&files[1])
    );
    assert_eq!(size(&files[0]), size(&files[1]));
    assert_eq!(channels(&files[0]), channels(&files[1]));
}
