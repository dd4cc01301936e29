//! Octave-band indicators against closed forms and a known burst.

use rubsim::features::filter_bank::FilterBank;
use rubsim::features::octave_bands::{OCTAVE_CENTRES_HZ, band_indicators, octave_band};
use rubsim::features::synthetic::{RingingImpacts, add_sine, add_white_noise};
use rubsim::features::time_domain::TimeFeatures;

const FS: f64 = 25_600.0;

/// A sine on a bin of a 2 s record: its octave holds its mean square a²/2
/// exactly, its analytic signal has a constant magnitude, so the spectral
/// kurtosis is 1 − 2 = −1 and every frame holds the same energy (burst
/// ln 1 = 0); the other octaves hold nothing. Rounding only: 1e-9.
#[test]
fn a_sine_has_closed_form_indicators() {
    let mut x = vec![0.0; 51_200];
    add_sine(&mut x, FS, 1000.0, 2.0, 0.3);
    let bank = FilterBank::new(&x, FS).unwrap();
    for centre in OCTAVE_CENTRES_HZ {
        let b = band_indicators(&bank, &octave_band(centre, 0.4 * FS).unwrap());
        println!("{centre} Hz: {b:?}");
        if centre == 1000.0 {
            assert!((b.power - 2.0).abs() < 1e-9, "{}", b.power);
            assert!((b.kurtosis + 1.0).abs() < 1e-9, "{}", b.kurtosis);
            assert!(b.burst.abs() < 1e-9, "{}", b.burst);
        } else {
            assert!(b.power < 1e-18, "{centre} Hz: {}", b.power);
        }
    }
}

/// Gaussian white noise of unit variance: the octave of width W holds
/// W / (fs/2) of it. Its analytic signal is complex Gaussian, spectral
/// kurtosis 0; the estimate from N ≈ W T independent samples has a
/// standard deviation ≈ 2/√N (0.03 for the 4 kHz octave, W T = 5657), so
/// ± 0.15 is 5 σ. Frame energies of 10 ms (≈ 28 independent samples) scatter
/// by ≈ 1/√28 = 19 %; the largest of 200 lies ≈ 3 σ up: burst ≈ ln 1.6 =
/// 0.45, under 0.8. The power within 5 % (its estimate: 1/√(W T) = 1.3 %).
#[test]
fn white_noise_is_gaussian_and_stationary_in_every_band() {
    let mut x = vec![0.0; 51_200];
    add_white_noise(&mut x, 1.0, 7);
    let bank = FilterBank::new(&x, FS).unwrap();
    let band = octave_band(4000.0, 0.4 * FS).unwrap();
    let b = band_indicators(&bank, &band);
    println!("{b:?}");
    let share = band.width_hz() / (0.5 * FS);
    assert!(
        (b.power / share - 1.0).abs() < 0.05,
        "{} vs {share}",
        b.power
    );
    assert!(b.kurtosis.abs() < 0.15, "{}", b.kurtosis);
    assert!(b.burst < 0.8, "{}", b.burst);
}

/// Ten impacts 4 ms apart, each ringing a 4 kHz resonance (amplitude a =
/// 10, decay τ = 1 ms), in 40 ms of a 2 s record, on top of a 100 Hz line
/// of amplitude 30 and unit white noise. The record's kurtosis stays the
/// line's 1.5 (the impacts hold 0.1 % of the power). An impact's energy
/// a² τ / 4 has a Lorentzian spectrum of half-width 1/(2π τ), of which
/// q = (2/π) atan(2π τ W/2) = 0.928 lies in the octave (width W = 2828 Hz).
/// The frame holding three impacts carries 3 q a² τ / 4 besides the noise's
/// P_band · 10 ms (P_band = W / (fs/2)), so burst = ln(1 + 3 q a² τ /
/// (4 P_band 10 ms)) = 3.48 (± 0.1: the noise of that frame is 3 % of it and
/// scatters by 19 %). And the band is impulsive: with σ² = 2 P_band and the
/// impacts' E|s|² = q · 10 a² τ / 2 / 2 s, E|s|⁴ ≈ q² · 10 a⁴ τ / 4 / 2 s,
/// E|z|⁴ = E|s|⁴ + 4 E|s|² σ² + 2 σ⁴ over (E|s|² + σ²)² gives a spectral
/// kurtosis ≈ 23 (rough: the band edges reshape the impacts' envelope), far
/// above noise's 0 ± 0.03: above 15.
#[test]
fn a_short_burst_of_impacts_stands_out_in_its_octave_only() {
    let mut x = vec![0.0; 51_200];
    add_sine(&mut x, FS, 100.0, 30.0, 0.0);
    add_white_noise(&mut x, 1.0, 11);
    let (a, tau) = (10.0, 1e-3);
    // Starts on a frame boundary: frames of 256 samples hold 3, 2, 3, 2 impacts.
    let start = 25_600;
    RingingImpacts {
        period_s: 4e-3,
        first_s: 0.0,
        carrier_hz: 4000.0,
        decay_s: tau,
        amplitude: a,
        modulation_depth: 0.0,
        modulation_hz: 0.0,
    }
    .add_to(&mut x[start..start + 1024], FS);
    let record = TimeFeatures::new(&x).unwrap();
    let bank = FilterBank::new(&x, FS).unwrap();
    let band = octave_band(4000.0, 0.4 * FS).unwrap();
    let hf = band_indicators(&bank, &band);
    let low = band_indicators(&bank, &octave_band(125.0, 0.4 * FS).unwrap());
    println!(
        "record kurtosis {}, 4 kHz octave {hf:?}, 125 Hz octave {low:?}",
        record.kurtosis
    );
    assert!((record.kurtosis - 1.5).abs() < 0.02, "{}", record.kurtosis);
    let noise_per_frame = band.width_hz() / (0.5 * FS) * 0.01;
    let q =
        (std::f64::consts::TAU * tau * band.width_hz() / 2.0).atan() * 2.0 / std::f64::consts::PI;
    let expected = (1.0 + 3.0 * q * a * a * tau / 4.0 / noise_per_frame).ln();
    assert!(
        (hf.burst - expected).abs() < 0.1,
        "{} vs {expected}",
        hf.burst
    );
    assert!(hf.kurtosis > 15.0, "{}", hf.kurtosis);
    assert!(low.burst < 0.1, "{}", low.burst);
}
