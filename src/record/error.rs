//! Errors of writing and reading recordings, each naming the file involved.

use std::io;
use std::path::PathBuf;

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
    /// The MCAP layer failed to write or parse the file.
    #[error("{}: MCAP: cannot {action}: {source}", path.display())]
    Mcap {
        path: PathBuf,
        action: &'static str,
        source: mcap::McapError,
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
}
