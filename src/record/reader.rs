//! Reads a rubsim MCAP file back into a [`Recording`]: samples bit-exact,
//! chunk CRCs checked, every block checked for gaps and every channel for
//! the count its metadata declares.

use std::collections::HashMap;
use std::fs;
use std::path::Path;

use mcap::read::Options;
use mcap::{McapError, MessageStream, Summary};
use prost::Message;

use super::layout::{SCENARIO_ATTACHMENT, role};
use super::messages as msg;
use super::parse::{ChannelInfo, FileRecords, format_error, sensor_metadata};
use super::recording::{RubEvent, RubState, Signal, SpeedSeries, TachTrain};
use super::{RecordError, Recording};

/// Where the messages of one channel go.
#[derive(Clone, Copy)]
enum Sink {
    Accel(usize),
    Truth(usize),
    Tach(usize),
    Speed(usize),
    RubEvents,
    RubState,
    /// Derived from a signal: not part of the recording.
    Preview,
}

/// Reads the whole recording at `path`.
pub fn read(path: &Path) -> Result<Recording, RecordError> {
    let bytes = fs::read(path).map_err(|source| RecordError::Io {
        path: path.to_owned(),
        action: "read",
        source,
    })?;
    let summary = Summary::read(&bytes)
        .map_err(mcap_error(path, "read summary"))?
        .ok_or_else(|| format_error(path, "no summary section".into()))?;
    let mut rec = empty_recording(path, &bytes, &summary)?;
    let mut channels: Vec<_> = summary.channels.values().collect();
    channels.sort_by_key(|c| c.id);
    let mut sinks = HashMap::new();
    for channel in channels {
        let info = ChannelInfo::new(path, channel)?;
        let sink = add_channel(path, &mut rec, &info, channel)?;
        sinks.insert(channel.id, (sink, info.count));
    }
    // A written rate is > 0 (validated), so 0 Hz means "no rub_state channel".
    if rec.rub_state.sample_rate_hz == 0.0 {
        return Err(format_error(path, "no rub_state channel".into()));
    }
    let stream = MessageStream::new_with_options(&bytes, Options::ValidateChunkCrcs.into())
        .map_err(mcap_error(path, "read messages"))?;
    for message in stream {
        let message = message.map_err(mcap_error(path, "read messages"))?;
        let topic = &message.channel.topic;
        let (sink, _) = sinks
            .get(&message.channel.id)
            .ok_or_else(|| format_error(path, format!("{topic}: channel not in summary")))?;
        add_message(path, &mut rec, *sink, topic, &message.data)?;
    }
    for channel in summary.channels.values() {
        let (sink, declared) = sinks[&channel.id];
        if let Some(found) = len(&rec, sink).filter(|&found| found != declared) {
            return Err(format_error(
                path,
                format!(
                    "{}: {found} values, its metadata says {declared}",
                    channel.topic
                ),
            ));
        }
    }
    Ok(rec)
}

/// The recording with its metadata, attachment and no channels yet.
fn empty_recording(path: &Path, bytes: &[u8], summary: &Summary) -> Result<Recording, RecordError> {
    let metadata = (summary.metadata_indexes.iter())
        .map(|index| mcap::read::metadata(bytes, index))
        .collect::<Result<_, _>>()
        .map_err(mcap_error(path, "read metadata"))?;
    let records = FileRecords::new(path, metadata)?;
    let scenario = (summary.attachment_indexes.iter())
        .find(|index| index.name == SCENARIO_ATTACHMENT)
        .ok_or_else(|| format_error(path, format!("no {SCENARIO_ATTACHMENT} attachment")))?;
    let scenario =
        mcap::read::attachment(bytes, scenario).map_err(mcap_error(path, "read attachment"))?;
    let scenario_json = String::from_utf8(scenario.data.into_owned())
        .map_err(|_| format_error(path, format!("{SCENARIO_ATTACHMENT} is not UTF-8")))?;
    Ok(Recording {
        start_time_ns: records.start_time_ns,
        accel: Vec::new(),
        truth: Vec::new(),
        tach: Vec::new(),
        speeds: Vec::new(),
        rub_events: Vec::new(),
        rub_state: RubState {
            sample_rate_hz: 0.0,
            in_contact: Vec::new(),
        },
        label: records.label,
        parameters: records.parameters,
        scenario_json,
    })
}

