//! A rub draw whose response diverges, grows or penetrates too deep is not
//! written: its fault parameters are drawn again (deterministically), and a
//! dataset that keeps drawing such responses fails naming the recording.

use crate::dataset_support;

use std::fs;
use std::path::{Path, PathBuf};

use dataset_support::scratch_dir;
use rubsim::dataset::manifest::{FileEntry, Row};
use rubsim::dataset::split::Split;
use rubsim::dataset::{DatasetScenario, draw_attempt, record};

/// `scenarios/default.toml` at the paper's Fig. 17 point (Ω1 = 2400 rpm,
/// κ = 1.6, e1 = 0.1 mm, D = 7.5 mm, one 5° dent of A = 10 mm, kc = 2e8,
/// ce = 0.9), rub classes only, with friction `friction` (TOML value), the
/// engine's tones and background kept. With μ = 0.3 this point is a
/// friction-driven divergent whirl (blow-up at t ≈ 1.35 s,
/// docs/simulation.md); with μ = 0 it is steady. `overrides` replace
/// further keys.
fn fig17_scenario(dir: &Path, friction: &str, overrides: &[(&str, &str)]) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = fs::read_to_string(root.join("scenarios/default.toml")).unwrap();
    let mut disk = "";
    let lines: Vec<String> = (text.lines())
        .map(|l| {
            let key = l.split('=').next().unwrap_or("").trim();
            if l.starts_with("disk =") {
                disk = if l.contains("disk4") {
                    "disk4"
                } else {
                    "disk3"
                };
            }
            // The paper's dent, not an incursion target.
            let key = if key == "incursion_m" {
                "dent_depth_ratio"
            } else {
                key
            };
            if let Some((_, v)) = overrides.iter().find(|(k, _)| *k == key) {
                return format!("{key} = {v}");
            }
            let value = match key {
                "healthy" => "0.0",
                "speed_variation" | "ratio_variation" => "0.0",
                "blade_tip_offset_m" => "0.0",
                "none" => "1.0",
                "ramp" | "pulse" => "0.0",
                "rub_multi_point" => "0.0",
                "speed_rpm" => "2400.0",
                "ratio" => "1.6",
                "eccentricity" if disk == "disk4" => "1.0e-4",
                "eccentricity" => "3.0e-4",
                "phase_deg" => "0.0",
                "clearance" => "7.5e-3",
                "stiffness" => "2.0e8",
                "restitution" => "0.9",
                "friction" => friction,
                "dent_centre_deg" => "90.0",
                "dent_half_width_deg" => "5.0",
                "dent_depth_ratio" => "1.3333333333333333",
                _ => return l.to_string(),
            };
            format!("{key} = {value}")
        })
        .collect();
    let path = dir.join("fig17.toml");
    fs::write(&path, lines.join("\n")).unwrap();
    path
}

#[test]
fn a_diverging_rub_draw_is_drawn_again() {
    let dir = scratch_dir("dataset_redraw");
    let path = fig17_scenario(
        &dir,
        "{ choice = { values = [0.3, 0.0], weights = [1.0, 1.0] } }",
        // kc = 2e8 with μ = 0 drives the casing past the ±490 g of the
        // default sensors now and then: keep clipped draws here.
        &[("max_clipped_fraction", "1.0")],
    );
    let d = DatasetScenario::load(&path).unwrap();
    let friction = |index: u64, attempt: u64| -> f64 {
        let dr = draw_attempt(&d, index, attempt).unwrap();
        dr.parameters["rub.friction"].parse().unwrap()
    };
    // The first index whose first fault draw has μ = 0.3.
    let index = (0..32).find(|&i| friction(i, 0) == 0.3).unwrap();
    let kept = (0..8).find(|&a| friction(index, a) == 0.0).unwrap();
    let rec = record(&d, index).unwrap();
    println!("index {index}: fault draw {kept} kept ({:?})", rec.label);
    assert_eq!(rec.label["fault_draw"], kept.to_string());
    assert_eq!(rec.parameters["rub.friction"], "0");
    assert!(kept >= 1);
}

#[test]
fn a_rub_that_always_diverges_fails_naming_the_recording() {
    let dir = scratch_dir("dataset_redraw_fails");
    let path = fig17_scenario(&dir, "0.3", &[]);
    // 8 draws, not the default 32: each diverging draw costs a whole run.
    let text = fs::read_to_string(&path).unwrap();
    fs::write(&path, format!("max_fault_draws = 8\n{text}")).unwrap();
    let d = DatasetScenario::load(&path).unwrap();
    let err = record(&d, 3).unwrap_err().to_string();
    println!("{err}");
    assert!(
        err.contains("recording 3") && err.contains("8 fault draws in a row (max_fault_draws)"),
        "{err}"
    );
    assert!(err.contains("blow-up") || err.contains("growing"), "{err}");
}

/// A dent 3 D deep at a soft kc (5e6 N/m^1.5, μ = 0) drives the blades
/// far deeper than the clearance: outside the local contact law, such a
/// draw is drawn again; the kept draw (the 1.33 D dent) penetrates less
/// than its clearance D, and the manifest row says which draw was kept.
#[test]
fn a_penetration_deeper_than_the_clearance_is_drawn_again() {
    let dir = scratch_dir("dataset_redraw_deep");
    let path = fig17_scenario(
        &dir,
        "0.0",
        &[
            ("stiffness", "5.0e6"),
            (
                "dent_depth_ratio",
                "{ choice = { values = [3.0, 1.3333333333333333], weights = [1.0, 1.0] } }",
            ),
        ],
    );
    let d = DatasetScenario::load(&path).unwrap();
    let depth = |index: u64, attempt: u64| -> f64 {
        let dr = draw_attempt(&d, index, attempt).unwrap();
        dr.parameters["rub.dent0.depth_ratio"].parse().unwrap()
    };
    let index = (0..32).find(|&i| depth(i, 0) == 3.0).unwrap();
    let rec = record(&d, index).unwrap();
    let label = |k: &str| -> f64 { rec.label[k].parse().unwrap() };
    let (penetration, clearance) = (label("peak_penetration_m"), label("param.rub.clearance_m"));
    println!(
        "index {index}, fault draw {}: penetration {penetration:.3e} m, D = {clearance:.3e} m",
        rec.label["fault_draw"]
    );
    assert_ne!(rec.label["fault_draw"], "0");
    assert_eq!(label("param.rub.dent0.depth_ratio"), 1.3333333333333333);
    assert!(penetration > 0.0 && penetration <= clearance);
    let file = FileEntry {
        path: "rec.mcap".into(),
        sha256: String::new(),
        bytes: 0,
    };
    let row = Row::new(&rec, file, None, 0, Split::Train).unwrap();
    assert_eq!(row.fault_draw.to_string(), rec.label["fault_draw"]);
}

/// Recording 759 of rubsim-rub-v1's scenario (the default as published,
/// a loose mount) grows on its first 8 fault draws: with at most 8 that
/// 1000-recording build failed there. The default `max_fault_draws` (32)
/// keeps a later draw.
#[test]
fn the_v1_scenario_redraws_past_eight_draws() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let v1 = root.join("benchmarks/scenarios/rubsim-rub-v1/default.toml");
    let d = DatasetScenario::load(&v1).unwrap();
    assert_eq!(d.file.max_fault_draws, 32);
    let rec = record(&d, 759).unwrap();
    println!("{:?}", rec.label);
    assert_eq!(rec.label["class"], "mount_looseness");
    let kept: u64 = rec.label["fault_draw"].parse().unwrap();
    assert!(kept >= 8, "fault draw {kept}");
}
