//! Errors of writing and reading recordings, each naming the file involved.

use std::io;
use std::path::PathBuf;

use crate::atomic::WriteError;
use crate::bounded_read::ReadError;

/// What went wrong with which file.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The recording breaks a rule of the format (rate ≤ 0, duplicate name, …).
    #[error("{}: invalid recording: {what}", path.display())]
    Invalid { path: PathBuf, what: String },
    /// A file-system operation failed.
    #[error("{}: cannot {action}: {source}", path.display())]
    Io {
        path: PathBuf,
        action: &'static str,
        source: io::Error,
    },
    /// The MCAP layer failed to write or parse the file. The message gives
    /// the reason in one line ([`reason`]): the parser's own error carries a
    /// multi-line, coloured backtrace with build paths, meant for its
    /// developers, so it is not passed on as a source.
    #[error("{}: MCAP: cannot {action}: {}", path.display(), reason(error))]
    Mcap {
        path: PathBuf,
        action: &'static str,
        error: mcap::McapError,
    },
    /// A message did not decode with its protobuf schema.
    #[error("{}: topic {topic}: cannot decode protobuf message: {source}", path.display())]
    Decode {
        path: PathBuf,
        topic: String,
        source: prost::DecodeError,
    },
    /// The file is valid MCAP but not a well-formed rubsim recording.
    #[error("{}: not a rubsim recording: {what}", path.display())]
    Format { path: PathBuf, what: String },
    /// The output path is taken by something that is not a regular file.
    #[error(transparent)]
    Output(WriteError),
    /// The input is not a regular file, or is larger than the read limit.
    #[error("{}: {why}", path.display())]
    Read { path: PathBuf, why: ReadError },
}

impl From<WriteError> for RecordError {
    fn from(e: WriteError) -> Self {
        match e {
            WriteError::Io {
                path,
                action,
                source,
            } => RecordError::Io {
                path,
                action,
                source,
            },
            target => RecordError::Output(target),
        }
    }
}

/// One line saying why the MCAP layer failed.
pub fn reason(e: &mcap::McapError) -> String {
    let text = match e {
        mcap::McapError::Parse(parse) => match parse.root_cause() {
            binrw::Error::BadMagic { pos, .. } => format!("bad magic number at byte {pos}"),
            binrw::Error::AssertFail { pos, message } => {
                format!("record parse failed at byte {pos}: {message}")
            }
            binrw::Error::Io(io) => format!("record parse failed: {io}"),
            binrw::Error::Custom { pos, .. }
            | binrw::Error::NoVariantMatch { pos }
            | binrw::Error::EnumErrors { pos, .. } => {
                format!("record parse failed at byte {pos}")
            }
            _ => "record parse failed".to_owned(),
        },
        other => other.to_string(),
    };
    crate::input::one_line(&text, 300)
}
