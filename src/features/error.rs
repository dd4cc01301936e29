//! The one error type of the feature extractors, and the input checks that
//! raise it. Bad parameters are reported, never clamped.

use thiserror::Error;

/// Why a feature could not be computed. Every message names the parameter,
/// the value given and what is allowed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FeatureError {
    /// A scalar parameter is out of its allowed range.
    #[error("{name} = {value} is invalid: {allowed}")]
    InvalidParameter {
        name: &'static str,
        value: f64,
        allowed: String,
    },
    /// A frequency band is empty, negative or beyond the Nyquist frequency.
    #[error(
        "{name} = [{low_hz}, {high_hz}] Hz is invalid: need 0 <= low < high <= Nyquist = {nyquist_hz} Hz"
    )]
    InvalidBand {
        name: String,
        low_hz: f64,
        high_hz: f64,
        nyquist_hz: f64,
    },
    /// The signal (or a frame of it) is too short for the requested analysis.
    #[error("{name} has {len} samples: at least {min} are needed")]
    TooShort {
        name: &'static str,
        len: usize,
        min: usize,
    },
    /// A sample or time stamp is NaN or infinite.
    #[error("{name}[{index}] = {value} is invalid: all values must be finite")]
    NonFinite {
        name: &'static str,
        index: usize,
        value: f64,
    },
    /// Tach pulse times are not strictly increasing.
    #[error(
        "{name}[{index}] = {value} s is invalid: pulse times must be strictly increasing (previous {previous} s)"
    )]
    NotIncreasing {
        name: &'static str,
        index: usize,
        value: f64,
        previous: f64,
    },
}

/// Result of the feature extractors.
pub type Result<T> = std::result::Result<T, FeatureError>;

/// Requires a finite, strictly positive value (a rate, a frequency, a width).
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(FeatureError::InvalidParameter {
            name,
            value,
            allowed: "must be finite and > 0".into(),
        })
    }
}

/// Requires a count of at least `min`.
pub(crate) fn check_count(name: &'static str, value: usize, min: usize) -> Result<()> {
    if value >= min {
        Ok(())
    } else {
        Err(FeatureError::InvalidParameter {
            name,
            value: value as f64,
            allowed: format!("must be >= {min}"),
        })
    }
}

/// Requires at least `min` samples, all finite.
pub(crate) fn check_signal(name: &'static str, signal: &[f64], min: usize) -> Result<()> {
    if signal.len() < min {
        return Err(FeatureError::TooShort {
            name,
            len: signal.len(),
            min,
        });
    }
    match signal.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(FeatureError::NonFinite {
            name,
            index,
            value: signal[index],
        }),
        None => Ok(()),
    }
}
