//! Per-channel random draws: the sensitivity tolerance, determinism, and
//! the truth that does not depend on them.

use std::f64::consts::TAU;

use rubsim::sensor::{
    HighPassSpec, MainsSpec, NoiseSpec, ResonanceSpec, STANDARD_GRAVITY_M_S2, SensorSpec, acquire,
};

const FS_OUT: f64 = 25_600.0;
const SENSITIVITY: f64 = 0.1 / STANDARD_GRAVITY_M_S2;
const TOLERANCE: f64 = 0.02;

/// Every stage on, every random stream used.
fn full_channel() -> SensorSpec {
    SensorSpec {
        sensitivity_tolerance: TOLERANCE,
        resonance: Some(ResonanceSpec {
            frequency_hz: 28_000.0,
            quality_factor: 20.0,
        }),
        high_pass: Some(HighPassSpec {
            corner_hz: 0.5,
            order: 1,
        }),
        noise: Some(NoiseSpec {
            density_ug_per_rthz: Some(50.0),
            snr_db: None,
            pink_corner_hz: Some(100.0),
            mains: Some(MainsSpec {
                frequency_hz: 50.0,
                amplitudes_m_s2: vec![0.05, 0.01],
            }),
        }),
        ..SensorSpec::ideal(FS_OUT, SENSITIVITY)
    }
}

fn tone(fs_in: f64, seconds: f64) -> Vec<f64> {
    (0..(seconds * fs_in) as usize)
        .map(|i| 3.0 * (TAU * 1_000.0 * i as f64 / fs_in).sin())
        .collect()
}

/// Over 20000 seeds, ε has mean 0 (± 4 σ/√N = 5.7e-4), the standard
/// deviation of a normal truncated at ±3σ (0.9866 σ, to 3 %: the estimate
/// scatters 1/√(2N) = 0.5 %), never leaves ±3σ and does reach its tails
/// (2.5σ < |ε| ≤ 3σ has probability 0.98 % after truncation: ~195 expected). The actual
/// sensitivity is nominal · (1 + ε) and the record shows that gain.
#[test]
fn sensitivity_draws_follow_the_tolerance() {
    let spec = SensorSpec {
        sensitivity_tolerance: TOLERANCE,
        ..SensorSpec::ideal(FS_OUT, SENSITIVITY)
    };
    let clean = vec![100.0; 16];
    let n = 20_000;
    let eps: Vec<f64> = (0..n as u64)
        .map(|seed| {
            let out = acquire(&clean, FS_OUT, &spec, seed).unwrap();
            let r = &out.realisation;
            assert_eq!(
                r.sensitivity_v_per_m_s2,
                SENSITIVITY * (1.0 + r.sensitivity_error)
            );
            let step = r.quantisation_step_v / SENSITIVITY;
            assert!((out.samples[0] - 100.0 * (1.0 + r.sensitivity_error)).abs() <= 0.5 * step);
            r.sensitivity_error
        })
        .collect();
    let mean = eps.iter().sum::<f64>() / n as f64;
    let std = (eps.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    let max = eps.iter().fold(0.0, |m: f64, e| m.max(e.abs()));
    let tails = eps.iter().filter(|e| e.abs() > 2.5 * TOLERANCE).count();
    let expected_std = 0.9866 * TOLERANCE;
    println!(
        "ε over {n} seeds: mean {mean:.2e}, std {std:.5} (truncated normal {expected_std:.5}), max |ε| {max:.4}, {tails} beyond 2.5σ"
    );
    assert!(mean.abs() < 4.0 * TOLERANCE / (n as f64).sqrt());
    assert!((std / expected_std - 1.0).abs() < 0.03);
    assert!(max <= 3.0 * TOLERANCE && tails > 150);
}

/// Same seed: bit-identical samples, counts, truth and realisation, also
/// from another thread; another seed: different sensitivity, noise and
/// phases, but the same truth.
#[test]
fn same_seed_same_record_on_any_thread() {
    let fs_in = 4.0 * FS_OUT;
    let (spec, clean) = (full_channel(), tone(fs_in, 1.0));
    let a = acquire(&clean, fs_in, &spec, 42).unwrap();
    let b = {
        let (spec, clean) = (spec.clone(), clean.clone());
        std::thread::spawn(move || acquire(&clean, fs_in, &spec, 42).unwrap())
            .join()
            .unwrap()
    };
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.samples), bits(&b.samples));
    assert_eq!(a.counts, b.counts);
    assert_eq!(bits(&a.truth), bits(&b.truth));
    assert_eq!(a.realisation, b.realisation);

    let c = acquire(&clean, fs_in, &spec, 43).unwrap();
    let differing = a
        .samples
        .iter()
        .zip(&c.samples)
        .filter(|(x, y)| x != y)
        .count();
    println!(
        "seed 42 vs 43: {differing} of {} samples differ; ε {:.4} vs {:.4}",
        a.samples.len(),
        a.realisation.sensitivity_error,
        c.realisation.sensitivity_error
    );
    assert!(differing > a.samples.len() * 99 / 100);
    assert_ne!(
        a.realisation.sensitivity_error,
        c.realisation.sensitivity_error
    );
    assert_ne!(a.realisation.noise_seed, c.realisation.noise_seed);
    assert_ne!(
        a.realisation.mains_phases_rad,
        c.realisation.mains_phases_rad
    );
    assert_eq!(bits(&a.truth), bits(&c.truth));
}

/// The truth is the clean tone at t = k / fs_out (group delay compensated)
/// to 1e-4 of its amplitude away from the ends — anti-alias ripple only —
/// even though the record itself went through the whole chain.
#[test]
fn truth_is_the_clean_signal_at_the_output_times() {
    let fs_in = 4.0 * FS_OUT;
    let out = acquire(&tone(fs_in, 0.5), fs_in, &full_channel(), 9).unwrap();
    assert_eq!(out.sample_rate_hz, FS_OUT);
    assert_eq!(out.realisation.decimation_factor, 4);
    assert_eq!(out.truth.len(), out.samples.len());
    let worst = (100..out.truth.len() - 100)
        .map(|k| (out.truth[k] - 3.0 * (TAU * 1_000.0 * k as f64 / FS_OUT).sin()).abs())
        .fold(0.0, f64::max);
    println!("truth vs clean tone: max error {worst:.2e} m/s² (amplitude 3)");
    assert!(worst < 3e-4);
}
