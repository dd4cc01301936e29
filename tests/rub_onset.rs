//! Incipient rub: one blade longer than the rest, and a clearance that
//! closes during the recording. The paper's κ = 1.6 case (2400 rpm, one 5°
//! dent) with the unbalance cut to 1 µm, so the rotor's orbit (≈ 1 µm) is
//! small against the 25 µm margins below, and no engine background.

use std::f64::consts::TAU;
use std::path::Path;

use rubsim::features::spectrum::Spectrum;
use rubsim::features::window::Window;
use rubsim::sim::{Response, Scenario, simulate};

/// The paper's rub case with a dent reaching `interference` (m) into the
/// nominal blades' path (negative: short of it), quiet unbalance, 2 s.
fn incipient(interference: f64) -> Scenario {
    let mut s = Scenario::load(Path::new("scenarios/paper_fig10_rub_k1.6.toml")).unwrap();
    s.unbalance.iter_mut().for_each(|u| u.moment *= 1e-6 / 2e-4);
    s.integration.duration = 2.0;
    let rub = s.rub.as_mut().unwrap();
    rub.clearance.dents[0].depth = rub.clearance.nominal + interference;
    s
}

fn run(s: &Scenario) -> Response {
    simulate(s).unwrap_or_else(|e| panic!("{e}"))
}

/// Blade 3 is 50 µm longer; the dent stops 25 µm short of the others: only
/// blade 3 touches, once per revolution, so the contact force repeats at f1
/// — its spectrum's strongest line below N·f1 + 10 Hz is f1 = 40 Hz, where
/// an N-blade rub has N·f1 = 240 Hz.
#[test]
fn one_long_blade_rubs_once_per_revolution() {
    let mut s = incipient(-25e-6);
    s.rub.as_mut().unwrap().tip_offsets = vec![0.0, 0.0, 50e-6];
    let r = run(&s);
    let revolutions = s.integration.duration * s.spin / TAU;
    println!(
        "{} contact events in {revolutions:.1} revolutions, blades {:?}",
        r.events.len(),
        (r.events.iter().map(|e| e.blade)).collect::<std::collections::BTreeSet<_>>()
    );
    assert!(r.events.iter().all(|e| e.blade == 3));
    assert!((r.events.len() as f64 - revolutions).abs() <= 1.0);
    let force: Vec<f64> = (r.rub_force[0].samples.iter())
        .zip(&r.rub_force[1].samples)
        .map(|(x, y)| x.hypot(*y))
        .collect();
    let spectrum = Spectrum::new(&force, r.sample_rate_hz, Window::Hann).unwrap();
    let df = spectrum.resolution_hz();
    let a = spectrum.amplitudes();
    let strongest = (((10.0 / df) as usize)..((250.0 / df) as usize))
        .max_by(|&i, &j| a[i].total_cmp(&a[j]))
        .unwrap() as f64
        * df;
    println!("strongest contact-force line in 10–250 Hz: {strongest} Hz");
    assert!((strongest - 40.0).abs() <= df);
}

/// The clearance closes by 75 µm from 0.3 to 0.8 s; the dent starts 25 µm
/// short of the blades, so the static interference turns positive at
/// 0.3 + 0.5 · 25/75 = 0.467 s. No contact before (less the ≈ 1 µm orbit:
/// 7 ms of ramp), contact on every passage after, and the first contact
/// within one revolution (25 ms) of that onset.
#[test]
fn a_closing_clearance_starts_the_rub_at_its_onset() {
    let mut s = incipient(-25e-6);
    let rub = s.rub.as_mut().unwrap();
    rub.closure = rubsim::rub::Closure::new(vec![(0.3, 0.0), (0.8, 75e-6)]);
    let onset = rub.onset_time(0.0, s.integration.duration).unwrap();
    assert!((onset - (0.3 + 0.5 * 25.0 / 75.0)).abs() < 1e-12);
    let r = run(&s);
    let first = r.events.first().unwrap().start_s;
    let revolution = TAU / s.spin;
    println!(
        "onset {onset:.4} s, first contact {first:.4} s ({:+.1} ms), {} events",
        1e3 * (first - onset),
        r.events.len()
    );
    assert!((first - onset).abs() < revolution);
    assert!(r.events.iter().all(|e| e.start_s > onset - revolution));
    // After the ramp every blade touches on every passage.
    let after = r.events.iter().filter(|e| e.start_s > 0.8).count() as f64;
    let passages = (s.integration.duration - 0.8) * s.spin / TAU * 6.0;
    assert!((after - passages).abs() <= 6.0, "{after} of {passages}");
}