/// Adds the empty series a channel fills to `rec`; says where it went.
fn add_channel(
    path: &Path,
    rec: &mut Recording,
    info: &ChannelInfo,
    channel: &mcap::Channel,
) -> Result<Sink, RecordError> {
    let signal = || -> Result<Signal, RecordError> {
        Ok(Signal {
            name: info.name.to_owned(),
            unit: info.unit.to_owned(),
            sample_rate_hz: info.rate(path)?,
            samples: Vec::with_capacity(info.count),
            metadata: sensor_metadata(channel),
        })
    };
    Ok(match info.role {
        role::ACCEL => {
            rec.accel.push(signal()?);
            Sink::Accel(rec.accel.len() - 1)
        }
        role::TRUTH => {
            rec.truth.push(signal()?);
            Sink::Truth(rec.truth.len() - 1)
        }
        role::TACH => {
            rec.tach.push(TachTrain {
                spool: info.name.to_owned(),
                pulse_times_s: Vec::with_capacity(info.count),
            });
            Sink::Tach(rec.tach.len() - 1)
        }
        role::SPEED => {
            rec.speeds.push(SpeedSeries {
                spool: info.name.to_owned(),
                sample_rate_hz: info.rate(path)?,
                rpm: Vec::with_capacity(info.count),
            });
            Sink::Speed(rec.speeds.len() - 1)
        }
        role::RUB_EVENTS => Sink::RubEvents,
        role::RUB_STATE if rec.rub_state.sample_rate_hz == 0.0 => {
            rec.rub_state.sample_rate_hz = info.rate(path)?;
            Sink::RubState
        }
        role::PREVIEW => Sink::Preview,
        other => {
            return Err(format_error(
                path,
                format!("{}: unexpected or repeated role {other:?}", info.topic),
            ));
        }
    })
}

/// Decodes one message into the series its channel fills.
fn add_message(
    path: &Path,
    rec: &mut Recording,
    sink: Sink,
    topic: &str,
    data: &[u8],
) -> Result<(), RecordError> {
    let contiguous = |first: u64, len: usize| {
        if first == len as u64 {
            Ok(())
        } else {
            Err(format_error(
                path,
                format!("{topic}: block starts at sample {first}, expected {len}"),
            ))
        }
    };
    match sink {
        Sink::Accel(i) | Sink::Truth(i) => {
            let signal = match sink {
                Sink::Accel(_) => &mut rec.accel[i],
                _ => &mut rec.truth[i],
            };
            let block: msg::SampleBlock = decode(path, topic, data)?;
            contiguous(block.first_sample, signal.samples.len())?;
            signal.samples.extend_from_slice(&block.samples);
        }
        Sink::Tach(i) => {
            let pulse: msg::TachPulse = decode(path, topic, data)?;
            rec.tach[i].pulse_times_s.push(pulse.time_s);
        }
        Sink::Speed(i) => {
            let speed: msg::RotorSpeed = decode(path, topic, data)?;
            rec.speeds[i].rpm.push(speed.rpm);
        }
        Sink::RubEvents => {
            let e: msg::RubEvent = decode(path, topic, data)?;
            rec.rub_events.push(RubEvent {
                start_s: e.start_s,
                end_s: e.end_s,
                blade: e.blade,
                peak_force_n: e.peak_force_n,
                peak_penetration_m: e.peak_penetration_m,
            });
        }
        Sink::RubState => {
            let block: msg::RubStateBlock = decode(path, topic, data)?;
            let flags = &mut rec.rub_state.in_contact;
            contiguous(block.first_sample, flags.len())?;
            flags.extend(block.in_contact.iter().map(|&b| b != 0));
        }
        Sink::Preview => {}
    }
    Ok(())
}

/// Values read so far into the series of `sink` (`None` for previews).
fn len(rec: &Recording, sink: Sink) -> Option<usize> {
    Some(match sink {
        Sink::Accel(i) => rec.accel[i].samples.len(),
        Sink::Truth(i) => rec.truth[i].samples.len(),
        Sink::Tach(i) => rec.tach[i].pulse_times_s.len(),
        Sink::Speed(i) => rec.speeds[i].rpm.len(),
        Sink::RubEvents => rec.rub_events.len(),
        Sink::RubState => rec.rub_state.in_contact.len(),
        Sink::Preview => return None,
    })
}

fn decode<M: Message + Default>(path: &Path, topic: &str, data: &[u8]) -> Result<M, RecordError> {
    M::decode(data).map_err(|source| RecordError::Decode {
        path: path.to_owned(),
        topic: topic.to_owned(),
        source,
    })
}

fn mcap_error<'a>(path: &'a Path, action: &'static str) -> impl Fn(McapError) -> RecordError + 'a {
    move |source| RecordError::Mcap {
        path: path.to_owned(),
        action,
        source,
    }
}
