//! Computed order tracking on signals of a known speed profile, with the
//! tach pulses where the profile's angle passes whole revolutions: a
//! chirped impact train stays at its order through a 0.6 → 1.4× run-up,
//! and the feature table's order lines read their truth under ±1.5 % drift
//! where a reading at order × mean speed does not.

use crate::common;

use rubsim::features::order_tracking::{AngleSignal, ShaftAngle};
use rubsim::features::spectrum::{FrequencyBand, Spectrum};
use rubsim::features::synthetic::{SpeedProfile, add_white_noise};
use rubsim::features::window::Window;
use rubsim::features::{Context, extract};

const FS: f64 = 25_600.0;

/// 24 impacts per revolution ringing 3 kHz (decay 0.4 ms) while the shaft
/// runs up 24 → 56 Hz (0.6 → 1.4 × 40 Hz) in 10 s: in hertz the impact
/// rate sweeps 576 → 1344 Hz; in orders it is one line at 24. The order
/// spectrum's strongest line within 24 ± 0.5 must be within 0.05 orders of
/// 24 (the bins are 1/400 orders apart: 400 revolutions) and stand 100×
/// above the band's median (measured: 1300×); read at 24 × the mean speed
/// ± 1 Hz in the time spectrum the same line is under a twentieth as
/// strong (measured: 2.6 %; smeared over 770 Hz).
#[test]
fn chirped_impacts_stay_at_order_n_through_a_run_up() {
    const N: usize = 24;
    let duration_s = 10.0;
    let profile = SpeedProfile::Ramp {
        start_hz: 24.0,
        end_hz: 56.0,
        duration_s,
    };
    // 10 ms past the ramp's end: the pulse at revolution 400 (t = 10 s) is in.
    let record_s = duration_s + 0.01;
    let mut x = vec![0.0; (record_s * FS) as usize];
    profile.add_impacts(&mut x, FS, N, 1.0, 3000.0, 4e-4);
    profile.add_order(&mut x, FS, 1.0, 0.5);
    add_white_noise(&mut x, 0.02, 7);
    let pulses = profile.pulses(record_s);
    assert_eq!(pulses.len(), 401);
    let angle = ShaftAngle::from_pulses("tach", &pulses).unwrap();
    for t in [0.5, 5.0, 9.5] {
        let (got, truth) = (angle.speed_hz(t), profile.speed_hz(t));
        assert!((got / truth - 1.0).abs() < 1e-5, "{t} s: {got} Hz, {truth}");
    }
    let resampled = AngleSignal::new(&x, FS, &angle, 2.0 * N as f64).unwrap();
    let spectrum = resampled.order_spectrum(Window::Hann).unwrap();
    assert!((spectrum.resolution_orders() - 1.0 / 400.0).abs() < 1e-12);
    let line = spectrum.line(N as f64, 0.5).unwrap();
    let df = spectrum.resolution_orders();
    let band =
        &spectrum.amplitudes()[((N as f64 - 0.5) / df) as usize..((N as f64 + 0.5) / df) as usize];
    let mut sorted = band.to_vec();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    let time = Spectrum::new(&x, FS, Window::Hann).unwrap();
    let mean_hz = 400.0 / (pulses[400] - pulses[0]);
    let at_mean = time.peak(&FrequencyBand::centred("N f1", N as f64 * mean_hz, 1.0, FS).unwrap());
    println!(
        "order line {:.4} ({:.3e}), band median {median:.3e}; at {:.1} Hz in the time spectrum {:.3e}; {} samples/rev",
        line.order,
        line.amplitude,
        N as f64 * mean_hz,
        at_mean.amplitude,
        resampled.samples_per_revolution
    );
    assert!((line.order - N as f64).abs() < 0.05);
    assert!(line.amplitude > 100.0 * median);
    assert!(at_mean.amplitude < 0.05 * line.amplitude);
}

