//! The data section is in log-time order (ties by channel id) and the
//! envelopes have one message per window at the envelope rate.

use crate::record_support;

use std::collections::BTreeMap;
use std::fs;

use mcap::MessageStream;
use record_support::{scratch_dir, two_second_run};
use rubsim::record::{self, DEFAULT_START_TIME_NS, WriteOptions};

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

#[test]
fn messages_in_log_time_order_and_envelopes_at_their_rate() {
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
    let mut window_times: BTreeMap<&str, Vec<u64>> = BTreeMap::new();
    for (_, topic, time, _) in &messages {
        if topic.ends_with("/envelope") || topic == "/rub/contact" {
            window_times.entry(topic).or_default().push(*time);
        }
    }
    assert_eq!(
        window_times.len(),
        11,
        "4 accel + 6 truth envelopes, contact"
    );
    let rate = WriteOptions::default().envelope_rate_hz;
    for (topic, times) in window_times {
        // 2 s × 1 kHz
        assert_eq!(times.len(), (2.0 * rate) as usize, "{topic}");
        assert_eq!(times[0], DEFAULT_START_TIME_NS);
        assert_eq!(times[1] - times[0], 1_000_000, "{topic}: 1 ms apart");
        assert_eq!(
            *times.last().unwrap(),
            DEFAULT_START_TIME_NS + 1_999_000_000
        );
    }
    println!("{} messages, in log-time order", messages.len());
}
