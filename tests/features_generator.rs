//! Generator truth through `rubsim features`: the paper's κ = 1.6 case
//! (Ω1 = 2400 rpm, f1 = 40 Hz, f2 = 64 Hz, N = 6, one dent at 90°, A = 10 mm
//! on D = 7.5 mm) simulated healthy and rubbing with the default sensors
//! and without the engine's tones and background, as in the paper.

use crate::dataset_support;

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use dataset_support::csv_rows;
use rubsim::dataset::{DatasetScenario, Layout, record_to};
use rubsim::features::spectrum::{FrequencyBand, Spectrum};
use rubsim::features::window::Window;

const N_F1_HZ: f64 = 240.0;
/// Bin width of a 2 s record (Hz).
const BIN_HZ: f64 = 0.5;

fn scratch_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(test);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// `scenarios/default.toml` fixed to the paper's κ = 1.6 case, every draw
/// of class `class`.
fn scenario_text(class: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = fs::read_to_string(root.join("scenarios/default.toml")).unwrap();
    let mut t: toml::Table = text.parse().unwrap();
    let set = |t: &mut toml::Table, section: &str, key: &str, v: toml::Value| {
        t[section].as_table_mut().unwrap().insert(key.into(), v);
    };
    for c in ["healthy", "rub_single_point", "rub_multi_point"] {
        set(&mut t, "classes", c, f64::from(u8::from(c == class)).into());
    }
    set(&mut t, "operating", "speed_rpm", 2400.0.into());
    set(&mut t, "operating", "ratio", 1.6.into());
    set(&mut t, "operating", "speed_variation", 0.0.into());
    set(&mut t, "operating", "ratio_variation", 0.0.into());
    t["operating"]
        .as_table_mut()
        .unwrap()
        .remove("drift_percent"); // a constant speed
    // The paper's case as the paper simulates it: no engine tones or
    // background.
    t.remove("engine");
    set(&mut t, "integration", "duration", 2.0.into());
    for (key, v) in [
        ("clearance", 7.5e-3),
        ("stiffness", 4.0e7),
        ("friction", 0.3),
        ("restitution", 0.9),
        ("dent_centre_deg", 90.0),
        ("dent_half_width_deg", 5.0),
        ("dent_depth_ratio", 1.0e-2 / 7.5e-3),
    ] {
        set(&mut t, "rub", key, v.into());
    }
    // The paper's dent and blades: no incursion target, tip offsets or
    // clearance closure.
    for key in ["incursion_m", "blade_tip_offset_m", "closure"] {
        t["rub"].as_table_mut().unwrap().remove(key);
    }
    // The paper's unbalance (e1 = 0.2 mm, e2 = 0.3 mm, phases 0).
    for (u, e) in t["unbalance"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .zip([2.0e-4, 3.0e-4])
    {
        let u = u.as_table_mut().unwrap();
        u.insert("eccentricity".into(), e.into());
        u.insert("phase_deg".into(), 0.0.into());
    }
    toml::to_string(&t).unwrap()
}

fn value(row: &BTreeMap<String, String>, column: &str) -> f64 {
    row[column].parse().unwrap()
}

fn db(power_ratio: f64) -> f64 {
    10.0 * power_ratio.log10()
}

/// Runs `rubsim features DATA --out CSV EXTRA…`; its rows (2 files × 4
/// channels).
fn features(data: &Path, csv: &Path, extra: &[&str]) -> Vec<BTreeMap<String, String>> {
    let run = Command::new(env!("CARGO_BIN_EXE_rubsim"))
        .arg("features")
        .arg(data)
        .arg("--out")
        .arg(csv)
        .args(extra)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let rows = csv_rows(csv);
    assert_eq!(rows.len(), 8, "2 files × 4 channels");
    rows
}

/// Largest amplitude within ±1 bin of `f_hz`.
fn line(s: &Spectrum, f_hz: f64) -> f64 {
    let band = FrequencyBand::centred("line", f_hz, 1.01 * BIN_HZ, 25_600.0).unwrap();
    s.peak(&band).amplitude
}

/// Simulates both recordings, extracts features through the CLI.
#[test]
fn kappa_1_6_impact_frequency_sidebands_and_band_power() {
    let dir = scratch_dir("features_generator");
    let data = dir.join("recordings");
    fs::create_dir_all(&data).unwrap();
    for (file, class) in [("healthy", "healthy"), ("rub", "rub_single_point")] {
        let toml_path = dir.join(format!("{file}.toml"));
        fs::write(&toml_path, scenario_text(class)).unwrap();
        let scenario = DatasetScenario::load(&toml_path).unwrap();
        let rec = record_to(
            &scenario,
            0,
            &data.join(format!("{file}.mcap")),
            Layout::Split,
            &Default::default(),
        )
        .unwrap();
        assert_eq!(rec.label["class"], class);
    }
    let kurtogram = features(&data, &dir.join("kurtogram.csv"), &[]);
    let (healthy, rub) = kurtogram.split_at(4);

    // Impact frequency with the kurtogram's band. The CLI limits the search
    // to the sensor chain's passband (0.4 fs = 10.24 kHz): above it the
    // anti-alias transition band held impulsive remnants that won the search
    // (12.6-12.8 kHz, f_imp = 128 Hz) even on healthy records.
    for r in &kurtogram {
        println!(
            "kurtogram band: {} {}: impact_frequency {} Hz, band {}..{} Hz, kurtosis {}",
            r["file_name"],
            r["channel"],
            r["impact_frequency"],
            r["envelope_band_low"],
            r["envelope_band_high"],
            r["kurtogram_max_kurtosis"]
        );
        assert!(r["envelope_band_high"].parse::<f64>().unwrap() <= 0.4 * 25_600.0 + 1e-6);
    }
    for r in rub {
        let f: f64 = r["impact_frequency"].parse().unwrap();
        assert!(
            (f - 240.0).abs() <= BIN_HZ,
            "{}: kurtogram-band f_imp {f} Hz",
            r["channel"]
        );
    }
    // With the envelope band fixed to 1-10 kHz: above the shaft and blade
    // orders (k N f1 ≤ 960 Hz for K = 4), below the simulated bandwidth.
    let fixed = features(
        &data,
        &dir.join("fixed_band.csv"),
        &["--envelope-band", "1000", "10000"],
    );
    for r in &fixed[4..] {
        let f = value(r, "impact_frequency");
        println!(
            "envelope band 1-10 kHz: {}: impact_frequency {f:.6} Hz (N f1 = {N_F1_HZ} Hz)",
            r["channel"]
        );
        assert!((f - N_F1_HZ).abs() <= BIN_HZ, "{}: {f} Hz", r["channel"]);
    }

    // Power in N f1 ± Δ/2 (Δ = f2 - f1 = 24 Hz): the same band on both.
    for (h, r) in healthy.iter().zip(rub) {
        assert_eq!(h["channel"], r["channel"]);
        let gain = db(value(r, "band_q1_1Fimp_power") / value(h, "band_q1_1Fimp_power"));
        println!(
            "{}: N f1 band power rub / healthy = {gain:.1} dB",
            r["channel"]
        );
        assert!(gain >= 20.0, "{}: {gain} dB", r["channel"]);
    }

    // The paper's 4 Hz family (Δ/N) as the CSV reports it, for the record.
    let r44 = &rub[1];
    assert_eq!(r44["channel"], "casing_44_y");
    for m in ["m3D", "m2D", "m1D", "p1D", "p2D", "p3D"] {
        let c = format!("band_q6_1Fimp_{m}");
        println!(
            "casing_44_y 4 Hz family {m}: {:.2} Hz {:.3e} m/s^2 (healthy {:.3e})",
            value(r44, &format!("{c}_peak_frequency")),
            value(r44, &format!("{c}_peak_amplitude")),
            value(&healthy[1], &format!("{c}_peak_amplitude")),
        );
    }
    sideband_families(&data);
}

/// Which family sits around N f1 on casing_44_y. Both files are index 0
/// of one build: same sensor sensitivities and noise streams, so rub −
/// healthy is the rub's own contribution without sensor noise (the chain
/// is linear up to 24-bit quantization). Floor: median of the bins off
/// the 4 Hz grid in N f1 ± 64 Hz (Hann leakage and quantization).
/// Present: ≥ 20 dB above it; absent: within 10 dB of it. What is there:
/// lines at N f1 + m f1 + n f2, all on the gcd(f1, f2) = 8 Hz grid; the
/// strong ones are ±24 Hz (Δ = f2 − f1, the q = 1 family), ±40 Hz (f1) and
/// ±64 Hz (f2). The 4 Hz family's odd members (Δ/N) are not there.
fn sideband_families(data: &Path) {
    let read = |f: &str| rubsim::record::read(&data.join(f)).unwrap();
    let (h, r) = (read("healthy.mcap"), read("rub.mcap"));
    let channel = |rec: &rubsim::record::Recording| {
        rec.accel
            .iter()
            .find(|s| s.name == "casing_44_y")
            .unwrap()
            .samples
            .clone()
    };
    let diff: Vec<f64> = (channel(&r).iter().zip(&channel(&h)))
        .map(|(a, b)| f64::from(*a) - f64::from(*b))
        .collect();
    let s = Spectrum::new(&diff, 25_600.0, Window::Hann).unwrap();
    let mut off_grid: Vec<f64> = (0..128)
        .map(|k| N_F1_HZ - 64.0 + k as f64 + 2.0)
        .filter(|f| (f % 4.0 - 2.0).abs() < 1e-9)
        .map(|f| line(&s, f))
        .collect();
    off_grid.sort_by(f64::total_cmp);
    let floor = off_grid[off_grid.len() / 2];
    let level = |f: f64| 20.0 * (line(&s, f) / floor).log10();
    let eight: Vec<(i32, f64)> = (-8..=8)
        .filter(|m| *m != 0)
        .map(|m| (8 * m, level(N_F1_HZ + 8.0 * f64::from(m))))
        .collect();
    // Within ±28 Hz: 12 Hz or more from the strong ±40 Hz lines, whose
    // Hann leakage would otherwise count.
    let four: Vec<(i32, f64)> = (-4..4)
        .map(|j| 4 * (2 * j + 1))
        .map(|o| (o, level(N_F1_HZ + f64::from(o))))
        .collect();
    println!("casing_44_y rub - healthy, floor {floor:.3e} m/s^2; levels in dB re floor");
    println!("  8 Hz family (gcd(f1, f2)): {eight:.0?}");
    println!("  4 Hz family, odd multiples of 4 Hz: {four:.0?}");
    for offset in [-64, -40, -24, 24, 40, 64] {
        let (_, l) = eight.iter().find(|(o, _)| *o == offset).unwrap();
        assert!(*l >= 20.0, "N f1 {offset:+} Hz: {l:.1} dB re floor");
    }
    for (offset, l) in &four {
        assert!(*l <= 10.0, "N f1 {offset:+} Hz: {l:.1} dB re floor");
    }
}
