//! Issue 3: the rub transient against the paper's spectra, the linear
//! frequency response, energy, convergence and blow-up detection.
//! Spectra are of the casing node 44 acceleration in y, the radial
//! direction at the dent (θ0 = 90°), over 4 s of steady state (0.25 Hz bins).

use std::path::Path;

use nalgebra::{Complex, DMatrix, DVector};
use rubsim::fe::SystemMatrices;
use rubsim::features::spectrum::Spectrum;
use rubsim::features::window::Window;
use rubsim::modal::{Basis, ReducedSystem};
use rubsim::model::{DOF_PER_NODE, DampingSpec};
use rubsim::sim::scheme::SchemeSpec;
use rubsim::sim::{Response, Scenario, SimError, run_raw, simulate, simulate_in};

fn load(name: &str) -> Scenario {
    Scenario::load(&Path::new("scenarios").join(format!("{name}.toml")))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn run(s: &Scenario) -> Response {
    simulate(s).unwrap_or_else(|e| panic!("{e}"))
}

fn channel<'a>(r: &'a Response, name: &str) -> &'a [f64] {
    &r.channels
        .iter()
        .chain(&r.rub_force)
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no {name}"))
        .samples
}

/// Hann amplitude spectrum of node 44's y acceleration.
fn casing(r: &Response) -> Spectrum {
    Spectrum::new(
        channel(r, "node44_y_acceleration"),
        r.sample_rate_hz,
        Window::Hann,
    )
    .unwrap()
}

fn bin(s: &Spectrum, f: f64) -> usize {
    (f / s.resolution_hz()).round() as usize
}

/// Largest amplitude within one bin of f.
fn amp(s: &Spectrum, f: f64) -> f64 {
    let k = bin(s, f);
    s.amplitudes()[k - 1..=k + 1]
        .iter()
        .copied()
        .fold(0.0, f64::max)
}

/// A local maximum within one bin of f.
fn local_max(s: &Spectrum, f: f64) -> bool {
    let a = s.amplitudes();
    let k = bin(s, f);
    (k - 1..=k + 1).any(|p| a[p] > a[p - 1] && a[p] > a[p + 1])
}

