//! Impact frequency and kurtogram on resonance-ringing impulse trains in noise.

use rubsim::features::envelope::envelope_spectrum;
use rubsim::features::filter_bank::FilterBank;
use rubsim::features::impact::impact_frequency;
use rubsim::features::kurtogram::fast_kurtogram;
use rubsim::features::spectrum::FrequencyBand;
use rubsim::features::synthetic::{RingingImpacts, add_sine, add_white_noise};
use rubsim::features::window::Window;

const FS: f64 = 25_600.0;

/// Impacts ringing a resonance at `carrier_hz`, buried in white noise of
/// std 0.5 (each impact peaks at 1.5 = 3σ), with a strong 500 Hz tone that a
/// broadband envelope would follow instead.
fn impulses_in_noise(period_s: f64, carrier_hz: f64, seconds: f64, seed: u64) -> Vec<f64> {
    let mut x = vec![0.0; (seconds * FS) as usize];
    RingingImpacts {
        period_s,
        first_s: 0.37e-3,
        carrier_hz,
        decay_s: 5e-4,
        amplitude: 1.5,
        modulation_depth: 0.0,
        modulation_hz: 0.0,
    }
    .add_to(&mut x, FS);
    add_sine(&mut x, FS, 500.0, 3.0, 0.0);
    add_white_noise(&mut x, 0.5, seed);
    x
}

/// The kurtogram must pick a band that contains the resonance: the issue's
/// "centre within the band's half-width". Resonance bandwidth 1/(π τ) =
/// 640 Hz, so any band that holds the carrier holds most of the impacts.
#[test]
fn kurtogram_finds_the_resonance_band() {
    for (carrier, seed) in [(6_000.0, 1), (9_300.0, 2), (2_400.0, 3)] {
        let x = impulses_in_noise(1.0 / 97.0, carrier, 2.0, seed);
        let bank = FilterBank::new(&x, FS).unwrap();
        let k = fast_kurtogram(&bank, 6, f64::INFINITY).unwrap();
        println!(
            "carrier {carrier} Hz: band {:.0}..{:.0} Hz (centre {:.0}, level {:.2}), K = {:.2}",
            k.band.low_hz,
            k.band.high_hz,
            k.band.centre_hz(),
            k.level,
            k.kurtosis
        );
        assert!((k.band.centre_hz() - carrier).abs() <= 0.5 * k.band.width_hz());
        assert!(k.kurtosis > 1.0, "impulsive band has clear excess kurtosis");
    }
}

/// Period T = 1/237.3 s (474.6 bins of the 2 s record: off-bin) → the
/// estimate is within 0.1 % (the bound; grid alone gives ±0.03 Hz
/// ≈ 0.013 %, the least-squares refinement does much better; measured
/// errors are printed).
#[test]
fn impact_frequency_of_an_impulse_train_in_noise() {
    for (f_imp, seed) in [(237.3, 4), (61.87, 5), (403.21, 6)] {
        let x = impulses_in_noise(1.0 / f_imp, 4_000.0, 2.0, seed);
        let bank = FilterBank::new(&x, FS).unwrap();
        let band = fast_kurtogram(&bank, 6, f64::INFINITY).unwrap().band;
        let envelope = envelope_spectrum(&bank, &band, Window::Hann, 5.0 * 1_010.0).unwrap();
        let search = FrequencyBand::new("search", 20.0, 1000.0, FS).unwrap();
        let estimate = impact_frequency(&envelope, &search, 5).unwrap();
        let rel = estimate.frequency_hz / f_imp - 1.0;
        println!(
            "f_imp {f_imp} Hz: estimated {:.5} Hz, relative error {rel:+.2e}",
            estimate.frequency_hz
        );
        assert!(rel.abs() < 1e-3);
    }
}

/// The envelope computed at a reduced rate is the full-rate envelope at
/// every 2^j-th sample (same band, same bins: equal to rounding), and its
/// spectrum's impact lines match the full-rate spectrum's: they differ only
/// by the |x_a| content between the reduced and the full Nyquist frequency
/// that folds back (the squared envelope itself has none there).
#[test]
fn reduced_rate_envelope_is_the_full_rate_envelope_subsampled() {
    let x = impulses_in_noise(1.0 / 237.3, 6_000.0, 2.0, 7);
    let bank = FilterBank::new(&x, FS).unwrap();
    let band = fast_kurtogram(&bank, 6, f64::INFINITY).unwrap().band;
    let (full, full_rate) = bank.envelope(&band, 0.5 * FS);
    let (reduced, rate) = bank.envelope(&band, 2_500.0);
    assert_eq!(full_rate, FS);
    let stride = full.len() / reduced.len();
    println!(
        "band {:.0}..{:.0} Hz: envelope at {rate} Hz (stride {stride})",
        band.low_hz, band.high_hz
    );
    assert!(rate >= 5_000.0 && rate >= 2.0 * band.width_hz() && stride >= 2);
    let scale = full.iter().cloned().fold(0.0, f64::max);
    let worst = (reduced.iter().enumerate())
        .map(|(i, e)| (e - full[i * stride]).abs())
        .fold(0.0, f64::max);
    println!(
        "largest sample difference {:.2e} of the peak",
        worst / scale
    );
    assert!(worst < 1e-12 * scale);

    let full = envelope_spectrum(&bank, &band, Window::Hann, 0.5 * FS).unwrap();
    let reduced = envelope_spectrum(&bank, &band, Window::Hann, 2_500.0).unwrap();
    for k in 1..=4 {
        let line = FrequencyBand::centred("line", k as f64 * 237.3, 3.0, FS).unwrap();
        let (a, b) = (full.peak(&line), reduced.peak(&line));
        let rel = b.amplitude / a.amplitude - 1.0;
        println!(
            "k = {k}: {:.4} vs {:.4} Hz, amplitude {rel:+.2e}",
            a.frequency_hz, b.frequency_hz
        );
        assert!(rel.abs() < 2e-3 && (a.frequency_hz - b.frequency_hz).abs() < 2e-3);
    }
}
