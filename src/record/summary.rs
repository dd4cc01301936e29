//! A cheap look at a recording for `rubsim inspect`: the label, parameters
//! and channel list with durations, read from the summary section and the
//! metadata records only (no message data is read or decompressed).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

use mcap::records::{Metadata, Record};
use mcap::sans_io::{SummaryReadEvent, SummaryReader, SummaryReaderOptions};
use mcap::{McapError, McapResult};

use super::RecordError;
use super::layout::Content;
use super::parse::{ChannelInfo, FileRecords, format_error};
use crate::bounded_read::{ReadError, open_regular};
use crate::limits::MAX_READ_BYTES;

/// Bytes after the summary CRC: the CRC itself (4) and the end magic (8).
const AFTER_CRC: u64 = 4 + 8;
/// The footer record: opcode, length, summary start, summary offset
/// start, CRC.
const FOOTER: u64 = 1 + 8 + 8 + 8 + 4;

/// What [`summary`] tells about a file.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingSummary {
    /// What the file holds.
    pub content: Content,
    /// Absolute time of sample 0, ns since the Unix epoch.
    pub start_time_ns: u64,
    /// The `rubsim.recording` record (empty in a truth sidecar).
    pub info: BTreeMap<String, String>,
    /// The `rubsim.label` metadata record (empty in a measured file).
    pub label: BTreeMap<String, String>,
    /// The `rubsim.parameters` metadata record (empty in a measured file).
    pub parameters: BTreeMap<String, String>,
    /// Every channel, in channel-id order.
    pub channels: Vec<ChannelSummary>,
    /// Messages in the file, all channels.
    pub message_count: u64,
    /// File size in bytes.
    pub file_bytes: u64,
    /// The chunks holding the messages.
    pub chunks: ChunkSummary,
}

/// The chunks of a file, from its chunk indexes.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct ChunkSummary {
    /// Number of chunks.
    pub count: usize,
    /// Each compression used, once, in file order (`""`: none).
    pub compressions: Vec<String>,
    /// Bytes of the chunks' records as stored.
    pub stored_bytes: u64,
    /// Bytes of the chunks' records uncompressed.
    pub uncompressed_bytes: u64,
}

/// One channel of a [`RecordingSummary`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelSummary {
    pub topic: String,
    /// One of the [`super::layout::role`] names.
    pub role: String,
    /// Signal or spool name; empty for the rub channels.
    pub name: String,
    /// Unit of the values.
    pub unit: String,
    /// Sample rate in Hz; `None` for tach pulses and rub events.
    pub sample_rate_hz: Option<f64>,
    /// Samples, pulses or events.
    pub count: usize,
    /// `count / sample_rate_hz` in s, for sampled channels.
    pub duration_s: Option<f64>,
    /// Messages on this channel.
    pub messages: u64,
}

/// Reads the summary of the recording at `path`.
pub fn summary(path: &Path) -> Result<RecordingSummary, RecordError> {
    let mcap_error = |source| RecordError::Mcap {
        path: path.to_owned(),
        action: "read summary",
        error: source,
    };
    let refused = |source| RecordError::Read {
        path: path.to_owned(),
        why: source,
    };
    let (mut file, meta) = open_regular(path).map_err(refused)?;
    let file_bytes = meta.len();
    (MAX_READ_BYTES.check("the file", file_bytes)).map_err(|e| refused(ReadError::TooLarge(e)))?;
    check_summary_crc(&mut file, file_bytes).map_err(mcap_error)?;
    let summary = read_summary(&mut file, file_bytes)
        .map_err(mcap_error)?
        .ok_or_else(|| format_error(path, "no summary section".into()))?;
    let metadata = (summary.metadata_indexes.iter())
        .map(|index| read_metadata(&mut file, file_bytes, index.offset, index.length))
        .collect::<McapResult<_>>()
        .map_err(mcap_error)?;
    let records = FileRecords::new(path, metadata)?;
    let mut chunks = ChunkSummary::default();
    for c in &summary.chunk_indexes {
        chunks.count += 1;
        chunks.stored_bytes += c.compressed_size;
        chunks.uncompressed_bytes += c.uncompressed_size;
        if !chunks.compressions.contains(&c.compression) {
            chunks.compressions.push(c.compression.clone());
        }
    }
    let stats = summary.stats.unwrap_or_default();
    let mut channels: Vec<_> = summary.channels.values().collect();
    channels.sort_by_key(|c| c.id);
    let channels = (channels.into_iter())
        .map(|channel| {
            let info = ChannelInfo::new(path, channel)?;
            Ok(ChannelSummary {
                topic: info.topic.to_owned(),
                role: info.role.to_owned(),
                name: info.name.to_owned(),
                unit: info.unit.to_owned(),
                sample_rate_hz: info.sample_rate_hz,
                count: info.count,
                duration_s: info.sample_rate_hz.map(|rate| info.count as f64 / rate),
                messages: (stats.channel_message_counts.get(&channel.id).copied()).unwrap_or(0),
            })
        })
        .collect::<Result<_, RecordError>>()?;
    Ok(RecordingSummary {
        content: records.content,
        start_time_ns: records.start_time_ns,
        info: records.info,
        label: records.label,
        parameters: records.parameters,
        channels,
        message_count: stats.message_count,
        file_bytes,
        chunks,
    })
}