/// Median amplitude within ±half Hz of f.
fn floor(s: &Spectrum, f: f64, half: f64) -> f64 {
    let (lo, hi) = (bin(s, f - half), bin(s, f + half));
    let mut v = s.amplitudes()[lo..=hi].to_vec();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Frequency of the largest bin between lo and hi (Hz).
fn strongest(s: &Spectrum, lo: f64, hi: f64) -> f64 {
    let a = s.amplitudes();
    let k = (bin(s, lo)..=bin(s, hi))
        .max_by(|&p, &q| a[p].total_cmp(&a[q]))
        .unwrap();
    k as f64 * s.resolution_hz()
}

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn healthy_and_rub_spectra_at_ratio_1_6() {
    let (healthy, rub) = (
        run(&load("paper_fig09_healthy_k1.6")),
        run(&load("paper_fig10_rub_k1.6")),
    );
    let (h, r) = (casing(&healthy), casing(&rub));
    let df = h.resolution_hz();
    assert!(df <= 0.25);
    // Check 1: the healthy casing shows f1 = 40 Hz and f2 = 64 Hz.
    let first = strongest(&h, 20.0, 150.0);
    assert!(
        (first - 64.0).abs() <= df || (first - 40.0).abs() <= df,
        "strongest healthy line {first} Hz"
    );
    assert!(local_max(&h, 40.0) && local_max(&h, 64.0));
    println!(
        "healthy: 40 Hz {:.1} dB, 64 Hz {:.1} dB, 240 Hz {:.1} dB; rub 240 Hz {:.1} dB",
        db(amp(&h, 40.0)),
        db(amp(&h, 64.0)),
        db(amp(&h, 240.0)),
        db(amp(&r, 240.0))
    );
    assert!(
        db(amp(&r, 240.0)) - db(amp(&h, 240.0)) >= 40.0,
        "healthy 240 Hz within 40 dB of the rub line"
    );
    // Check 2: the impact frequency N·f1 = 240 Hz leads its neighbourhood,
    // and its multiples are lines.
    let lead = strongest(&r, 150.0, 360.0);
    assert!(
        (lead - 240.0).abs() <= df,
        "strongest 150–360 Hz line at {lead} Hz"
    );
    for k in [2.0, 3.0, 4.0] {
        assert!(local_max(&r, 240.0 * k), "{} Hz", 240.0 * k);
    }
    // The sideband family around 240 Hz: in this model its spacing is
    // gcd(f1, f2) = 8 Hz (= (f2 − f1)/3), not the paper's 4 Hz.
    for k in 1..=3 {
        for f in [240.0 - 8.0 * k as f64, 240.0 + 8.0 * k as f64] {
            let above = db(amp(&r, f)) - db(floor(&r, f, 20.0));
            println!(
                "sideband {f} Hz: {above:.1} dB above the local floor; 4 Hz family: {:.1} dB",
                db(amp(&r, 240.0 + 4.0 * (2 * k - 1) as f64)) - db(floor(&r, 240.0, 20.0))
            );
            assert!(
                above >= 6.0,
                "sideband {f} Hz only {above:.1} dB above the floor"
            );
        }
    }
}

/// The paper's contact damping, ṙ the disk's radial velocity
/// (`damping_rate = "disk"`), at the κ = 1.6 rub: the response stays
/// steady, the 240 Hz line is within 1 dB of the default (penetration-rate)
/// damping's, and the sidebands stay on the 8 Hz grid (≥ 6 dB above the
/// local floor) with no 4 Hz family (every 240 ± 4, 12, 20 Hz line below
/// 6 dB above it): the state-dependent damping does not period-double the
/// response (docs/simulation.md).
#[test]
fn the_papers_disk_velocity_damping_keeps_the_8_hz_grid() {
    let path = std::env::temp_dir().join("paper_fig10_rub_k1.6_disk_rate.toml");
    let text = std::fs::read_to_string("scenarios/paper_fig10_rub_k1.6.toml").unwrap();
    assert!(text.contains("[rub]\n"));
    std::fs::write(
        &path,
        text.replacen("[rub]\n", "[rub]\ndamping_rate = \"disk\"\n", 1),
    )
    .unwrap();
    let disk = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let (d, p) = (
        casing(&run(&disk)),
        casing(&run(&load("paper_fig10_rub_k1.6"))),
    );
    let (line_d, line_p) = (db(amp(&d, 240.0)), db(amp(&p, 240.0)));
    println!("240 Hz: {line_d:.2} dB (disk rate), {line_p:.2} dB (penetration rate)");
    assert!((line_d - line_p).abs() < 1.0);
    let above = |f: f64| db(amp(&d, f)) - db(floor(&d, 240.0, 20.0));
    for k in 1..=3 {
        let k = k as f64;
        let (eight, four) = (
            [above(240.0 - 8.0 * k), above(240.0 + 8.0 * k)],
            [
                above(240.0 - 4.0 * (2.0 * k - 1.0)),
                above(240.0 + 4.0 * (2.0 * k - 1.0)),
            ],
        );
        println!(
            "± {} Hz: {eight:.1?} dB; ± {} Hz: {four:.1?} dB",
            8.0 * k,
            4.0 * (2.0 * k - 1.0)
        );
        assert!(eight.iter().all(|a| *a >= 6.0) && four.iter().all(|a| *a < 6.0));
    }
}

#[test]
fn rub_spectrum_at_ratio_1_1_shows_table_3() {
    let r = casing(&run(&load("paper_fig14_rub_k1.1")));
    for f in [240.0, 480.0, 720.0, 960.0] {
        assert!(local_max(&r, f), "{f} Hz");
    }
    let table3 = [
        84.0, 88.0, 92.0, 104.0, 108.0, 112.0, 116.0, 120.0, 124.0, 128.0, 132.0, 136.0, 148.0,
    ];
    let found: Vec<f64> = table3
        .iter()
        .copied()
        .filter(|&f| local_max(&r, f) && db(amp(&r, f)) - db(floor(&r, f, 10.0)) >= 6.0)
        .collect();
    println!("Table 3 lines found: {} of 13: {found:?}", found.len());
    assert!(found.len() >= 10);
}

#[test]
fn amplitudes_grow_with_eccentricity_and_rubbing_stiffness() {
    let line40: Vec<f64> = ["0.2", "0.3", "0.4"]
        .iter()
        .map(|e| amp(&casing(&run(&load(&format!("paper_fig16_e1_{e}mm")))), 40.0))
        .collect();
    println!("40 Hz amplitude for e1 = 0.2, 0.3, 0.4 mm: {line40:?} m/s²");
    assert!(line40.windows(2).all(|w| w[1] > w[0]));
    // Rubbing stiffness (Fig. 17, e1 = 0.1 mm). With the paper's μ = 0.3
    // the stiffest contact, kc = 2e8, drives a friction-induced whirl that
    // grows without bound (the same at Δt/5, stable with μ = 0): the run
    // must be reported as a blow-up. Without friction the RMS grows
    // monotonically over all three.
    let casing_rms = |s: &Scenario| rms(channel(&run(s), "node44_y_acceleration"));
    let sweep = |mu: f64| -> Vec<Scenario> {
        ["5e6", "2e7", "2e8"]
            .iter()
            .map(|k| {
                let mut s = load(&format!("paper_fig17_kc_{k}"));
                s.rub.as_mut().unwrap().law.friction = mu;
                s
            })
            .collect()
    };
    let paper = sweep(0.3);
    let rms_paper: Vec<f64> = paper[..2].iter().map(casing_rms).collect();
    println!("μ = 0.3: casing RMS for kc = 5e6, 2e7: {rms_paper:?} m/s²");
    assert!(rms_paper[1] > rms_paper[0]);
    match simulate(&paper[2]) {
        Err(SimError::BlowUp { time_s, .. }) => {
            println!("μ = 0.3, kc = 2e8: unstable, reported at t = {time_s:.3} s")
        }
        other => panic!(
            "kc = 2e8 with friction: expected the friction-induced blow-up, got {:?}",
            other.map(|r| r.events.len())
        ),
    }
    let rms_frictionless: Vec<f64> = sweep(0.0).iter().map(casing_rms).collect();
    println!("μ = 0: casing RMS for kc = 5e6, 2e7, 2e8: {rms_frictionless:?} m/s²");
    assert!(rms_frictionless.windows(2).all(|w| w[1] > w[0]));
}

/// The paper's Fig. 17 sweep (μ = 0.3) with structural damping calibrated
/// per component (`damping_scale`): doubling the inner rotor's makes the
/// kc = 2e8 point steady and the casing RMS grow monotonically over the
/// three kc, while the kc = 5e6 and 2e7 points move by < 1 %; tripling
/// the casing's alone does not (the friction-driven whirl lives in the
/// inner rotor, which carries the blades).
#[test]
fn doubled_inner_rotor_damping_makes_fig17_computable() {
    let scaled = |kc: &str, component: &str, factor: f64| {
        let mut s = load(&format!("paper_fig17_kc_{kc}"));
        let c = (s.model.components.iter_mut())
            .find(|c| c.name == component)
            .unwrap();
        c.damping_scale = factor;
        s
    };
    let casing_rms = |s: &Scenario| rms(channel(&run(s), "node44_y_acceleration"));
    let sweep: Vec<f64> = (["5e6", "2e7", "2e8"].iter())
        .map(|kc| casing_rms(&scaled(kc, "inner_rotor", 2.0)))
        .collect();
    println!("inner rotor damping × 2: casing RMS for kc = 5e6, 2e7, 2e8: {sweep:?} m/s²");
    assert!(sweep.windows(2).all(|w| w[1] > w[0]));
    for (kc, with) in ["5e6", "2e7"].iter().zip(&sweep) {
        let plain = casing_rms(&load(&format!("paper_fig17_kc_{kc}")));
        assert!(
            (with / plain - 1.0).abs() < 0.01,
            "kc = {kc}: {with} vs {plain}"
        );
    }
    let casing_only = simulate(&scaled("2e8", "casing", 3.0));
    assert!(
        matches!(casing_only, Err(SimError::BlowUp { .. })),
        "casing damping × 3: {:?}",
        casing_only.map(|r| r.events.len())
    );
}

/// Generalised-α (`integration.scheme`) is second-order accurate like
/// Newmark and damps only what the step barely resolves: at the dent-
/// resolving step (9.8 µs) with ρ∞ = 0.5 the paper's κ = 1.6 rub case keeps
/// its 240 Hz line and casing RMS within 1 % (Newmark's own convergence
/// error at Δt/2 is 0.8 % on the RMS).
#[test]
fn generalised_alpha_keeps_the_papers_rub_response() {
    let newmark = run(&load("paper_fig10_rub_k1.6"));
    let mut s = load("paper_fig10_rub_k1.6");
    s.integration.scheme = SchemeSpec::GeneralizedAlpha { rho_infinity: 0.5 };
    let alpha = run(&s);
    let (line_n, line_a) = (amp(&casing(&newmark), 240.0), amp(&casing(&alpha), 240.0));
    let rms_of = |r: &Response| rms(channel(r, "node44_y_acceleration"));
    let (rms_n, rms_a) = (rms_of(&newmark), rms_of(&alpha));
    println!("240 Hz: {line_a:.4} vs {line_n:.4} m/s²; RMS {rms_a:.3} vs {rms_n:.3} m/s²");
    assert!((line_a / line_n - 1.0).abs() < 0.01);
    assert!((rms_a / rms_n - 1.0).abs() < 0.01);
}

/// Numerical dissipation does not make Fig. 17(c) computable: the
/// friction-driven whirl at kc = 2e8 still diverges with the most
/// dissipative generalised-α (ρ∞ = 0) at the dent-resolving step (its
/// damping ratio there, ≈ 1.6e-4 at the 1.15 kHz casing mode, is below the
/// mode's own), and at the paper's Δt = 1e-4 s, where it damps that mode by
/// ≈ 7 %, a 669 Hz whirl grows instead (docs/simulation.md).
#[test]
fn numerical_damping_does_not_stabilise_the_friction_whirl() {
    let mut s = load("paper_fig17_kc_2e8");
    s.integration.scheme = SchemeSpec::GeneralizedAlpha { rho_infinity: 0.0 };
    let fine = simulate(&s);
    assert!(
        matches!(fine, Err(SimError::BlowUp { .. })),
        "{:?}",
        fine.map(|r| r.events.len())
    );
    s.integration.time_step = Some(1e-4);
    s.integration.output_rate_hz = 5000.0;
    let coarse = simulate(&s);
    assert!(
        matches!(coarse, Err(SimError::SelfExcited { growth, .. }) if growth > 100.0),
        "{:?}",
        coarse.map(|r| r.events.len())
    );
}

#[test]
fn healthy_lines_equal_the_full_order_frequency_response() {
    // Check 5: (K − ω²M + iωC(Ω)) X = F per unbalance, full 248 DOF; the
    // casing acceleration amplitude is ω²|X|. Flat-top window: amplitude
    // exact to < 0.01 % on a line.
    let s = load("paper_fig09_healthy_k1.6");
    let r = run(&s);
    let sys = SystemMatrices::assemble(&s.model);
    let c = sys.damping_at(s.spin, s.ratio);
    let n = sys.dof_count();
    let dof = DOF_PER_NODE * 43 + 1; // node 44, y
    let spectrum = Spectrum::new(
        channel(&r, "node44_y_acceleration"),
        r.sample_rate_hz,
        Window::FlatTop,
    )
    .unwrap();
    for u in &s.unbalance {
        let w = u.spool.factor(s.ratio) * s.spin;
        let a = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(
                sys.stiffness[(i, j)] - w * w * sys.mass[(i, j)],
                w * c[(i, j)],
            )
        });
        let mut f = DVector::from_element(n, Complex::new(0.0, 0.0));
        f[DOF_PER_NODE * u.node] = Complex::new(u.moment * w * w, 0.0);
        f[DOF_PER_NODE * u.node + 1] = Complex::new(0.0, -u.moment * w * w);
        let x = a.lu().solve(&f).unwrap();
        let expected = w * w * x[dof].norm();
        let hz = w / std::f64::consts::TAU;
        let measured = amp(&spectrum, hz);
        println!(
            "{hz:.1} Hz: simulated {measured:.6e}, frequency response {expected:.6e} m/s² ({:+.3} %)",
            100.0 * (measured / expected - 1.0)
        );
        assert!((measured / expected - 1.0).abs() < 0.01);
    }
}

