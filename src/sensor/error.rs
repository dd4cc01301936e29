//! The one error type of the sensor chain and tachometer. Every message
//! names the field, the value given and what is allowed; bad input is
//! reported, never clamped, and never panics.

use thiserror::Error;

/// Why a channel could not be acquired (or a tach signal generated).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SensorError {
    /// A scalar parameter is outside its allowed range.
    #[error("{field} = {value}: allowed: {allowed}")]
    OutOfRange {
        field: String,
        value: f64,
        allowed: String,
    },
    /// Both ways of setting the white-noise level were given.
    #[error(
        "sensor.noise: density_ug_per_rthz = {density_ug_per_rthz} and snr_db = {snr_db} both given: allowed: exactly one of the two"
    )]
    NoiseLevelAmbiguous {
        density_ug_per_rthz: f64,
        snr_db: f64,
    },
    /// Noise is switched on but its level is not set.
    #[error(
        "sensor.noise: neither density_ug_per_rthz nor snr_db given: allowed: exactly one of the two (omit sensor.noise for a noiseless channel)"
    )]
    NoiseLevelMissing,
    /// The noise level is set by SNR but the clean signal has no power.
    #[error(
        "sensor.noise.snr_db = {snr_db}: allowed only when the clean signal's RMS is > 0 (it is 0): use density_ug_per_rthz"
    )]
    SnrOfSilentSignal { snr_db: f64 },
    /// The output rate is not on the standard ladder.
    #[error(
        "sensor.output_rate_hz = {rate_hz}: allowed: 12800, 25600, 51200 or 102400 Hz (or any finite rate > 0 with sensor.allow_nonstandard_rate = true)"
    )]
    UnsupportedOutputRate { rate_hz: f64 },
    /// The input rate is not an integer multiple of the output rate.
    #[error(
        "fs_in = {input_rate_hz} Hz: allowed: an integer multiple (1, 2, 3, …) of sensor.output_rate_hz = {output_rate_hz} Hz"
    )]
    NotIntegerMultiple {
        input_rate_hz: f64,
        output_rate_hz: f64,
    },
    /// The mounted resonance cannot be represented at the input rate.
    #[error(
        "sensor.resonance.frequency_hz = {frequency_hz}: allowed: < fs_in/2 = {nyquist_hz} Hz (raise the input rate, or omit sensor.resonance)"
    )]
    ResonanceAboveNyquist { frequency_hz: f64, nyquist_hz: f64 },
    /// The high-pass corner would cut into the anti-alias passband.
    #[error(
        "sensor.high_pass.corner_hz = {corner_hz}: allowed: > 0 and < the anti-alias passband edge {passband_hz} Hz"
    )]
    HighPassAbovePassband { corner_hz: f64, passband_hz: f64 },
    /// A clean-signal sample is NaN or infinite.
    #[error("clean[{index}] = {value}: allowed: finite values (m/s²)")]
    NonFiniteInput { index: usize, value: f64 },
    /// The clean signal is empty.
    #[error("clean has 0 samples: allowed: at least 1")]
    EmptyInput,
    /// Edge jitter is so large that two tach pulses swapped order.
    #[error(
        "tach.jitter_s = {jitter_s}: allowed: small enough that pulses stay in order (pulse {index} fell before its predecessor)"
    )]
    JitterReordersPulses { jitter_s: f64, index: usize },
}

/// Result of the sensor chain.
pub type Result<T> = std::result::Result<T, SensorError>;

/// An [`SensorError::OutOfRange`] for `field` = `value`.
pub(crate) fn out_of_range(field: impl Into<String>, value: f64, allowed: &str) -> SensorError {
    SensorError::OutOfRange {
        field: field.into(),
        value,
        allowed: allowed.into(),
    }
}

/// Requires `valid` (written so that NaN fails), else [`out_of_range`].
pub(crate) fn require(valid: bool, field: &str, value: f64, allowed: &str) -> Result<()> {
    if valid {
        Ok(())
    } else {
        Err(out_of_range(field, value, allowed))
    }
}
