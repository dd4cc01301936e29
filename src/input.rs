//! Reading and checking input files (model and scenario TOML). Every error
//! names the file, the field path and what is allowed, so a user can fix
//! the file unaided. Errors are one line and never quote the file's text:
//! a position (line, column) says where, so a path that reaches a file
//! that is not a rubsim input (`model = "../../etc/shadow"`) shows none of
//! it, and a 50 MB one-line file gives a short message.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use crate::bounded_read::{ReadError, read_whole};
use crate::limits::MAX_TOML_BYTES;

/// Longest parser explanation quoted in an error (characters); longer ones
/// (a huge unexpected value) are cut.
const MAX_MESSAGE_CHARS: usize = 300;

/// Why an input file was refused.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file could not be read (missing, not a regular file, too large).
    #[error("{file}: {why}")]
    Io {
        /// The input file.
        file: PathBuf,
        /// Why.
        why: ReadError,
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

/// Reads a TOML file into `T`: a regular file of at most
/// [`MAX_TOML_BYTES`], UTF-8.
pub fn load_toml<T: DeserializeOwned>(path: &Path) -> Result<T, InputError> {
    let io = |why| InputError::Io {
        file: path.to_path_buf(),
        why,
    };
    let bytes = read_whole(path, &MAX_TOML_BYTES).map_err(io)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        io(ReadError::Io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )))
    })?;
    parse_toml(&text, path)
}

/// Parses TOML text into `T`; `path` only names it in errors, which carry
/// the dotted field path of the offending value and its line and column.
pub fn parse_toml<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T, InputError> {
    let parse_error = |field: String, e: &toml::de::Error| InputError::Parse {
        file: path.to_path_buf(),
        path: field,
        message: located(text, e),
    };
    let de = toml::Deserializer::parse(text).map_err(|e| parse_error("(document)".into(), &e))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        parse_error(field, &e.into_inner())
    })
}

/// `line L, column C: explanation` on one line, without quoting the input.
fn located(text: &str, e: &toml::de::Error) -> String {
    let message = one_line(e.message(), MAX_MESSAGE_CHARS);
    match e.span() {
        Some(span) => {
            let before = &text.as_bytes()[..span.start.min(text.len())];
            let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
            let line_start = before
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |i| i + 1);
            let column = 1 + String::from_utf8_lossy(&before[line_start..])
                .chars()
                .count();
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}

/// A number as a user would write it: plain between 1e-4 and 1e15,
/// otherwise in exponent form (Rust's `Display` writes 1e-200 as 200
/// zeros).
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

/// `text` with every run of whitespace and control characters (newlines,
/// ANSI escapes) made one space, cut to `max` characters with `…`.
pub fn one_line(text: &str, max: usize) -> String {
    let mut out = String::new();
    for word in text.split(|c: char| c.is_whitespace() || c.is_control()) {
        if word.is_empty() {
            continue;
        }
        if !out.is_empty() {
            out.push(' ');
        }
        out.push_str(word);
        if out.chars().count() > max {
            let cut: String = out.chars().take(max).collect();
            return format!("{cut}…");
        }
    }
    out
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
            value: one_line(value, MAX_MESSAGE_CHARS),
            allowed: allowed.to_string(),
        }
    }

    /// The item of `items` named `name` (by `name_of`), or an error at
    /// `path` listing every name after `what` (e.g. "one of the disks").
    pub fn named<'a, T>(
        &self,
        path: &str,
        name: &str,
        items: &'a [T],
        name_of: impl Fn(&T) -> &str,
        what: &str,
    ) -> Result<&'a T, InputError> {
        items.iter().find(|t| name_of(t) == name).ok_or_else(|| {
            let names: Vec<&str> = items.iter().map(&name_of).collect();
            self.fail(
                path,
                &format!("\"{name}\""),
                &format!("{what} [{}]", names.join(", ")),
            )
        })
    }

    /// A finite number.
    pub fn finite(&self, path: &str, v: f64) -> Result<(), InputError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.fail(path, &number(v), "a finite number"))
        }
    }

    /// A finite number > 0 in `unit`.
    pub fn positive(&self, path: &str, v: f64, unit: &str) -> Result<(), InputError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.fail(path, &number(v), &format!("a finite number > 0 ({unit})")))
        }
    }

    /// A finite number ≥ 0 in `unit`.
    pub fn non_negative(&self, path: &str, v: f64, unit: &str) -> Result<(), InputError> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.fail(path, &number(v), &format!("a finite number ≥ 0 ({unit})")))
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
            Err(self.fail(path, &number(v), allowed))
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