#[test]
fn energy_is_conserved_without_damping_or_friction() {
    // Check 6: μ = 0, ce = 1, no structural or support damping, no
    // unbalance, blades (almost) at rest: blade 1 starts inside a dent
    // centred on it, so the contact releases its stored energy into the
    // structure and the blade keeps hitting the dent. Total energy
    // (kinetic + strain + contact potential) must stay within 0.1 %.
    let mut s = load("paper_fig10_rub_k1.6");
    s.model.damping = DampingSpec::Rayleigh {
        alpha: 0.0,
        beta: 0.0,
    };
    s.model
        .supports
        .iter_mut()
        .for_each(|sp| sp.damping = [0.0, 0.0]);
    s.unbalance.clear();
    s.spin = 1e-6;
    let rub = s.rub.as_mut().unwrap();
    rub.law.friction = 0.0;
    rub.law.restitution = 1.0;
    rub.clearance.dents[0].centre = std::f64::consts::TAU / 6.0;
    rub.clearance.dents[0].depth = 7.6e-3;
    s.integration.time_step = Some(2e-6);
    s.integration.settle = 0.0;
    s.integration.duration = 0.2;
    let raw = run_raw(&s, 0.0, true).unwrap_or_else(|e| panic!("{e}"));
    let e = raw.energy.unwrap();
    let e0 = e[0];
    let drift = e.iter().map(|x| (x / e0 - 1.0).abs()).fold(0.0, f64::max);
    let contacts = raw.rub_force[1].iter().filter(|f| f.abs() > 0.0).count();
    println!(
        "energy {e0:.4e} J, largest drift {:.2e}, {} contact steps of {}",
        drift,
        contacts,
        e.len()
    );
    assert!(contacts > 1000, "the run must keep contact");
    assert!(drift < 1e-3);
}

