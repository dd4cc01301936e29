//! Output sample rates (Hz): the usual data-acquisition ladder, and the
//! integer decimation factor from the chain's input rate to the output rate.

use super::error::{Result, SensorError};

/// The standard output rates (Hz): 12.8, 25.6, 51.2 and 102.4 kHz, the
/// ladder of common vibration DAQ front ends (2.56 × 5, 10, 20, 40 kHz spans).
pub const STANDARD_OUTPUT_RATES_HZ: [f64; 4] = [12_800.0, 25_600.0, 51_200.0, 102_400.0];

/// The standard output rates (Hz), ascending.
pub fn standard_output_rates() -> &'static [f64] {
    &STANDARD_OUTPUT_RATES_HZ
}

/// Checks an output rate (Hz): one of [`STANDARD_OUTPUT_RATES_HZ`], or, when
/// `allow_nonstandard`, any finite rate > 0.
pub fn check_output_rate(rate_hz: f64, allow_nonstandard: bool) -> Result<()> {
    let standard = STANDARD_OUTPUT_RATES_HZ.contains(&rate_hz);
    let any = allow_nonstandard && rate_hz.is_finite() && rate_hz > 0.0;
    if standard || any {
        Ok(())
    } else {
        Err(SensorError::UnsupportedOutputRate { rate_hz })
    }
}

/// The integer factor fs_in / fs_out (≥ 1), both in Hz. The ratio must be
/// an integer to within 1e-9 relative (rates are usually written as
/// decimals; a simulator's 1/Δt can be off by an ulp).
pub fn decimation_factor(input_rate_hz: f64, output_rate_hz: f64) -> Result<usize> {
    let ratio = input_rate_hz / output_rate_hz;
    let factor = ratio.round();
    let integer = ratio.is_finite() && factor >= 1.0 && (ratio - factor).abs() <= 1e-9 * ratio;
    if integer && factor <= u32::MAX as f64 {
        Ok(factor as usize)
    } else {
        Err(SensorError::NotIntegerMultiple {
            input_rate_hz,
            output_rate_hz,
        })
    }
}
