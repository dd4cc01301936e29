//! `integration.initial_state = "rest"`: the run starts with the structure
//! at rest, so besides the speed-locked lines every lightly damped mode
//! rings down at its damped natural frequency — the whirl lines of the
//! paper's healthy spectra (Wang et al. 2019, Figs. 9 and 13), which a run
//! started on the steady orbit does not have.

use std::path::Path;

use rubsim::features::spectrum::{FrequencyBand, Spectrum};
use rubsim::features::window::Window;
use rubsim::modal::ComplexModes;
use rubsim::model::Model;
use rubsim::sim::scenario::ScenarioFile;
use rubsim::sim::{Response, Scenario, default_basis, simulate};

/// `paper_fig13_healthy_k1.1` (Ω1 = 2400 rpm, κ = 1.1), recorded from
/// t = 0 for 2 s without settling, starting `initial_state`.
fn fig13(initial_state: &str) -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("scenarios/paper_fig13_healthy_k1.1.toml"))
        .unwrap()
        .replace("settle = 1.0", "settle = 0.0")
        .replace("duration = 4.0", "duration = 2.0")
        .replace(
            "output_rate_hz = 25600.0",
            &format!("output_rate_hz = 25600.0\ninitial_state = \"{initial_state}\""),
        );
    let file: ScenarioFile = toml::from_str(&text).unwrap();
    let model = Model::from_toml(rubsim::cli::DEFAULT_MODEL, Path::new("drbc.toml")).unwrap();
    Scenario::check(file, model, Path::new("fig13.toml")).unwrap()
}

/// Largest amplitude of channel `name` in `band` (Hz), Hann window over
/// the whole record.
fn line(r: &Response, name: &str, band: FrequencyBand) -> (f64, f64) {
    let c = r.channels.iter().find(|c| c.name == name).unwrap();
    let p = Spectrum::new(&c.samples, r.sample_rate_hz, Window::Hann)
        .unwrap()
        .peak(&band);
    (p.frequency_hz, p.amplitude)
}

/// Below 140 Hz the model has two whirl pairs at 2400 rpm, κ = 1.1 (45.5 /
/// 51.2 and 121.5 / 126.0 Hz, ζ 0.7–0.9 %). Started from rest, each pair
/// shows a line within 5 % of one of its damped frequencies, away from
/// the 1× lines (f1 = 40, f2 = 44 Hz and their harmonics ± 2 Hz), at least
/// 100 times (40 dB) the steady run's spectrum there (window leakage of
/// the 1× lines only); the 1× lines themselves are the same in both.
#[test]
fn a_run_from_rest_shows_the_whirl_lines_beside_40_and_44_hz() {
    let (rest, steady) = (fig13("rest"), fig13("steady"));
    let modes = ComplexModes::new(&default_basis(&rest).unwrap(), rest.spin, rest.ratio).unwrap();
    let mut damped: Vec<f64> = (modes.eigenvalues().iter())
        .map(|l| l.im / std::f64::consts::TAU)
        .filter(|f| *f > 1.0 && *f < 140.0)
        .collect();
    damped.sort_by(f64::total_cmp);
    println!("damped frequencies below 140 Hz: {damped:.2?}");
    assert_eq!(damped.len(), 4);
    let (r_rest, r_steady) = (simulate(&rest).unwrap(), simulate(&steady).unwrap());
    let fs = r_rest.sample_rate_hz;
    let channel = &r_rest.channels[0].name;
    let spool_lines = [40.0, 44.0, 80.0, 84.0, 88.0, 120.0, 128.0, 132.0];
    for pair in damped.chunks(2) {
        let best = pair
            .iter()
            .flat_map(|&f| {
                // The band f ± 5 %, cut where it would reach a 1× line.
                let (mut lo, mut hi) = (0.95 * f, 1.05 * f);
                for s in spool_lines {
                    if s < f {
                        lo = lo.max(s + 2.0);
                    } else {
                        hi = hi.min(s - 2.0);
                    }
                }
                (hi > lo).then(|| {
                    let band = FrequencyBand::new("whirl", lo, hi, fs).unwrap();
                    let (at, a) = line(&r_rest, channel, band);
                    let (_, b) = line(&r_steady, channel, band);
                    (f, at, a, b)
                })
            })
            .max_by(|x, y| (x.2 / x.3).total_cmp(&(y.2 / y.3)))
            .unwrap();
        let (f, at, a, b) = best;
        println!(
            "{channel}: mode {f:.2} Hz: line at {at:.2} Hz, {a:.3e} from rest, {b:.3e} steady"
        );
        assert!((at - f).abs() <= 0.05 * f, "{at} vs {f}");
        assert!(a >= 100.0 * b, "{a:.3e} vs {b:.3e}");
    }
    for f in [40.0, 44.0] {
        let band = FrequencyBand::centred("1x", f, 1.0, fs).unwrap();
        let (a, b) = (
            line(&r_rest, channel, band).1,
            line(&r_steady, channel, band).1,
        );
        println!("{channel}: {f} Hz line {a:.4e} from rest, {b:.4e} steady");
        assert!((a / b - 1.0).abs() < 0.05, "{f} Hz: {a} vs {b}");
    }
}