#[test]
fn halving_the_step_and_the_full_basis_leave_the_rub_response() {
    // Check 7 and the reduced-basis claim: the 240 Hz line and the RMS.
    let s = load("paper_fig10_rub_k1.6");
    let measure = |r: &Response| {
        (
            amp(&casing(r), 240.0),
            rms(channel(r, "node44_y_acceleration")),
        )
    };
    let base = run(&s);
    let dt = base.time_step_s;
    let mut fine = s.clone();
    fine.integration.time_step = Some(dt / 2.0);
    let ((a0, r0), (a1, r1)) = (measure(&base), measure(&run(&fine)));
    println!(
        "Δt = {:.3} µs: 240 Hz {a0:.5} m/s², RMS {r0:.4} m/s²; Δt/2: {a1:.5}, {r1:.4} ({:+.3} %, {:+.3} %)",
        1e6 * dt,
        100.0 * (a1 / a0 - 1.0),
        100.0 * (r1 / r0 - 1.0)
    );
    assert!((a1 / a0 - 1.0).abs() < 0.02);
    assert!((r1 / r0 - 1.0).abs() < 0.01);

    // The paper's Δt = 1e-4 s, against the default rule, both written at 5 kHz.
    let mut coarse = s.clone();
    coarse.integration.output_rate_hz = 5000.0;
    let mut paper = coarse.clone();
    paper.integration.time_step = Some(1e-4);
    let (rc, rp) = (run(&coarse), run(&paper));
    let ((ac, qc), (ap, qp)) = (measure(&rc), measure(&rp));
    println!(
        "at 5 kHz output: default Δt = {:.3} µs: 240 Hz {ac:.5}, RMS {qc:.4}; Δt = {:.1} µs: 240 Hz {ap:.5} ({:+.1} %), RMS {qp:.4} ({:+.1} %)",
        1e6 * rc.time_step_s,
        1e6 * rp.time_step_s,
        100.0 * (ap / ac - 1.0),
        100.0 * (qp / qc - 1.0)
    );
    assert_eq!(rp.time_step_s, 1e-4);

    // Full-order Newmark (every mode) over a shorter record.
    let mut short = s.clone();
    short.integration.settle = 0.5;
    short.integration.duration = 1.0;
    let system = SystemMatrices::assemble(&short.model);
    let full = simulate_in(&short, &ReducedSystem::new(&system, Basis::Full).unwrap()).unwrap();
    let ((af, rf), (ar, rr)) = (measure(&full), measure(&run(&short)));
    println!(
        "full order ({} modes): 240 Hz {af:.5}, RMS {rf:.4}; default ({} modes): {ar:.5} ({:+.3} %), {rr:.4} ({:+.3} %)",
        full.basis_modes,
        run(&short).basis_modes,
        100.0 * (ar / af - 1.0),
        100.0 * (rr / rf - 1.0)
    );
    assert!((ar / af - 1.0).abs() < 0.01);
    assert!((rr / rf - 1.0).abs() < 0.01);
}

