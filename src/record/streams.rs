//! What goes into a file: one stream (channel + its messages) per signal,
//! its envelope (and, on request, its per-sample messages), tach train,
//! speed series, and the rub events, log lines, state and contact windows.
//! Streams are listed in a fixed order, which is also their channel order.

use std::collections::BTreeMap;

use prost::{Message, Name};

use super::envelope;
use super::interleave::{Messages, Timed};
use super::layout::{self, Content, key, role};
use super::messages::{self as msg, KeyValuePair};
use super::recording::{Recording, RubEvent, RubState, Signal, SpeedSeries, TachTrain};
use super::writer::WriteOptions;

/// One channel to write: its topic, schema name, metadata and messages.
pub(crate) struct Stream<'a> {
    pub topic: String,
    pub schema: String,
    pub metadata: BTreeMap<String, String>,
    pub messages: Messages<'a>,
}

/// The streams of `rec` a file of `content` holds, in channel order:
/// measured — accel signals (each followed by its envelope and, with
/// [`WriteOptions::per_sample`], its per-sample stream), tach, speeds;
/// truth — truth signals (likewise), rub events, rub log, rub state, rub
/// contact; complete — accel, truth, tach, speeds, then the rub streams.
pub(crate) fn streams<'a>(
    rec: &'a Recording,
    opts: &'a WriteOptions,
    content: Content,
) -> Vec<Stream<'a>> {
    let start = rec.start_time_ns;
    let signals = |role: &'static str, group: &'a [Signal]| {
        group.iter().flat_map(move |s| {
            let block = block_stream(role, s, start, opts);
            let envelope = envelope_stream(&block.topic, s, start, opts);
            let per_sample = (opts.per_sample).then(|| sample_stream(&block.topic, s, start));
            [Some(block), Some(envelope), per_sample]
                .into_iter()
                .flatten()
        })
    };
    let mut out = Vec::new();
    if content.has_measured() {
        out.extend(signals(role::ACCEL, &rec.accel));
    }
    if content.has_truth() {
        out.extend(signals(role::TRUTH, &rec.truth));
    }
    if content.has_measured() {
        out.extend(rec.tach.iter().map(|t| tach_stream(t, start)));
        out.extend(rec.speeds.iter().map(|s| speed_stream(s, start)));
    }
    if content.has_truth() {
        out.push(events_stream(&rec.rub_events, start));
        out.push(log_stream(&rec.rub_events, start));
        out.push(state_stream(&rec.rub_state, start, opts));
        out.push(contact_stream(&rec.rub_state, start, opts));
    }
    out
}

/// Samples per block message for a series at `rate_hz` (at least 1).
fn block_len(rate_hz: f64, opts: &WriteOptions) -> usize {
    ((rate_hz * opts.block_duration_s).round() as usize).max(1)
}

fn metadata(pairs: &[(&str, String)]) -> BTreeMap<String, String> {
    pairs
        .iter()
        .map(|(k, v)| ((*k).to_owned(), v.clone()))
        .collect()
}

fn block_stream<'a>(role: &str, s: &'a Signal, start: u64, opts: &WriteOptions) -> Stream<'a> {
    let block = block_len(s.sample_rate_hz, opts);
    let mut meta = metadata(&[
        (key::ROLE, role.to_owned()),
        (key::NAME, s.name.clone()),
        (key::UNIT, s.unit.clone()),
        (key::SAMPLE_RATE_HZ, s.sample_rate_hz.to_string()),
        (key::COUNT, s.samples.len().to_string()),
        (key::BLOCK_SAMPLES, block.to_string()),
    ]);
    meta.extend(
        (s.metadata.iter()).map(|(k, v)| (format!("{}{k}", key::SENSOR_PREFIX), v.clone())),
    );
    let rate = s.sample_rate_hz;
    Stream {
        topic: layout::signal_topic(role, &s.name),
        schema: msg::SampleBlock::full_name(),
        metadata: meta,
        messages: Box::new(s.samples.chunks(block).enumerate().map(move |(b, chunk)| {
            let first = b * block;
            Timed {
                log_time_ns: layout::sample_time_ns(start, first, rate),
                data: msg::SampleBlock {
                    first_sample: first as u64,
                    samples: chunk.to_vec(),
                }
                .encode_to_vec(),
            }
        })),
    }
}

