//! The data section is in log-time order (ties by channel id), previews
//! have one message per sample at the preview rate, and they are low-passed.

mod record_support;

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::fs;

use mcap::MessageStream;
use record_support::{scratch_dir, synthetic, two_second_run};
use rubsim::record::{self, DEFAULT_START_TIME_NS, Recording, WriteOptions};

/// `(topic, log time ns, data)` of every message, in file order.
fn raw_messages(path: &std::path::Path) -> Vec<(u16, String, u64, Vec<u8>)> {
    let bytes = fs::read(path).unwrap();
    (MessageStream::new(&bytes).unwrap())
        .map(|m| {
            let m = m.unwrap();
            (
                m.channel.id,
                m.channel.topic.clone(),
                m.log_time,
                m.data.into_owned(),
            )
        })
        .collect()
}

/// Decodes `rubsim.Sample { float value = 1; }` by hand (an absent field is 0).
fn sample_value(data: &[u8]) -> f32 {
    match data {
        [] => 0.0,
        [0x0d, b @ ..] => f32::from_le_bytes(b.try_into().unwrap()),
        _ => panic!("not a rubsim.Sample: {data:?}"),
    }
}

#[test]
fn messages_in_log_time_order_and_preview_at_its_rate() {
    let dir = scratch_dir("record_order");
    let path = dir.join("run.mcap");
    record::write(&path, &two_second_run(1)).unwrap();
    let messages = raw_messages(&path);
    for pair in messages.windows(2) {
        let ((c0, t0, l0, _), (c1, t1, l1, _)) = (&pair[0], &pair[1]);
        assert!(l0 <= l1, "{t1} at {l1} ns after {t0} at {l0} ns");
        assert!(
            l0 < l1 || c0 <= c1,
            "tie at {l0} ns: channel {c1} after {c0}"
        );
    }
    let mut preview_times: BTreeMap<&str, Vec<u64>> = BTreeMap::new();
    for (_, topic, time, _) in &messages {
        if topic.ends_with("/preview") {
            preview_times.entry(topic).or_default().push(*time);
        }
    }
    assert_eq!(preview_times.len(), 10, "4 accel + 6 truth previews");
    let preview_rate = WriteOptions::default().preview_rate_hz;
    for (topic, times) in preview_times {
        // 2 s × 1 kHz
        assert_eq!(times.len(), (2.0 * preview_rate) as usize, "{topic}");
        assert_eq!(times[0], DEFAULT_START_TIME_NS);
        assert_eq!(times[1] - times[0], 1_000_000, "{topic}: 1 ms apart");
        assert_eq!(
            *times.last().unwrap(),
            DEFAULT_START_TIME_NS + 1_999_000_000
        );
    }
    println!("{} messages, in log-time order", messages.len());
}

#[test]
fn preview_passes_low_and_rejects_aliasing_frequencies() {
    const RATE: f64 = 25_600.0;
    let mut rec: Recording = synthetic(5);
    let tone = |hz: f64| -> Vec<f32> {
        (0..51_200)
            .map(|k| (TAU * hz * k as f64 / RATE).sin() as f32)
            .collect()
    };
    let tones = [100.0, 250.0, 300.0, 400.0, 560.0, 700.0, 1_300.0, 5_000.0];
    rec.accel.truncate(tones.len());
    while rec.accel.len() < tones.len() {
        rec.accel.push(rec.accel[0].clone());
    }
    for (signal, hz) in rec.accel.iter_mut().zip(tones) {
        signal.name = format!("tone_{hz}");
        signal.sample_rate_hz = RATE;
        signal.samples = tone(hz);
    }
    let dir = scratch_dir("record_preview_filter");
    let path = dir.join("tones.mcap");
    record::write(&path, &rec).unwrap();
    let messages = raw_messages(&path);
    let amplitude = |hz: f64| -> f64 {
        let topic = format!("/accel/tone_{hz}/preview");
        let values: Vec<f32> = (messages.iter())
            .filter(|(_, t, _, _)| *t == topic)
            .map(|(_, _, _, d)| sample_value(d))
            .collect();
        assert_eq!(values.len(), 2000);
        // √2 × RMS over 1.96 s (whole periods of every tone), away from
        // both ends where the kernel is cut off
        let interior = &values[20..1980];
        let mean_square = interior.iter().map(|&v| f64::from(v).powi(2)).sum::<f64>();
        (2.0 * mean_square / interior.len() as f64).sqrt()
    };
    let gains: Vec<f64> = tones.iter().map(|&hz| amplitude(hz)).collect();
    println!("preview gain at {tones:?} Hz: {gains:?}");
    assert!((gains[0] - 1.0).abs() < 1e-3, "100 Hz passes: {}", gains[0]);
    assert!((gains[1] - 1.0).abs() < 1e-2, "250 Hz passes: {}", gains[1]);
    for (hz, gain) in tones.iter().zip(&gains).skip(4) {
        assert!(
            *gain < 1e-3,
            "{hz} Hz (above 0.53 x 1 kHz) is removed: {gain}"
        );
    }
}
