//! What a scenario file says about one accelerometer channel
//! ([`SensorSpec`]), and its validation against the chain's input rate.
//! SI units inside; each field's unit is in its name and doc comment.

use serde::{Deserialize, Serialize};

use super::error::{Result, SensorError, require};
use super::fir::{Decimator, lowpass_decimator};
use super::rates::{check_output_rate, decimation_factor};

/// One accelerometer channel: transducer, coupling, noise, anti-alias
/// filter and ADC. Optional stages (`resonance`, `high_pass`, `noise`) are
/// absent when omitted: an omitted stage is not applied.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// Nominal (datasheet) sensitivity, V/(m/s²). A general-purpose ICP
    /// accelerometer is 100 mV/g = 0.010197 V/(m/s²); a high-g, high-frequency
    /// one 10 mV/g = 0.0010197 V/(m/s²). The ADC scales back by this value.
    pub sensitivity_v_per_m_s2: f64,
    /// Relative standard deviation of the actual sensitivity about the
    /// nominal (dimensionless, e.g. 0.02 for 2 %), drawn once per channel
    /// and truncated at ±3σ; 0 ≤ value < 1/3 keeps it positive.
    pub sensitivity_tolerance: f64,
    /// Mounted resonance; omitted = an ideal flat transducer.
    #[serde(default)]
    pub resonance: Option<ResonanceSpec>,
    /// Mounting transfer between casing and sensor (gain and smooth
    /// bumps or dips across the band); omitted = none.
    #[serde(default)]
    pub mounting: Option<MountingSpec>,
    /// AC coupling high-pass; omitted = DC coupled.
    #[serde(default)]
    pub high_pass: Option<HighPassSpec>,
    /// Noise and interference; omitted = a noiseless channel.
    #[serde(default)]
    pub noise: Option<NoiseSpec>,
    /// Anti-alias low-pass before the ADC (defaults: 0.4, 0.5, 90 dB).
    #[serde(default)]
    pub anti_alias: AntiAliasSpec,
    pub adc: AdcSpec,
    /// Output (ADC) sample rate, Hz: one of 12800, 25600, 51200, 102400.
    pub output_rate_hz: f64,
    /// Accept any finite output rate > 0 (Hz), not only the ladder.
    #[serde(default)]
    pub allow_nonstandard_rate: bool,
}

/// Mounted resonance of the accelerometer on its mount (a stud mount puts it
/// at 25–30 kHz; adhesive or magnet mounts lower it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResonanceSpec {
    /// Natural frequency f_r, Hz; must be below the chain's input Nyquist
    /// frequency fs_in/2 (otherwise [`SensorError::ResonanceAboveNyquist`]).
    pub frequency_hz: f64,
    /// Quality factor Q (> 0, dimensionless): gain at f_r; 10–50 is typical.
    pub quality_factor: f64,
}

/// The transfer of the mount and the channel's gain error: a broadband
/// gain (cable, conditioner, calibration) and peaking sections (the mount
/// and bracket), applied to the acceleration after the mounted resonance.
/// The DAQ still scales by the nominal sensitivity, so the recording
/// carries them.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MountingSpec {
    /// Broadband gain error, dB (finite, |gain| ≤ 20).
    #[serde(default)]
    pub gain_db: f64,
    /// Peaking sections, in order.
    #[serde(default)]
    pub sections: Vec<PeakingSpec>,
}

/// One peaking section of a [`MountingSpec`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeakingSpec {
    /// Centre frequency, Hz (> 0, below fs_in/2).
    pub frequency_hz: f64,
    /// Gain at the centre, dB (finite, |gain| ≤ 20).
    pub gain_db: f64,
    /// Quality factor (> 0): bandwidth ≈ centre / Q.
    pub quality_factor: f64,
}

/// AC coupling (the ICP constant-current supply's decoupling capacitor).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HighPassSpec {
    /// −3 dB corner, Hz (e.g. 0.5); must lie below the anti-alias passband.
    pub corner_hz: f64,
    /// Butterworth order: 1 (a single RC, the usual ICP coupling) or 2.
    pub order: u8,
}

