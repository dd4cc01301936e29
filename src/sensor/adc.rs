//! The ADC: mid-tread quantisation with step q = 2 V_fs / 2^bits and codes
//! −2^(bits−1) … 2^(bits−1) − 1, so the representable range is
//! [−V_fs, V_fs − q]. A sample whose rounded code falls outside is clipped
//! to the nearest end code and counted.

use super::spec::AdcSpec;

/// Codes of a converted record and how many of them clipped.
#[derive(Debug, Clone, PartialEq)]
pub struct Conversion {
    /// Raw ADC codes (counts); volts = code · step.
    pub counts: Vec<i32>,
    /// Number of samples clipped at either end of the range.
    pub clipped: usize,
}

/// Converts `volts` (V) with `adc` (validated: 1 ≤ bits ≤ 32, V_fs > 0).
pub fn convert(volts: &[f64], adc: &AdcSpec) -> Conversion {
    let step = adc.step_v();
    let top = (1i64 << (adc.bits - 1)) - 1;
    let bottom = -(1i64 << (adc.bits - 1));
    let mut clipped = 0;
    let counts = volts
        .iter()
        .map(|v| {
            let code = (v / step).round();
            if code > top as f64 {
                clipped += 1;
                top as i32
            } else if code < bottom as f64 {
                clipped += 1;
                bottom as i32
            } else {
                code as i32
            }
        })
        .collect();
    Conversion { counts, clipped }
}
