//! Input-referred noise and interference, added as voltage at the sensor
//! output at the input rate fs_in — after the mounted resonance (the noise
//! is electronic, not mechanical), before the high-pass and the anti-alias
//! filter: white (one-sided density N0 over 0…fs_in/2), optional pink with
//! S(f) = N0 · corner / f, optional mains lines. Acceleration-equivalent
//! levels are turned into volts with the nominal sensitivity, so a
//! recording (scaled back by the nominal value) shows the set density
//! whatever the channel's drawn sensitivity error.

use std::f64::consts::TAU;

use rand::{RngExt, rngs::StdRng};
use rand_distr::StandardNormal;
use rustfft::num_complex::Complex;

use super::STANDARD_GRAVITY_M_S2;
use super::error::{Result, SensorError};
use super::spec::{NoiseLevel, NoiseSpec};

/// The white density N0^½ the spec asks for, m/s²/√Hz (one-sided).
/// `truth_rms_m_s2` is the RMS of the anti-aliased clean signal (used by
/// `snr_db`), `output_rate_hz` the recording's rate.
pub fn white_density_m_s2(
    spec: &NoiseSpec,
    truth_rms_m_s2: f64,
    output_rate_hz: f64,
) -> Result<f64> {
    match spec.level()? {
        NoiseLevel::DensityUgPerRtHz(d) => Ok(d * 1e-6 * STANDARD_GRAVITY_M_S2),
        NoiseLevel::SnrDb(snr_db) if truth_rms_m_s2 > 0.0 => {
            let noise_power = truth_rms_m_s2 * truth_rms_m_s2 / 10f64.powf(snr_db / 10.0);
            Ok((noise_power / (0.5 * output_rate_hz)).sqrt())
        }
        NoiseLevel::SnrDb(snr_db) => Err(SensorError::SnrOfSilentSignal { snr_db }),
    }
}

/// Adds the noise of `spec` to `signal_v` (V, sampled at `sample_rate_hz`):
/// white of density `density_m_s2` (m/s²/√Hz), then pink, then mains, all
/// converted at `volts_per_m_s2`. Draws, in this order, from `rng`: the
/// mains phases (one per harmonic, uniform in [0, 2π)), the white samples,
/// the pink spectrum. Returns the mains phases (rad).
pub fn add_noise(
    signal_v: &mut [f64],
    sample_rate_hz: f64,
    spec: &NoiseSpec,
    density_m_s2: f64,
    volts_per_m_s2: f64,
    rng: &mut StdRng,
) -> Vec<f64> {
    let phases: Vec<f64> = spec
        .mains
        .iter()
        .flat_map(|m| m.amplitudes_m_s2.iter())
        .map(|_| rng.random_range(0.0..TAU))
        .collect();
    let density_v = density_m_s2 * volts_per_m_s2;
    // One-sided density N0 over 0…fs/2 ⇒ per-sample variance N0 · fs/2.
    let sigma_v = density_v * (0.5 * sample_rate_hz).sqrt();
    for x in signal_v.iter_mut() {
        *x += sigma_v * rng.sample::<f64, _>(StandardNormal);
    }
    if let Some(corner_hz) = spec.pink_corner_hz {
        add_pink(signal_v, sample_rate_hz, density_v, corner_hz, rng);
    }
    if let Some(mains) = &spec.mains {
        for (h, (&a, &phase)) in mains.amplitudes_m_s2.iter().zip(&phases).enumerate() {
            let omega = TAU * mains.frequency_hz * (h + 1) as f64 / sample_rate_hz;
            let amplitude_v = a * volts_per_m_s2;
            for (i, x) in signal_v.iter_mut().enumerate() {
                *x += amplitude_v * (omega * i as f64 + phase).sin();
            }
        }
    }
    phases
}

/// Adds 1/f noise of one-sided density density_v² · corner / f (V²/Hz),
/// shaped in the frequency domain over the record: bin k > 0 gets complex
/// Gaussian X_k with E|X_k|² = S(f_k) · N · fs / 2, so the record's
/// periodogram 2|X_k|²/(N fs) has mean S(f_k). DC and (even N) Nyquist are 0.
fn add_pink(
    signal_v: &mut [f64],
    sample_rate_hz: f64,
    density_v: f64,
    corner_hz: f64,
    rng: &mut StdRng,
) {
    let n = signal_v.len();
    let plan = crate::fft::real_inverse(n);
    let mut spectrum = plan.make_input_vec();
    let resolution_hz = sample_rate_hz / n as f64;
    let last = spectrum.len() - 1;
    for (k, c) in spectrum.iter_mut().enumerate().skip(1) {
        if k == last && n.is_multiple_of(2) {
            break;
        }
        let density = density_v * density_v * corner_hz / (k as f64 * resolution_hz);
        let sigma = (density * n as f64 * sample_rate_hz / 4.0).sqrt();
        let (re, im): (f64, f64) = (rng.sample(StandardNormal), rng.sample(StandardNormal));
        *c = Complex::new(sigma * re, sigma * im);
    }
    let mut pink = plan.make_output_vec();
    plan.process(&mut spectrum, &mut pink)
        .expect("buffers are sized by the plan itself, DC and Nyquist are real");
    // The inverse is unnormalised: x = (1/N) Σ X_k e^{…}.
    for (x, p) in signal_v.iter_mut().zip(&pink) {
        *x += p / n as f64;
    }
}