/// Input-referred noise and interference. The white level is set by exactly
/// one of `density_ug_per_rthz` and `snr_db`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// One-sided white density, µg/√Hz (1 g = 9.80665 m/s²), ≥ 0, referred to
    /// the input: it is added at the input rate fs_in, flat over 0…fs_in/2,
    /// before the anti-alias filter, so the recording shows this density
    /// throughout its passband.
    #[serde(default)]
    pub density_ug_per_rthz: Option<f64>,
    /// Signal-to-noise ratio, dB: the white density N0 is chosen so that
    /// N0 · fs_out/2 (the white power over the output band 0…fs_out/2) equals
    /// truth RMS² / 10^(snr_db/10), the truth being the clean signal after the
    /// anti-alias decimator (see [`crate::sensor::Acquired::truth`]).
    #[serde(default)]
    pub snr_db: Option<f64>,
    /// Pink (1/f) component: the frequency, Hz (> 0), at which its density
    /// equals the white density: S_pink(f) = N0 · corner / f. Omitted = none.
    #[serde(default)]
    pub pink_corner_hz: Option<f64>,
    /// Mains interference lines; omitted = none.
    #[serde(default)]
    pub mains: Option<MainsSpec>,
}

/// Mains pick-up: sines at the fundamental and its harmonics, each with a
/// random phase drawn per channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MainsSpec {
    /// Fundamental, Hz (50 or 60 in practice; any > 0 accepted).
    pub frequency_hz: f64,
    /// Peak amplitude of harmonic h = 1, 2, … (m/s² equivalent at the
    /// input), each ≥ 0; every h · frequency must be below fs_in/2.
    pub amplitudes_m_s2: Vec<f64>,
}

/// Anti-alias low-pass before the ADC, edges as fractions of fs_out.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AntiAliasSpec {
    /// Passband edge / fs_out (flat to here; 0.4 by default).
    pub passband_fraction: f64,
    /// Stopband edge / fs_out, ≤ 0.5 so nothing aliases (0.5 by default).
    pub stopband_fraction: f64,
    /// Minimum stopband attenuation, dB (90 by default; 20…150).
    pub attenuation_db: f64,
}

impl Default for AntiAliasSpec {
    fn default() -> Self {
        Self {
            passband_fraction: 0.4,
            stopband_fraction: 0.5,
            attenuation_db: 90.0,
        }
    }
}

/// The analogue-to-digital converter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdcSpec {
    /// Full-scale range ±V_fs, V (> 0; ±5 V or ±10 V are common).
    pub full_scale_v: f64,
    /// Resolution, bits (1…32): step 2 V_fs / 2^bits.
    pub bits: u32,
}

impl AdcSpec {
    /// Quantisation step 2 V_fs / 2^bits, V.
    pub fn step_v(&self) -> f64 {
        2.0 * self.full_scale_v / 2f64.powi(self.bits as i32)
    }
}

impl AntiAliasSpec {
    /// Passband edge, Hz, at output rate `output_rate_hz`.
    pub fn passband_hz(&self, output_rate_hz: f64) -> f64 {
        self.passband_fraction * output_rate_hz
    }

    /// The decimator from `input_rate_hz` by `factor` meeting this spec.
    pub fn decimator(&self, input_rate_hz: f64, factor: usize) -> Result<Decimator> {
        let output_rate_hz = input_rate_hz / factor as f64;
        lowpass_decimator(
            input_rate_hz,
            factor,
            self.passband_hz(output_rate_hz),
            self.stopband_fraction * output_rate_hz,
            self.attenuation_db,
        )
    }
}

