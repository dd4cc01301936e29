//! Dual-spool sideband bands: MATLAB's `faultBands` / `faultBandMetrics`
//! generalised to a carrier family k·F_imp modulated at a spool-difference
//! spacing Δ = |f2 − f1| / q. For the DRBC model (Wang et al. 2019, Section 3) q = N gives
//! the (f2 − f1)/N family around N·f1 (κ = 1.6: Δ = 4 Hz) and q = 1 the
//! f2 − f1 family (κ = 1.1: Δ = 4 Hz).
//!
//! Label grammar: `{k}Fimp` for the carrier k·F_imp, `{k}Fimp+{m}Δ` and
//! `{k}Fimp-{m}Δ` for the m-th upper and lower sideband, k, m ≥ 1 in decimal
//! (so "1Fimp", "1Fimp+2Δ", "3Fimp-1Δ"). [`SidebandBand::ascii_label`]
//! spells Δ as D and ± as p/m for column names ("1Fimp_p2D").

use super::error::{FeatureError, Result, check_count, check_positive};
use super::spectrum::{FrequencyBand, Peak, Spectrum};

/// The band family: carriers k·F_imp (k = 1..=harmonics), sidebands ±m·Δ
/// (m = 1..=sidebands), each band k·F_imp + mΔ ± Δ/2 so neighbours tile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SidebandFamily {
    /// F_imp (Hz).
    pub fundamental_hz: f64,
    /// Δ (Hz).
    pub spacing_hz: f64,
    pub harmonics: usize,
    pub sidebands: usize,
}

impl SidebandFamily {
    /// The family with Δ = |f2 − f1| / q around `fundamental_hz`.
    pub fn dual_spool(
        fundamental_hz: f64,
        inner_hz: f64,
        outer_hz: f64,
        divisor: usize,
        harmonics: usize,
        sidebands: usize,
    ) -> Result<Self> {
        check_count("sideband divisor q", divisor, 1)?;
        let spacing_hz = (outer_hz - inner_hz).abs() / divisor as f64;
        if !(spacing_hz.is_finite() && spacing_hz > 0.0) {
            return Err(FeatureError::InvalidParameter {
                name: "|f2 - f1| (spool frequency difference, Hz)",
                value: (outer_hz - inner_hz).abs(),
                allowed: "must be finite and > 0 (f1 != f2)".into(),
            });
        }
        Ok(Self {
            fundamental_hz,
            spacing_hz,
            harmonics,
            sidebands,
        })
    }

    /// The labelled bands, carrier first then −1Δ, +1Δ, −2Δ, +2Δ, … per
    /// harmonic; an error if any band leaves [0, Nyquist].
    pub fn bands(&self, sample_rate_hz: f64) -> Result<Vec<(SidebandIndex, FrequencyBand)>> {
        check_positive("fundamental_hz", self.fundamental_hz)?;
        check_positive("sideband spacing_hz", self.spacing_hz)?;
        check_count("harmonics", self.harmonics, 1)?;
        let offsets = std::iter::once(0).chain((1..=self.sidebands as i64).flat_map(|m| [-m, m]));
        let offsets: Vec<i64> = offsets.collect();
        let mut bands = Vec::with_capacity(self.harmonics * offsets.len());
        for harmonic in 1..=self.harmonics {
            for &offset in &offsets {
                let index = SidebandIndex { harmonic, offset };
                let centre =
                    harmonic as f64 * self.fundamental_hz + offset as f64 * self.spacing_hz;
                let band = FrequencyBand::centred(
                    &index.label(),
                    centre,
                    0.5 * self.spacing_hz,
                    sample_rate_hz,
                )?;
                bands.push((index, band));
            }
        }
        Ok(bands)
    }

    /// Per-band metrics read from `spectrum` (like `faultBandMetrics`).
    pub fn metrics(&self, spectrum: &Spectrum, sample_rate_hz: f64) -> Result<Vec<SidebandBand>> {
        Ok(self
            .bands(sample_rate_hz)?
            .into_iter()
            .map(|(index, band)| SidebandBand {
                index,
                band,
                peak: spectrum.peak(&band),
                power: spectrum.band_power(&band),
            })
            .collect())
    }
}

/// Position of a band in the family: harmonic k ≥ 1, sideband offset m
/// (0 = carrier).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SidebandIndex {
    pub harmonic: usize,
    pub offset: i64,
}

impl SidebandIndex {
    /// The label in the grammar of the module doc ("2Fimp-1Δ").
    pub fn label(&self) -> String {
        self.spell("Δ", "+", "-", "")
    }

    /// The label spelled in [A-Za-z0-9_] ("2Fimp_m1D").
    pub fn ascii_label(&self) -> String {
        self.spell("D", "p", "m", "_")
    }

    fn spell(&self, delta: &str, plus: &str, minus: &str, joint: &str) -> String {
        let k = self.harmonic;
        match self.offset {
            0 => format!("{k}Fimp"),
            m if m > 0 => format!("{k}Fimp{joint}{plus}{m}{delta}"),
            m => format!("{k}Fimp{joint}{minus}{}{delta}", -m),
        }
    }
}

/// Metrics of one band: its largest (interpolated) line and its power.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SidebandBand {
    pub index: SidebandIndex,
    pub band: FrequencyBand,
    /// Peak frequency (Hz) and peak amplitude (signal unit).
    pub peak: Peak,
    /// Band power (unit²).
    pub power: f64,
}

/// Sideband energy ratio: for harmonic k, SER_k = Σ_{m≠0} A_{k,m}² / A_{k,0}²
/// with A the band peak amplitudes (so an AM tone (1 + μ cos) has
/// SER = μ²/2); the total is Σ_k Σ_{m≠0} A_{k,m}² / Σ_k A_{k,0}².
#[derive(Debug, Clone, PartialEq)]
pub struct SidebandEnergyRatio {
    /// SER_k for k = 1, 2, … (dimensionless).
    pub per_harmonic: Vec<f64>,
    pub total: f64,
}

impl SidebandEnergyRatio {
    /// Ratios of the metrics of one family (harmonic numbers from 1 up).
    pub fn new(metrics: &[SidebandBand]) -> Self {
        let harmonics = metrics.iter().map(|b| b.index.harmonic).max().unwrap_or(0);
        let mut carrier = vec![0.0; harmonics];
        let mut sideband = vec![0.0; harmonics];
        for b in metrics {
            let a2 = b.peak.amplitude * b.peak.amplitude;
            let slot = if b.index.offset == 0 {
                &mut carrier
            } else {
                &mut sideband
            };
            slot[b.index.harmonic - 1] += a2;
        }
        Self {
            per_harmonic: sideband.iter().zip(&carrier).map(|(s, c)| s / c).collect(),
            total: sideband.iter().sum::<f64>() / carrier.iter().sum::<f64>(),
        }
    }
}
