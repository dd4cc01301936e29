//! The per-channel acquisition chain, [`acquire`]: clean casing
//! acceleration (m/s², at fs_in) → recorded accelerometer signal (m/s², at
//! fs_out), plus the noise-free truth.
//!
//! Stages, in order, all at fs_in until the decimator:
//! 1. mounted resonance (if set), on the acceleration;
//! 2. mounting transfer (if set): its gain and peaking sections;
//! 3. actual sensitivity S = S_nom (1 + ε): acceleration → volts;
//! 4. noise and mains (if set), input-referred, converted at S_nom;
//! 5. AC-coupling high-pass (if set);
//! 6. anti-alias FIR and decimation to fs_out (delay compensated);
//! 7. ADC (clip, quantise), then codes · step / S_nom → m/s²: like a real
//!    DAQ, the scaling knows only the datasheet sensitivity.
//!
//! The IIR stages (1, 2, 5) start from rest and keep their physical phase: the
//! record is delayed against the truth only by what a real sensor does.

use rand::{RngExt, SeedableRng, rngs::StdRng};

use super::STANDARD_GRAVITY_M_S2;
use super::adc::convert;
use super::biquad::Biquad;
use super::error::{Result, SensorError};
use super::noise::{add_noise, white_density_m_s2};
use super::realisation::{SensorRealisation, draw_sensitivity_error};
use super::spec::SensorSpec;

/// One acquired channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Acquired {
    /// Recorded acceleration, m/s² (ADC codes · step / nominal sensitivity).
    pub samples: Vec<f64>,
    /// Raw ADC codes (counts), one per sample.
    pub counts: Vec<i32>,
    /// Ground truth, m/s²: the clean input through the same anti-alias
    /// decimator (same taps, same delay compensation) and nothing else —
    /// no sensitivity error, resonance, mounting, noise, high-pass or ADC.
    pub truth: Vec<f64>,
    /// Output rate fs_out, Hz; sample k is at time k / fs_out. The first and
    /// last [`super::Decimator::edge_outputs`] samples of `samples` and
    /// `truth` see the record's ends (the filter pads with zeros).
    pub sample_rate_hz: f64,
    /// What was drawn for this channel.
    pub realisation: SensorRealisation,
    /// Samples clipped by the ADC.
    pub clipped: usize,
}

/// Acquires `clean` (m/s², sampled at `input_rate_hz` = fs_in, an integer
/// multiple of `spec.output_rate_hz`, or equal to it) through the channel
/// `spec`. All random draws come from `StdRng::seed_from_u64(seed)`: same
/// seed, same output, bit for bit, on any thread.
pub fn acquire(
    clean: &[f64],
    input_rate_hz: f64,
    spec: &SensorSpec,
    seed: u64,
) -> Result<Acquired> {
    let noise_seed: u64 = {
        let mut rng = StdRng::seed_from_u64(seed);
        draw_sensitivity_error(&mut rng, spec.sensitivity_tolerance);
        rng.random()
    };
    acquire_seeded(clean, input_rate_hz, spec, seed, noise_seed)
}

/// [`acquire`] with the sensitivity draw and the noise from separate seeds:
/// a dataset keeps one sensor (one sensitivity) per engine build while
/// every recording gets its own noise.
pub fn acquire_seeded(
    clean: &[f64],
    input_rate_hz: f64,
    spec: &SensorSpec,
    seed: u64,
    noise_seed: u64,
) -> Result<Acquired> {
    if clean.is_empty() {
        return Err(SensorError::EmptyInput);
    }
    if let Some(index) = clean.iter().position(|x| !x.is_finite()) {
        return Err(SensorError::NonFiniteInput {
            index,
            value: clean[index],
        });
    }
    let factor = spec.validate(input_rate_hz)?;
    let decimator = spec.anti_alias.decimator(input_rate_hz, factor)?;
    let truth = decimator.process(clean);

    let mut rng = StdRng::seed_from_u64(seed);
    let sensitivity_error = draw_sensitivity_error(&mut rng, spec.sensitivity_tolerance);
    let nominal = spec.sensitivity_v_per_m_s2;
    let actual = nominal * (1.0 + sensitivity_error);

    let mut volts = clean.to_vec(); // m/s² until scaled by the sensitivity
    if let Some(r) = &spec.resonance {
        Biquad::mounted_resonance(r.frequency_hz, r.quality_factor, input_rate_hz)
            .process_in_place(&mut volts);
    }
    let mut gain = actual;
    if let Some(m) = &spec.mounting {
        for p in &m.sections {
            Biquad::peaking(p.frequency_hz, p.gain_db, p.quality_factor, input_rate_hz)
                .process_in_place(&mut volts);
        }
        gain *= m.gain();
    }
    volts.iter_mut().for_each(|v| *v *= gain);
    let (density_m_s2, mains_phases_rad) = match &spec.noise {
        Some(noise) => {
            let density = white_density_m_s2(noise, rms(&truth), spec.output_rate_hz)?;
            let mut noise_rng = StdRng::seed_from_u64(noise_seed);
            let phases = add_noise(
                &mut volts,
                input_rate_hz,
                noise,
                density,
                nominal,
                &mut noise_rng,
            );
            (density, phases)
        }
        None => (0.0, Vec::new()),
    };
    if let Some(hp) = &spec.high_pass {
        Biquad::high_pass(hp.corner_hz, hp.order, input_rate_hz).process_in_place(&mut volts);
    }
    let conversion = convert(&decimator.process(&volts), &spec.adc);
    let m_s2_per_count = spec.adc.step_v() / nominal;
    Ok(Acquired {
        samples: conversion
            .counts
            .iter()
            .map(|&c| c as f64 * m_s2_per_count)
            .collect(),
        counts: conversion.counts,
        truth,
        sample_rate_hz: spec.output_rate_hz,
        realisation: SensorRealisation {
            seed,
            sensitivity_error,
            sensitivity_v_per_m_s2: actual,
            noise_seed,
            white_density_ug_per_rthz: density_m_s2 / (1e-6 * STANDARD_GRAVITY_M_S2),
            mains_phases_rad,
            input_rate_hz,
            decimation_factor: factor,
            anti_alias_taps: decimator.taps().len(),
            quantisation_step_v: spec.adc.step_v(),
        },
        clipped: conversion.clipped,
    })
}

/// Root mean square of `x` (its unit).
fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}
