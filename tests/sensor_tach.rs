//! Once-per-revolution tachometer: pulse count, timing, key angle, jitter,
//! a run-up through the angle API, and its errors.

use std::f64::consts::TAU;

use rubsim::sensor::{SensorError, TachSpec, tach_pulses, tach_pulses_from_angle};

fn spec(key_angle_rad: f64, jitter_s: f64) -> TachSpec {
    TachSpec {
        key_angle_rad,
        jitter_s,
    }
}

/// Pulse count = completed revolutions ⌊rpm/60 · T⌋ (key at the probe at
/// t = 0) over speeds from the paper's 2400 rpm to its 13702 rpm critical
/// speed and durations from 0.1 to 10 s — chosen off whole revolutions (the
/// test checks that), where a crossing at T is a matter of rounding — and
/// the noise-free times are t_n = 2π n / ω to 1e-12 relative.
#[test]
fn count_equals_completed_revolutions() {
    for rpm in [600.0, 2_400.0, 3_840.0, 9_000.7, 13_702.0] {
        for duration in [0.1037, 1.0013, 2.345, 10.0071] {
            let revolutions: f64 = rpm / 60.0 * duration;
            let frac = revolutions.fract();
            assert!(
                frac > 1e-6 && frac < 1.0 - 1e-6,
                "{rpm} rpm, {duration} s is on a boundary"
            );
            let pulses = tach_pulses(rpm, duration, &spec(0.0, 0.0), 1).unwrap();
            assert_eq!(
                pulses.len(),
                revolutions.floor() as usize,
                "{rpm} rpm, {duration} s"
            );
            let omega = rpm * TAU / 60.0;
            for (n, t) in pulses.iter().enumerate() {
                let exact = TAU * (n + 1) as f64 / omega;
                assert!((t / exact - 1.0).abs() < 1e-12);
            }
        }
    }
}

/// A key θ_k ahead of the probe fires after 2π − θ_k: first pulse at
/// (2π − θ_k)/ω, count ⌊revolutions + θ_k/2π⌋.
#[test]
fn key_angle_shifts_the_pulses() {
    let (rpm, duration, key) = (2_400.0, 1.01, 1.0);
    let omega = rpm * TAU / 60.0;
    let pulses = tach_pulses(rpm, duration, &spec(key, 0.0), 1).unwrap();
    let expected = (rpm / 60.0 * duration + key / TAU).floor() as usize;
    println!(
        "key {key} rad: {} pulses, first at {:.6} s",
        pulses.len(),
        pulses[0]
    );
    assert_eq!(pulses.len(), expected);
    assert!((pulses[0] - (TAU - key) / omega).abs() < 1e-14);
}

/// Jitter σ = 2 µs at 3000 rpm over 100 s (5000 pulses): the errors
/// against the exact times have standard deviation σ to 5 % (estimate
/// scatter 1/√(2N) = 1 %) and mean 0 to 4σ/√N; the count is unchanged.
#[test]
fn jitter_has_the_set_sigma() {
    let (rpm, duration, sigma) = (3_000.0, 100.01, 2e-6);
    let pulses = tach_pulses(rpm, duration, &spec(0.0, sigma), 77).unwrap();
    assert_eq!(pulses.len(), 5000);
    let errors: Vec<f64> = pulses
        .iter()
        .enumerate()
        .map(|(n, t)| t - (n + 1) as f64 * 60.0 / rpm)
        .collect();
    let n = errors.len() as f64;
    let mean = errors.iter().sum::<f64>() / n;
    let std = (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    println!(
        "jitter: mean {:.3e} s, std {:.4e} s (set {sigma:e})",
        mean, std
    );
    assert!((std / sigma - 1.0).abs() < 0.05);
    assert!(mean.abs() < 4.0 * sigma / n.sqrt());
    assert_eq!(
        tach_pulses(rpm, duration, &spec(0.0, sigma), 77).unwrap(),
        pulses
    );
    assert_ne!(
        tach_pulses(rpm, duration, &spec(0.0, sigma), 78).unwrap(),
        pulses
    );
}

/// A linear run-up 600 → 6000 rpm over 5 s through the angle API:
/// φ = ω0 t + α t²/2; pulse n solves φ = 2π n (closed form), found by
/// bisection to 1e-12 s; count ⌊φ(T)/2π⌋.
#[test]
fn run_up_through_the_angle_api() {
    let (w0, w1, duration) = (600.0 * TAU / 60.0, 6_000.0 * TAU / 60.0, 5.0);
    let alpha = (w1 - w0) / duration;
    let angle = |t: f64| w0 * t + 0.5 * alpha * t * t;
    let pulses = tach_pulses_from_angle(angle, duration, &spec(0.0, 0.0), 0).unwrap();
    assert_eq!(pulses.len(), (angle(duration) / TAU).floor() as usize);
    for (n, t) in pulses.iter().enumerate() {
        let target = TAU * (n + 1) as f64;
        let exact = (-w0 + (w0 * w0 + 2.0 * alpha * target).sqrt()) / alpha;
        assert!((t - exact).abs() < 1e-12, "pulse {n}: {t} vs {exact}");
    }
    println!("run-up: {} pulses", pulses.len());
}

/// Standstill gives no pulses; bad values are reported by field.
#[test]
fn errors_name_the_field() {
    assert!(
        tach_pulses(0.0, 1.0, &spec(0.0, 0.0), 0)
            .unwrap()
            .is_empty()
    );
    let field_of = |e: SensorError| match e {
        SensorError::OutOfRange { field, .. } => field,
        other => panic!("unexpected {other}"),
    };
    let cases = [
        (tach_pulses(-1.0, 1.0, &spec(0.0, 0.0), 0), "tach.speed_rpm"),
        (tach_pulses(1.0, 0.0, &spec(0.0, 0.0), 0), "tach.duration_s"),
        (
            tach_pulses(1.0, 1.0, &spec(TAU, 0.0), 0),
            "tach.key_angle_rad",
        ),
        (tach_pulses(1.0, 1.0, &spec(0.0, -1e-6), 0), "tach.jitter_s"),
        (
            tach_pulses(1e12, 1e3, &spec(0.0, 0.0), 0),
            "tach pulse count",
        ),
    ];
    for (result, field) in cases {
        let e = result.unwrap_err();
        println!("{e}");
        assert_eq!(field_of(e), field);
    }
    // 10 ms period, 10 ms jitter: pulses swap order.
    let e = tach_pulses(6_000.0, 1.0, &spec(0.0, 0.01), 0).unwrap_err();
    println!("{e}");
    assert!(matches!(e, SensorError::JitterReordersPulses { .. }));
}
