//! Synthetic signals with a known truth, to test and benchmark the
//! extractors: sines, resonance-ringing impact trains, seeded white noise,
//! and a rub-like casing record with its tach.

use std::f64::consts::PI;

use rand::{SeedableRng, rngs::StdRng};
use rand_distr::{Distribution, Normal};

/// Add a · sin(2π f t + φ) (t = i / fs) to `signal`.
pub fn add_sine(
    signal: &mut [f64],
    sample_rate_hz: f64,
    frequency_hz: f64,
    amplitude: f64,
    phase_rad: f64,
) {
    for (i, x) in signal.iter_mut().enumerate() {
        *x += amplitude * (2.0 * PI * frequency_hz * i as f64 / sample_rate_hz + phase_rad).sin();
    }
}

/// Add Gaussian white noise of standard deviation `std` from a seeded RNG.
pub fn add_white_noise(signal: &mut [f64], std: f64, seed: u64) {
    let mut rng = StdRng::seed_from_u64(seed);
    let normal = Normal::new(0.0, std).expect("std must be finite and >= 0");
    for x in signal.iter_mut() {
        *x += normal.sample(&mut rng);
    }
}

/// Impacts at t_n = first + n · period, each ringing a resonance:
/// a_n e^{−(t−t_n)/τ} sin(2π f_c (t − t_n)) for t ≥ t_n (cut after 12 τ),
/// with a_n = amplitude · (1 + depth · cos(2π f_m t_n)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingingImpacts {
    pub period_s: f64,
    pub first_s: f64,
    pub carrier_hz: f64,
    pub decay_s: f64,
    pub amplitude: f64,
    pub modulation_depth: f64,
    pub modulation_hz: f64,
}

impl RingingImpacts {
    /// Add the impacts falling inside `signal` (sampled at `sample_rate_hz`).
    pub fn add_to(&self, signal: &mut [f64], sample_rate_hz: f64) {
        let duration = signal.len() as f64 / sample_rate_hz;
        let span = (12.0 * self.decay_s * sample_rate_hz).ceil() as usize;
        let mut t_n = self.first_s;
        while t_n < duration {
            let a = self.amplitude
                * (1.0 + self.modulation_depth * (2.0 * PI * self.modulation_hz * t_n).cos());
            let start = (t_n * sample_rate_hz).ceil() as usize;
            for (i, x) in signal.iter_mut().enumerate().skip(start).take(span) {
                let dt = i as f64 / sample_rate_hz - t_n;
                *x += a * (-dt / self.decay_s).exp() * (2.0 * PI * self.carrier_hz * dt).sin();
            }
            t_n += self.period_s;
        }
    }
}

/// A rub-like casing record and the tach that goes with it.
#[derive(Debug, Clone, PartialEq)]
pub struct RubRecord {
    pub signal: Vec<f64>,
    pub inner_tach_s: Vec<f64>,
    pub outer_tach_s: Vec<f64>,
}

/// Truth of [`rub_like`]: 1× lines of amplitude 1.0 (inner, f1) and 0.6
/// (outer, f2) plus impacts at N·f1 ringing a 3 kHz resonance (decay 0.4 ms),
/// modulated 50 % at (f2 − f1)/N, plus white noise of std 0.05.
pub fn rub_like(
    duration_s: f64,
    sample_rate_hz: f64,
    inner_hz: f64,
    outer_hz: f64,
    blades: usize,
    seed: u64,
) -> RubRecord {
    let n = (duration_s * sample_rate_hz).round() as usize;
    let mut signal = vec![0.0; n];
    add_sine(&mut signal, sample_rate_hz, inner_hz, 1.0, 0.0);
    add_sine(&mut signal, sample_rate_hz, outer_hz, 0.6, 0.3);
    RingingImpacts {
        period_s: 1.0 / (blades as f64 * inner_hz),
        first_s: 1e-3,
        carrier_hz: 3000.0,
        decay_s: 4e-4,
        amplitude: 2.0,
        modulation_depth: 0.5,
        modulation_hz: (outer_hz - inner_hz).abs() / blades as f64,
    }
    .add_to(&mut signal, sample_rate_hz);
    add_white_noise(&mut signal, 0.05, seed);
    let pulses = |f: f64| {
        (0..)
            .map(|k| k as f64 / f)
            .take_while(|&t| t < duration_s)
            .collect()
    };
    RubRecord {
        signal,
        inner_tach_s: pulses(inner_hz),
        outer_tach_s: pulses(outer_hz),
    }
}
