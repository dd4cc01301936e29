//! `rubsim simulate`: outputs on success; a clear error and no output on
//! bad input or blow-up.

use std::path::{Path, PathBuf};
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rubsim-sim-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `rubsim simulate`, which must succeed.
fn simulate_ok(scenario: &Path, out: &Path) {
    let run = simulate(scenario, out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
}

fn simulate(scenario: &Path, out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rubsim"))
        .args([
            "simulate",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap()
}

/// The κ = 1.6 rub scenario with `edit` applied to its text, in `dir`.
fn variant(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string("scenarios/paper_fig10_rub_k1.6.toml").unwrap();
    let path = dir.join("scenario.toml");
    std::fs::write(&path, edit(text)).unwrap();
    path
}

#[test]
fn simulate_writes_plots_and_a_peak_table() {
    let dir = tmp("ok");
    let scenario = variant(&dir, |t| t.replace("duration = 4.0", "duration = 1.0"));
    let out = dir.join("out");
    simulate_ok(&scenario, &out);
    for f in ["summary.json", "spectrum.png", "waveform.png", "orbit.png"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    assert!(
        !out.join("waterfall.png").exists(),
        "a constant speed draws no waterfall"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let y = summary["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["channel"] == "node44_y_acceleration")
        .unwrap();
    assert!(
        y["lines"]
            .as_array()
            .unwrap()
            .iter()
            .any(|l| (l["frequency_hz"].as_f64().unwrap() - 240.0).abs() < 1.0)
    );
    assert_eq!(summary["contact_events"].as_u64().unwrap(), 6 * 40);
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .contains("partial")
        })
        .collect();
    assert!(leftovers.is_empty());
}

/// A healthy run-up (the κ = 1.6 paper case, 2000 → 2900 rpm in 2 s) also
/// draws its waterfall, and the summary counts each spool's tach pulses,
/// one per whole turn: θ(T)/2π = (2000 + 2900)/2/60 · 2 = 81.67 inner
/// revolutions, 130.67 outer.
#[test]
fn a_run_up_writes_its_waterfall() {
    let dir = tmp("runup");
    let text = std::fs::read_to_string("scenarios/paper_fig09_healthy_k1.6.toml").unwrap();
    let text = text.replace("duration = 4.0", "duration = 2.0").replace(
        "ratio = 1.6",
        "ratio = 1.6\n\n[operating.profile]\nkind = \"ramp\"\nfrom_rpm = 2000.0\nto_rpm = 2900.0\nstart_s = 0.0\nend_s = 2.0",
    );
    let scenario = dir.join("runup.toml");
    std::fs::write(&scenario, text).unwrap();
    let out = dir.join("out");
    simulate_ok(&scenario, &out);
    let png = std::fs::read(out.join("waterfall.png")).unwrap();
    assert!(
        png.starts_with(b"\x89PNG") && png.len() > 50_000,
        "{} bytes",
        png.len()
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let pulses: Vec<u64> = (summary["spools"].as_array().unwrap().iter())
        .map(|s| s["tach_pulses"].as_u64().unwrap())
        .collect();
    assert_eq!(pulses, [81, 130]);
}

/// A tone at node NODE, inserted before `[rub]`.
const TONE: &str = "[[tones]]\nname = \"stage\"\nnode = NODE\nspool = \"inner\"\norder = 26.0\namplitude = 5.0\n\n[rub]";
/// A background source of RMS `RMS` with a band up to `TOP` Hz.
const BACKGROUND: &str = "[[background]]\nname = \"casing\"\nnode = 44\nrms = RMS\nseed = 1\nshape_db = [[50.0, 0.0], [TOP, -10.0]]\n\n[rub]";

/// A bearing defect on a bearing with no rolling elements, before `[rub]`.
const BEARING: &str = "[[bearing_defects]]\nbearing = \"bearing1\"\nrace = \"outer\"\nelements = 0\n\
    element_diameter = 0.008\npitch_diameter = 0.04\nimpulse_n = 50.0\nimpulse_duration_s = 1.0e-4\n\n[rub]";

#[test]
fn bad_scenarios_are_refused_and_write_nothing() {
    let tone_node = TONE.replace("NODE", "99");
    let background = |rms: &str, top: &str| BACKGROUND.replace("RMS", rms).replace("TOP", top);
    let (negative, nan, wide) = (
        background("-5.0", "9000.0"),
        background("nan", "9000.0"),
        background("5.0", "14000.0"),
    );
    for (name, edit, expect) in [
        (
            "kc",
            ("stiffness = 4.0e7", "stiffness = -4.0e7"),
            "rub.stiffness",
        ),
        (
            "ce",
            ("restitution = 0.9", "restitution = 1.5"),
            "0 < ce ≤ 1",
        ),
        ("ratio", ("ratio = 1.6", "ratio = 0.0"), "operating.ratio"),
        (
            "disk",
            ("disk = \"disk4\"", "disk = \"disk9\""),
            "one of the disks",
        ),
        (
            "key",
            (
                "friction = 0.3",
                "friction = 0.3\nfriction_coefficient = 0.3",
            ),
            "unknown field `friction_coefficient`",
        ),
        (
            "casing",
            ("casing_node = 44", "casing_node = 4"),
            "a node of a static",
        ),
        (
            "dent",
            ("half_width_deg = 5.0", "half_width_deg = 0.0"),
            "0 < β ≤ 180",
        ),
        (
            "blowup",
            ("stiffness = 4.0e7", "stiffness = 1.0e18"),
            "t = ",
        ),
        ("tone_node", ("[rub]", tone_node.as_str()), "tones[0].node"),
        (
            "background_rms",
            ("[rub]", negative.as_str()),
            "background[0].rms",
        ),
        (
            "background_nan",
            ("[rub]", nan.as_str()),
            "background[0].rms",
        ),
        (
            "background_band",
            ("[rub]", wide.as_str()),
            "below the output Nyquist frequency 12800 Hz",
        ),
        (
            "tip_offsets",
            (
                "friction = 0.3",
                "friction = 0.3\ntip_offsets = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0e-5]",
            ),
            "rub.tip_offsets",
        ),
        (
            "closure_backwards",
            (
                "friction = 0.3",
                "friction = 0.3\nclosure = [[1.0, 0.0], [0.5, 1.0e-4]]",
            ),
            "the closure cannot end before it starts",
        ),
        (
            "bearing_elements",
            ("[rub]", BEARING),
            "bearing_defects[0].elements",
        ),
        (
            "rho_infinity",
            (
                "output_rate_hz = 25600.0",
                "output_rate_hz = 25600.0\nscheme = { kind = \"generalized_alpha\", rho_infinity = 1.5 }",
            ),
            "field `integration.scheme.rho_infinity` = 1.5: allowed: 0 to 1",
        ),
        (
            "scheme_kind",
            (
                "output_rate_hz = 25600.0",
                "output_rate_hz = 25600.0\nscheme = { kind = \"hht\" }",
            ),
            "unknown variant `hht`",
        ),
    ] {
        let dir = tmp(name);
        let scenario = variant(&dir, |t| {
            let t = t.replace(edit.0, edit.1);
            if name == "blowup" {
                t.replace(
                    "output_rate_hz = 25600.0",
                    "output_rate_hz = 5000.0\ntime_step = 1.0e-4",
                )
            } else {
                t
            }
        });
        let out = dir.join("out");
        let run = simulate(&scenario, &out);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{name}: {stderr}");
        assert!(stderr.contains(expect), "{name}: {stderr}");
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        assert!(!out.join("summary.json").exists(), "{name}: wrote output");
    }
}

#[test]
fn bad_speed_profiles_are_refused_and_write_nothing() {
    let profile = |lines: &str| format!("ratio = 1.6\n\n[operating.profile]\n{lines}");
    let outer = |lines: &str| format!("ratio = 1.6\n\n[operating.outer_profile]\n{lines}");
    let ramp = |from: f64, to: f64, start: f64, end: f64| {
        profile(&format!(
            "kind = \"ramp\"\nfrom_rpm = {from:?}\nto_rpm = {to:?}\nstart_s = {start:?}\nend_s = {end:?}"
        ))
    };
    for (name, edits, expect) in [
        (
            "profile_times",
            vec![(
                "ratio = 1.6",
                profile("kind = \"table\"\npoints = [[0.0, 2000.0], [2.0, 3000.0], [1.5, 2500.0]]"),
            )],
            "field `operating.profile.points[2][0]` = 1.5: allowed: a time after the previous point's (2 s)",
        ),
        (
            "profile_negative_speed",
            vec![("ratio = 1.6", ramp(-100.0, 3000.0, 0.0, 1.0))],
            "field `operating.profile.from_rpm` = -100",
        ),
        (
            "profile_negative_table_speed",
            vec![(
                "ratio = 1.6",
                profile("kind = \"table\"\npoints = [[0.0, 2000.0], [1.0, -5.0]]"),
            )],
            "field `operating.profile.points[1][1]` = -5",
        ),
        (
            "profile_end_before_start",
            vec![("ratio = 1.6", ramp(1000.0, 3000.0, 1.0, 0.5))],
            "field `operating.profile.end_s` = 0.5: allowed: a time after operating.profile.start_s",
        ),
        (
            "profile_acceleration",
            vec![("ratio = 1.6", ramp(0.0, 20000.0, 0.0, 0.001))],
            "field `operating.profile` = a speed change of",
        ),
        (
            "profile_drift_percent",
            vec![(
                "ratio = 1.6",
                profile("kind = \"drift\"\npercent = 50.0\nbandwidth_hz = 1.0\nseed = 1"),
            )],
            "field `operating.profile.percent` = 50",
        ),
        (
            "profile_drift_without_set_point",
            vec![
                ("speed_rpm = 2400.0\n", String::new()),
                (
                    "ratio = 1.6",
                    profile("kind = \"drift\"\npercent = 1.0\nbandwidth_hz = 1.0\nseed = 1"),
                ),
            ],
            "field `operating.speed_rpm` = (missing)",
        ),
        (
            "outer_profile_times",
            vec![(
                "ratio = 1.6",
                outer("kind = \"table\"\npoints = [[0.0, 3000.0], [1.0, 3500.0], [1.0, 4000.0]]"),
            )],
            "field `operating.outer_profile.points[2][0]` = 1: allowed: a time after the previous point's (1 s)",
        ),
        (
            "outer_profile_negative_speed",
            vec![(
                "ratio = 1.6",
                outer("kind = \"table\"\npoints = [[0.0, 3000.0], [1.0, -1.0]]"),
            )],
            "field `operating.outer_profile.points[1][1]` = -1",
        ),
        (
            "outer_profile_acceleration",
            vec![(
                "ratio = 1.6",
                outer(
                    "kind = \"ramp\"\nfrom_rpm = 0.0\nto_rpm = 30000.0\nstart_s = 0.0\nend_s = 0.001",
                ),
            )],
            "field `operating.outer_profile` = a speed change of",
        ),
        (
            "outer_profile_drift_without_set_point",
            vec![
                ("speed_rpm = 2400.0\n", String::new()),
                (
                    "ratio = 1.6",
                    profile(
                        "kind = \"ramp\"\nfrom_rpm = 2000.0\nto_rpm = 2400.0\nstart_s = 0.0\nend_s = 1.0",
                    ) + "\n\n[operating.outer_profile]\nkind = \"drift\"\npercent = 1.0\nbandwidth_hz = 1.0\nseed = 1",
                ),
            ],
            "field `operating.speed_rpm` = (missing): allowed: a speed > 0 (rpm): an outer_profile drift",
        ),
        (
            "profile_tolerance",
            vec![
                ("ratio = 1.6", ramp(2000.0, 3000.0, 0.0, 1.0)),
                (
                    "output_rate_hz = 25600.0",
                    "output_rate_hz = 25600.0\nspeed_tolerance = 0.0".into(),
                ),
            ],
            "field `integration.speed_tolerance` = 0",
        ),
    ] {
        let dir = tmp(name);
        let scenario = variant(&dir, |t| {
            (edits.iter()).fold(
                t.replace("duration = 4.0", "duration = 1.0"),
                |t, (from, to)| t.replacen(from, to, 1),
            )
        });
        let out = dir.join("out");
        let run = simulate(&scenario, &out);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{name}: {stderr}");
        assert!(stderr.contains("scenario.toml: field"), "{name}: {stderr}");
        assert!(stderr.contains(expect), "{name}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{name}: {stderr}");
        assert!(!out.exists(), "{name}: wrote output");
    }
}
