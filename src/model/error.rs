//! Errors of reading and checking a model file. Every message names the file,
//! the field path and what is allowed, so a user can fix the file unaided.

use std::path::PathBuf;

/// Why a model file was refused.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The model file.
        file: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The text is not TOML of the model-file shape (unknown key, missing
    /// field, wrong type, bad syntax).
    #[error("{file}: field `{path}`: {message}")]
    Parse {
        /// The model file.
        file: PathBuf,
        /// Dotted path of the offending field, e.g. `components[0].kind`.
        path: String,
        /// The parser's explanation, with the allowed keys or type.
        message: String,
    },
    /// A value of the right type but outside what is physically allowed.
    #[error("{file}: field `{path}` = {value}: allowed: {allowed}")]
    Invalid {
        /// The model file.
        file: PathBuf,
        /// Dotted path of the offending field.
        path: String,
        /// The value found, as written.
        value: String,
        /// What would be accepted.
        allowed: String,
    },
}
