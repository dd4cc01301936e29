//! Reads a rubsim MCAP file (a complete one, or a measured one with its
//! truth sidecar) back into a [`Recording`]: samples bit-exact, chunk CRCs
//! checked, every block checked for gaps and every channel for the count
//! its metadata declares.

use std::collections::HashMap;
use std::path::Path;

use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use mcap::{McapError, Summary};
use prost::Message;

use super::layout::{Content, SCENARIO_ATTACHMENT, role, truth_path};
use super::messages as msg;
use super::parse::{ChannelInfo, FileRecords, format_error, sensor_metadata};
use super::recording::{RubEvent, RubState, Signal, SpeedSeries, TachTrain};
use super::{RecordError, Recording, summary};
use crate::bounded_read::read_whole;
use crate::limits::MAX_READ_BYTES;

/// Values reserved per series before reading (16 Mi): a count in the
/// file's metadata is checked against the file but still not trusted with
/// an allocation of its size; a series longer than this grows as read.
const MAX_RESERVED: usize = 1 << 24;

/// Where the messages of one channel go.
#[derive(Clone, Copy)]
enum Sink {
    Accel(usize),
    Truth(usize),
    Tach(usize),
    Speed(usize),
    RubEvents,
    RubState,
    /// Not read: an envelope, per-sample, log or contact channel (derived
    /// from another, not part of the recording) or a truth signal that was
    /// not asked for.
    Skip,
}

/// Which sampled signals to decode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signals {
    /// Accelerometer and ground-truth signals: the whole recording.
    All,
    /// Accelerometer signals only (what a diagnostic algorithm sees):
    /// [`Recording::truth`] stays empty. Tach, speeds, rub events and state,
    /// label and parameters are read as with `All`.
    Measured,
}

/// Reads the whole recording at `path`: a complete file, or a measured
/// file with its truth sidecar ([`truth_path`]) when that exists.
pub fn read(path: &Path) -> Result<Recording, RecordError> {
    read_signals(path, Signals::All)
}

/// Reads the recording at `path` with the sampled signals `signals`; chunk
/// CRCs, block continuity and counts are checked on everything decoded.
/// A measured file is read with its truth sidecar when that exists — with
/// `Measured`, only the sidecar's label and parameters (its summary and
/// metadata records; no message is decoded) — and alone when it does not
/// (label, parameters and truth then stay empty). A truth sidecar alone is
/// refused: it is read through its measured file.
pub fn read_signals(path: &Path, signals: Signals) -> Result<Recording, RecordError> {
    let (mut rec, content) = read_one(path, signals)?;
    match content {
        Content::Complete => Ok(rec),
        Content::Truth => Err(format_error(
            path,
            "a truth sidecar; read its measured recording (the same name without .truth)".into(),
        )),
        Content::Measured => {
            let sidecar = truth_path(path);
            if !sidecar.exists() {
                return Ok(rec);
            }
            if signals == Signals::Measured {
                let s = summary(&sidecar)?;
                check_sidecar(&sidecar, s.content, s.start_time_ns, rec.start_time_ns)?;
                (rec.label, rec.parameters) = (s.label, s.parameters);
                return Ok(rec);
            }
            let (truth, content) = read_one(&sidecar, Signals::All)?;
            check_sidecar(&sidecar, content, truth.start_time_ns, rec.start_time_ns)?;
            rec.truth = truth.truth;
            rec.rub_events = truth.rub_events;
            rec.rub_state = truth.rub_state;
            rec.label = truth.label;
            rec.parameters = truth.parameters;
            rec.scenario_json = truth.scenario_json;
            Ok(rec)
        }
    }
}

/// A sidecar must be a truth file on the measured file's time base.
fn check_sidecar(
    path: &Path,
    content: Content,
    start: u64,
    measured_start: u64,
) -> Result<(), RecordError> {
    if content != Content::Truth {
        return Err(format_error(
            path,
            format!("a {} file where a truth sidecar belongs", content.name()),
        ));
    }
    if start != measured_start {
        return Err(format_error(
            path,
            format!("starts at {start} ns, its measured file at {measured_start} ns"),
        ));
    }
    Ok(())
}

