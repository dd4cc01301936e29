//! The engine background and tones: the drawn forces have the configured
//! PSD, the structure's response to them equals |H(f)|² S_F(f) from the
//! full FE matrices, and tones appear where their orders put them.

use crate::dataset_support;

use std::path::Path;

use nalgebra::{Complex, DMatrix, DVector};
use rubsim::fe::SystemMatrices;
use rubsim::features::framing::Framing;
use rubsim::features::welch::{Psd, WelchConfig};
use rubsim::features::window::Window;
use rubsim::model::{DOF_PER_NODE, Model};
use rubsim::sim::background::ForceSpectra;
use rubsim::sim::scenario::ScenarioFile;
use rubsim::sim::{Scenario, simulate};

fn default_model() -> Model {
    Model::from_toml(rubsim::cli::DEFAULT_MODEL, Path::new("drbc.toml")).unwrap()
}

/// A healthy scenario at 2400 rpm, κ = 1.6, with the given extra TOML
/// (tones, background, outputs) and no unbalance.
fn scenario(extra: &str, duration: f64) -> Scenario {
    let text = format!(
        r#"
name = "background_test"
[operating]
speed_rpm = 2400.0
ratio = 1.6
[integration]
settle = 0.0
duration = {duration}
output_rate_hz = 25600.0
{extra}
"#
    );
    let file: ScenarioFile = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}"));
    Scenario::check(file, default_model(), Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

const SHAPE: &str = "shape_db = [[50.0, -10.0], [400.0, 0.0], [3000.0, 0.0], [10000.0, -12.0]]";

/// Fractional-octave bands (1/`per_octave` octave) from `lo` to `hi` (Hz),
/// the last one cut at `hi`.
fn bands(lo: f64, hi: f64, per_octave: i32) -> Vec<(f64, f64)> {
    let step = 2f64.powf(1.0 / f64::from(per_octave));
    (0..)
        .map(|k| (lo * step.powi(k), (lo * step.powi(k + 1)).min(hi)))
        .take_while(|(a, _)| *a < hi * 0.999)
        .collect()
}

/// The bins of `psd` whose centre lies in [lo, hi).
fn bins_in(psd: &Psd, lo: f64, hi: f64) -> std::ops::Range<usize> {
    let df = psd.resolution_hz();
    (lo / df).ceil() as usize..(hi / df).ceil() as usize
}

fn db(x: f64) -> f64 {
    10.0 * x.log10()
}

/// Must-show 1a. Sixth-octave bands from 100 Hz hold ≥ 4 bins of 3.1 Hz,
/// each the mean of ≥ 32 (here 99) segments: a band mean scatters by
/// ≈ 1/√(4 · 99) = 5 % (0.2 dB) at the lowest band and less above, so
/// 1 dB is ≥ 5σ and any systematic error worth finding exceeds it.
#[test]
fn drawn_forces_have_the_configured_psd() {
    let s = scenario(
        &format!("[[background]]\nname = \"casing\"\nnode = 44\nrms = 50.0\nseed = 7\n{SHAPE}"),
        1.0,
    );
    let b = &s.background[0];
    let fs = 25600.0;
    let spectra = ForceSpectra::draw(&s.background, 16 * 25600, 1.0 / fs);
    let config = WelchConfig {
        segments: Framing {
            frame_len: 8192,
            hop: 4096,
        },
        window: Window::Hann,
    };
    for input in &spectra.inputs {
        let x = spectra.series(&input.spectrum);
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
        let psd = Psd::welch(&x, fs, &config).unwrap();
        assert!(psd.averages() >= 32, "{} segments", psd.averages());
        let df = psd.resolution_hz();
        let mut worst: f64 = 0.0;
        for (lo, hi) in bands(100.0, 9500.0, 6) {
            let bins = bins_in(&psd, lo, hi);
            let n = bins.len() as f64;
            let estimate = psd.density()[bins.clone()].iter().sum::<f64>() / n;
            let configured = bins.map(|k| b.density(k as f64 * df)).sum::<f64>() / n;
            worst = worst.max((db(estimate) - db(configured)).abs());
        }
        println!(
            "DOF {}: RMS {rms:.2} N (configured 50 N), worst sixth-octave band {worst:.3} dB",
            input.dof
        );
        // The RMS over 16 s of a 10 kHz band scatters by ≈ 1/√(2·16·1e4) ≪ 2 %.
        assert!((rms / 50.0 - 1.0).abs() < 0.02);
        assert!(worst < 1.0);
    }
}

/// |H(f)|² of the casing acceleration at (node, dir) to unit forces in x
/// and y at `force_node`, summed (independent, equal PSDs), from the full
/// FE matrices: (K − ω²M + iωC(Ω)) X = F.
fn full_order_power_gain(s: &Scenario, force_node: usize, out_dof: usize, f_hz: f64) -> f64 {
    let sys = SystemMatrices::assemble(&s.model);
    let n = sys.dof_count();
    let w = std::f64::consts::TAU * f_hz;
    let c = sys.damping_at(s.spin, s.ratio);
    let a = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(
            sys.stiffness[(i, j)] - w * w * sys.mass[(i, j)],
            w * c[(i, j)],
        )
    });
    let lu = a.lu();
    (0..2)
        .map(|d| {
            let f = DVector::from_fn(n, |i, _| {
                Complex::new(f64::from(i == DOF_PER_NODE * force_node + d), 0.0)
            });
            let x = lu.solve(&f).unwrap();
            (w * w * x[out_dof].norm()).powi(2)
        })
        .sum()
}

