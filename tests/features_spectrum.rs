//! Amplitude spectrum and Welch PSD against known truths.

use rubsim::features::spectrum::{FrequencyBand, Spectrum};
use rubsim::features::synthetic::{add_sine, add_white_noise};
use rubsim::features::welch::{Psd, WelchConfig};
use rubsim::features::{framing::Framing, window::Window};

const FS: f64 = 25_600.0;
const N: usize = 51_200; // 2 s, bins every 0.5 Hz

fn sine(frequency_hz: f64, amplitude: f64) -> Vec<f64> {
    let mut x = vec![0.0; N];
    add_sine(&mut x, FS, frequency_hz, amplitude, 0.7);
    x
}

fn around(f: f64) -> FrequencyBand {
    FrequencyBand::centred("test band", f, 5.0, FS).unwrap()
}

/// 0.1 % on amplitude (the bound). The window correction is exact
/// for one tone up to O((δ/N)²) and the negative-frequency image's leakage,
/// ~1e-7 here, so every window meets it at any offset; the frequency is
/// asserted to 1e-3 bin.
#[test]
fn sine_amplitude_and_frequency_after_correction() {
    for window in [Window::Rectangular, Window::Hann, Window::FlatTop] {
        for (f, a) in [(1234.37, 2.5), (1000.25, 0.8), (777.0, 1.0)] {
            let s = Spectrum::new(&sine(f, a), FS, window).unwrap();
            let p = s.peak(&around(f));
            let (rel, bins) = (
                (p.amplitude - a) / a,
                (p.frequency_hz - f) / s.resolution_hz(),
            );
            println!(
                "{:12} f {f:8} amplitude error {rel:+.2e}, frequency error {bins:+.2e} bin",
                window.name()
            );
            assert!(
                rel.abs() < 1e-3,
                "{window:?} at {f} Hz: amplitude {}",
                p.amplitude
            );
            assert!(
                bins.abs() < 1e-3,
                "{window:?} at {f} Hz: frequency {}",
                p.frequency_hz
            );
        }
    }
}

/// Flat-top needs no correction: its largest bin reads within 0.1 % even at
/// the worst offset, half a bin (HFT95 scallops by at most 0.05 %).
#[test]
fn flat_top_bin_reads_amplitude_without_interpolation() {
    let (f, a) = (1000.25, 1.3);
    let s = Spectrum::new(&sine(f, a), FS, Window::FlatTop).unwrap();
    let max_bin = s.amplitudes()[s.bins(&around(f))]
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    let rel = (max_bin - a) / a;
    println!("flat-top raw bin amplitude error at half-bin offset: {rel:+.2e}");
    assert!(rel.abs() < 1e-3);
    // Hann at the same offset loses 15 %: the correction is what fixes it.
    let hann = Spectrum::new(&sine(f, a), FS, Window::Hann).unwrap();
    let hann_bin = hann.amplitudes()[hann.bins(&around(f))]
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    assert!((hann_bin / a - 0.8488).abs() < 1e-3);
}

/// A sine of amplitude a wholly in a band has power a²/2; DC reads the mean.
#[test]
fn band_power_and_dc() {
    let (f, a) = (1234.37, 2.0);
    let mut x = sine(f, a);
    x.iter_mut().for_each(|v| *v += 0.25);
    for window in [Window::Hann, Window::FlatTop] {
        let s = Spectrum::new(&x, FS, window).unwrap();
        let power = s.band_power(&around(f));
        assert!(
            (power / (a * a / 2.0) - 1.0).abs() < 1e-3,
            "{window:?}: {power}"
        );
        assert!((s.amplitudes()[0] - 0.25).abs() < 1e-3);
    }
}

/// White noise of variance σ² has one-sided PSD 2σ²/fs. With K averaged
/// 50 %-overlapped Hann segments each bin scatters with relative standard
/// deviation √((1 + 2ρ²)/K), ρ = 0.167 the Hann overlap correlation (Welch
/// 1967); the measured scatter must match it within 15 % (the scatter of
/// ~500 bins' estimate of it is ~3 %, bin correlations widen it), and the
/// integral must equal σ² within 5 standard deviations of a variance
/// estimate, 5 √(2/n) (doubled for the window's uneven weighting).
#[test]
fn welch_psd_of_white_noise() {
    let (fs, sigma, n) = (1000.0, 2.0, 1 << 18);
    let mut x = vec![0.0; n];
    add_white_noise(&mut x, sigma, 7);
    let config = WelchConfig {
        segments: Framing::new(1024, 512).unwrap(),
        window: Window::Hann,
    };
    let psd = Psd::welch(&x, fs, &config).unwrap();
    let k = psd.averages();
    assert_eq!(k, 511);
    let level = 2.0 * sigma * sigma / fs;
    let interior = &psd.density()[1..psd.density().len() - 1];
    let scatter = (interior
        .iter()
        .map(|p| (p / level - 1.0).powi(2))
        .sum::<f64>()
        / interior.len() as f64)
        .sqrt();
    let expected_scatter = ((1.0 + 2.0 * 0.167f64.powi(2)) / k as f64).sqrt();
    let total_error = psd.total_power() / (sigma * sigma) - 1.0;
    let total_bound = 2.0 * 5.0 * (2.0 / n as f64).sqrt();
    println!(
        "K = {k}: bin scatter {scatter:.4} (expected {expected_scatter:.4}); total power error {total_error:+.2e} (bound {total_bound:.2e})"
    );
    assert!((scatter / expected_scatter - 1.0).abs() < 0.15);
    assert!(total_error.abs() < total_bound);
    let band = FrequencyBand::new("half band", 100.0, 300.0, fs).unwrap();
    let band_error = psd.band_power(&band) / (level * 200.0) - 1.0;
    assert!(band_error.abs() < 5.0 * expected_scatter / (200.0 / psd.resolution_hz() / 2.0).sqrt());
}