impl SensorSpec {
    /// An ideal channel at `output_rate_hz` (Hz) with nominal sensitivity
    /// `sensitivity_v_per_m_s2` (V/(m/s²)): exact sensitivity, no resonance,
    /// high-pass or noise, the default anti-alias filter, a ±5 V 24-bit ADC.
    /// A starting point to switch stages on.
    pub fn ideal(output_rate_hz: f64, sensitivity_v_per_m_s2: f64) -> Self {
        Self {
            sensitivity_v_per_m_s2,
            sensitivity_tolerance: 0.0,
            resonance: None,
            mounting: None,
            high_pass: None,
            noise: None,
            anti_alias: AntiAliasSpec::default(),
            adc: AdcSpec {
                full_scale_v: 5.0,
                bits: 24,
            },
            output_rate_hz,
            allow_nonstandard_rate: false,
        }
    }

    /// Checks every field against the chain's input rate `input_rate_hz`
    /// and returns the decimation factor fs_in / fs_out.
    pub fn validate(&self, input_rate_hz: f64) -> Result<usize> {
        require(
            self.sensitivity_v_per_m_s2.is_finite() && self.sensitivity_v_per_m_s2 > 0.0,
            "sensor.sensitivity_v_per_m_s2",
            self.sensitivity_v_per_m_s2,
            "finite and > 0 (V/(m/s²))",
        )?;
        require(
            (0.0..1.0 / 3.0).contains(&self.sensitivity_tolerance),
            "sensor.sensitivity_tolerance",
            self.sensitivity_tolerance,
            "≥ 0 and < 1/3 (relative σ, so that 1 − 3σ > 0)",
        )?;
        check_output_rate(self.output_rate_hz, self.allow_nonstandard_rate)?;
        require(
            input_rate_hz.is_finite() && input_rate_hz > 0.0,
            "fs_in",
            input_rate_hz,
            "finite and > 0 (Hz)",
        )?;
        let factor = decimation_factor(input_rate_hz, self.output_rate_hz)?;
        let aa = &self.anti_alias;
        require(
            aa.passband_fraction > 0.0 && aa.passband_fraction < aa.stopband_fraction,
            "sensor.anti_alias.passband_fraction",
            aa.passband_fraction,
            "> 0 and < stopband_fraction (of fs_out)",
        )?;
        require(
            aa.stopband_fraction <= 0.5,
            "sensor.anti_alias.stopband_fraction",
            aa.stopband_fraction,
            "≤ 0.5 (of fs_out: nothing may alias)",
        )?;
        require(
            (20.0..=150.0).contains(&aa.attenuation_db),
            "sensor.anti_alias.attenuation_db",
            aa.attenuation_db,
            "20 to 150 (dB)",
        )?;
        let nyquist_hz = 0.5 * input_rate_hz;
        if let Some(r) = &self.resonance {
            require(
                r.frequency_hz.is_finite() && r.frequency_hz > 0.0,
                "sensor.resonance.frequency_hz",
                r.frequency_hz,
                "finite and > 0 (Hz)",
            )?;
            if r.frequency_hz >= nyquist_hz {
                return Err(SensorError::ResonanceAboveNyquist {
                    frequency_hz: r.frequency_hz,
                    nyquist_hz,
                });
            }
            require(
                r.quality_factor.is_finite() && r.quality_factor > 0.0,
                "sensor.resonance.quality_factor",
                r.quality_factor,
                "finite and > 0",
            )?;
        }
        if let Some(m) = &self.mounting {
            m.validate(nyquist_hz)?;
        }
        if let Some(hp) = &self.high_pass {
            let passband_hz = aa.passband_hz(self.output_rate_hz);
            if !(hp.corner_hz > 0.0 && hp.corner_hz < passband_hz) {
                return Err(SensorError::HighPassAbovePassband {
                    corner_hz: hp.corner_hz,
                    passband_hz,
                });
            }
            require(
                matches!(hp.order, 1 | 2),
                "sensor.high_pass.order",
                hp.order as f64,
                "1 or 2",
            )?;
        }
        if let Some(noise) = &self.noise {
            noise.validate(nyquist_hz)?;
        }
        require(
            self.adc.full_scale_v.is_finite() && self.adc.full_scale_v > 0.0,
            "sensor.adc.full_scale_v",
            self.adc.full_scale_v,
            "finite and > 0 (V)",
        )?;
        require(
            (1..=32).contains(&self.adc.bits),
            "sensor.adc.bits",
            self.adc.bits as f64,
            "1 to 32",
        )?;
        Ok(factor)
    }
}