/// Must-show 1b: the simulated casing acceleration's PSD equals
/// |H(f)|² S_F(f) within 1.5 dB in every third-octave band from 100 Hz to
/// 10 kHz, H computed independently from the full-order FE matrices. Band
/// powers are compared: the estimate's bins summed (36 segments, 3.1 Hz
/// bins, ≥ 7 bins a band: ≤ 3 % scatter), the reference integrated on a
/// log grid fine enough for the narrowest resonance (0.2 % steps: 0.2 Hz
/// at 100 Hz against half-power widths ≥ 1 Hz).
#[test]
fn the_casing_response_equals_the_full_order_frequency_response() {
    let s = scenario(
        &format!(
            "[[background]]\nname = \"casing\"\nnode = 46\nrms = 50.0\nseed = 11\n{SHAPE}\n\
             [[outputs]]\nnode = 44\ndirection = \"y\"\nquantity = \"acceleration\""
        ),
        6.0,
    );
    let r = simulate(&s).unwrap();
    let x = &r.channels[0].samples;
    let config = WelchConfig {
        segments: Framing {
            frame_len: 8192,
            hop: 4096,
        },
        window: Window::Hann,
    };
    let psd = Psd::welch(x, r.sample_rate_hz, &config).unwrap();
    assert!(psd.averages() >= 32, "{} segments", psd.averages());
    let out_dof = DOF_PER_NODE * 43 + 1;
    let b = &s.background[0];
    let grid: Vec<f64> = (0..)
        .map(|k| 90.0 * 1.002f64.powi(k))
        .take_while(|f| *f < 10_100.0)
        .collect();
    let reference: Vec<f64> = grid
        .iter()
        .map(|&f| full_order_power_gain(&s, 45, out_dof, f) * b.density(f))
        .collect();
    let df = psd.resolution_hz();
    let mut worst: f64 = 0.0;
    for (lo, hi) in bands(100.0, 10000.0, 3) {
        // The bins whose centre lies in the band stand for [k − ½, k + ½) df.
        let bins = bins_in(&psd, lo, hi);
        let (flo, fhi) = ((bins.start as f64 - 0.5) * df, (bins.end as f64 - 0.5) * df);
        let estimate: f64 = psd.density()[bins].iter().sum::<f64>() * df;
        let expected: f64 = (grid.windows(2).zip(reference.windows(2)))
            .filter(|(f, _)| f[0] >= flo && f[1] <= fhi)
            .map(|(f, y)| 0.5 * (y[0] + y[1]) * (f[1] - f[0]))
            .sum();
        let err = db(estimate) - db(expected);
        println!("{lo:7.0}–{hi:7.0} Hz: {err:+.2} dB");
        worst = worst.max(err.abs());
    }
    println!("worst band {worst:.2} dB");
    assert!(worst < 1.5);
}

