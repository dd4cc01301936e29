//! The faults that look like rub, each against an independent expectation,
//! on the paper's healthy κ = 1.6 case (2400 rpm: f1 = 40 Hz, f2 = 64 Hz;
//! e1 = 0.2 mm, e2 = 0.3 mm), 2 s at 25.6 kHz, no engine background.

use std::f64::consts::TAU;
use std::path::Path;

use rubsim::features::envelope::envelope_spectrum;
use rubsim::features::filter_bank::FilterBank;
use rubsim::features::spectrum::{FrequencyBand, Spectrum};
use rubsim::features::window::Window;
use rubsim::sim::scenario::{Direction, ProbeSpec, Quantity, ScenarioFile};
use rubsim::sim::{Response, Scenario, simulate};

/// The paper's healthy case with `extra` TOML appended and the casing
/// acceleration at nodes 42 and 44 (y) written.
fn healthy(extra: &str) -> Scenario {
    let text = std::fs::read_to_string("scenarios/paper_fig09_healthy_k1.6.toml").unwrap();
    let text = text.replace("duration = 4.0", "duration = 2.0") + extra;
    let mut file: ScenarioFile = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}"));
    file.outputs = [42, 44]
        .map(|node| ProbeSpec {
            node,
            direction: Direction::Y,
            quantity: Quantity::Acceleration,
        })
        .to_vec();
    let model = rubsim::model::Model::from_toml(rubsim::cli::DEFAULT_MODEL, Path::new("drbc.toml"))
        .unwrap();
    Scenario::check(file, model, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

fn run(s: &Scenario) -> Response {
    simulate(s).unwrap_or_else(|e| panic!("{e}"))
}

/// Hann amplitude at f (Hz): the largest bin within ±1 bin.
fn amplitude(x: &[f64], fs: f64, f: f64) -> f64 {
    let s = Spectrum::new(x, fs, Window::Hann).unwrap();
    let df = s.resolution_hz();
    let k = (f / df).round() as usize;
    s.amplitudes()[k - 1..=k + 1]
        .iter()
        .copied()
        .fold(0.0, f64::max)
}

/// An outer-race defect on bearing 1 (9 elements, d/D = 0.2, φ = 0):
/// BPFO = 4.5 (1 − 0.2) f1 = 144 Hz. The envelope of the casing
/// acceleration at the bearing's casing node (2–8 kHz band, where the
/// impulses ring the casing and the unbalance lines are absent) has its
/// strongest line between 50 and 400 Hz at BPFO within one bin.
#[test]
fn a_bearing_defect_shows_in_the_envelope_at_its_defect_frequency() {
    let s = healthy(
        "\n[[bearing_defects]]\nbearing = \"bearing1\"\nrace = \"outer\"\nelements = 9\n\
         element_diameter = 0.008\npitch_diameter = 0.04\nimpulse_n = 50.0\n\
         impulse_duration_s = 1.0e-4\nseed = 3\n",
    );
    let r = run(&s);
    let x = &r.channels[0].samples;
    let bank = FilterBank::new(x, r.sample_rate_hz).unwrap();
    let band = FrequencyBand::new("resonances", 2000.0, 8000.0, r.sample_rate_hz).unwrap();
    let env = envelope_spectrum(&bank, &band, Window::Hann, 500.0).unwrap();
    let df = env.resolution_hz();
    let a = env.amplitudes();
    let k = ((50.0 / df) as usize..(400.0 / df) as usize)
        .max_by(|&i, &j| a[i].total_cmp(&a[j]))
        .unwrap();
    let bpfo = 4.5 * 0.8 * 40.0;
    println!(
        "envelope line at {:.2} Hz (BPFO {bpfo} Hz, bin {df} Hz)",
        k as f64 * df
    );
    assert!((k as f64 * df - bpfo).abs() <= df);
}

/// Misalignment as a 2× forward force on the LP turbine disk (20 N): the
/// 2 f1 = 80 Hz line of the casing acceleration appears (the healthy
/// baseline has none: ≤ 1e-12 of the 1× line) at the amplitude the
/// full-order FE matrices give for that force, (K − ω²M + iωC(Ω)) X = F,
/// within 1 % (the Hann line read on its bin).
#[test]
fn misalignment_raises_the_2x_line() {
    use nalgebra::{Complex, DMatrix, DVector};
    use rubsim::model::DOF_PER_NODE;
    let base = run(&healthy(""));
    let s = healthy(
        "\n[[tones]]\nname = \"misalignment\"\nnode = 24\nspool = \"inner\"\norder = 2.0\n\
         amplitude = 20.0\ndirection = \"forward\"\n",
    );
    let r = run(&s);
    let fs = r.sample_rate_hz;
    let (healthy_1x, healthy_2x, misaligned_2x) = (
        amplitude(&base.channels[1].samples, fs, 40.0),
        amplitude(&base.channels[1].samples, fs, 80.0),
        amplitude(&r.channels[1].samples, fs, 80.0),
    );
    let sys = rubsim::fe::SystemMatrices::assemble(&s.model);
    let n = sys.dof_count();
    let w = 2.0 * s.spin;
    let c = sys.damping_at(s.spin, s.ratio);
    let a = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(
            sys.stiffness[(i, j)] - w * w * sys.mass[(i, j)],
            w * c[(i, j)],
        )
    });
    let f = DVector::from_fn(n, |i, _| match i.checked_sub(DOF_PER_NODE * 23) {
        Some(0) => Complex::new(20.0, 0.0),
        Some(1) => Complex::new(0.0, -20.0),
        _ => Complex::new(0.0, 0.0),
    });
    let x = a.lu().solve(&f).unwrap();
    let expected = w * w * x[DOF_PER_NODE * 43 + 1].norm();
    println!(
        "2x line: healthy {healthy_2x:.3e}, misaligned {misaligned_2x:.4e} m/s², full-order FRF {expected:.4e} ({:+.3} %)",
        100.0 * (misaligned_2x / expected - 1.0)
    );
    assert!(healthy_2x <= 1e-12 * healthy_1x);
    assert!((misaligned_2x / expected - 1.0).abs() < 0.01);
}