#[test]
fn blow_up_is_reported_not_written() {
    let mut s = load("paper_fig10_rub_k1.6");
    s.rub.as_mut().unwrap().law.stiffness = 1e18;
    s.integration.time_step = Some(1e-4);
    s.integration.output_rate_hz = 5000.0;
    match simulate(&s) {
        Err(e @ (SimError::BlowUp { .. } | SimError::NoConvergence { .. })) => {
            let msg = e.to_string();
            println!("{msg}");
            assert!(msg.contains("paper_fig10_rub_k1.6") && msg.contains("t = "));
        }
        other => panic!(
            "expected a blow-up, got {:?}",
            other.map(|r| r.events.len())
        ),
    }
}

/// Between the paper's kc = 4e7 (steady) and 2e8 (divergent), kc = 1e8 with
/// μ = 0.3 is a friction-driven self-excited vibration at ≈ 1154 Hz that
/// grows slowly (its line: 24, 33, 63, 227 m/s² after 0.5, 1, 2, 4 s of
/// settling) and blows up near 9 s: it must be refused as growing, not
/// written. The paper's case itself is steady (every written output within
/// the 5 % limit) and so is kc = 1e8 without friction.
#[test]
fn a_growing_rub_response_is_refused() {
    let mut s = load("paper_fig10_rub_k1.6");
    s.integration.output_rate_hz = 5000.0;
    s.rub.as_mut().unwrap().law.stiffness = 1e8;
    match simulate(&s) {
        Err(e @ SimError::SelfExcited { growth, limit, .. }) => {
            println!("{e}");
            assert!(growth > 2.0 && limit == 1.05, "{e}");
            assert!(e.to_string().contains("paper_fig10_rub_k1.6"));
        }
        other => panic!(
            "kc = 1e8, μ = 0.3: expected a growing response, got {:?}",
            other.map(|r| r.events.len())
        ),
    }
    s.rub.as_mut().unwrap().law.friction = 0.0;
    assert!(simulate(&s).is_ok());
}