/// The summary section, read by seeking to it (the data section is skipped).
fn read_summary(file: &mut File, size: u64) -> McapResult<Option<mcap::Summary>> {
    let mut reader =
        SummaryReader::new_with_options(SummaryReaderOptions::default().with_file_size(size));
    while let Some(event) = reader.next_event() {
        match event? {
            SummaryReadEvent::ReadRequest(n) => {
                let read = file.read(reader.insert(n))?;
                reader.notify_read(read);
            }
            SummaryReadEvent::SeekRequest(to) => reader.notify_seeked(file.seek(to)?),
        }
    }
    Ok(reader.finish())
}

/// Checks the footer's summary CRC: the CRC-32 of every byte from the
/// start of the summary section (or of the footer, if there is none) up to
/// the CRC field. A CRC of 0 means "not computed" (MCAP).
fn check_summary_crc(file: &mut File, size: u64) -> McapResult<()> {
    let footer_start = size
        .checked_sub(FOOTER + 8)
        .ok_or(McapError::UnexpectedEof)?;
    let mut footer = [0u8; FOOTER as usize];
    file.seek(SeekFrom::Start(footer_start))?;
    file.read_exact(&mut footer)?;
    let field = |at: usize| u64::from_le_bytes(footer[at..at + 8].try_into().expect("8 bytes"));
    let summary_start = field(9);
    let saved = u32::from_le_bytes(footer[25..29].try_into().expect("4 bytes"));
    let start = if summary_start == 0 {
        footer_start
    } else {
        summary_start
    };
    if saved == 0 {
        return Ok(());
    }
    if start > footer_start {
        return Err(McapError::BadFooter);
    }
    let mut covered = vec![0; (size - AFTER_CRC - start) as usize];
    file.seek(SeekFrom::Start(start))?;
    file.read_exact(&mut covered)?;
    let calculated = crc32fast::hash(&covered);
    if calculated == saved {
        Ok(())
    } else {
        Err(McapError::BadSummaryCrc { saved, calculated })
    }
}

/// The metadata record of `length` bytes at `offset` (opcode, u64 length,
/// body), which must lie inside the file of `size` bytes.
fn read_metadata(file: &mut File, size: u64, offset: u64, length: u64) -> McapResult<Metadata> {
    const HEADER: usize = 1 + 8;
    if offset.checked_add(length).is_none_or(|end| end > size) {
        return Err(McapError::BadIndex);
    }
    let mut record = vec![0; usize::try_from(length).map_err(|_| McapError::BadIndex)?];
    file.seek(SeekFrom::Start(offset))?;
    file.read_exact(&mut record)?;
    if record.len() < HEADER {
        return Err(McapError::BadIndex);
    }
    match mcap::parse_record(record[0], &record[HEADER..])? {
        Record::Metadata(metadata) => Ok(metadata),
        _ => Err(McapError::BadIndex),
    }
}