/// Reads one file, whatever its content.
fn read_one(path: &Path, signals: Signals) -> Result<(Recording, Content), RecordError> {
    let bytes = read_whole(path, &MAX_READ_BYTES).map_err(|source| RecordError::Read {
        path: path.to_owned(),
        why: source,
    })?;
    let summary = Summary::read(&bytes)
        .map_err(mcap_error(path, "read summary"))?
        .ok_or_else(|| format_error(path, "no summary section".into()))?;
    let (mut rec, content) = empty_recording(path, &bytes, &summary)?;
    let mut channels: Vec<_> = summary.channels.values().collect();
    channels.sort_by_key(|c| c.id);
    let message_bytes =
        (summary.chunk_indexes.iter()).fold(0u64, |sum, c| sum.saturating_add(c.uncompressed_size));
    let mut sinks = HashMap::new();
    for channel in channels {
        let info = ChannelInfo::new(path, channel)?;
        // Every value takes at least one byte of message data.
        if info.count as u64 > message_bytes {
            return Err(format_error(
                path,
                format!(
                    "{}: count = {} in its metadata, more than the {message_bytes} bytes of \
                     messages the file holds",
                    info.topic, info.count
                ),
            ));
        }
        let sink = add_channel(path, &mut rec, &info, channel, signals)?;
        sinks.insert(channel.id, (sink, info.count));
    }
    // A written rate is > 0 (validated), so 0 Hz means "no rub_state channel".
    if content.has_truth() && rec.rub_state.sample_rate_hz == 0.0 {
        return Err(format_error(path, "no rub_state channel".into()));
    }
    let record_limit = MAX_READ_BYTES
        .value()
        .map_err(|e| format_error(path, e.to_string()))?;
    for_each_message(&bytes, record_limit, |id, data| {
        let (sink, _) = sinks
            .get(&id)
            .ok_or_else(|| format_error(path, format!("channel {id}: not in summary")))?;
        if !matches!(sink, Sink::Skip) {
            let topic = &summary.channels[&id].topic;
            add_message(path, &mut rec, *sink, topic, data)?;
        }
        Ok(())
    })
    .map_err(|e| match e {
        Visit::Mcap(source) => mcap_error(path, "read messages")(source),
        Visit::Sink(e) => e,
    })?;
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
    Ok((rec, content))
}

/// The recording with its metadata, attachment (files with the truth) and
/// no channels yet.
fn empty_recording(
    path: &Path,
    bytes: &[u8],
    summary: &Summary,
) -> Result<(Recording, Content), RecordError> {
    let metadata = (summary.metadata_indexes.iter())
        .map(|index| mcap::read::metadata(bytes, index))
        .collect::<Result<_, _>>()
        .map_err(mcap_error(path, "read metadata"))?;
    let records = FileRecords::new(path, metadata)?;
    let scenario_json = if records.content.has_truth() {
        let scenario = (summary.attachment_indexes.iter())
            .find(|index| index.name == SCENARIO_ATTACHMENT)
            .ok_or_else(|| format_error(path, format!("no {SCENARIO_ATTACHMENT} attachment")))?;
        let scenario =
            mcap::read::attachment(bytes, scenario).map_err(mcap_error(path, "read attachment"))?;
        String::from_utf8(scenario.data.into_owned())
            .map_err(|_| format_error(path, format!("{SCENARIO_ATTACHMENT} is not UTF-8")))?
    } else {
        String::new()
    };
    let rec = Recording {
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
        info: records.info,
        label: records.label,
        parameters: records.parameters,
        scenario_json,
    };
    Ok((rec, records.content))
}

