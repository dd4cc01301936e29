//! The mounted resonance and the AC-coupling high-pass (digital biquads).

use std::f64::consts::PI;

use realfft::RealFftPlanner;
use rubsim::sensor::biquad::Biquad;
use rubsim::sensor::{ResonanceSpec, STANDARD_GRAVITY_M_S2, SensorSpec, acquire};

/// |H| on the FFT bins of the impulse response (`len` samples, from rest).
fn impulse_gain(filter: &Biquad, len: usize) -> Vec<f64> {
    let mut x = vec![0.0; len];
    x[0] = 1.0;
    filter.process_in_place(&mut x);
    let plan = RealFftPlanner::<f64>::new().plan_fft_forward(len);
    let mut out = plan.make_output_vec();
    plan.process(&mut x, &mut out).unwrap();
    out.iter().map(|c| c.norm()).collect()
}

/// |H(e^{j2πf/fs})| straight from the coefficients.
fn gain_at(filter: &Biquad, f_hz: f64, fs: f64) -> f64 {
    let w = 2.0 * PI * f_hz / fs;
    let z = |k: f64| (k * w).cos() - (k * w).sin() * num_i();
    let num = filter.b[0] + filter.b[1] * z(1.0) + filter.b[2] * z(2.0);
    let den = 1.0 + filter.a[0] * z(1.0) + filter.a[1] * z(2.0);
    (num / den).norm()
}

fn num_i() -> realfft::num_complex::Complex<f64> {
    realfft::num_complex::Complex::new(0.0, 1.0)
}

/// The impulse response's spectrum (2^18 points: bins of 0.4–0.8 Hz,
/// against half-power widths f_r/Q ≥ 900 Hz, so reading the peak on a bin
/// costs < 1e-6 in gain) peaks within 2 % of f_r — the analog peak sits at
/// f_r √(1 − 1/(2Q²)), −1 % for Q = 5, and pre-warping keeps it there even
/// at 0.88 · Nyquist — with gain Q/√(1 − 1/(4Q²)) to 0.5 % (the bilinear
/// map preserves the analog peak's height exactly; 0.5 % covers the bin)
/// and unit DC gain.
#[test]
fn resonance_peaks_at_its_frequency_with_gain_q() {
    let len = 1 << 18;
    for (f_r, q, fs) in [
        (28_000.0, 20.0, 204_800.0),
        (25_000.0, 10.0, 102_400.0),
        (30_000.0, 33.0, 204_800.0),
        (45_000.0, 5.0, 102_400.0),
    ] {
        let g = impulse_gain(&Biquad::mounted_resonance(f_r, q, fs), len);
        let (k, peak) = g
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, &p)| (k, p))
            .unwrap();
        let f_peak = k as f64 * fs / len as f64;
        let expected_peak = q / (1.0 - 1.0 / (4.0 * q * q)).sqrt();
        println!(
            "f_r {f_r} Hz, Q {q}, fs {fs}: peak at {f_peak:.1} Hz ({:+.3} %), gain {peak:.4} (Q {q}, exact peak {expected_peak:.4}), DC {:.9}",
            100.0 * (f_peak / f_r - 1.0),
            g[0]
        );
        assert!((f_peak / f_r - 1.0).abs() < 0.02);
        assert!((peak / expected_peak - 1.0).abs() < 0.005);
        assert!((g[0] - 1.0).abs() < 1e-9);
    }
}

/// A mounting peaking section has its gain at its centre frequency exactly
/// (the bilinear map is pre-warped there: 1e-9 dB), unit gain at DC (1e-6
/// dB) and just below the Nyquist frequency (1e-3 dB), and is symmetric about the centre on a log
/// axis for the analog prototype; the digital one keeps this to 1 % at an
/// octave either side when the centre is far below Nyquist.
#[test]
fn peaking_section_has_its_gain_at_its_centre() {
    let fs = 102_400.0;
    for (f0, g_db, q) in [(500.0, 3.0, 1.0), (2000.0, -4.0, 2.0), (8000.0, 2.5, 0.7)] {
        let p = Biquad::peaking(f0, g_db, q, fs);
        let at = |f: f64| 20.0 * gain_at(&p, f, fs).log10();
        println!(
            "f0 {f0} Hz, {g_db} dB, Q {q}: {:.6} dB at f0, DC {:.2e} dB, octave below {:.3} dB, above {:.3} dB",
            at(f0),
            at(1e-3),
            at(f0 / 2.0),
            at(f0 * 2.0)
        );
        assert!((at(f0) - g_db).abs() < 1e-9);
        assert!(at(1e-3).abs() < 1e-6);
        assert!(at(fs / 2.0 - 1e-3).abs() < 1e-3);
        if f0 < 0.05 * fs {
            assert!((at(f0 / 2.0) - at(f0 * 2.0)).abs() < 0.01 * g_db.abs());
        }
    }
}

/// Through the chain: a tone at f_r (with f_r in the passband of a
/// 102.4 kHz recording made at 204.8 kHz) is recorded Q times larger than
/// the truth, to 1 % (the start-up transient is excluded; anti-alias ripple
/// and quantisation are < 1e-4).
#[test]
fn chain_applies_the_resonance() {
    let (fs_in, fs_out, f_r, q) = (204_800.0, 102_400.0, 28_000.0, 20.0);
    let spec = SensorSpec {
        resonance: Some(ResonanceSpec {
            frequency_hz: f_r,
            quality_factor: q,
        }),
        ..SensorSpec::ideal(fs_out, 0.01 / STANDARD_GRAVITY_M_S2)
    };
    let clean: Vec<f64> = (0..fs_in as usize / 10)
        .map(|i| (2.0 * PI * f_r * i as f64 / fs_in).sin())
        .collect();
    let out = acquire(&clean, fs_in, &spec, 1).unwrap();
    let steady = out.samples.len() / 2..out.samples.len() - 1000;
    let peak = |x: &[f64]| {
        x[steady.clone()]
            .iter()
            .fold(0.0, |m: f64, v| m.max(v.abs()))
    };
    let ratio = peak(&out.samples) / peak(&out.truth);
    println!("recorded / truth amplitude at f_r: {ratio:.3} (Q {q})");
    assert!((ratio / q - 1.0).abs() < 0.01);
}

/// The high-pass is −3 dB at its corner (pre-warped: exact), follows the
/// analog Butterworth |H|² = 1/(1 + (f_c/f)^(2n)) in the band (at 20 Hz,
/// to 1e-6 dB: the bilinear warping is ~1e-7 relative there), and blocks DC.
#[test]
fn high_pass_corner_and_band() {
    let fs = 25_600.0;
    for order in [1, 2] {
        let hp = Biquad::high_pass(0.5, order, fs);
        let corner_db = 20.0 * gain_at(&hp, 0.5, fs).log10();
        let band_db = 20.0 * gain_at(&hp, 20.0, fs).log10();
        println!("order {order}: {corner_db:.6} dB at the corner, {band_db:.2e} dB at 20 Hz");
        assert!((corner_db + 10.0 * 2f64.log10()).abs() < 1e-6);
        let analog_db = -10.0 * (1.0 + (0.5f64 / 20.0).powi(2 * order as i32)).log10();
        assert!((band_db - analog_db).abs() < 1e-6);
        assert!(gain_at(&hp, 0.0, fs) < 1e-12);
    }
}
