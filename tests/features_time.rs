//! Time-domain features against closed forms.

use rubsim::features::synthetic::{add_sine, add_white_noise};
use rubsim::features::time_domain::TimeFeatures;

/// A sampled sine over whole periods has exactly the continuous moments:
/// crest √2, kurtosis 3/2, skewness 0, shape π/(2√2), impulse π/2,
/// clearance 1/(mean √|sin|)² = 1.7188 with mean √|sin| = Γ(3/4)/(√π Γ(5/4)) (Γ(3/4) = 1.2254167, Γ(5/4) =
/// 0.9064025). The moments are exact up to rounding (1e-9). The Riemann
/// sums of |sin| and √|sin| converge only as M⁻² and M⁻¹·⁵ (the kinks at
/// the zeros): with M = 4096 samples a period, 2e-7 and 2e-5 relative, so
/// 1e-6 and 5e-5.
#[test]
fn sine_has_closed_form_factors() {
    let mut x = vec![0.0; 4 * 4096];
    add_sine(&mut x, 4096.0, 1.0, 3.0, 0.0); // 4 periods, the peak sampled
    let t = TimeFeatures::new(&x).unwrap();
    let pi = std::f64::consts::PI;
    let mean_root_sin = 1.225_416_702_465_178 / (pi.sqrt() * 0.906_402_477_055_477);
    let checks = [
        ("crest", t.crest_factor, 2f64.sqrt(), 1e-9),
        ("kurtosis", t.kurtosis, 1.5, 1e-9),
        ("skewness", t.skewness, 0.0, 1e-9),
        ("rms", t.rms, 3.0 / 2f64.sqrt(), 1e-9),
        ("peak_to_peak", t.peak_to_peak, 6.0, 1e-9),
        ("impulse", t.impulse_factor, pi / 2.0, 1e-6),
        ("shape", t.shape_factor, pi / (2.0 * 2f64.sqrt()), 1e-6),
        (
            "clearance",
            t.clearance_factor,
            3.0 / (3f64.sqrt() * mean_root_sin).powi(2),
            5e-5,
        ),
    ];
    for (name, got, want, tol) in checks {
        println!("{name}: {got:.12} (closed form {want:.12})");
        assert!(
            (got - want).abs() < tol * want.abs().max(1.0),
            "{name}: {got} vs {want}"
        );
    }
}

/// Gaussian noise: the sample kurtosis has standard deviation √(24/n) and
/// the skewness √(6/n); 5σ bounds (1 in 1.7 million to fail by chance,
/// and the seed is fixed).
#[test]
fn gaussian_noise_kurtosis_is_three() {
    let n = 200_000;
    let mut x = vec![0.0; n];
    add_white_noise(&mut x, 1.7, 11);
    let t = TimeFeatures::new(&x).unwrap();
    let (k_bound, s_bound) = (
        5.0 * (24.0 / n as f64).sqrt(),
        5.0 * (6.0 / n as f64).sqrt(),
    );
    println!(
        "kurtosis {:.4} (3 ± {k_bound:.4}), skewness {:+.4} (± {s_bound:.4})",
        t.kurtosis, t.skewness
    );
    assert!((t.kurtosis - 3.0).abs() < k_bound);
    assert!(t.skewness.abs() < s_bound);
    // Shape factor of a Gaussian: rms / mean|x| = √(π/2).
    assert!((t.shape_factor - (std::f64::consts::PI / 2.0).sqrt()).abs() < 0.01);
}

/// A constant signal has no spread: ratios over it are NaN, not a panic.
#[test]
fn constant_signal_gives_nan_ratios() {
    let t = TimeFeatures::new(&[0.0; 100]).unwrap();
    assert!(t.crest_factor.is_nan() && t.kurtosis.is_nan());
    assert_eq!(t.rms, 0.0);
}
