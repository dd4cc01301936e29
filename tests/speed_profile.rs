//! Speed profiles (run-up, coast-down, drift) in the simulator: a constant
//! profile through the propagator equals the closed form, the propagator
//! under a fast ramp equals a plain Newmark integration with the speed
//! re-evaluated every step, tach pulses follow the integrated angle, and
//! computed order tracking puts a rub run-up's impacts at order N.

use std::path::Path;

use rubsim::features::order_tracking::{AngleSignal, ShaftAngle};
use rubsim::features::window::Window;
use rubsim::model::{DOF_PER_NODE as DOF, Model};
use rubsim::sim::excitation::SpoolRef;
use rubsim::sim::scenario::ScenarioFile;
use rubsim::sim::{Response, Scenario, simulate};

fn default_model() -> Model {
    Model::from_toml(rubsim::cli::DEFAULT_MODEL, Path::new("drbc.toml")).unwrap()
}

/// A repository scenario with `settle` and `duration` (s) replaced and
/// `profile` (TOML lines of `[operating.profile]`, or "") added.
fn scenario(file: &str, settle: f64, duration: f64, profile: &str) -> Scenario {
    checked(&scenario_text(file, settle, duration, profile))
}

/// The text of [`scenario`]'s scenario.
fn scenario_text(file: &str, settle: f64, duration: f64, profile: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("scenarios").join(file)).unwrap();
    let mut text: String = text
        .lines()
        .map(|l| match l.split('=').next().map(str::trim) {
            Some("settle") => format!("settle = {settle}"),
            Some("duration") => format!("duration = {duration}"),
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    if !profile.is_empty() {
        let at = text.find("ratio = ").unwrap();
        let end = at + text[at..].find('\n').unwrap();
        text.insert_str(end, &format!("\n[operating.profile]\n{profile}"));
    }
    text
}

/// `text` with `outer` (TOML lines of `[operating.outer_profile]`) added
/// at the end of `[operating]`.
fn with_outer(text: &str, outer: &str) -> String {
    let at = text.find("ratio = ").unwrap();
    let end = at + text[at..].find("\n\n").unwrap();
    let mut text = text.to_string();
    text.insert_str(end, &format!("\n[operating.outer_profile]\n{outer}"));
    text
}

/// A scenario text, checked with the built-in model.
fn checked(text: &str) -> Scenario {
    let file: ScenarioFile = toml::from_str(text).unwrap_or_else(|e| panic!("{e}"));
    let name = file_name(&file.name);
    Scenario::check(file, default_model(), Path::new(&name)).unwrap_or_else(|e| panic!("{e}"))
}

fn file_name(name: &str) -> String {
    format!("{name}.toml")
}

/// Largest |a − b| over the largest |b| of every channel.
fn relative_difference(a: &Response, b: &Response) -> f64 {
    (a.channels.iter().zip(&b.channels))
        .map(|(x, y)| {
            let peak = y.samples.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let diff =
                (x.samples.iter().zip(&y.samples)).fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
            diff / peak
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_constant_profile_through_the_propagator_equals_the_closed_form() {
    // A one-point table is a constant speed, but not the `Constant`
    // profile: the run takes the step-by-step propagator and the re-formed
    // Newmark path, so this compares them with today's closed form.
    let constant = "kind = \"table\"\npoints = [[0.0, 2400.0]]";
    for (file, settle) in [
        ("paper_fig09_healthy_k1.6.toml", 0.0),
        ("paper_fig10_rub_k1.6.toml", 0.1),
    ] {
        let today = simulate(&scenario(file, settle, 0.25, "")).unwrap();
        let profiled = simulate(&scenario(file, settle, 0.25, constant)).unwrap();
        let diff = relative_difference(&profiled, &today);
        println!("{file}: largest relative difference {diff:.3e}");
        assert!(diff < 1e-9, "{file}: {diff:.3e}");
    }
}

/// The engine background and the transient forces under a speed profile:
/// their forces follow the profile, their response is the periodic one at
/// the run's mean speed. Through a one-point table (the propagator path)
/// they reproduce the closed form at that speed.
#[test]
fn background_and_transients_through_the_propagator_equal_the_closed_form() {
    let constant = "kind = \"table\"\npoints = [[0.0, 2400.0]]";
    let forces = "\n[[background]]\nname = \"casing\"\nnode = 44\nrms = 5.0\nseed = 1\n\
        shape_db = [[50.0, 0.0], [9000.0, -10.0]]\n\
        \n[[bearing_defects]]\nbearing = \"bearing1\"\nrace = \"inner\"\nelements = 9\n\
        element_diameter = 0.008\npitch_diameter = 0.04\nimpulse_n = 50.0\n\
        impulse_duration_s = 1.0e-4\nslip = 0.01\nseed = 3\n\
        \n[[unbalance_steps]]\ndisk = \"disk4\"\ntime_s = 0.1\neccentricity = 2.0e-4\nrise_s = 5.0e-3\n\
        \n[[impacts]]\nnode = 44\ntime_s = 0.15\npeak_n = 200.0\nduration_s = 2.0e-4\n";
    let file = "paper_fig09_healthy_k1.6.toml";
    let with = |profile: &str| {
        let mut s = scenario_text(file, 0.0, 0.25, profile);
        s.push_str(forces);
        checked(&s)
    };
    let today = simulate(&with("")).unwrap();
    let profiled = simulate(&with(constant)).unwrap();
    let diff = relative_difference(&profiled, &today);
    println!("background and transients: largest relative difference {diff:.3e}");
    assert!(diff < 1e-9, "{diff:.3e}");
}

/// A plain modal Newmark integration (β = ¼, γ = ½) of the linear response
/// to the unbalances, with D(Ω1(t), Ω2(t)) and the forces re-evaluated
/// every sub-step (`sub` per step of `s`'s grid) and the unbalance force
/// m e (ω² (cos φ, sin φ) + `accel_sign` ω̇ (sin φ, −cos φ)) at its spool's
/// angle and speed; from the steady state at the start (at Ω1 and κ Ω1).
/// The probes of `s` at every grid step from t = 0, like `run_reduced`'s.
fn reference_newmark(
    s: &Scenario,
    reduced: &rubsim::modal::ReducedSystem,
    sub: usize,
    accel_sign: f64,
) -> Vec<Vec<f64>> {
    use nalgebra::{DMatrix, DVector};
    let plan = rubsim::sim::StepPlan::for_scenario(s, 0.0);
    let r = reduced.size();
    let phi = reduced.basis();
    let w2 = reduced.omega_squared();
    let speeds = s.speeds();
    let force = |t: f64| -> DVector<f64> {
        let mut f = DVector::zeros(r);
        for u in &s.unbalance {
            let p = speeds.of(u.spool);
            let angle = p.angle(t) + u.phase;
            let (w, dw) = (p.speed(t), p.acceleration(t));
            let fx = u.moment * (w * w * angle.cos() + accel_sign * dw * angle.sin());
            let fy = u.moment * (w * w * angle.sin() - accel_sign * dw * angle.cos());
            for j in 0..r {
                f[j] += fx * phi[(DOF * u.node, j)] + fy * phi[(DOF * u.node + 1, j)];
            }
        }
        f
    };
    let damping = |t: f64| {
        let d = reduced.damping_at_speeds(speeds.inner.speed(t), speeds.outer.speed(t));
        DMatrix::from_fn(r, r, |i, j| d[(i, j)])
    };
    // Steady state at the start speed (constant until t = 0).
    let t0 = plan.start;
    let (mut q, mut v) = (DVector::zeros(r), DVector::zeros(r));
    for ph in rubsim::sim::linear::phasors(s) {
        let amp = rubsim::sim::linear::modal_amplitude(s, reduced, &ph);
        let turn = nalgebra::Complex::from_polar(1.0, ph.omega * t0);
        for j in 0..r {
            let z = amp[j] * turn;
            q[j] += z.re;
            v[j] += (z * nalgebra::Complex::new(0.0, ph.omega)).re;
        }
    }
    let lambda = DVector::from_column_slice(w2);
    let accel = |t: f64, q: &DVector<f64>, v: &DVector<f64>| {
        force(t) - damping(t) * v - lambda.component_mul(q)
    };
    let mut a = accel(t0, &q, &v);
    let h = plan.time_step / sub as f64;
    let (a0, a1, a2) = (4.0 / (h * h), 2.0 / h, 4.0 / h);
    let rows: Vec<DVector<f64>> = (s.outputs.iter())
        .map(|o| DVector::from_fn(r, |j, _| phi[(o.dof(), j)]))
        .collect();
    let mut out = vec![Vec::new(); s.outputs.len()];
    for step in 0..plan.steps {
        for k in 0..sub {
            let t = t0 + (step * sub + k + 1) as f64 * h;
            let d = damping(t);
            let mut m = d.clone() * a1;
            for i in 0..r {
                m[(i, i)] += a0 + w2[i];
            }
            let rhs = force(t) + (&q * a0 + &v * a2 + &a) + &d * (&q * a1 + &v);
            let q_new = m.lu().solve(&rhs).unwrap();
            let a_new = (&q_new - &q) * a0 - &v * a2 - &a;
            v = (&q_new - &q) * a1 - &v;
            (q, a) = (q_new, a_new);
        }
        let t = t0 + (step + 1) as f64 * plan.time_step;
        if t < -1e-12 {
            continue;
        }
        for ((o, row), series) in s.outputs.iter().zip(&rows).zip(out.iter_mut()) {
            let state = match o.quantity {
                rubsim::sim::scenario::Quantity::Displacement => &q,
                rubsim::sim::scenario::Quantity::Velocity => &v,
                rubsim::sim::scenario::Quantity::Acceleration => &a,
            };
            series.push(row.dot(state));
        }
    }
    out
}

/// Largest |a − b| over the largest |b| of every series pair, over the
/// samples both have.
fn series_difference(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    (a.iter().zip(b))
        .map(|(x, y)| {
            let peak = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let diff = (x.iter().zip(y)).fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
            diff / peak
        })
        .fold(0.0, f64::max)
}

/// Checks the propagator against [`reference_newmark`] on `s` (scenario
/// `what`): its largest difference over the peak below 2e-4 at the default
/// speed tolerance, less than half that at a quarter of the tolerance
/// (the error is the tolerance's, first order in it), and reversing the
/// Ω̇ force moving the reference by more than 10 × the difference.
fn assert_tracks_newmark(mut s: Scenario, what: &str) {
    s.integration.basis_cutoff_hz = Some(250.0);
    let reduced = rubsim::sim::default_basis(&s).unwrap();
    // Sub-steps 8 vs 4 differ by 4.5e-5 of the peak on the inner ramp: the
    // reference is within ~1.5e-5 (second order).
    let reference = reference_newmark(&s, &reduced, 8, 1.0);
    let wrong_sign = reference_newmark(&s, &reduced, 8, -1.0);
    let error = |tolerance: f64| {
        let mut s = s.clone();
        s.integration.speed_tolerance = Some(tolerance);
        let raw = rubsim::sim::run_reduced(&s, &reduced, 0.0, false).unwrap();
        series_difference(&raw.probes, &reference)
    };
    let default = rubsim::sim::scenario::DEFAULT_SPEED_TOLERANCE;
    let (diff, finer) = (error(default), error(default / 4.0));
    let sign = series_difference(&wrong_sign, &reference);
    println!(
        "{what}, {} modes: propagator vs Newmark {diff:.3e} of the peak ({finer:.3e} at a \
         quarter of the tolerance); the Ω̇ force reversed moves the reference by {sign:.3e}",
        reduced.size(),
    );
    assert!(diff < 2e-4, "{what}: {diff:.3e}");
    assert!(finer < 0.5 * diff, "{what}: {finer:.3e} vs {diff:.3e}");
    assert!(sign > 10.0 * diff, "{what}: {sign:.3e} vs {diff:.3e}");
}

#[test]
fn the_propagator_under_a_fast_ramp_equals_a_newmark_integration() {
    // 1200 → 4800 rpm in 0.5 s through the first inner forward critical
    // (~3150 rpm): Ω̇ = 754 rad/s², up to 7 % of ω² at 1× — enough that a
    // wrong sign of the angular-acceleration force shows.
    let ramp = "kind = \"ramp\"\nfrom_rpm = 1200.0\nto_rpm = 4800.0\nstart_s = 0.0\nend_s = 0.5";
    let s = scenario("paper_fig09_healthy_k1.6.toml", 0.2, 0.6, ramp);
    // Measured 1.16e-4 at the default tolerance, 2.4e-5 at a quarter (9.6e-5
    // and 2.3e-5 with every segment's modes decomposed, none continued),
    // 5.1e-3 reversed.
    assert_tracks_newmark(s, "inner ramp");
}

#[test]
fn an_outer_spool_on_its_own_ramp_equals_a_newmark_integration() {
    // The inner spool held at 1200 rpm while the outer runs 1920 → 7680
    // rpm in 0.5 s (κ from 1.6 to 6.4): Ω̇2 = 1206 rad/s², through the
    // modes the outer spool's gyroscopic terms move; the paper's two
    // unbalances, the outer one turning with θ2 = ∫Ω2.
    let outer = "kind = \"ramp\"\nfrom_rpm = 1920.0\nto_rpm = 7680.0\nstart_s = 0.0\nend_s = 0.5";
    let text = scenario_text("paper_fig09_healthy_k1.6.toml", 0.2, 0.6, "")
        .replace("speed_rpm = 2400.0", "speed_rpm = 1200.0");
    let s = checked(&with_outer(&text, outer));
    assert_eq!(s.speeds().locked_ratio, None);
    // Measured 9.1e-5, 2.0e-5 at a quarter, 4.7e-3 reversed.
    assert_tracks_newmark(s, "outer ramp");
}

#[test]
fn an_outer_profile_at_kappa_times_the_inner_equals_the_locked_spools() {
    // A run-up 1200 → 4800 rpm with the outer spool given its own table at
    // exactly 1.6 × the inner's: the same speeds through the two-speed
    // path (two couplings, segments cut on both spools, the rub's Newmark
    // matrices at both speeds). The cuts and decompositions fall on the
    // same steps, so only rounding differs (measured 2.4e-12 healthy).
    let ramp = "kind = \"table\"\npoints = [[0.0, 1200.0], [0.5, 4800.0]]";
    let outer = "kind = \"table\"\npoints = [[0.0, 1920.0], [0.5, 7680.0]]";
    for (file, duration) in [
        ("paper_fig09_healthy_k1.6.toml", 0.6),
        ("paper_fig10_rub_k1.6.toml", 0.2),
    ] {
        let text = scenario_text(file, 0.2, duration, ramp);
        let (locked, free) = (checked(&text), checked(&with_outer(&text, outer)));
        assert_eq!(locked.speeds().locked_ratio, Some(1.6));
        assert_eq!(free.speeds().locked_ratio, None);
        let (a, b) = (simulate(&locked).unwrap(), simulate(&free).unwrap());
        let diff = relative_difference(&b, &a);
        println!("{file}, outer table at 1.6 × the inner: largest relative difference {diff:.3e}");
        assert!(diff < 1e-9, "{file}: {diff:.3e}");
    }
}

/// The first inner forward critical speed `rubsim campbell --ratio 1.6`
/// reports for the built-in model (rpm): its default basis and speed grid.
fn campbell_critical_rpm() -> f64 {
    use rubsim::fe::SystemMatrices;
    use rubsim::modal::{Campbell, ReducedSystem};
    let system = SystemMatrices::assemble(&default_model());
    let reduced = ReducedSystem::new(&system, rubsim::modal::DEFAULT_BASIS).unwrap();
    let speeds: Vec<f64> = (0..100).map(|k| 15000.0 * k as f64 / 99.0).collect();
    Campbell::compute(&reduced, &speeds, 1.6, 16)
        .unwrap()
        .inner_forward_critical_rpm()[0]
}

/// The speed (rpm) at which the forward 1× amplitude of the probe pair
/// (x, y) = channels `x`, `x + 1` of `r` peaks: (x + iy) e^{−iθ1} averaged
/// over 8 revolutions, read at each window's mean speed.
fn peak_1x_rpm(r: &Response, x: usize) -> (f64, f64) {
    let fs = r.sample_rate_hz;
    let inner = &r.spools[0];
    let pulses = &inner.pulse_times_s;
    let (xs, ys) = (&r.channels[x].samples, &r.channels[x + 1].samples);
    let mut best = (0.0, 0.0);
    for w in pulses.windows(9) {
        let (a, b) = ((w[0] * fs).ceil() as usize, (w[8] * fs).floor() as usize);
        // The angle is linear between pulses to well under a degree at
        // these accelerations; read it from the pulses themselves.
        let mut sum = nalgebra::Complex::new(0.0, 0.0);
        for k in a..b {
            let t = k as f64 / fs;
            let n = w.partition_point(|p| *p <= t) - 1;
            let angle = std::f64::consts::TAU * (n as f64 + (t - w[n]) / (w[n + 1] - w[n]));
            sum +=
                nalgebra::Complex::new(xs[k], ys[k]) * nalgebra::Complex::from_polar(1.0, -angle);
        }
        let amplitude = sum.norm() / (b - a) as f64;
        if amplitude > best.1 {
            let rpm = inner.speed_rpm[a..b].iter().sum::<f64>() / (b - a) as f64;
            best = (rpm, amplitude);
        }
    }
    best
}

#[test]
fn a_run_up_peaks_at_the_critical_speed_and_the_peak_lags_with_the_sweep_rate() {
    let critical = campbell_critical_rpm();
    let sweep = |from: f64, to: f64, seconds: f64| {
        let profile = format!(
            "kind = \"ramp\"\nfrom_rpm = {}\nto_rpm = {}\nstart_s = 0.0\nend_s = {seconds}",
            from * critical,
            to * critical
        );
        let mut s = scenario("paper_fig09_healthy_k1.6.toml", 0.0, seconds, &profile);
        // Only the inner unbalance: its 1× is what crosses the inner
        // critical. A coarse output (basis to 614 Hz) keeps it fast; the
        // 52.6 Hz mode is far inside.
        s.unbalance.truncate(1);
        s.integration.output_rate_hz = 1024.0;
        simulate(&s).unwrap()
    };
    let mut peaks = Vec::new();
    for seconds in [20.0, 5.0] {
        let up = sweep(0.6, 1.4, seconds);
        let down = sweep(1.4, 0.6, seconds);
        let (casing_up, rotor_up) = (peak_1x_rpm(&up, 0), peak_1x_rpm(&up, 2));
        let (casing_down, rotor_down) = (peak_1x_rpm(&down, 0), peak_1x_rpm(&down, 2));
        println!(
            "{seconds} s sweep: casing 1× peak at {:.1} rpm up, {:.1} rpm down; rotor at {:.1} up, {:.1} down (critical {critical:.1} rpm)",
            casing_up.0, casing_down.0, rotor_up.0, rotor_down.0
        );
        peaks.push((casing_up.0, casing_down.0));
    }
    // Measured: 20 s: 3207.0 up, 3109.3 down; 5 s: 3274.2 up, 3052.7 down
    // (critical 3153.5 rpm).
    let (slow, fast) = (peaks[0], peaks[1]);
    for rpm in [slow.0, slow.1] {
        assert!((rpm / critical - 1.0).abs() < 0.03, "{rpm} vs {critical}");
    }
    // The response lags the forcing: the peak comes late on a run-up, early
    // on a coast-down, the more so the faster the sweep.
    assert!(fast.0 > slow.0 && slow.0 > critical, "{peaks:?}");
    assert!(fast.1 < slow.1 && slow.1 < critical, "{peaks:?}");
    // A lightly damped mode swept at rate α shifts its peak by ∝ √α (Lewis
    // 1932): 4× the rate, 2× the split between run-up and coast-down
    // (measured 2.27).
    let split = (fast.0 - fast.1) / (slow.0 - slow.1);
    assert!((1.6..3.0).contains(&split), "{split}");
}

#[test]
fn tach_pulses_count_the_integrated_revolutions() {
    let own_outer = "kind = \"drift\"\npercent = 5.0\nbandwidth_hz = 2.0\nseed = 4";
    for (profile, outer) in [
        (
            "kind = \"table\"\npoints = [[0.0, 1000.0], [1.0, 3000.0], [2.0, 2500.0]]",
            "",
        ),
        (
            "kind = \"drift\"\npercent = 5.0\nbandwidth_hz = 2.0\nseed = 3",
            "",
        ),
        (
            "kind = \"drift\"\npercent = 5.0\nbandwidth_hz = 2.0\nseed = 3",
            own_outer,
        ),
    ] {
        let text = scenario_text("paper_fig09_healthy_k1.6.toml", 0.0, 3.0, profile);
        let text = if outer.is_empty() {
            text
        } else {
            with_outer(&text, outer)
        };
        let mut s = checked(&text);
        s.integration.output_rate_hz = 1024.0;
        let r = simulate(&s).unwrap();
        for (track, spool) in r.spools.iter().zip([SpoolRef::Inner, SpoolRef::Outer]) {
            let speeds = s.speeds();
            let p = speeds.of(spool);
            let turns = (p.angle(3.0) - p.angle(0.0)) / std::f64::consts::TAU;
            let count = track.pulse_times_s.len() as f64;
            println!("{}: {count} pulses, θ(T)/2π = {turns:.4}", track.spool);
            assert!((count - turns).abs() <= 1.0, "{count} vs {turns}");
            // Each pulse at a whole turn of the integrated angle.
            for (n, t) in track.pulse_times_s.iter().enumerate() {
                let at = (p.angle(*t) - p.angle(0.0)) / std::f64::consts::TAU;
                assert!((at - (n + 1) as f64).abs() < 1e-9, "{at}");
            }
            // The speed channel is the profile's true speed.
            let k = 1500;
            let rpm = p.speed(k as f64 / r.sample_rate_hz) * 60.0 / std::f64::consts::TAU;
            assert!((track.speed_rpm[k] - rpm).abs() < 1e-9 * rpm);
        }
    }
}

#[test]
fn the_run_up_scenarios_sweep_0_6_to_1_4_of_the_critical_speed() {
    let critical = campbell_critical_rpm();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    for (file, from, to) in [
        ("runup_healthy.toml", 0.6, 1.4),
        ("runup_rub.toml", 0.6, 1.4),
        ("coastdown_healthy.toml", 1.4, 0.6),
        ("runup_two_spool.toml", 0.6, 1.4),
    ] {
        let s = Scenario::load(&root.join(file)).unwrap_or_else(|e| panic!("{e}"));
        let speeds = s.speeds();
        if file == "runup_two_spool.toml" {
            // κ falls from 1.8 to 1.45 on the outer spool's own ramp.
            let kappa = |t: f64| speeds.outer.speed(t) / speeds.inner.speed(t);
            assert_eq!(speeds.locked_ratio, None);
            assert!((kappa(0.0) - 1.8).abs() < 1e-4, "{}", kappa(0.0));
            assert!((kappa(20.0) - 1.45).abs() < 1e-4, "{}", kappa(20.0));
        }
        let rpm = |t: f64| speeds.inner.speed(t) * 60.0 / std::f64::consts::TAU;
        let duration = s.integration.duration;
        assert!(
            (rpm(0.0) / critical - from).abs() < 1e-4,
            "{file}: {}",
            rpm(0.0)
        );
        assert!(
            (rpm(duration) / critical - to).abs() < 1e-4,
            "{file}: {}",
            rpm(duration)
        );
        assert_eq!(duration, 20.0, "{file}");
    }
}

#[test]
fn in_a_rub_run_up_every_blade_passage_through_the_dent_is_one_contact() {
    // 2000 → 3000 rpm in 0.5 s: the blades sit at 2πi/N + θ1(t), so the
    // contacts count the passages of the integrated angle (at the start
    // speed held, 0.5 s would give 20 % fewer).
    let ramp = "kind = \"ramp\"\nfrom_rpm = 2000.0\nto_rpm = 3000.0\nstart_s = 0.0\nend_s = 0.5";
    let mut s = scenario("paper_fig10_rub_k1.6.toml", 0.1, 0.5, ramp);
    // A 5120 Hz output: a basis to 3 kHz, so the ≈ 330 speed segments'
    // eigendecompositions stay cheap.
    s.integration.output_rate_hz = 5120.0;
    let r = simulate(&s).unwrap();
    let blades = s.rub.as_ref().unwrap().blades as f64;
    let passages = blades * r.spools[0].revolutions;
    println!(
        "{} contacts, {passages:.2} blade passages, {} tach pulses",
        r.events.len(),
        r.spools[0].pulse_times_s.len()
    );
    assert!(
        (r.events.len() as f64 - passages).abs() <= blades,
        "{}",
        r.events.len()
    );
    assert!((r.spools[0].pulse_times_s.len() as f64 - r.spools[0].revolutions).abs() <= 1.0);
    // Computed order tracking on the tach puts the impacts at order N: the
    // casing acceleration resampled to θ1, its largest line within N ± 0.5
    // orders (bins 1/20 order apart, corrected between bins) within 0.05.
    let casing = (r.channels.iter())
        .find(|c| c.name == "node44_x_acceleration")
        .unwrap();
    let angle = ShaftAngle::from_pulses("inner tach", &r.spools[0].pulse_times_s).unwrap();
    let resampled =
        AngleSignal::new(&casing.samples, r.sample_rate_hz, &angle, 3.0 * blades).unwrap();
    let line = (resampled.order_spectrum(Window::Hann).unwrap())
        .line(blades, 0.5)
        .unwrap();
    println!("impact line at order {:.4}", line.order);
    assert!((line.order - blades).abs() < 0.05, "{}", line.order);
}

/// A run-up that ramps from its first instant starts on its orbit: the
/// first segment's modes sit at the segment's mean speed, and a steady state
/// taken in them (not at the start speed) started `runup_healthy` off its
/// orbit by a transient first order in the speed tolerance that rings for
/// seconds. Over the first 0.5 s at a 2048 Hz output (a 26-mode basis) the
/// rotor displacement at the default tolerance against 1/16 of it: 7.1e-3
/// of the RMS so, 6.1e-5 with the start state taken at the start speed
/// (bound 2e-3).
#[test]
fn a_run_up_starts_on_its_orbit() {
    let mut s = scenario("runup_healthy.toml", 0.0, 0.5, "");
    s.integration.output_rate_hz = 2048.0;
    let reduced = rubsim::sim::default_basis(&s).unwrap();
    let run = |tolerance: f64| {
        let mut s = s.clone();
        s.integration.speed_tolerance = Some(tolerance);
        rubsim::sim::run_reduced(&s, &reduced, 0.0, false)
            .unwrap()
            .probes
    };
    let default = rubsim::sim::scenario::DEFAULT_SPEED_TOLERANCE;
    let (coarse, fine) = (run(default), run(default / 16.0));
    for (o, (x, y)) in s.outputs.iter().zip(coarse.iter().zip(&fine)) {
        if o.quantity != rubsim::sim::scenario::Quantity::Displacement {
            continue;
        }
        let rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
        let worst = (x.iter().zip(y)).fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
        println!(
            "{}: largest difference {:.3e} of the RMS",
            o.name(),
            worst / rms
        );
        assert!(worst < 2e-3 * rms, "{}: {:.3e}", o.name(), worst / rms);
    }
}