/// Mount 1 loose (a 20 µm gap, 2 % residual stiffness, 300 N of the
/// engine's weight): the casing leaves and hits its stop, and lines
/// appear where the linear system has none — f1/2, 2 f1, 3 f1 (the tight
/// mount's are ≤ 1e-12 of its 1× line) — the strongest of them at ≥ 10 %
/// of the loose mount's 1× line.
#[test]
fn a_loose_mount_adds_sub_and_super_harmonics_of_1x() {
    let tight = run(&healthy(""));
    let s = healthy("\n[[loose_mounts]]\nsupport = \"mount1\"\ngap = 2.0e-5\npreload_n = 300.0\n");
    let loose = run(&s);
    let fs = loose.sample_rate_hz;
    let one = |r: &Response| amplitude(&r.channels[1].samples, fs, 40.0);
    let mut strongest: f64 = 0.0;
    for f in [20.0, 80.0, 120.0] {
        let (a, b) = (
            amplitude(&tight.channels[1].samples, fs, f),
            amplitude(&loose.channels[1].samples, fs, f),
        );
        println!("{f} Hz: tight {a:.3e}, loose {b:.3e} m/s²");
        assert!(a <= 1e-12 * one(&tight));
        strongest = strongest.max(b);
    }
    println!("strongest / loose 1x line: {:.3}", strongest / one(&loose));
    assert!(strongest >= 0.1 * one(&loose));
}

