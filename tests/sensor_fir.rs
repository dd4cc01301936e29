//! The anti-alias decimator: stopband attenuation, passband flatness,
//! timing (group delay compensated), pass-through at factor 1.

use std::f64::consts::PI;

use rubsim::features::spectrum::{FrequencyBand, Spectrum};
use rubsim::features::window::Window;
use rubsim::sensor::fir::{Decimator, lowpass_decimator};

const FS_OUT: f64 = 25_600.0;
const FACTOR: usize = 8;
const FS_IN: f64 = FS_OUT * FACTOR as f64;
const ATTENUATION_DB: f64 = 90.0;

/// The chain's default: flat to 0.4 fs_out, ≥ 90 dB from fs_out/2.
fn decimator() -> Decimator {
    lowpass_decimator(FS_IN, FACTOR, 0.4 * FS_OUT, 0.5 * FS_OUT, ATTENUATION_DB).unwrap()
}

/// |H(f)| of the taps (zero-phase DTFT, the filter is symmetric).
fn gain(d: &Decimator, f_hz: f64) -> f64 {
    let half = (d.taps().len() / 2) as f64;
    let w = 2.0 * PI * f_hz / (d.output_rate_hz() * d.factor() as f64);
    d.taps()
        .iter()
        .enumerate()
        .map(|(n, h)| h * (w * (n as f64 - half)).cos())
        .sum::<f64>()
        .abs()
}

/// cos(2π f t + φ) at fs_in, `seconds` long.
fn tone(f_hz: f64, phase: f64, seconds: f64) -> Vec<f64> {
    let n = (seconds * FS_IN) as usize;
    (0..n)
        .map(|i| (2.0 * PI * f_hz * i as f64 / FS_IN + phase).cos())
        .collect()
}

/// The decimated samples away from the zero-padded record ends.
fn interior(d: &Decimator, y: &[f64]) -> std::ops::Range<usize> {
    d.edge_outputs()..y.len() - d.edge_outputs()
}

/// Dense check of the designed responses: the whole stopband [fs_out/2,
/// fs_in/2] on a 1 Hz grid (far finer than the ≥ 400 Hz lobe width of
/// these filters) stays below the attenuation; the passband [0, 0.4 fs_out]
/// within ±0.01 dB (Kaiser: ripple ≈ δ, 0.0003 dB at 90 dB).
#[test]
fn designed_response_meets_the_spec() {
    for (fs_out, factor, attenuation_db) in [
        (FS_OUT, FACTOR, ATTENUATION_DB),
        (51_200.0, 2, 90.0),
        (51_200.0, 4, 120.0),
        (12_800.0, 3, 60.0),
    ] {
        let fs_in = fs_out * factor as f64;
        let d =
            lowpass_decimator(fs_in, factor, 0.4 * fs_out, 0.5 * fs_out, attenuation_db).unwrap();
        let stop_max = (0..=((fs_in - fs_out) / 2.0) as usize)
            .map(|k| gain(&d, 0.5 * fs_out + k as f64))
            .fold(0.0, f64::max);
        let pass_dev = (0..=(0.4 * fs_out) as usize)
            .map(|k| (20.0 * gain(&d, k as f64).log10()).abs())
            .fold(0.0, f64::max);
        println!(
            "fs_in {fs_in} / {factor}, {attenuation_db} dB: {} taps, group delay {:.1} µs; stopband max {:.2} dB, passband ripple {:.2e} dB",
            d.taps().len(),
            d.group_delay_s() * 1e6,
            20.0 * stop_max.log10(),
            pass_dev
        );
        assert!(20.0 * stop_max.log10() <= -attenuation_db);
        assert!(pass_dev < 0.01);
    }
}

/// Tones above the output Nyquist frequency, through `process`: each lands
/// at its alias |f − m fs_out| with amplitude ≤ 10^(−90/20) = 3.2e-5. Read
/// with a Hann spectrum's corrected peak on the interior samples (a 1-unit
/// tone's residual leakage and the edges are far below 1e-6).
#[test]
fn tones_above_output_nyquist_are_attenuated() {
    let d = decimator();
    for f in [
        12_801.0, 12_900.0, 14_000.0, 19_111.0, 31_000.0, 77_777.0, 101_000.0,
    ] {
        let y = d.process(&tone(f, 0.3, 2.0));
        let alias = (f - (f / FS_OUT).round() * FS_OUT).abs();
        let s = Spectrum::new(&y[interior(&d, &y)], FS_OUT, Window::Hann).unwrap();
        let band = FrequencyBand::new(
            "alias",
            (alias - 20.0).max(0.0),
            (alias + 20.0).min(0.5 * FS_OUT),
            FS_OUT,
        )
        .unwrap();
        let a = s.peak(&band).amplitude;
        println!("tone {f} Hz → alias {alias} Hz: {:.1} dB", 20.0 * a.log10());
        assert!(20.0 * a.log10() <= -ATTENUATION_DB, "tone {f} Hz: {a}");
    }
}

/// Passband tones come out with the input amplitude and phase at t = k /
/// fs_out: the largest sample error against the exact tone, relative to
/// its amplitude, is < 1e-4 (≈ 0.001 dB of amplitude, or a timing error
/// below 1e-4 / (2π f) s: 1.6 ns at 10 kHz, vs 2.5 ms of raw group delay).
#[test]
fn passband_tones_keep_amplitude_and_timing() {
    let d = decimator();
    for f in [5.0, 1_000.0, 6_400.0, 10_240.0] {
        let phase = 0.7;
        let y = d.process(&tone(f, phase, 1.0));
        let worst = interior(&d, &y)
            .map(|k| {
                let t = k as f64 / FS_OUT;
                (y[k] - (2.0 * PI * f * t + phase).cos()).abs()
            })
            .fold(0.0, f64::max);
        println!("tone {f} Hz: max error {worst:.2e}");
        assert!(worst < 1e-4, "tone {f} Hz: {worst}");
    }
}

/// Factor 1 with a stopband at fs_in/2 is an exact pass-through; factor 1
/// with a lower stopband filters (a general resampler can ask for it).
#[test]
fn factor_one_passes_through_unless_asked() {
    let x = tone(1234.5, 0.1, 0.01);
    let d = lowpass_decimator(FS_IN, 1, 0.4 * FS_IN, 0.5 * FS_IN, 90.0).unwrap();
    assert_eq!(d.taps(), &[1.0]);
    assert_eq!(d.group_delay_s(), 0.0);
    assert_eq!(d.process(&x), x);
    let filtering = lowpass_decimator(FS_IN, 1, 0.2 * FS_IN, 0.3 * FS_IN, 90.0).unwrap();
    assert!(filtering.taps().len() > 1);
    assert_eq!(filtering.process(&x).len(), x.len());
}

/// Odd factors and lengths: ⌈len/factor⌉ outputs, output k = filtered
/// input sample k · factor (a DC input reads 1 away from the edges).
#[test]
fn any_integer_factor() {
    for factor in [2, 3, 5, 7] {
        let d = lowpass_decimator(
            FS_IN,
            factor,
            0.3 * FS_IN / factor as f64,
            0.5 * FS_IN / factor as f64,
            80.0,
        )
        .unwrap();
        let y = d.process(&vec![1.0; 1001]);
        assert_eq!(y.len(), 1001_usize.div_ceil(factor));
        for k in interior(&d, &y) {
            assert!(
                (y[k] - 1.0).abs() < 1e-12,
                "factor {factor}, k {k}: {}",
                y[k]
            );
        }
        assert!((d.output_rate_hz() - FS_IN / factor as f64).abs() < 1e-9);
    }
}