fn envelope_stream<'a>(source: &str, s: &'a Signal, start: u64, opts: &WriteOptions) -> Stream<'a> {
    let rate = envelope::envelope_rate(s.sample_rate_hz, opts.envelope_rate_hz);
    let count = envelope::window_count(s.samples.len(), s.sample_rate_hz, rate);
    let windows = envelope::envelope(&s.samples, s.sample_rate_hz, rate);
    Stream {
        topic: layout::envelope_topic(source),
        schema: msg::Envelope::full_name(),
        metadata: metadata(&[
            (key::ROLE, role::ENVELOPE.to_owned()),
            (key::NAME, s.name.clone()),
            (key::UNIT, s.unit.clone()),
            (key::SAMPLE_RATE_HZ, rate.to_string()),
            (key::COUNT, count.to_string()),
            (key::SOURCE_TOPIC, source.to_owned()),
            (key::WINDOW, envelope::WINDOW.to_owned()),
        ]),
        messages: Box::new(windows.enumerate().map(move |(k, w)| {
            Timed {
                log_time_ns: layout::sample_time_ns(start, k, rate),
                data: msg::Envelope {
                    min: Some(w.min),
                    max: Some(w.max),
                    rms: Some(w.rms),
                }
                .encode_to_vec(),
            }
        })),
    }
}

/// Every sample as its own message, for a plot panel at full rate.
fn sample_stream<'a>(source: &str, s: &'a Signal, start: u64) -> Stream<'a> {
    let rate = s.sample_rate_hz;
    Stream {
        topic: layout::sample_topic(source),
        schema: msg::Sample::full_name(),
        metadata: metadata(&[
            (key::ROLE, role::SAMPLE.to_owned()),
            (key::NAME, s.name.clone()),
            (key::UNIT, s.unit.clone()),
            (key::SAMPLE_RATE_HZ, rate.to_string()),
            (key::COUNT, s.samples.len().to_string()),
            (key::SOURCE_TOPIC, source.to_owned()),
        ]),
        messages: Box::new(s.samples.iter().enumerate().map(move |(k, &value)| Timed {
            log_time_ns: layout::sample_time_ns(start, k, rate),
            data: msg::Sample { value: Some(value) }.encode_to_vec(),
        })),
    }
}

fn tach_stream(t: &TachTrain, start: u64) -> Stream<'_> {
    Stream {
        topic: layout::tach_topic(&t.spool),
        schema: msg::TachPulse::full_name(),
        metadata: metadata(&[
            (key::ROLE, role::TACH.to_owned()),
            (key::NAME, t.spool.clone()),
            (key::UNIT, "s".to_owned()),
            (key::COUNT, t.pulse_times_s.len().to_string()),
        ]),
        messages: Box::new(t.pulse_times_s.iter().map(move |&time_s| Timed {
            log_time_ns: layout::seconds_to_ns(start, time_s),
            data: msg::TachPulse { time_s }.encode_to_vec(),
        })),
    }
}

fn speed_stream(s: &SpeedSeries, start: u64) -> Stream<'_> {
    let rate = s.sample_rate_hz;
    Stream {
        topic: layout::speed_topic(&s.spool),
        schema: msg::RotorSpeed::full_name(),
        metadata: metadata(&[
            (key::ROLE, role::SPEED.to_owned()),
            (key::NAME, s.spool.clone()),
            (key::UNIT, "rpm".to_owned()),
            (key::SAMPLE_RATE_HZ, rate.to_string()),
            (key::COUNT, s.rpm.len().to_string()),
        ]),
        messages: Box::new(s.rpm.iter().enumerate().map(move |(k, &rpm)| Timed {
            log_time_ns: layout::sample_time_ns(start, k, rate),
            data: msg::RotorSpeed { rpm }.encode_to_vec(),
        })),
    }
}

fn events_stream(events: &[RubEvent], start: u64) -> Stream<'_> {
    Stream {
        topic: layout::RUB_EVENTS_TOPIC.to_owned(),
        schema: msg::RubEvent::full_name(),
        metadata: metadata(&[
            (key::ROLE, role::RUB_EVENTS.to_owned()),
            (key::UNIT, "s, N, m".to_owned()),
            (key::COUNT, events.len().to_string()),
        ]),
        messages: Box::new(events.iter().map(move |e| Timed {
            log_time_ns: layout::seconds_to_ns(start, e.start_s),
            data: event_message(e, start).encode_to_vec(),
        })),
    }
}

fn event_message(e: &RubEvent, start: u64) -> msg::RubEvent {
    let text = [
        ("blade", e.blade.to_string()),
        ("peak_force_n", e.peak_force_n.to_string()),
        ("peak_penetration_m", e.peak_penetration_m.to_string()),
        ("start_s", e.start_s.to_string()),
        ("end_s", e.end_s.to_string()),
    ];
    msg::RubEvent {
        start_time: Some(timestamp(layout::seconds_to_ns(start, e.start_s))),
        end_time: Some(timestamp(layout::seconds_to_ns(start, e.end_s))),
        metadata: (text.into_iter())
            .map(|(key, value)| KeyValuePair {
                key: key.to_owned(),
                value,
            })
            .collect(),
        blade: e.blade,
        peak_force_n: e.peak_force_n,
        peak_penetration_m: e.peak_penetration_m,
        start_s: e.start_s,
        end_s: e.end_s,
    }
}

