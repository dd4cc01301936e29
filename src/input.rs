//! Reading and checking input files (model and scenario TOML). Every error
//! names the file, the field path and what is allowed, so a user can fix
//! the file unaided.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

/// Why an input file was refused.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The input file.
        file: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The text is not TOML of the expected shape (unknown key, missing
    /// field, wrong type, bad syntax).
    #[error("{file}: field `{path}`: {message}")]
    Parse {
        /// The input file.
        file: PathBuf,
        /// Dotted path of the offending field, e.g. `components[0].kind`.
        path: String,
        /// The parser's explanation, with the allowed keys or type.
        message: String,
    },
    /// A value of the right type but outside what is physically allowed.
    #[error("{file}: field `{path}` = {value}: allowed: {allowed}")]
    Invalid {
        /// The input file.
        file: PathBuf,
        /// Dotted path of the offending field.
        path: String,
        /// The value found, as written.
        value: String,
        /// What would be accepted.
        allowed: String,
    },
}

/// Reads a TOML file into `T`.
pub fn load_toml<T: DeserializeOwned>(path: &Path) -> Result<T, InputError> {
    let text = std::fs::read_to_string(path).map_err(|source| InputError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    parse_toml(&text, path)
}

/// Parses TOML text into `T`; `path` only names it in errors, which carry
/// the dotted field path of the offending value.
pub fn parse_toml<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T, InputError> {
    let parse_error = |field: String, message: String| InputError::Parse {
        file: path.to_path_buf(),
        path: field,
        message,
    };
    let de = toml::Deserializer::parse(text)
        .map_err(|e| parse_error("(document)".into(), e.to_string()))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        parse_error(field, e.into_inner().to_string().trim().to_string())
    })
}

/// Builds the value errors of one file.
pub struct Checker {
    file: PathBuf,
}

impl Checker {
    /// A checker for the named file.
    pub fn new(file: &Path) -> Checker {
        Checker {
            file: file.to_path_buf(),
        }
    }

    /// An error for field `path` holding `value`.
    pub fn fail(&self, path: &str, value: &str, allowed: &str) -> InputError {
        InputError::Invalid {
            file: self.file.clone(),
            path: path.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    /// A finite number.
    pub fn finite(&self, path: &str, v: f64) -> Result<(), InputError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.fail(path, &v.to_string(), "a finite number"))
        }
    }

    /// A finite number > 0 in `unit`.
    pub fn positive(&self, path: &str, v: f64, unit: &str) -> Result<(), InputError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.fail(
                path,
                &v.to_string(),
                &format!("a finite number > 0 ({unit})"),
            ))
        }
    }

    /// A finite number ≥ 0 in `unit`.
    pub fn non_negative(&self, path: &str, v: f64, unit: &str) -> Result<(), InputError> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.fail(
                path,
                &v.to_string(),
                &format!("a finite number ≥ 0 ({unit})"),
            ))
        }
    }

    /// A finite number in `[low, high]`, described as `allowed`.
    pub fn within(
        &self,
        path: &str,
        v: f64,
        low: f64,
        high: f64,
        allowed: &str,
    ) -> Result<(), InputError> {
        if v.is_finite() && (low..=high).contains(&v) {
            Ok(())
        } else {
            Err(self.fail(path, &v.to_string(), allowed))
        }
    }

    /// A 1-based node number, returned 0-based.
    pub fn node(&self, path: &str, n: usize, nodes: usize) -> Result<usize, InputError> {
        if (1..=nodes).contains(&n) {
            Ok(n - 1)
        } else {
            Err(self.fail(
                path,
                &n.to_string(),
                &format!("a node number from 1 to {nodes}"),
            ))
        }
    }
}