/// A 2 kN, 0.2 ms impact on the casing at t = 0.8 s: one burst — the
/// largest casing acceleration of the recording within 5 ms after the
/// impact, and the 10 ms RMS there ≥ 10 × the RMS over the rest.
#[test]
fn a_foreign_object_impact_is_one_burst_at_its_time() {
    let s = healthy(
        "\n[[impacts]]\nnode = 46\ntime_s = 0.8\npeak_n = 2000.0\nduration_s = 2.0e-4\n\
         direction_deg = 90.0\n",
    );
    let r = run(&s);
    let (x, fs) = (&r.channels[1].samples, r.sample_rate_hz);
    let peak = (0..x.len())
        .max_by(|&i, &j| x[i].abs().total_cmp(&x[j].abs()))
        .unwrap();
    let t_peak = peak as f64 / fs;
    let window = (0.8 * fs) as usize..(0.81 * fs) as usize;
    let rms = |r: &[f64]| (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt();
    let burst = rms(&x[window.clone()]);
    let rest: Vec<f64> = (x.iter().enumerate())
        .filter(|(i, _)| !window.contains(i))
        .map(|(_, v)| *v)
        .collect();
    println!(
        "peak at {t_peak:.4} s, burst RMS {burst:.3}, elsewhere {:.3} m/s²",
        rms(&rest)
    );
    assert!((0.8..0.805).contains(&t_peak));
    assert!(burst >= 10.0 * rms(&rest));
}

/// An unbalance that appears on the LP turbine disk at 0.5 s (rise 5 ms):
/// after its transient (1 s on) the 1× line is linear in the total
/// eccentricity: e1 + Δe with Δe = e1 doubles it, with Δe = 2 e1 triples
/// it (to 1 %; the phases are equal).
#[test]
fn a_grown_unbalance_is_linear_in_eccentricity() {
    let line = |added: f64| {
        let s = healthy(&format!(
            "\n[[unbalance_steps]]\ndisk = \"disk4\"\ntime_s = 0.5\neccentricity = {added}\n\
             rise_s = 5.0e-3\n"
        ));
        let r = run(&s);
        let fs = r.sample_rate_hz;
        let late = &r.channels[1].samples[fs as usize..];
        amplitude(late, fs, s.spin / TAU)
    };
    let (one, two, three) = (line(0.0), line(2e-4), line(4e-4));
    println!(
        "1x line: {one:.4e}, {two:.4e}, {three:.4e} m/s² ({:.4}, {:.4})",
        two / one,
        three / one
    );
    assert!((two / one - 2.0).abs() < 0.02);
    assert!((three / one - 3.0).abs() < 0.03);
}

/// A bowed shaft pulls on its own bow: the elastic force K_shaft u_bow is
/// internal to the rotor, so its forces sum to zero in x and y, and so do
/// its moments about the first node (z F_x − θ moment terms), to 1e-9 of
/// the largest force; and a 20 µm bow of the LP rotor raises the casing's
/// 1× line.
#[test]
fn a_bows_elastic_force_is_internal_and_shows_at_1x() {
    use rubsim::model::DOF_PER_NODE;
    let s = healthy("\n[[bows]]\ncomponent = \"inner_rotor\"\namplitude = 2.0e-5\n");
    let p = s.bows[0].phasor(&s.model, s.spin);
    let largest = p.forces.iter().map(|(_, f)| f.norm()).fold(0.0, f64::max);
    for axis in 0..2 {
        let sum: nalgebra::Complex<f64> = (p.forces.iter())
            .filter(|(dof, _)| dof % DOF_PER_NODE == axis)
            .map(|(_, f)| *f)
            .sum();
        println!("axis {axis}: Σ F = {:.3e} N of {largest:.3e}", sum.norm());
        assert!(sum.norm() < 1e-9 * largest);
    }
    // Moment about the rotor's first node in the x–θb plane: Σ (z F_x) + Σ M_θb.
    let z0 = s.model.node_z[0];
    let moment: nalgebra::Complex<f64> = (p.forces.iter())
        .map(|(dof, f)| match dof % DOF_PER_NODE {
            0 => f * (s.model.node_z[dof / DOF_PER_NODE] - z0),
            3 => -f,
            _ => nalgebra::Complex::new(0.0, 0.0),
        })
        .sum();
    println!("x–θb moment {:.3e} N·m", moment.norm());
    assert!(moment.norm() < 1e-9 * largest);
    let base = run(&healthy(""));
    let bowed = run(&s);
    let fs = bowed.sample_rate_hz;
    let (a, b) = (
        amplitude(&base.channels[1].samples, fs, 40.0),
        amplitude(&bowed.channels[1].samples, fs, 40.0),
    );
    println!("1x line: straight {a:.4e}, bowed {b:.4e} m/s²");
    assert!((b - a).abs() > 0.05 * a);
}

/// `Confuser::keys` (the keys every recording carries) and the values
/// `Confuser::draw` writes are two lists: on the default scenario's first
/// draws of each confuser class, the `confuser.<class>.*` keys holding a
/// value are exactly that class's keys, and every other confuser's are
/// `none`.
#[test]
fn each_confuser_draws_exactly_its_listed_keys() {
    use rubsim::dataset::confusers::Confuser;
    use rubsim::dataset::{Class, DatasetScenario, draw};
    let scenario = DatasetScenario::load(Path::new("scenarios/default.toml")).unwrap();
    let mut seen = Vec::new();
    for index in 0..200 {
        let d = draw(&scenario, index).unwrap();
        let Class::Confuser(confuser) = d.class else {
            continue;
        };
        for other in Confuser::ALL {
            let mut listed = other.keys();
            listed.sort();
            let prefix = format!("confuser.{}.", other.name());
            let present: Vec<&String> = (d.parameters.keys())
                .filter(|k| k.starts_with(&prefix))
                .collect();
            assert_eq!(present, listed.iter().collect::<Vec<_>>(), "index {index}");
            let drawn = listed.iter().all(|k| d.parameters[k] != "none");
            let sentinel = listed.iter().all(|k| d.parameters[k] == "none");
            assert!(
                if other == confuser { drawn } else { sentinel },
                "index {index}: {} keys in a {} draw",
                other.name(),
                confuser.name()
            );
        }
        if !seen.contains(&confuser) {
            seen.push(confuser);
        }
    }
    assert_eq!(seen.len(), Confuser::ALL.len(), "{seen:?}");
}
