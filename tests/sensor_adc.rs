//! The ADC: clipping at ±V_fs and quantisation step 2 V_fs / 2^bits.

use std::f64::consts::TAU;

use rubsim::sensor::{AdcSpec, STANDARD_GRAVITY_M_S2, SensorSpec, acquire};

const FS: f64 = 25_600.0;
/// 100 mV/g: ±5 V is ±50 g = ±490.3 m/s².
const SENSITIVITY: f64 = 0.1 / STANDARD_GRAVITY_M_S2;

fn sine(amplitude_m_s2: f64, frequency_hz: f64) -> Vec<f64> {
    (0..FS as usize)
        .map(|i| amplitude_m_s2 * (TAU * frequency_hz * i as f64 / FS).sin())
        .collect()
}

fn channel(bits: u32) -> SensorSpec {
    SensorSpec {
        adc: AdcSpec {
            full_scale_v: 5.0,
            bits,
        },
        ..SensorSpec::ideal(FS, SENSITIVITY)
    }
}

/// A 600 m/s² sine through a ±490 m/s² range (chain at the output rate, so
/// no filter overshoot): the record is pinned at the end codes
/// −2^23 and 2^23 − 1 (in m/s²: code · step / S), and the clipped count is
/// the number of samples beyond the range — bracketed between those beyond
/// V_fs and those beyond V_fs − step, which coincide here (no sample lands
/// within one 0.6 µV step of the edge).
#[test]
fn clips_at_the_full_scale_range() {
    let spec = channel(24);
    let clean = sine(600.0, 37.0);
    let out = acquire(&clean, FS, &spec, 0).unwrap();
    let step = spec.adc.step_v();
    let volts = |a: &f64| a.abs() * SENSITIVITY;
    let surely = clean.iter().filter(|a| volts(a) > 5.0).count();
    let maybe = clean.iter().filter(|a| volts(a) > 5.0 - step).count();
    let max = out.samples.iter().cloned().fold(f64::MIN, f64::max);
    let min = out.samples.iter().cloned().fold(f64::MAX, f64::min);
    println!(
        "clipped {} of {} (bracket {surely}…{maybe}); record in [{min:.4}, {max:.4}] m/s²",
        out.clipped,
        clean.len()
    );
    assert!(out.clipped > 0 && (surely..=maybe).contains(&out.clipped));
    assert_eq!(max, ((1 << 23) - 1) as f64 * (step / SENSITIVITY));
    assert_eq!(min, -((1 << 23) as f64) * (step / SENSITIVITY));
    assert_eq!(*out.counts.iter().max().unwrap(), (1 << 23) - 1);
    assert_eq!(*out.counts.iter().min().unwrap(), -(1 << 23));
    // Inside the range the record is the input to half a step.
    let unclipped = clean
        .iter()
        .zip(&out.samples)
        .filter(|(a, _)| volts(a) < 4.9);
    for (a, s) in unclipped {
        assert!((a - s).abs() <= 0.5 * step / SENSITIVITY * (1.0 + 1e-9));
    }
    // Within the range nothing clips.
    assert_eq!(
        acquire(&sine(400.0, 37.0), FS, &spec, 0).unwrap().clipped,
        0
    );
}

/// A slow 400 m/s² (4.08 V) sine: the gaps between distinct output levels
/// (in volts: level × S_nom) are whole multiples of 2 V_fs / 2^bits and the
/// smallest is exactly one step; on 12 bits (step 2.44 mV) it visits every
/// code in ±1671, so all gaps are one step. Samples are counts × step / S.
/// 1 bit: the two levels −V_fs and 0.
#[test]
fn quantisation_step_is_two_full_scale_over_two_to_the_bits() {
    for (bits, expected_step) in [(12, 10.0 / 4096.0), (16, 10.0 / 65_536.0), (1, 5.0)] {
        let spec = channel(bits);
        let out = acquire(&sine(400.0, 1.0), FS, &spec, 0).unwrap();
        assert_eq!(spec.adc.step_v(), expected_step);
        assert_eq!(out.realisation.quantisation_step_v, expected_step);
        let mut levels: Vec<f64> = out.samples.iter().map(|s| s * SENSITIVITY).collect();
        levels.sort_by(f64::total_cmp);
        levels.dedup();
        let gaps: Vec<f64> = levels
            .windows(2)
            .map(|w| (w[1] - w[0]) / expected_step)
            .collect();
        let off_grid = gaps
            .iter()
            .map(|g| (g - g.round()).abs())
            .fold(0.0, f64::max);
        let smallest = gaps.iter().cloned().fold(f64::MAX, f64::min);
        println!(
            "{bits} bits: {} distinct levels, smallest gap {smallest:.12} steps, gaps off whole steps by ≤ {off_grid:.1e}",
            levels.len()
        );
        assert!(off_grid < 1e-9 && (smallest - 1.0).abs() < 1e-9);
        for (s, c) in out.samples.iter().zip(&out.counts) {
            assert_eq!(*s, *c as f64 * (expected_step / SENSITIVITY));
        }
        if bits == 12 {
            assert_eq!(levels.len(), 2 * 1671 + 1);
            assert!(gaps.iter().all(|g| (g - 1.0).abs() < 1e-9));
        }
        if bits == 1 {
            assert_eq!(levels.len(), 2);
            assert!((levels[0] + 5.0).abs() < 1e-12 && levels[1] == 0.0);
        }
    }
}

/// 32 bits is accepted and the codes fit an i32 at the ends of the range.
#[test]
fn thirty_two_bits_fit() {
    let out = acquire(&sine(600.0, 37.0), FS, &channel(32), 0).unwrap();
    assert_eq!(*out.counts.iter().max().unwrap(), i32::MAX);
    assert_eq!(*out.counts.iter().min().unwrap(), i32::MIN);
}