/// Adds the empty series a channel fills to `rec`; says where it went.
fn add_channel(
    path: &Path,
    rec: &mut Recording,
    info: &ChannelInfo,
    channel: &mcap::Channel,
    signals: Signals,
) -> Result<Sink, RecordError> {
    let signal = || -> Result<Signal, RecordError> {
        Ok(Signal {
            name: info.name.to_owned(),
            unit: info.unit.to_owned(),
            sample_rate_hz: info.rate(path)?,
            samples: Vec::with_capacity(info.count.min(MAX_RESERVED)),
            metadata: sensor_metadata(channel),
        })
    };
    Ok(match info.role {
        role::ACCEL => {
            rec.accel.push(signal()?);
            Sink::Accel(rec.accel.len() - 1)
        }
        role::TRUTH if signals == Signals::Measured => Sink::Skip,
        role::TRUTH => {
            rec.truth.push(signal()?);
            Sink::Truth(rec.truth.len() - 1)
        }
        role::TACH => {
            rec.tach.push(TachTrain {
                spool: info.name.to_owned(),
                pulse_times_s: Vec::with_capacity(info.count.min(MAX_RESERVED)),
            });
            Sink::Tach(rec.tach.len() - 1)
        }
        role::SPEED => {
            rec.speeds.push(SpeedSeries {
                spool: info.name.to_owned(),
                sample_rate_hz: info.rate(path)?,
                rpm: Vec::with_capacity(info.count.min(MAX_RESERVED)),
            });
            Sink::Speed(rec.speeds.len() - 1)
        }
        role::RUB_EVENTS => Sink::RubEvents,
        role::RUB_STATE if rec.rub_state.sample_rate_hz == 0.0 => {
            rec.rub_state.sample_rate_hz = info.rate(path)?;
            Sink::RubState
        }
        role::ENVELOPE | role::SAMPLE | role::RUB_LOG | role::RUB_CONTACT => Sink::Skip,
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
        Sink::Skip => {}
    }
    Ok(())
}

/// Values read so far into the series of `sink` (`None` if skipped).
fn len(rec: &Recording, sink: Sink) -> Option<usize> {
    Some(match sink {
        Sink::Accel(i) => rec.accel[i].samples.len(),
        Sink::Truth(i) => rec.truth[i].samples.len(),
        Sink::Tach(i) => rec.tach[i].pulse_times_s.len(),
        Sink::Speed(i) => rec.speeds[i].rpm.len(),
        Sink::RubEvents => rec.rub_events.len(),
        Sink::RubState => rec.rub_state.in_contact.len(),
        Sink::Skip => return None,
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
        error: source,
    }
}

/// Why [`for_each_message`] stopped.
enum Visit {
    Mcap(McapError),
    Sink(RecordError),
}

impl From<McapError> for Visit {
    fn from(e: McapError) -> Self {
        Visit::Mcap(e)
    }
}

impl From<RecordError> for Visit {
    fn from(e: RecordError) -> Self {
        Visit::Sink(e)
    }
}

/// Calls `f(channel id, message data)` for every message of the MCAP file
/// in `bytes`, in file order. Each chunk is decompressed whole and its CRC
/// checked before any of its messages is passed on (mcap's "prevalidate"
/// option: one bulk decompression per chunk instead of a streamed one per
/// record, which cost most of the read time with 20 000 small envelope
/// messages per file). The data-section CRC (which covers the magic and
/// the header record) and the summary CRC (the summary and the footer) are
/// checked too, so a flipped byte anywhere in the file is an error; no
/// record, compressed or decompressed, may exceed `record_limit` bytes.
fn for_each_message(
    bytes: &[u8],
    record_limit: u64,
    mut f: impl FnMut(u16, &[u8]) -> Result<(), RecordError>,
) -> Result<(), Visit> {
    let options = LinearReaderOptions::default()
        .with_prevalidate_chunk_crcs(true)
        .with_validate_data_section_crc(true)
        .with_validate_summary_section_crc(true)
        .with_record_length_limit(usize::try_from(record_limit).unwrap_or(usize::MAX));
    let mut reader = LinearReader::new_with_options(options);
    let mut rest = bytes;
    while let Some(event) = reader.next_event() {
        match event? {
            LinearReadEvent::ReadRequest(need) => {
                let n = need.min(rest.len());
                reader.insert(n).copy_from_slice(&rest[..n]);
                reader.notify_read(n);
                rest = &rest[n..];
            }
            LinearReadEvent::Record { opcode, data } if opcode == mcap::records::op::MESSAGE => {
                if let mcap::records::Record::Message { header, data } =
                    mcap::parse_record(opcode, data)?
                {
                    f(header.channel_id, &data)?;
                }
            }
            LinearReadEvent::Record { .. } => {}
        }
    }
    Ok(())
}