/// The linear part of every run is evaluated in closed form
/// (`sim::linear`); a plain modal Newmark integration of the same forces
/// (both unbalances and a modulated, fixed-direction tone on the casing),
/// started on the same orbit, must stay on it to Newmark's accuracy,
/// O((ωΔt)²): 1.2e-4 at the tone's upper sideband (552 Hz) with
/// Δt = 2.5 µs (measured 3.0e-5 of the peak on the accelerations, 6e-7 on
/// the displacements; at the default Δt = 19.5 µs, 1.2e-3; bound 1e-4).
#[test]
fn the_closed_form_linear_response_equals_newmark_integration() {
    use rubsim::sim::excitation::{ForceDirection, Modulation, SpoolRef, Tone};
    use rubsim::sim::linear::{modal_amplitude, phasors};
    let mut s = load("paper_fig09_healthy_k1.6");
    s.integration.settle = 0.0;
    s.integration.duration = 0.5;
    s.integration.time_step = Some(2.5e-6);
    s.tones.push(Tone {
        name: "stage".into(),
        node: 45,
        spool: SpoolRef::Outer,
        order: 8.0,
        amplitude: 40.0,
        phase: 0.3,
        direction: ForceDirection::Fixed(0.7),
        modulation: Some(Modulation {
            depth: 0.3,
            spool: SpoolRef::Inner,
            order: 1.0,
            phase: 1.1,
        }),
    });
    let reduced = rubsim::sim::default_basis(&s).unwrap();
    let closed = rubsim::sim::run_reduced(&s, &reduced, 0.0, false).unwrap();
    let plan = closed.plan;
    let (r, dt) = (reduced.size(), plan.time_step);
    let phi = reduced.basis();
    let d = reduced.damping_at(s.spin, s.ratio);
    let d = DMatrix::from_fn(r, r, |i, j| d[(i, j)]);
    let w2 = reduced.omega_squared();
    let (a0, a1, a2) = (4.0 / (dt * dt), 2.0 / dt, 4.0 / dt);
    let lu = DMatrix::from_fn(r, r, |i, j| {
        a1 * d[(i, j)] + if i == j { a0 + w2[i] } else { 0.0 }
    })
    .lu();
    let forces = phasors(&s);
    let amplitudes: Vec<_> = forces
        .iter()
        .map(|p| modal_amplitude(&s, &reduced, p))
        .collect();
    let state = |t: f64, order: u32| -> DVector<f64> {
        DVector::from_fn(r, |j, _| {
            (forces.iter().zip(&amplitudes))
                .map(|(p, q)| {
                    let z = q[j]
                        * Complex::new(0.0, p.omega).powu(order)
                        * Complex::from_polar(1.0, p.omega * t);
                    z.re
                })
                .sum()
        })
    };
    let force = |t: f64| -> DVector<f64> {
        DVector::from_fn(r, |j, _| {
            forces
                .iter()
                .flat_map(|p| {
                    let e = Complex::from_polar(1.0, p.omega * t);
                    p.forces
                        .iter()
                        .map(move |(dof, f)| (f * e).re * phi[(*dof, j)])
                })
                .sum()
        })
    };
    let (mut q, mut v, mut a) = (
        state(plan.start, 0),
        state(plan.start, 1),
        state(plan.start, 2),
    );
    let rows: Vec<DVector<f64>> = s
        .outputs
        .iter()
        .map(|p| DVector::from_fn(r, |j, _| phi[(p.dof(), j)]))
        .collect();
    let mut worst = vec![0.0_f64; rows.len()];
    let mut peak = vec![0.0_f64; rows.len()];
    for step in 0..plan.steps {
        let t = plan.start + (step + 1) as f64 * dt;
        let rhs = force(t) + &a + (&q * a0) + (&v * a2) + &d * (&q * a1 + &v);
        let q_new = lu.solve(&rhs).unwrap();
        let a_new = (&q_new - &q) * a0 - &v * a2 - &a;
        v = (&q_new - &q) * a1 - &v;
        (q, a) = (q_new, a_new);
        if step < closed.first_step {
            continue;
        }
        for (k, (row, p)) in rows.iter().zip(&s.outputs).enumerate() {
            let x = match p.quantity {
                rubsim::sim::scenario::Quantity::Displacement => row.dot(&q),
                rubsim::sim::scenario::Quantity::Velocity => row.dot(&v),
                rubsim::sim::scenario::Quantity::Acceleration => row.dot(&a),
            };
            let y = closed.probes[k][step - closed.first_step];
            worst[k] = worst[k].max((x - y).abs());
            peak[k] = peak[k].max(y.abs());
        }
    }
    for (p, (w, m)) in s.outputs.iter().zip(worst.iter().zip(&peak)) {
        println!("{}: largest difference {:.2e} of the peak", p.name(), w / m);
        assert!(*w < 1e-4 * m, "{}", p.name());
    }
}
