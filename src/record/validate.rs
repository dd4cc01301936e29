//! Checks a recording against the format's rules before anything is
//! written, so a bad recording never leaves a file behind.

use std::collections::BTreeSet;

use super::recording::{Recording, Signal};
use super::writer::WriteOptions;

/// The first broken rule, in words, or `Ok`.
pub(crate) fn validate(rec: &Recording, opts: &WriteOptions) -> Result<(), String> {
    positive("block_duration_s", opts.block_duration_s)?;
    positive("envelope_rate_hz", opts.envelope_rate_hz)?;
    signals("accel", &rec.accel)?;
    signals("truth", &rec.truth)?;
    unique_names("tach spool", rec.tach.iter().map(|t| t.spool.as_str()))?;
    for t in &rec.tach {
        times(
            &format!("tach {} pulse", t.spool),
            t.pulse_times_s.iter().copied(),
        )?;
    }
    unique_names("speed spool", rec.speeds.iter().map(|s| s.spool.as_str()))?;
    for s in &rec.speeds {
        positive(
            &format!("speed {} sample_rate_hz", s.spool),
            s.sample_rate_hz,
        )?;
        if let Some(rpm) = s.rpm.iter().find(|r| !r.is_finite()) {
            return Err(format!("speed {}: rpm {rpm} is not finite", s.spool));
        }
    }
    times("rub event start", rec.rub_events.iter().map(|e| e.start_s))?;
    if let Some(e) = rec
        .rub_events
        .iter()
        .find(|e| !e.end_s.is_finite() || e.end_s < e.start_s)
    {
        return Err(format!(
            "rub event ends ({} s) before it starts ({} s)",
            e.end_s, e.start_s
        ));
    }
    positive("rub_state sample_rate_hz", rec.rub_state.sample_rate_hz)
}

fn signals(group: &str, signals: &[Signal]) -> Result<(), String> {
    unique_names(group, signals.iter().map(|s| s.name.as_str()))?;
    for s in signals {
        positive(
            &format!("{group} {} sample_rate_hz", s.name),
            s.sample_rate_hz,
        )?;
        if s.unit.is_empty() {
            return Err(format!("{group} {}: empty unit", s.name));
        }
    }
    Ok(())
}

/// Names become topic parts: non-empty, no `/`, unique in their group.
fn unique_names<'a>(what: &str, names: impl Iterator<Item = &'a str>) -> Result<(), String> {
    let mut seen = BTreeSet::new();
    for name in names {
        if name.is_empty() || name.contains('/') {
            return Err(format!("{what} name {name:?} is empty or contains '/'"));
        }
        if !seen.insert(name) {
            return Err(format!("{what} name {name:?} appears twice"));
        }
    }
    Ok(())
}

fn positive(what: &str, value: f64) -> Result<(), String> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(format!("{what} = {value}, must be finite and > 0"))
    }
}

/// Times in s: finite, ≥ 0 (log times are unsigned) and non-decreasing
/// (each channel's messages are in time order).
fn times(what: &str, times: impl Iterator<Item = f64>) -> Result<(), String> {
    let mut previous = 0.0;
    for t in times {
        if !t.is_finite() || t < previous {
            return Err(format!(
                "{what} time {t} s is not finite, negative or before {previous} s"
            ));
        }
        previous = t;
    }
    Ok(())
}
