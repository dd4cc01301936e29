//! The waterfall of a synthetic run-up (inner 24 → 56 Hz in 10 s, κ = 1.6,
//! 6 impacts per revolution): the 1× ridge follows the profile within one
//! bin, the drawn speeds are the profile's, the order-tracked map holds
//! the impacts at order 6 in every slice, and the figure is written (the
//! PNG is left in the test's scratch folder to look at) the same bytes
//! twice.

use crate::common;

use std::path::PathBuf;

use rubsim::features::synthetic::add_white_noise;
use rubsim::plot::{WaterfallInput, save};

const FS: f64 = 25_600.0;
const N: usize = 6;

/// Strongest bin of `amplitudes` (bin width `df`) within [lo, hi]: its
/// centre.
fn ridge(amplitudes: &[f64], df: f64, lo: f64, hi: f64) -> f64 {
    let (a, b) = ((lo / df).ceil() as usize, (hi / df).floor() as usize);
    let k = (a..=b)
        .max_by(|&i, &j| amplitudes[i].total_cmp(&amplitudes[j]))
        .unwrap();
    k as f64 * df
}

#[test]
fn run_up_ridges_follow_the_profile() {
    let duration_s = 10.0;
    let (inner, outer) = common::run_up_spools(duration_s);
    let mut x = vec![0.0; (duration_s * FS) as usize];
    inner.add_order(&mut x, FS, 1.0, 1.0);
    inner.add_order(&mut x, FS, 2.0, 0.3);
    outer.add_order(&mut x, FS, 1.0, 0.6);
    inner.add_impacts(&mut x, FS, N, 2.0, 3000.0, 4e-4);
    add_white_noise(&mut x, 0.05, 5);
    let (inner_tach, outer_tach) = (inner.pulses(duration_s), outer.pulses(duration_s));
    let figure = WaterfallInput {
        signal: &x,
        sample_rate_hz: FS,
        channel: "synthetic run-up",
        unit: "m/s^2",
        inner_tach_s: &inner_tach,
        outer_tach_s: Some(&outer_tach),
        blades: Some(N),
        max_frequency_hz: None,
        slice_s: None,
    }
    .figure()
    .unwrap();
    let s = &figure.spectrogram;
    let df = s.resolution_hz;
    // 1/√(6 × 3.2 Hz/s) = 0.228 s: N·f1 moves 0.73 of a 4.4 Hz bin per slice.
    assert!((s.slice_s - 0.2282).abs() < 1e-3, "{} s", s.slice_s);
    assert!(s.times_s.len() > 150);
    let mut worst_bins: f64 = 0.0;
    for ((amplitudes, &t), &speed) in s
        .amplitudes
        .iter()
        .zip(&s.times_s)
        .zip(&figure.inner_speed_hz)
    {
        let truth = inner.speed_hz(t);
        assert!(
            (speed - truth).abs() < 1e-3,
            "{t} s: tach {speed} Hz, profile {truth} Hz"
        );
        let found = ridge(amplitudes, df, 0.8 * speed, 1.2 * speed);
        worst_bins = worst_bins.max((found - truth).abs() / df);
    }
    println!(
        "{} slices of {:.3} s, Δf {df:.2} Hz; 1x ridge worst {worst_bins:.2} bins from the profile",
        s.times_s.len(),
        s.slice_s
    );
    assert!(worst_bins <= 1.0);
    let o = &figure.orders;
    let mut worst_orders: f64 = 0.0;
    for amplitudes in &o.amplitudes {
        let found = ridge(
            amplitudes,
            o.resolution_orders,
            N as f64 - 0.5,
            N as f64 + 0.5,
        );
        worst_orders = worst_orders.max((found - N as f64).abs());
    }
    println!(
        "order map: {} slices of {} revolutions; impact ridge worst {worst_orders} orders from {N}",
        o.times_s.len(),
        o.slice_revolutions
    );
    assert!(worst_orders <= o.resolution_orders);

    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("waterfall");
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (dir.join("run_up.png"), dir.join("again.png"));
    save(&a, &figure).unwrap();
    save(&b, &figure).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    println!("figure: {}", a.display());
}