/// Must-show 2: the first (healthy) draw of the default dataset scenario
/// carries every configured tone — each harmonic of every family, its
/// frequency from the draw's own speeds — ≥ 10 dB above the median of the
/// Hann amplitude spectrum within ±30 Hz on the channel that shows it
/// best, and a shaped background: the standard deviation of the Welch PSD
/// in dB over 200 Hz–9 kHz is ≥ 6 dB on every channel (white noise gives
/// ≈ 4.3/√24 ≈ 0.9 dB with these 24 segments). At a constant speed: the
/// default's speed drift spreads a high order's line over many bins of a
/// 2 s time spectrum (the 82nd outer order stood 4 dB over its floor), which
/// is what order tracking is for (`tests/order_tracking.rs`).
#[test]
fn a_healthy_default_recording_shows_its_tones_over_a_shaped_background() {
    use rubsim::dataset::{Class, DatasetScenario, draw, record};
    use rubsim::features::spectrum::Spectrum;
    let dir = dataset_support::scratch_dir("engine_background_tones");
    let d = DatasetScenario::load(&dataset_support::constant_speed_default(&dir)).unwrap();
    let dr = draw(&d, 0).unwrap();
    assert_eq!(dr.class, Class::Healthy);
    let rec = record(&d, 0).unwrap();
    let fs = rec.accel[0].sample_rate_hz;
    let signals: Vec<Vec<f64>> = (rec.accel.iter())
        .map(|s| s.samples.iter().map(|&v| f64::from(v)).collect())
        .collect();
    let spectra: Vec<Spectrum> = (signals.iter())
        .map(|x| Spectrum::new(x, fs, Window::Hann).unwrap())
        .collect();
    let s = &dr.scenario;
    let mut weakest = f64::INFINITY;
    for tone in &s.tones {
        let f = tone.order * tone.spool.factor(s.ratio) * s.spin / std::f64::consts::TAU;
        let above = (spectra.iter())
            .map(|sp| {
                let df = sp.resolution_hz();
                let a = sp.amplitudes();
                let k = (f / df).round() as usize;
                let line = a[k - 2..=k + 2].iter().copied().fold(0.0, f64::max);
                let mut around = a[((f - 30.0) / df) as usize..((f + 30.0) / df) as usize].to_vec();
                around.sort_by(f64::total_cmp);
                20.0 * (line / around[around.len() / 2]).log10()
            })
            .fold(f64::MIN, f64::max);
        println!(
            "{} at {f:.1} Hz: {above:.1} dB above the local floor",
            tone.name
        );
        weakest = weakest.min(above);
    }
    assert!(s.tones.len() >= 15, "{} tones", s.tones.len());
    assert!(weakest >= 10.0, "weakest line {weakest:.1} dB");
    let config = WelchConfig {
        segments: Framing {
            frame_len: 4096,
            hop: 2048,
        },
        window: Window::Hann,
    };
    for (signal, x) in rec.accel.iter().zip(&signals) {
        let psd = Psd::welch(x, fs, &config).unwrap();
        let db: Vec<f64> = (bins_in(&psd, 200.0, 9000.0))
            .map(|k| 10.0 * psd.density()[k].log10())
            .collect();
        let mean = db.iter().sum::<f64>() / db.len() as f64;
        let std = (db.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / db.len() as f64).sqrt();
        println!("{}: PSD std over 200 Hz–9 kHz {std:.1} dB", signal.name);
        assert!(std >= 6.0, "{}: {std:.1} dB", signal.name);
    }
}
