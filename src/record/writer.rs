//! Writes a [`Recording`] as one complete MCAP file, or as a measured file
//! and its truth sidecar: protobuf messages interleaved in log-time order,
//! then the metadata records and (with the truth) the `scenario.json`
//! attachment. The output is byte-deterministic (single-threaded zstd) and
//! appears atomically.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use mcap::records::{MessageHeader, Metadata};
use mcap::{Attachment, Compression, McapError, McapResult, Writer};

use super::interleave::merge;
use super::layout::{
    self, Content, FORMAT_RECORD, LABEL_RECORD, PARAMETERS_RECORD, RECORDING_RECORD, truth_path,
};
use super::schema::{MESSAGE_ENCODING, SCHEMA_ENCODING, descriptor_set};
use super::streams::streams;
use super::validate::validate;
use super::{RecordError, Recording};
use crate::atomic::write_file as write_atomically;

/// Layout choices; the defaults are the documented layout.
#[derive(Debug, Clone, PartialEq)]
pub struct WriteOptions {
    /// Duration of one block message in s (0.01 s = 256 samples at 25.6 kHz).
    pub block_duration_s: f64,
    /// Rate of the envelope (and contact) windows in Hz.
    pub envelope_rate_hz: f64,
    /// Also write every accel and truth sample as its own message
    /// (`<signal topic>/sample`): full rate in any plot panel, ~36 bytes
    /// per sample (7.4 MB per 2 s of four 25.6 kHz channels); for short
    /// recordings.
    pub per_sample: bool,
}

impl Default for WriteOptions {
    fn default() -> Self {
        Self {
            block_duration_s: 0.01,
            envelope_rate_hz: 1000.0,
            per_sample: false,
        }
    }
}

/// Writes `rec` to `path` as one complete file with the default
/// [`WriteOptions`].
pub fn write(path: &Path, rec: &Recording) -> Result<(), RecordError> {
    write_with(path, rec, &WriteOptions::default())
}

/// Writes `rec` to `path` as one complete file. The file appears only when
/// complete; on error nothing is left behind and an existing file at
/// `path` is untouched.
pub fn write_with(path: &Path, rec: &Recording, opts: &WriteOptions) -> Result<(), RecordError> {
    write_content(path, rec, opts, Content::Complete)
}

/// Writes `rec` as a measured file at `path` and its truth sidecar at
/// [`truth_path`]`(path)`, the sidecar first: a measured file never stands
/// without its truth. Each appears only when complete.
pub fn write_split(path: &Path, rec: &Recording, opts: &WriteOptions) -> Result<(), RecordError> {
    write_content(&truth_path(path), rec, opts, Content::Truth)?;
    write_content(path, rec, opts, Content::Measured)
}

fn write_content(
    path: &Path,
    rec: &Recording,
    opts: &WriteOptions,
    content: Content,
) -> Result<(), RecordError> {
    validate(rec, opts).map_err(|what| RecordError::Invalid {
        path: path.to_owned(),
        what,
    })?;
    write_atomically(path, |file| {
        encode(file, rec, opts, content).map_err(|source| RecordError::Mcap {
            path: path.to_owned(),
            action: "write",
            error: source,
        })
    })
}

/// The whole file, written to `file`, which is handed back flushed. A
/// measured file is stored uncompressed: compressed float samples shrink
/// with their amplitude (zstd: 40 % of the raw size at 0.03 m/s² RMS, 93 %
/// at 100 m/s²), so a compressed file's size would tell a rub from a
/// healthy engine.
fn encode(file: File, rec: &Recording, opts: &WriteOptions, content: Content) -> McapResult<File> {
    let compression = match content {
        Content::Measured => None,
        Content::Complete | Content::Truth => Some(Compression::Zstd),
    };
    let mut writer = mcap::WriteOptions::new()
        .compression(compression)
        .compression_threads(0)
        .library(concat!("rubsim/", env!("CARGO_PKG_VERSION")))
        .create(BufWriter::new(file))?;
    write_messages(&mut writer, rec, opts, content)?;
    write_records(&mut writer, rec, opts, content)?;
    writer.finish()?;
    (writer.into_inner().into_inner()).map_err(|e| McapError::Io(e.into_error()))
}

/// Registers every channel, then writes all messages merged by log time.
fn write_messages<W: std::io::Write + std::io::Seek>(
    writer: &mut Writer<W>,
    rec: &Recording,
    opts: &WriteOptions,
    content: Content,
) -> McapResult<()> {
    let descriptors = descriptor_set();
    let mut channels = Vec::new();
    let mut sources = Vec::new();
    for stream in streams(rec, opts, content) {
        let schema = writer.add_schema(&stream.schema, SCHEMA_ENCODING, descriptors)?;
        let channel =
            writer.add_channel(schema, &stream.topic, MESSAGE_ENCODING, &stream.metadata)?;
        channels.push(channel);
        sources.push(stream.messages);
    }
    let mut sequences = vec![0u32; channels.len()];
    for (i, message) in merge(sources) {
        let header = MessageHeader {
            channel_id: channels[i],
            sequence: sequences[i],
            log_time: message.log_time_ns,
            publish_time: message.log_time_ns,
        };
        writer.write_to_known_channel(&header, &message.data)?;
        sequences[i] += 1;
    }
    Ok(())
}

/// Metadata records and the scenario attachment, once, after the messages
/// (each closes the current chunk): the format record always; the
/// recording record with the measured channels; label, parameters and the
/// scenario with the truth. A file does not name its sidecar: the pair is
/// found by name ([`truth_path`]), so two copies of one recording under
/// other names hold the same bytes.
fn write_records<W: std::io::Write + std::io::Seek>(
    writer: &mut Writer<W>,
    rec: &Recording,
    opts: &WriteOptions,
    content: Content,
) -> McapResult<()> {
    let format = [
        ("format_version", layout::FORMAT_VERSION.to_owned()),
        ("content", content.name().to_owned()),
        ("start_time_ns", rec.start_time_ns.to_string()),
        ("block_duration_s", opts.block_duration_s.to_string()),
        ("envelope_rate_hz", opts.envelope_rate_hz.to_string()),
        ("per_sample", opts.per_sample.to_string()),
        ("rubsim_version", env!("CARGO_PKG_VERSION").to_owned()),
    ];
    let mut records: Vec<(&str, BTreeMap<String, String>)> = vec![(
        FORMAT_RECORD,
        format.into_iter().map(|(k, v)| (k.to_owned(), v)).collect(),
    )];
    if content.has_measured() {
        records.push((RECORDING_RECORD, rec.info.clone()));
    }
    if content.has_truth() {
        records.push((LABEL_RECORD, rec.label.clone()));
        records.push((PARAMETERS_RECORD, rec.parameters.clone()));
    }
    for (name, metadata) in records {
        writer.write_metadata(&Metadata {
            name: name.to_owned(),
            metadata,
        })?;
    }
    if !content.has_truth() {
        return Ok(());
    }
    writer.attach(&Attachment {
        log_time: rec.start_time_ns,
        create_time: rec.start_time_ns,
        name: layout::SCENARIO_ATTACHMENT.to_owned(),
        media_type: layout::SCENARIO_MEDIA_TYPE.to_owned(),
        data: Cow::Borrowed(rec.scenario_json.as_bytes()),
    })
}