/// Known order amplitudes under slow drift: the inner spool (mean 40 Hz)
/// drifts ±1.5 % once per 2 s record, the outer (64 Hz) ±1 % at 0.35 Hz.
/// With constant speed these lines read within 1 % (`features_extract`);
/// under drift the `order_*_amplitude` columns must still read them within
/// 1 %: the angle-domain lines sit on their bins, and the noise (σ = 0.01,
/// Hann, 2 s) is ~1e-4 per bin, 5e-4 of the weakest line (measured: worst
/// 6.8e-4). The constant-speed reading, the largest line within ± 1 Hz of
/// order × mean speed of the plain spectrum, loses at least 25 % on every
/// line from the 2nd order up (measured: 29–65 %; 1.5 % of 80 Hz is
/// 1.2 Hz, 2.4 bins of 0.5 Hz) and 11–14 % on the 1× lines.
#[test]
fn order_features_hold_under_drift() {
    let duration_s = 2.0;
    let inner = SpeedProfile::Drift {
        mean_hz: 40.0,
        depth: 0.015,
        rate_hz: 0.5,
        phase_rad: 0.0,
    };
    let outer = SpeedProfile::Drift {
        mean_hz: 64.0,
        depth: 0.01,
        rate_hz: 0.35,
        phase_rad: 1.0,
    };
    let inner_lines = [("1x", 1.0, 1.0), ("2x", 2.0, 0.4), ("6x", 6.0, 0.25)];
    let outer_lines = [("1x", 1.0, 0.6), ("2x", 2.0, 0.2)];
    let mut x = vec![0.0; (duration_s * FS) as usize];
    for (_, order, a) in inner_lines {
        inner.add_order(&mut x, FS, order, a);
    }
    for (_, order, a) in outer_lines {
        outer.add_order(&mut x, FS, order, a);
    }
    add_white_noise(&mut x, 0.01, 11);
    let (inner_tach, outer_tach) = (inner.pulses(duration_s), outer.pulses(duration_s));
    let ctx = Context {
        blade_count: Some(6),
        inner_spool_hz: Some(40.0),
        outer_spool_hz: Some(64.0),
        inner_tach_s: Some(inner_tach.clone()),
        outer_tach_s: Some(outer_tach.clone()),
        ..Context::default()
    };
    let set = extract(&x, FS, &ctx).unwrap();
    let time = Spectrum::new(&x, FS, Window::Hann).unwrap();
    let mut worst_tracked: f64 = 0.0;
    for (spool, lines, tach) in [
        ("inner", &inner_lines[..], &inner_tach),
        ("outer", &outer_lines[..], &outer_tach),
    ] {
        let revolutions = (tach.len() - 1) as f64;
        let mean_hz = revolutions / (tach[tach.len() - 1] - tach[0]);
        for &(label, order, truth) in lines {
            let tracked = set
                .get(&format!("order_{spool}_{label}_amplitude"))
                .unwrap();
            let band = FrequencyBand::centred("line", order * mean_hz, 1.0, FS).unwrap();
            let at_mean = time.peak(&band).amplitude;
            let (e_tracked, e_mean) = (tracked / truth - 1.0, at_mean / truth - 1.0);
            println!(
                "{spool} {label}: truth {truth}, tracked {tracked:.5} ({e_tracked:+.2e}), at order x mean speed {at_mean:.5} ({e_mean:+.2e})"
            );
            worst_tracked = worst_tracked.max(e_tracked.abs());
            assert!(e_tracked.abs() < 0.01, "{spool} {label}");
            if order >= 2.0 {
                assert!(e_mean < -0.25, "{spool} {label}: mean-speed reading holds");
            }
        }
    }
    println!("worst tracked error {worst_tracked:.2e}");
}

/// At constant speed the order columns are what the time spectrum reads
/// at order × speed (the former columns): on the `rub_like` record (1×
/// lines 1.0 and 0.6, 2 s, 40 and 64 Hz, impacts at 240 Hz, noise σ 0.05)
/// every order line of both spools agrees with the time-spectrum line
/// within ± 1 Hz of it to 1e-3 of the 1× amplitude (measured: 1.5e-4, on
/// the noise-floor ½× line; 3e-5 on the 1× lines).
#[test]
fn constant_speed_columns_match_the_time_spectrum() {
    use rubsim::features::orders::Order;
    use rubsim::features::synthetic::rub_like;
    let rec = rub_like(2.0, FS, 40.0, 64.0, 6, 3);
    let ctx = Context {
        blade_count: Some(6),
        inner_spool_hz: Some(40.0),
        outer_spool_hz: Some(64.0),
        inner_tach_s: Some(rec.inner_tach_s.clone()),
        outer_tach_s: Some(rec.outer_tach_s.clone()),
        ..Context::default()
    };
    let set = extract(&rec.signal, FS, &ctx).unwrap();
    let time = Spectrum::new(&rec.signal, FS, Window::Hann).unwrap();
    let mut worst: f64 = 0.0;
    for (spool, speed) in [("inner", 40.0), ("outer", 64.0)] {
        for order in Order::standard(Some(6)) {
            let label = order.label();
            let tracked = set
                .get(&format!("order_{spool}_{label}_amplitude"))
                .unwrap();
            let band = FrequencyBand::centred("line", order.value() * speed, 1.0, FS).unwrap();
            let before = time.peak(&band).amplitude;
            println!("{spool} {label}: order spectrum {tracked:.5}, time spectrum {before:.5}");
            worst = worst.max((tracked - before).abs());
        }
    }
    println!("worst difference {worst:.2e}");
    assert!(worst < 1e-3);
}

