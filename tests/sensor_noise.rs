//! Noise of the accelerometer chain against its specification: white
//! density (set directly or by SNR), the pink corner, mains lines.

use std::f64::consts::{PI, TAU};

use rubsim::features::framing::Framing;
use rubsim::features::spectrum::FrequencyBand;
use rubsim::features::welch::{Psd, WelchConfig};
use rubsim::features::window::Window;
use rubsim::sensor::{
    HighPassSpec, MainsSpec, NoiseSpec, ResonanceSpec, STANDARD_GRAVITY_M_S2, SensorSpec, acquire,
};

const FS_OUT: f64 = 25_600.0;
/// 100 mV/g.
const SENSITIVITY: f64 = 0.1 / STANDARD_GRAVITY_M_S2;

fn noise(density_ug_per_rthz: Option<f64>, snr_db: Option<f64>) -> NoiseSpec {
    NoiseSpec {
        density_ug_per_rthz,
        snr_db,
        pink_corner_hz: None,
        mains: None,
    }
}

/// A realistic channel: 2 % sensitivity tolerance, stud-mount resonance,
/// 0.5 Hz AC coupling, the given noise.
fn channel(noise: NoiseSpec) -> SensorSpec {
    SensorSpec {
        sensitivity_tolerance: 0.02,
        resonance: Some(ResonanceSpec {
            frequency_hz: 28_000.0,
            quality_factor: 20.0,
        }),
        high_pass: Some(HighPassSpec {
            corner_hz: 0.5,
            order: 1,
        }),
        noise: Some(noise),
        ..SensorSpec::ideal(FS_OUT, SENSITIVITY)
    }
}

fn welch(x: &[f64], frame_len: usize) -> Psd {
    let config = WelchConfig {
        segments: Framing {
            frame_len,
            hop: frame_len / 2,
        },
        window: Window::Hann,
    };
    Psd::welch(x, FS_OUT, &config).unwrap()
}

/// Mean density (unit²/Hz) of the bins in [low, high] Hz.
fn mean_density(psd: &Psd, low: f64, high: f64) -> f64 {
    let band = FrequencyBand::new("test band", low, high, FS_OUT).unwrap();
    psd.band_power(&band) / (band.width_hz() + psd.resolution_hz())
}

/// µg/√Hz from m²/s⁴/Hz.
fn ug_per_rthz(density: f64) -> f64 {
    density.sqrt() / (1e-6 * STANDARD_GRAVITY_M_S2)
}

/// A zero-input channel records the set density (20 µg/√Hz) in its
/// passband, whether the chain runs at 4 × fs_out (noise added at 102.4 kHz,
/// then anti-aliased) or at fs_out, and whatever the drawn sensitivity (the
/// noise is input-referred at the nominal one). 20 s, 4096-sample Hann
/// segments, 50 % overlap: 249 averages, per-bin scatter ≈ 1.03/√249 =
/// 6.5 %, and each sub-band averages ≥ 140 bins (≥ 70 independent), so the
/// estimator's scatter is < 1 %: the 10 % bound is > 10 σ. The ADC's own
/// quantisation noise (24 bit, ±5 V) is 0.015 µg/√Hz, negligible.
#[test]
fn zero_input_records_the_set_density() {
    let set = 20.0;
    for factor in [4, 1] {
        let fs_in = FS_OUT * factor as f64;
        let mut spec = channel(noise(Some(set), None));
        if factor == 1 {
            spec.resonance = None; // 28 kHz is above 12.8 kHz
        }
        let clean = vec![0.0; 20 * fs_in as usize];
        let out = acquire(&clean, fs_in, &spec, 7).unwrap();
        let psd = welch(&out.samples, 4096);
        for (low, high) in [(100.0, 1_000.0), (1_000.0, 5_000.0), (5_000.0, 10_240.0)] {
            let measured = ug_per_rthz(mean_density(&psd, low, high));
            println!(
                "fs_in {fs_in} Hz, band {low}–{high} Hz: {measured:.3} µg/√Hz (set {set}), {} averages",
                psd.averages()
            );
            assert!((measured / set - 1.0).abs() < 0.10);
        }
        assert_eq!(out.realisation.white_density_ug_per_rthz, set);
    }
}