/// One `foxglove.Log` line per contact episode, at its start, so a Log
/// panel lists the contacts.
fn log_stream(events: &[RubEvent], start: u64) -> Stream<'_> {
    Stream {
        topic: layout::RUB_LOG_TOPIC.to_owned(),
        schema: msg::Log::full_name(),
        metadata: metadata(&[
            (key::ROLE, role::RUB_LOG.to_owned()),
            (key::UNIT, "s, N, m".to_owned()),
            (key::COUNT, events.len().to_string()),
        ]),
        messages: Box::new(events.iter().map(move |e| {
            let log_time_ns = layout::seconds_to_ns(start, e.start_s);
            Timed {
                log_time_ns,
                data: msg::Log {
                    timestamp: Some(timestamp(log_time_ns)),
                    level: msg::Level::Warning as i32,
                    message: log_line(e),
                    name: LOG_NAME.to_owned(),
                    file: String::new(),
                    line: 0,
                }
                .encode_to_vec(),
            }
        })),
    }
}

/// The `name` of every rub log line.
const LOG_NAME: &str = "rubsim.rub";

/// `blade 3 in contact 0.412345-0.412678 s (333 us): peak force 1.234e2 N,
/// penetration 1.500e-5 m` (ASCII, so any log panel shows it).
fn log_line(e: &RubEvent) -> String {
    format!(
        "blade {} in contact {:.6}-{:.6} s ({:.0} us): peak force {:.3e} N, penetration {:.3e} m",
        e.blade,
        e.start_s,
        e.end_s,
        (e.end_s - e.start_s) * 1e6,
        e.peak_force_n,
        e.peak_penetration_m
    )
}

fn timestamp(ns: u64) -> prost_types::Timestamp {
    prost_types::Timestamp {
        seconds: (ns / 1_000_000_000) as i64,
        nanos: (ns % 1_000_000_000) as i32,
    }
}

fn state_stream<'a>(s: &'a RubState, start: u64, opts: &WriteOptions) -> Stream<'a> {
    let block = block_len(s.sample_rate_hz, opts);
    let rate = s.sample_rate_hz;
    Stream {
        topic: layout::RUB_STATE_TOPIC.to_owned(),
        schema: msg::RubStateBlock::full_name(),
        metadata: metadata(&[
            (key::ROLE, role::RUB_STATE.to_owned()),
            (key::UNIT, "1".to_owned()),
            (key::SAMPLE_RATE_HZ, rate.to_string()),
            (key::COUNT, s.in_contact.len().to_string()),
            (key::BLOCK_SAMPLES, block.to_string()),
        ]),
        messages: Box::new(
            s.in_contact
                .chunks(block)
                .enumerate()
                .map(move |(b, chunk)| {
                    let first = b * block;
                    let touching = chunk.iter().filter(|&&c| c).count();
                    Timed {
                        log_time_ns: layout::sample_time_ns(start, first, rate),
                        data: msg::RubStateBlock {
                            first_sample: first as u64,
                            in_contact: chunk.iter().map(|&c| u8::from(c)).collect(),
                            duty: touching as f32 / chunk.len() as f32,
                        }
                        .encode_to_vec(),
                    }
                }),
        ),
    }
}

/// The contact state per envelope window: duty fraction and any-contact
/// flag as floats, which a plot panel draws against time.
fn contact_stream<'a>(s: &'a RubState, start: u64, opts: &WriteOptions) -> Stream<'a> {
    let rate = envelope::envelope_rate(s.sample_rate_hz, opts.envelope_rate_hz);
    let n = s.in_contact.len();
    Stream {
        topic: layout::RUB_CONTACT_TOPIC.to_owned(),
        schema: msg::ContactWindow::full_name(),
        metadata: metadata(&[
            (key::ROLE, role::RUB_CONTACT.to_owned()),
            (key::UNIT, "1".to_owned()),
            (key::SAMPLE_RATE_HZ, rate.to_string()),
            (
                key::COUNT,
                envelope::window_count(n, s.sample_rate_hz, rate).to_string(),
            ),
            (key::SOURCE_TOPIC, layout::RUB_STATE_TOPIC.to_owned()),
            (key::WINDOW, envelope::WINDOW.to_owned()),
        ]),
        messages: Box::new(
            envelope::windows(n, s.sample_rate_hz, rate)
                .enumerate()
                .map(move |(k, r)| {
                    let flags = &s.in_contact[r];
                    let touching = flags.iter().filter(|&&c| c).count();
                    Timed {
                        log_time_ns: layout::sample_time_ns(start, k, rate),
                        data: msg::ContactWindow {
                            duty: Some(touching as f32 / flags.len() as f32),
                            contact: Some(if touching > 0 { 1.0 } else { 0.0 }),
                        }
                        .encode_to_vec(),
                    }
                }),
        ),
    }
}
