//! Synthetic signals with a known truth, to test and benchmark the
//! extractors: sines, resonance-ringing impact trains, seeded white noise,
//! a rub-like casing record with its tach, and varying-speed signals:
//! shaft orders and impacts at angles of a known speed profile, with the
//! tach pulses where its angle θ(t) = ∫Ω dt passes whole revolutions.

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
        let mut t_n = self.first_s;
        while t_n < duration {
            let a = self.amplitude
                * (1.0 + self.modulation_depth * (2.0 * PI * self.modulation_hz * t_n).cos());
            add_ringing(
                signal,
                sample_rate_hz,
                t_n,
                a,
                self.carrier_hz,
                self.decay_s,
            );
            t_n += self.period_s;
        }
    }
}

/// Add one impact at `t_n` (s): a e^{−(t−t_n)/τ} sin(2π f_c (t − t_n)) for
/// t ≥ t_n, cut after 12 τ.
pub fn add_ringing(
    signal: &mut [f64],
    sample_rate_hz: f64,
    t_n: f64,
    amplitude: f64,
    carrier_hz: f64,
    decay_s: f64,
) {
    let span = (12.0 * decay_s * sample_rate_hz).ceil() as usize;
    let start = (t_n * sample_rate_hz).ceil() as usize;
    for (i, x) in signal.iter_mut().enumerate().skip(start).take(span) {
        let dt = i as f64 / sample_rate_hz - t_n;
        *x += amplitude * (-dt / decay_s).exp() * (2.0 * PI * carrier_hz * dt).sin();
    }
}

/// A known spool speed history Ω(t) (Hz) from t = 0, with its angle
/// θ(t) = ∫₀ᵗ Ω dt (revolutions) in closed form.
///
/// ```
/// use rubsim::features::synthetic::SpeedProfile;
/// let ramp = SpeedProfile::Ramp { start_hz: 20.0, end_hz: 40.0, duration_s: 2.0 };
/// assert_eq!(ramp.revolutions(2.0), 60.0);
/// let pulses = ramp.pulses(2.0);
/// assert_eq!(pulses.len(), 60); // θ = 0 … 59 before 2 s
/// assert!((ramp.revolutions(pulses[59]) - 59.0).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedProfile {
    /// Linear run-up or coast-down from `start_hz` at t = 0 to `end_hz` at
    /// `duration_s`.
    Ramp {
        start_hz: f64,
        end_hz: f64,
        duration_s: f64,
    },
    /// Drift around `mean_hz`: Ω = mean (1 + depth sin(2π rate t + phase)),
    /// `depth` a fraction (0.01 = ±1 %).
    Drift {
        mean_hz: f64,
        depth: f64,
        rate_hz: f64,
        phase_rad: f64,
    },
}

impl SpeedProfile {
    /// Ω(t) (Hz).
    pub fn speed_hz(&self, t_s: f64) -> f64 {
        match *self {
            SpeedProfile::Ramp {
                start_hz,
                end_hz,
                duration_s,
            } => start_hz + (end_hz - start_hz) * t_s / duration_s,
            SpeedProfile::Drift {
                mean_hz,
                depth,
                rate_hz,
                phase_rad,
            } => mean_hz * (1.0 + depth * (2.0 * PI * rate_hz * t_s + phase_rad).sin()),
        }
    }

    /// θ(t) (revolutions since t = 0).
    pub fn revolutions(&self, t_s: f64) -> f64 {
        match *self {
            SpeedProfile::Ramp {
                start_hz,
                end_hz,
                duration_s,
            } => start_hz * t_s + 0.5 * (end_hz - start_hz) / duration_s * t_s * t_s,
            SpeedProfile::Drift {
                mean_hz,
                depth,
                rate_hz,
                phase_rad,
            } => {
                let w = 2.0 * PI * rate_hz;
                mean_hz * (t_s - depth / w * ((w * t_s + phase_rad).cos() - phase_rad.cos()))
            }
        }
    }

    /// The time (s) at which θ = `revolutions` (Newton's method: θ is
    /// increasing with slope Ω > 0).
    pub fn time_at(&self, revolutions: f64) -> f64 {
        let mut t = revolutions / self.speed_hz(0.0);
        for _ in 0..50 {
            let step = (self.revolutions(t) - revolutions) / self.speed_hz(t);
            t -= step;
            if step.abs() < 1e-15 * t.abs().max(1e-3) {
                break;
            }
        }
        t
    }

    /// Once-per-revolution pulse times (s) before `duration_s`: where θ
    /// passes 0, 1, 2, …
    pub fn pulses(&self, duration_s: f64) -> Vec<f64> {
        (0..)
            .map(|k| self.time_at(k as f64))
            .take_while(|&t| t < duration_s)
            .collect()
    }

    /// Add a · sin(2π o θ(t)) (t = i / fs): order `order` of this shaft.
    pub fn add_order(&self, signal: &mut [f64], sample_rate_hz: f64, order: f64, amplitude: f64) {
        for (i, x) in signal.iter_mut().enumerate() {
            let theta = self.revolutions(i as f64 / sample_rate_hz);
            *x += amplitude * (2.0 * PI * order * theta).sin();
        }
    }

    /// Add `per_revolution` impacts per revolution, at θ = (j + ½) /
    /// `per_revolution`, each ringing `carrier_hz` with decay `decay_s`
    /// ([`add_ringing`]).
    pub fn add_impacts(
        &self,
        signal: &mut [f64],
        sample_rate_hz: f64,
        per_revolution: usize,
        amplitude: f64,
        carrier_hz: f64,
        decay_s: f64,
    ) {
        let duration = signal.len() as f64 / sample_rate_hz;
        let times = (0..)
            .map(|j| self.time_at((j as f64 + 0.5) / per_revolution as f64))
            .take_while(|&t| t < duration);
        for t_n in times {
            add_ringing(signal, sample_rate_hz, t_n, amplitude, carrier_hz, decay_s);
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
