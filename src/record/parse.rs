//! Turns channel metadata and metadata records back into typed facts;
//! shared by the full reader and the cheap summary.

use std::collections::BTreeMap;
use std::path::Path;
use std::str::FromStr;

use mcap::records::Metadata;

use super::RecordError;
use super::layout::{
    Content, FORMAT_RECORD, FORMAT_VERSION, LABEL_RECORD, PARAMETERS_RECORD, RECORDING_RECORD, key,
};

/// The layout facts of one channel, from its metadata.
pub(crate) struct ChannelInfo<'c> {
    pub topic: &'c str,
    pub role: &'c str,
    /// Signal or spool name; empty for the rub channels.
    pub name: &'c str,
    pub unit: &'c str,
    /// Sample rate in Hz; `None` for tach pulses and rub events.
    pub sample_rate_hz: Option<f64>,
    /// Number of samples, pulses or events.
    pub count: usize,
}

impl<'c> ChannelInfo<'c> {
    pub(crate) fn new(path: &Path, channel: &'c mcap::Channel) -> Result<Self, RecordError> {
        let meta = &channel.metadata;
        let text = |k: &str| meta.get(k).map(String::as_str);
        let required = |k: &str| {
            text(k).ok_or_else(|| format_error(path, format!("{}: no {k:?}", channel.topic)))
        };
        Ok(Self {
            topic: &channel.topic,
            role: required(key::ROLE)?,
            name: text(key::NAME).unwrap_or(""),
            unit: required(key::UNIT)?,
            sample_rate_hz: (text(key::SAMPLE_RATE_HZ))
                .map(|v| number(path, &channel.topic, key::SAMPLE_RATE_HZ, v))
                .transpose()?,
            count: number(path, &channel.topic, key::COUNT, required(key::COUNT)?)?,
        })
    }

    /// The sample rate, which this channel's role requires.
    pub(crate) fn rate(&self, path: &Path) -> Result<f64, RecordError> {
        self.sample_rate_hz
            .ok_or_else(|| format_error(path, format!("{}: no sample rate", self.topic)))
    }
}

/// The caller's sensor metadata of a signal channel, prefix stripped.
pub(crate) fn sensor_metadata(channel: &mcap::Channel) -> BTreeMap<String, String> {
    (channel.metadata.iter())
        .filter_map(|(k, v)| Some((k.strip_prefix(key::SENSOR_PREFIX)?.to_owned(), v.clone())))
        .collect()
}

/// What the file's metadata records hold.
pub(crate) struct FileRecords {
    /// What the file holds.
    pub content: Content,
    /// `rubsim.recording` (files with the measured channels; else empty).
    pub info: BTreeMap<String, String>,
    /// `rubsim.label` (files with the truth; else empty).
    pub label: BTreeMap<String, String>,
    /// `rubsim.parameters` (files with the truth; else empty).
    pub parameters: BTreeMap<String, String>,
    /// Absolute time of sample 0, ns since the Unix epoch.
    pub start_time_ns: u64,
}

impl FileRecords {
    pub(crate) fn new(path: &Path, records: Vec<Metadata>) -> Result<Self, RecordError> {
        let mut by_name: BTreeMap<String, BTreeMap<String, String>> =
            records.into_iter().map(|m| (m.name, m.metadata)).collect();
        let mut take = |name: &str| {
            by_name
                .remove(name)
                .ok_or_else(|| format_error(path, format!("no {name:?} metadata record")))
        };
        let format = take(FORMAT_RECORD)?;
        let field = |k: &str| {
            format
                .get(k)
                .map(String::as_str)
                .ok_or_else(|| format_error(path, format!("{FORMAT_RECORD} has no {k:?}")))
        };
        let version = field("format_version")?;
        if version != FORMAT_VERSION {
            return Err(format_error(
                path,
                format!("format version {version}; this reader reads {FORMAT_VERSION}"),
            ));
        }
        let content = Content::from_name(field("content")?).ok_or_else(|| {
            format_error(
                path,
                format!(
                    "{FORMAT_RECORD}: content {:?} is none of complete, measured, truth",
                    field("content").unwrap_or("")
                ),
            )
        })?;
        let mut take_if = |wanted: bool, name: &str| {
            if wanted {
                take(name)
            } else {
                Ok(BTreeMap::new())
            }
        };
        Ok(Self {
            content,
            start_time_ns: number(
                path,
                FORMAT_RECORD,
                "start_time_ns",
                field("start_time_ns")?,
            )?,
            info: take_if(content.has_measured(), RECORDING_RECORD)?,
            label: take_if(content.has_truth(), LABEL_RECORD)?,
            parameters: take_if(content.has_truth(), PARAMETERS_RECORD)?,
        })
    }
}

/// Parses the number stored under `key` in `place`.
fn number<T: FromStr>(path: &Path, place: &str, key: &str, text: &str) -> Result<T, RecordError> {
    text.parse()
        .map_err(|_| format_error(path, format!("{place}: {key} = {text:?} is not a number")))
}

pub(crate) fn format_error(path: &Path, what: String) -> RecordError {
    RecordError::Format {
        path: path.to_owned(),
        what,
    }
}