/// Per-window rows of a run-up recording (inner 24 → 56 Hz in 4 s, κ =
/// 1.6, speed series at 10 Hz): each window's f1 is the time average of
/// the speed series over the window, so `impact_expected_inner` = N × the
/// profile's mean speed over the window within 0.1 % (exact on a ramp but
/// in the last 0.1 s, past the series' last sample, where it is held:
/// measured 0.08 % there), and the 1× order column reads the 1.0 line
/// within 1 % in every window (the noise, σ 0.01, is ~3e-4 per bin).
#[test]
fn window_rows_follow_a_run_up() {
    use std::collections::BTreeMap;

    use rubsim::features::Settings;
    use rubsim::features::recording_rows::{Windowing, rows};
    use rubsim::record::{Recording, RubState, Signal, SpeedSeries, TachTrain};
    let duration_s = 4.0;
    let (inner, outer) = common::run_up_spools(duration_s);
    let mut x = vec![0.0; (duration_s * FS) as usize];
    inner.add_order(&mut x, FS, 1.0, 1.0);
    outer.add_order(&mut x, FS, 1.0, 0.6);
    add_white_noise(&mut x, 0.01, 3);
    let series = |spool: &str, p: &SpeedProfile| SpeedSeries {
        spool: spool.into(),
        sample_rate_hz: 10.0,
        rpm: (0..40)
            .map(|k| 60.0 * p.speed_hz(k as f64 / 10.0))
            .collect(),
    };
    let tach = |spool: &str, p: &SpeedProfile| TachTrain {
        spool: spool.into(),
        pulse_times_s: p.pulses(duration_s),
    };
    let rec = Recording {
        start_time_ns: 0,
        accel: vec![Signal {
            name: "casing".into(),
            unit: "m/s^2".into(),
            sample_rate_hz: FS,
            samples: x.iter().map(|&v| v as f32).collect(),
            metadata: BTreeMap::new(),
        }],
        truth: Vec::new(),
        tach: vec![tach("lp", &inner), tach("hp", &outer)],
        speeds: vec![series("lp", &inner), series("hp", &outer)],
        rub_events: Vec::new(),
        rub_state: RubState {
            sample_rate_hz: FS,
            in_contact: Vec::new(),
        },
        info: BTreeMap::from([("blades".to_owned(), "6".to_owned())]),
        label: BTreeMap::new(),
        parameters: BTreeMap::new(),
        scenario_json: String::new(),
    };
    let windowing = Windowing {
        length_s: 1.0,
        hop_s: 1.0,
    };
    let out = rows(
        "runup.mcap",
        &rec,
        Some(windowing),
        &Settings::for_recordings(),
    )
    .unwrap();
    assert_eq!(out.len(), 4);
    for row in &out {
        let start = row.key.window_start_s;
        let mean_hz = (inner.revolutions(start + 1.0) - inner.revolutions(start)) / 1.0;
        let expected = row.features.get("impact_expected_inner").unwrap();
        let a1 = row.features.get("order_inner_1x_amplitude").unwrap();
        println!(
            "window at {start} s: N f1 {expected:.3} Hz (profile {:.3}), 1x {a1:.4}",
            6.0 * mean_hz
        );
        assert!((expected / (6.0 * mean_hz) - 1.0).abs() < 1e-3);
        assert!((a1 - 1.0).abs() < 0.01);
    }
}

/// Bad tachs are errors naming them: too few pulses, a pulse out of
/// order, pulses past the record's end; an order-map slice longer than
/// the tach holds.
#[test]
fn bad_tachs_are_named() {
    use rubsim::features::waterfall::OrderMap;
    let message = |e: rubsim::features::FeatureError| e.to_string();
    let few = ShaftAngle::from_pulses("lp tach", &[0.0, 0.025]).unwrap_err();
    assert_eq!(message(few), "lp tach has 2 samples: at least 3 are needed");
    let back = ShaftAngle::from_pulses("lp tach", &[0.0, 0.025, 0.02]).unwrap_err();
    assert!(message(back).starts_with("lp tach[2] = 0.02 s is invalid"));
    let x = vec![0.0; 25_600];
    let late: Vec<f64> = (0..50).map(|k| k as f64 * 0.025).collect();
    let angle = ShaftAngle::from_pulses("lp tach", &late).unwrap();
    let e = AngleSignal::new(&x, FS, &angle, 6.0).unwrap_err();
    assert_eq!(
        message(e),
        "tach pulse times = 1.225 is invalid: must lie within the record, 0 to 1 s"
    );
    let angle = ShaftAngle::from_pulses("lp tach", &late[..40]).unwrap();
    let resampled = AngleSignal::new(&x, FS, &angle, 6.0).unwrap();
    let e = OrderMap::new(&resampled, &angle, 40, 6.0).unwrap_err();
    assert_eq!(
        message(e),
        "slice_revolutions = 40 is invalid: must be from 4 to the 39 revolutions of the tach"
    );
}
