//! Sideband bands: AM sidebands with the analytic ratio, and the paper's
//! κ = 1.6 family (Δ = (f2 − f1)/N = 4 Hz around N·f1 = 240 Hz).

use rubsim::features::bands::{SidebandEnergyRatio, SidebandFamily};
use rubsim::features::spectrum::Spectrum;
use rubsim::features::synthetic::{add_sine, add_white_noise};
use rubsim::features::window::Window;

const FS: f64 = 25_600.0;

/// (1 + μ cos 2π f_m t) cos 2π f_c t has lines μ/2 at f_c ± f_m: ratio
/// μ/2 within 2 % (the bound; off-bin lines, measured ~1e-5 after
/// the window correction) and SER = μ²/2.
#[test]
fn am_sidebands_have_the_analytic_ratio() {
    let (fc, fm, mu, n) = (1003.3, 17.7, 0.4, 51_200);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / FS;
            (1.0 + mu * (2.0 * std::f64::consts::PI * fm * t).cos())
                * (2.0 * std::f64::consts::PI * fc * t).cos()
        })
        .collect();
    let spectrum = Spectrum::new(&x, FS, Window::Hann).unwrap();
    // Δ = |f2 − f1| / 1 = f_m.
    let family = SidebandFamily::dual_spool(fc, 100.0, 100.0 + fm, 1, 1, 1).unwrap();
    let metrics = family.metrics(&spectrum, FS).unwrap();
    let carrier = metrics[0].peak.amplitude;
    for b in &metrics[1..] {
        let ratio = b.peak.amplitude / carrier;
        println!(
            "{}: {:.4} Hz, ratio {ratio:.6} (μ/2 = {})",
            b.index.label(),
            b.peak.frequency_hz,
            mu / 2.0
        );
        assert!((ratio / (mu / 2.0) - 1.0).abs() < 0.02);
        assert!((b.peak.frequency_hz - (fc + b.index.offset as f64 * fm)).abs() < 0.01);
    }
    let ser = SidebandEnergyRatio::new(&metrics);
    assert!((ser.total / (mu * mu / 2.0) - 1.0).abs() < 0.02);
}

/// κ = 1.6: f1 = 40 Hz, f2 = 64 Hz, N = 6. Carrier 240 Hz (1.0) with
/// sidebands ±4 Hz (0.3) and ±8 Hz (0.1), 480 Hz (0.5) with ±4 Hz (0.15),
/// in noise of std 0.01 (a per-bin noise amplitude ~1e-4 against the
/// smallest line 0.1: amplitudes within 0.5 %, frequencies within 0.01 Hz).
#[test]
fn paper_kappa_1_6_family() {
    let n = 51_200;
    let mut x = vec![0.0; n];
    let lines = [
        (240.0, 1.0),
        (236.0, 0.3),
        (244.0, 0.3),
        (232.0, 0.1),
        (248.0, 0.1),
        (480.0, 0.5),
        (476.0, 0.15),
        (484.0, 0.15),
    ];
    for (i, (f, a)) in lines.iter().enumerate() {
        add_sine(&mut x, FS, *f, *a, i as f64);
    }
    add_white_noise(&mut x, 0.01, 21);
    let (n_blades, f1, f2) = (6, 40.0, 64.0);
    let family = SidebandFamily::dual_spool(n_blades as f64 * f1, f1, f2, n_blades, 2, 2).unwrap();
    assert_eq!(family.spacing_hz, 4.0);
    let wide = SidebandFamily::dual_spool(240.0, f1, f2, 1, 2, 2).unwrap();
    assert_eq!(wide.spacing_hz, 24.0);
    let bands = family.bands(FS).unwrap();
    let labels: Vec<String> = bands.iter().map(|(i, _)| i.label()).collect();
    let expected = [
        "1Fimp",
        "1Fimp-1Δ",
        "1Fimp+1Δ",
        "1Fimp-2Δ",
        "1Fimp+2Δ",
        "2Fimp",
        "2Fimp-1Δ",
        "2Fimp+1Δ",
        "2Fimp-2Δ",
        "2Fimp+2Δ",
    ];
    assert_eq!(labels, expected);
    assert_eq!(bands[4].0.ascii_label(), "1Fimp_p2D");
    assert_eq!((bands[4].1.low_hz, bands[4].1.high_hz), (246.0, 250.0));

    let spectrum = Spectrum::new(&x, FS, Window::Hann).unwrap();
    let metrics = family.metrics(&spectrum, FS).unwrap();
    let truth = |f: f64| lines.iter().find(|l| l.0 == f).map_or(0.0, |l| l.1);
    for b in &metrics {
        let f = b.band.centre_hz();
        let want = truth(f);
        println!(
            "{:9} peak {:.4} Hz {:.5} power {:.5}",
            b.index.label(),
            b.peak.frequency_hz,
            b.peak.amplitude,
            b.power
        );
        if want > 0.0 {
            assert!(
                (b.peak.amplitude / want - 1.0).abs() < 5e-3,
                "{}",
                b.index.label()
            );
            assert!((b.peak.frequency_hz - f).abs() < 0.01);
            assert!((b.power / (want * want / 2.0) - 1.0).abs() < 1e-2);
        } else {
            assert!(
                b.peak.amplitude < 1e-3,
                "{} holds only noise",
                b.index.label()
            );
        }
    }
    let ser = SidebandEnergyRatio::new(&metrics);
    // SER_1 = (2·0.3² + 2·0.1²)/1² = 0.2; SER_2 = 2·0.15²/0.5² = 0.18;
    // total = (0.2 + 0.045)/(1 + 0.25) = 0.196.
    println!("SER {:?}", ser);
    for (got, want) in ser
        .per_harmonic
        .iter()
        .chain([&ser.total])
        .zip([0.2, 0.18, 0.196])
    {
        assert!((got / want - 1.0).abs() < 1e-2);
    }
}