/// By SNR: the white density N0 is set so that N0 · fs_out/2 = truth RMS² /
/// 10^(SNR/10). The noise actually recorded is N0 times the anti-alias
/// filter's noise bandwidth, Σh² · fs_in/2 (Parseval; the stopband adds
/// < 1e-9 of it). The residual (same seed without noise subtracted: the
/// sensitivity draw comes first, so it is identical) must carry that power
/// to 3 % (512 000 samples of ≈ 0.45·fs_out-wide noise: the power estimate
/// scatters ≈ 0.3 %).
#[test]
fn snr_sets_the_density_over_the_output_band() {
    let (fs_in, snr_db, amplitude) = (4.0 * FS_OUT, 30.0, 10.0);
    let clean: Vec<f64> = (0..20 * fs_in as usize)
        .map(|i| amplitude * (TAU * 1_000.0 * i as f64 / fs_in).sin())
        .collect();
    let noisy_spec = channel(noise(None, Some(snr_db)));
    let quiet_spec = SensorSpec {
        noise: None,
        ..noisy_spec.clone()
    };
    let noisy = acquire(&clean, fs_in, &noisy_spec, 11).unwrap();
    let quiet = acquire(&clean, fs_in, &quiet_spec, 11).unwrap();
    let truth_rms =
        (noisy.truth.iter().map(|x| x * x).sum::<f64>() / noisy.truth.len() as f64).sqrt();
    let n0 = truth_rms * truth_rms / 10f64.powf(snr_db / 10.0) / (0.5 * FS_OUT);
    let density = (
        n0.sqrt() / (1e-6 * STANDARD_GRAVITY_M_S2),
        noisy.realisation.white_density_ug_per_rthz,
    );
    println!(
        "density from SNR: expected {:.4} µg/√Hz, realised {:.4}",
        density.0, density.1
    );
    assert!((density.1 / density.0 - 1.0).abs() < 1e-12);

    let residual: Vec<f64> = noisy
        .samples
        .iter()
        .zip(&quiet.samples)
        .map(|(a, b)| a - b)
        .collect();
    let power = residual.iter().map(|x| x * x).sum::<f64>() / residual.len() as f64;
    let aa = noisy_spec.anti_alias.decimator(fs_in, 4).unwrap();
    let expected = n0 * aa.taps().iter().map(|h| h * h).sum::<f64>() * 0.5 * fs_in;
    let measured_snr = 10.0 * (truth_rms * truth_rms / power).log10();
    println!(
        "residual power {power:.4e} (expected {expected:.4e}), SNR in the recording {measured_snr:.2} dB (set {snr_db} over 0…fs_out/2)"
    );
    assert!((power / expected - 1.0).abs() < 0.03);
}

/// Pink: the density is N0 (1 + corner/f). 40 s at 25.6 kHz, 32768-sample
/// segments (0.78 Hz bins), 61 averages: per-bin scatter 13 %, each band
/// holds ≥ 25 bins, so ≈ 3.5 % on its mean: the 10 % bound is ≈ 3 σ. The
/// expectation is the model averaged over the same bins.
#[test]
fn pink_component_meets_white_at_its_corner() {
    let (set, corner) = (10.0, 200.0);
    let spec = SensorSpec {
        noise: Some(NoiseSpec {
            pink_corner_hz: Some(corner),
            ..noise(Some(set), None)
        }),
        ..SensorSpec::ideal(FS_OUT, SENSITIVITY)
    };
    let out = acquire(&vec![0.0; 40 * FS_OUT as usize], FS_OUT, &spec, 3).unwrap();
    let psd = welch(&out.samples, 32_768);
    let n0 = (set * 1e-6 * STANDARD_GRAVITY_M_S2).powi(2);
    for (low, high) in [(20.0, 40.0), (100.0, 300.0), (3_000.0, 6_000.0)] {
        let r = psd.resolution_hz();
        let bins = (low / r).ceil() as usize..=(high / r).floor() as usize;
        let expected = bins
            .clone()
            .map(|k| n0 * (1.0 + corner / (k as f64 * r)))
            .sum::<f64>()
            / bins.count() as f64;
        let measured = mean_density(&psd, low, high);
        println!(
            "band {low}–{high} Hz: density ratio {:.3}",
            measured / expected
        );
        assert!((measured / expected - 1.0).abs() < 0.10);
    }
}

/// Mains lines land with the set amplitudes and the recorded phases: the
/// record (no white noise) equals Σ a_h sin(2π h f t + φ_h) at t = k / fs_out
/// to within half an ADC step (2.9e-5 m/s² here) plus 1e-4 of Σ a_h (the
/// anti-alias ripple is 3e-5), away from the record's ends.
#[test]
fn mains_lines_have_their_amplitudes_and_phases() {
    let amplitudes = vec![0.1, 0.03, 0.01];
    let spec = SensorSpec {
        noise: Some(NoiseSpec {
            mains: Some(MainsSpec {
                frequency_hz: 50.0,
                amplitudes_m_s2: amplitudes.clone(),
            }),
            ..noise(Some(0.0), None)
        }),
        ..SensorSpec::ideal(FS_OUT, SENSITIVITY)
    };
    let fs_in = 2.0 * FS_OUT;
    let out = acquire(&vec![0.0; 2 * fs_in as usize], fs_in, &spec, 5).unwrap();
    let phases = &out.realisation.mains_phases_rad;
    assert_eq!(phases.len(), 3);
    assert!(phases.iter().all(|p| (0.0..TAU).contains(p)));
    let worst = (200..out.samples.len() - 200)
        .map(|k| {
            let t = k as f64 / FS_OUT;
            let expected: f64 = amplitudes
                .iter()
                .zip(phases)
                .enumerate()
                .map(|(h, (a, p))| a * (2.0 * PI * 50.0 * (h + 1) as f64 * t + p).sin())
                .sum();
            (out.samples[k] - expected).abs()
        })
        .fold(0.0, f64::max);
    let bound = 0.5 * out.realisation.quantisation_step_v / SENSITIVITY
        + 1e-4 * amplitudes.iter().sum::<f64>();
    println!("mains: phases {phases:.3?}, max error {worst:.2e} m/s² (bound {bound:.2e})");
    assert!(worst < bound);
}