impl MountingSpec {
    /// The linear gain 10^(gain_db/20) (1).
    pub fn gain(&self) -> f64 {
        10f64.powf(self.gain_db / 20.0)
    }

    /// Checks the gain and every section; `nyquist_hz` is fs_in/2 (Hz).
    fn validate(&self, nyquist_hz: f64) -> Result<()> {
        require(
            self.gain_db.is_finite() && self.gain_db.abs() <= 20.0,
            "sensor.mounting.gain_db",
            self.gain_db,
            "finite, from -20 to 20 (dB)",
        )?;
        for (i, p) in self.sections.iter().enumerate() {
            require(
                p.frequency_hz > 0.0 && p.frequency_hz < nyquist_hz,
                &format!("sensor.mounting.sections[{i}].frequency_hz"),
                p.frequency_hz,
                &format!("> 0 and below fs_in/2 = {nyquist_hz} Hz"),
            )?;
            require(
                p.gain_db.is_finite() && p.gain_db.abs() <= 20.0,
                &format!("sensor.mounting.sections[{i}].gain_db"),
                p.gain_db,
                "finite, from -20 to 20 (dB)",
            )?;
            require(
                p.quality_factor.is_finite() && p.quality_factor > 0.0,
                &format!("sensor.mounting.sections[{i}].quality_factor"),
                p.quality_factor,
                "finite and > 0",
            )?;
        }
        Ok(())
    }
}

/// How the white-noise level is set: the one of the two fields given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoiseLevel {
    /// One-sided density, µg/√Hz.
    DensityUgPerRtHz(f64),
    /// Signal-to-noise ratio over 0…fs_out/2, dB.
    SnrDb(f64),
}

impl NoiseSpec {
    /// The white level: exactly one of `density_ug_per_rthz` and `snr_db`.
    pub fn level(&self) -> Result<NoiseLevel> {
        match (self.density_ug_per_rthz, self.snr_db) {
            (Some(d), None) => Ok(NoiseLevel::DensityUgPerRtHz(d)),
            (None, Some(s)) => Ok(NoiseLevel::SnrDb(s)),
            (Some(density_ug_per_rthz), Some(snr_db)) => Err(SensorError::NoiseLevelAmbiguous {
                density_ug_per_rthz,
                snr_db,
            }),
            (None, None) => Err(SensorError::NoiseLevelMissing),
        }
    }

    /// Checks the noise fields; `nyquist_hz` is fs_in/2 (Hz).
    fn validate(&self, nyquist_hz: f64) -> Result<()> {
        match self.level()? {
            NoiseLevel::DensityUgPerRtHz(d) => require(
                d.is_finite() && d >= 0.0,
                "sensor.noise.density_ug_per_rthz",
                d,
                "finite and ≥ 0 (µg/√Hz)",
            )?,
            NoiseLevel::SnrDb(s) => {
                require(s.is_finite(), "sensor.noise.snr_db", s, "finite (dB)")?
            }
        }
        if let Some(c) = self.pink_corner_hz {
            require(
                c.is_finite() && c > 0.0,
                "sensor.noise.pink_corner_hz",
                c,
                "finite and > 0 (Hz)",
            )?;
        }
        if let Some(m) = &self.mains {
            let harmonics = m.amplitudes_m_s2.len().max(1) as f64;
            require(
                m.frequency_hz > 0.0 && m.frequency_hz * harmonics < nyquist_hz,
                "sensor.noise.mains.frequency_hz",
                m.frequency_hz,
                &format!("> 0 (Hz), with every harmonic below fs_in/2 = {nyquist_hz} Hz"),
            )?;
            for (i, &a) in m.amplitudes_m_s2.iter().enumerate() {
                require(
                    a.is_finite() && a >= 0.0,
                    &format!("sensor.noise.mains.amplitudes_m_s2[{i}]"),
                    a,
                    "finite and ≥ 0 (m/s²)",
                )?;
            }
        }
        Ok(())
    }
}
