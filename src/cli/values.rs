//! Command-line numbers, refused at parse time (clap value parsers): NaN,
//! infinities and values outside what the command can use never reach it.
//! clap's message names the flag and the value; each parser adds what is
//! allowed.

use crate::limits::{Limit, MAX_CAMPBELL_SPEEDS, MAX_RECORDINGS};

/// Fastest inner-spool speed accepted anywhere (rpm), as in scenarios.
const MAX_RPM: f64 = 1e6;
/// Largest speed ratio κ, as in scenarios.
const MAX_RATIO: f64 = 100.0;
/// Highest frequency a flag may name (Hz): far above any output rate.
const MAX_HZ: f64 = 1e7;
/// Longest window or hop (s).
const MAX_SECONDS: f64 = 1e6;
/// Most worker threads.
const MAX_JOBS: usize = 1024;
/// Most modes, branches or spectral lines listed.
const MAX_LISTED: usize = 100_000;

/// A finite number in `[low, high]`, or why not.
fn real(text: &str, low: f64, high: f64, allowed: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && (low..=high).contains(&v) => Ok(v),
        _ => Err(format!("allowed: {allowed}")),
    }
}

/// A whole number in `[low, high]`, or why not.
fn whole(text: &str, low: u64, high: u64, allowed: &str) -> Result<u64, String> {
    match text.trim().parse::<u64>() {
        Ok(v) if (low..=high).contains(&v) => Ok(v),
        _ => Err(format!("allowed: {allowed}")),
    }
}

/// A whole number from `low` to the limit in force.
fn up_to_limit(text: &str, low: u64, limit: &Limit) -> Result<u64, String> {
    let max = limit.value().map_err(|e| e.to_string())?;
    whole(
        text,
        low,
        max,
        &format!(
            "a whole number from {low} to {max} {} (raise the limit with {}=N)",
            limit.unit, limit.env
        ),
    )
}

/// An inner-spool speed (rpm).
pub fn rpm(text: &str) -> Result<f64, String> {
    real(text, 0.0, MAX_RPM, "a finite speed from 0 to 1e6 (rpm)")
}

/// A speed ratio κ = Ω2/Ω1.
pub fn ratio(text: &str) -> Result<f64, String> {
    real(
        text,
        f64::MIN_POSITIVE,
        MAX_RATIO,
        "a finite speed ratio κ with 0 < κ ≤ 100",
    )
}

/// A frequency ≥ 0 (Hz).
pub fn frequency_hz(text: &str) -> Result<f64, String> {
    real(text, 0.0, MAX_HZ, "a finite frequency from 0 to 1e7 (Hz)")
}

/// A frequency > 0 (Hz).
pub fn positive_frequency_hz(text: &str) -> Result<f64, String> {
    real(
        text,
        f64::MIN_POSITIVE,
        MAX_HZ,
        "a finite frequency > 0 and ≤ 1e7 (Hz)",
    )
}

/// A time > 0 (s).
pub fn seconds(text: &str) -> Result<f64, String> {
    real(
        text,
        f64::MIN_POSITIVE,
        MAX_SECONDS,
        "a finite time > 0 and ≤ 1e6 (s)",
    )
}

/// A worker-thread count.
pub fn jobs(text: &str) -> Result<usize, String> {
    whole(text, 1, MAX_JOBS as u64, "a whole number from 1 to 1024").map(|v| v as usize)
}

/// How many modes, branches or lines to list.
pub fn listed(text: &str) -> Result<usize, String> {
    whole(
        text,
        1,
        MAX_LISTED as u64,
        "a whole number from 1 to 100000",
    )
    .map(|v| v as usize)
}

/// The speeds of a Campbell diagram.
pub fn campbell_speeds(text: &str) -> Result<usize, String> {
    up_to_limit(text, 2, &MAX_CAMPBELL_SPEEDS).map(|v| v as usize)
}

/// The recordings of a dataset.
pub fn recordings(text: &str) -> Result<u64, String> {
    up_to_limit(text, 1, &MAX_RECORDINGS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_and_out_of_range_numbers_are_refused() {
        for bad in ["NaN", "nan", "inf", "-inf", "1e300", "-1", "1e7", ""] {
            assert!(rpm(bad).is_err(), "{bad}");
        }
        assert_eq!(rpm("2400"), Ok(2400.0));
        assert!(ratio("0").is_err() && ratio("1.6").is_ok());
        assert!(seconds("0").is_err() && seconds("0.5").is_ok());
        assert!(jobs("0").is_err() && jobs("2").is_ok());
        assert!(recordings("0").is_err() && recordings("18446744073709551615").is_err());
        assert!(campbell_speeds("1").is_err() && campbell_speeds("3").is_ok());
    }
}
