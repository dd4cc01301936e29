//! What varies from one engine build's accelerometer to the next: the
//! mounted resonance (stud, adhesive or magnet mount, the mounting
//! surface), the channel's gain error and the mounting transfer (bracket
//! and surface: smooth bumps and dips of a few dB). Drawn per build and
//! channel, applied to the scenario's chain (`sensor::SensorSpec`).

use std::collections::BTreeMap;

use rand::rngs::StdRng;
use serde::{Deserialize, Serialize};

use super::param::Param;
use crate::input::{Checker, InputError};
use crate::sensor::{PeakingSpec, ResonanceSpec, SensorSpec};

/// `[sensors.variation]`: per-build draws replacing the chain's values.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SensorVariation {
    /// Mounted resonance frequency (Hz).
    #[serde(default)]
    pub resonance_frequency_hz: Option<Param>,
    /// Mounted resonance quality factor (1).
    #[serde(default)]
    pub resonance_quality_factor: Option<Param>,
    /// Broadband gain error of the channel (dB).
    #[serde(default)]
    pub gain_db: Option<Param>,
    /// Peaking sections of the mounting transfer.
    #[serde(default)]
    pub mounting: Option<MountingDraw>,
}

/// `sections` peaking sections, each drawn from the same distributions.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MountingDraw {
    /// Number of sections (0 to 8).
    pub sections: usize,
    /// Centre frequency (Hz).
    pub frequency_hz: Param,
    /// Gain at the centre (dB).
    pub gain_db: Param,
    /// Quality factor (1).
    pub quality_factor: Param,
}

impl SensorVariation {
    /// Checks the draws of sensor `at` (e.g. `sensors[2]`) against its
    /// chain, run at `input_rate_hz` (Hz).
    pub(crate) fn check(
        &self,
        c: &Checker,
        at: &str,
        chain: &SensorSpec,
        input_rate_hz: f64,
    ) -> Result<(), InputError> {
        let nyquist = 0.5 * input_rate_hz;
        let p = |name: &str| format!("{at}.variation.{name}");
        let below_nyquist = format!("0 < f < fs_in/2 = {nyquist} Hz");
        if let Some(f) = &self.resonance_frequency_hz {
            f.check(
                c,
                &p("resonance_frequency_hz"),
                1e-3,
                nyquist * 0.999,
                &below_nyquist,
            )?;
        }
        if let Some(q) = &self.resonance_quality_factor {
            q.check(
                c,
                &p("resonance_quality_factor"),
                1e-3,
                1000.0,
                "0 < Q ≤ 1000",
            )?;
        }
        let partial =
            self.resonance_frequency_hz.is_some() != self.resonance_quality_factor.is_some();
        if partial && chain.resonance.is_none() {
            return Err(c.fail(
                &p("resonance_frequency_hz"),
                "only one of resonance_frequency_hz and resonance_quality_factor",
                "both, or a chain with a resonance to take the other from",
            ));
        }
        if let Some(g) = &self.gain_db {
            g.check(c, &p("gain_db"), -20.0, 20.0, "-20 to 20 (dB)")?;
        }
        if let Some(m) = &self.mounting {
            if m.sections > 8 {
                return Err(c.fail(
                    &p("mounting.sections"),
                    &m.sections.to_string(),
                    "0 to 8 sections",
                ));
            }
            m.frequency_hz.check(
                c,
                &p("mounting.frequency_hz"),
                1e-3,
                nyquist * 0.999,
                &below_nyquist,
            )?;
            m.gain_db
                .check(c, &p("mounting.gain_db"), -20.0, 20.0, "-20 to 20 (dB)")?;
            m.quality_factor
                .check(c, &p("mounting.quality_factor"), 1e-3, 100.0, "0 < Q ≤ 100")?;
        }
        Ok(())
    }

    /// `chain` with this variation drawn from `rng`; every drawn value is
    /// recorded in `params` as `sensor.<name>.*`.
    pub(crate) fn apply(
        &self,
        name: &str,
        chain: &SensorSpec,
        rng: &mut StdRng,
        params: &mut BTreeMap<String, String>,
    ) -> SensorSpec {
        let mut put = |k: &str, v: f64| {
            params.insert(format!("sensor.{name}.{k}"), format!("{v}"));
            v
        };
        let mut out = chain.clone();
        let f = (self.resonance_frequency_hz.as_ref())
            .map(|p| put("resonance_frequency_hz", p.draw(rng)));
        let q = (self.resonance_quality_factor.as_ref())
            .map(|p| put("resonance_quality_factor", p.draw(rng)));
        if f.is_some() || q.is_some() {
            let base = chain.resonance;
            out.resonance = Some(ResonanceSpec {
                frequency_hz: f.or(base.map(|r| r.frequency_hz)).expect("checked"),
                quality_factor: q.or(base.map(|r| r.quality_factor)).expect("checked"),
            });
        }
        let gain = self.gain_db.as_ref().map(|g| put("gain_db", g.draw(rng)));
        let sections: Vec<PeakingSpec> = (self.mounting.iter())
            .flat_map(|m| (0..m.sections).map(move |k| (k, m)))
            .map(|(k, m)| PeakingSpec {
                frequency_hz: put(
                    &format!("mounting{k}.frequency_hz"),
                    m.frequency_hz.draw(rng),
                ),
                gain_db: put(&format!("mounting{k}.gain_db"), m.gain_db.draw(rng)),
                quality_factor: put(
                    &format!("mounting{k}.quality_factor"),
                    m.quality_factor.draw(rng),
                ),
            })
            .collect();
        if gain.is_some() || !sections.is_empty() {
            let mut mounting = chain.mounting.clone().unwrap_or_default();
            mounting.gain_db += gain.unwrap_or(0.0);
            mounting.sections.extend(sections);
            out.mounting = Some(mounting);
        }
        out
    }
}
