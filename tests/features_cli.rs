//! `rubsim features`: row order, per-window rows, the CSV as numpy reads
//! it (the Python of `tools/python_env.sh` at `$RUBSIM_PYTHON` or
//! `.venv/bin/python`; fails without it), and clear errors that leave no
//! file behind.

use crate::python_env;
use python_env::python;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use rubsim::dataset::{DatasetScenario, Layout, record_to};
use rubsim::features::Settings;
use rubsim::features::recording_rows::rows;
use rubsim::record::truth_path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn scratch_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(test);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// Recording 0 of the default dataset scenario (healthy), simulated once.
fn recording() -> &'static Path {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let dir = scratch_dir("features_cli_source");
        let scenario = DatasetScenario::load(&root().join("scenarios/default.toml")).unwrap();
        let path = dir.join("draw0.mcap");
        record_to(&scenario, 0, &path, Layout::Split, &Default::default()).unwrap();
        path
    })
}

/// A folder holding the recording under each of `names`.
fn dataset(test: &str, names: &[&str]) -> PathBuf {
    let dir = scratch_dir(test);
    let data = dir.join("data");
    fs::create_dir_all(&data).unwrap();
    for n in names {
        fs::copy(recording(), data.join(n)).unwrap();
        fs::copy(truth_path(recording()), truth_path(&data.join(n))).unwrap();
    }
    data
}

fn rubsim(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rubsim"))
        .arg("features")
        .args(args)
        .output()
        .unwrap()
}

/// Loads the CSV with numpy and the sidecar with json; prints the header,
/// the row count, every column's unit and a few values, `repr` (exact).
const NUMPY_CHECK: &str = r#"
import json, sys
import numpy as np
csv, sidecar = sys.argv[1], sys.argv[2]
t = np.genfromtxt(csv, names=True, delimiter=",", dtype=None, encoding="utf-8")
cols = json.load(open(sidecar, encoding="utf-8"))["columns"]
assert list(t.dtype.names) == [c["name"] for c in cols], "header and sidecar differ"
for c in cols:
    assert {"name", "unit", "meaning", "type"} <= set(c), c
    kind = t.dtype[c["name"]].kind
    # genfromtxt reads a column of empty fields (split, no manifest) as bool
    empty = kind == "b" and c["name"] == "split" and not t["split"].any()
    assert (kind == "U") == (c["type"] == "text") or empty, (c["name"], kind, c["type"])
print("rows", t.shape[0])
print("units", ";".join(c["name"] + "=" + c["unit"] for c in cols))
for name in ["rms", "kurtosis", "impact_frequency", "psd_total_power", "order_inner_speed"]:
    print("value", name, ";".join(repr(float(v)) for v in t[name]))
print("keys", ";".join(f"{f}|{c}|{k}|{s}" for f, c, k, s in zip(t["file_name"], t["channel"], t["class"], t["severity_grade"])))
print("groups", ";".join(f"{s or ''}|{b}|{i}" for s, b, i in zip(t["split"], t["build"], t["index"])))
"#;

#[test]
fn numpy_reads_the_documented_columns_and_rusts_values() {
    let data = dataset("features_cli_numpy", &["b.mcap", "a.mcap"]);
    let csv = data.parent().unwrap().join("features.csv");
    let run = rubsim(&[data.as_os_str(), "--out".as_ref(), csv.as_os_str()]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let sidecar = csv.with_extension("columns.json");
    let py = Command::new(python())
        .args(["-c", NUMPY_CHECK])
        .arg(&csv)
        .arg(&sidecar)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&py.stdout).into_owned();
    println!("{out}{}", String::from_utf8_lossy(&py.stderr));
    assert!(py.status.success(), "numpy check failed");
    let line = |key: &str| {
        out.lines()
            .find_map(|l| l.strip_prefix(&format!("{key} ")))
            .unwrap_or_else(|| panic!("no '{key}' line"))
            .to_string()
    };
    assert_eq!(line("rows"), "8");

    // Row order: file name, then channel; Rust's features of each row.
    let rec = rubsim::record::read(recording()).unwrap();
    let mut expected = rows("a.mcap", &rec, None, &Settings::for_recordings()).unwrap();
    expected.extend(rows("b.mcap", &rec, None, &Settings::for_recordings()).unwrap());
    let keys: Vec<String> = (expected.iter())
        .map(|r| {
            let k = &r.key;
            format!("{}|{}|{}|{}", k.file, k.channel, k.class, k.severity_grade)
        })
        .collect();
    assert_eq!(line("keys"), keys.join(";"));
    // No manifest beside the files: no split; build and index from the
    // recording record (draw 0 of the default scenario: build 0).
    assert_eq!(
        (rec.info["build"].as_str(), rec.info["index"].as_str()),
        ("0", "0")
    );
    assert_eq!(line("groups"), ["|0|0"; 8].join(";"));
    for name in [
        "rms",
        "kurtosis",
        "impact_frequency",
        "psd_total_power",
        "order_inner_speed",
    ] {
        let rust: Vec<f64> = expected
            .iter()
            .map(|r| r.features.get(name).unwrap())
            .collect();
        let python: Vec<f64> = (line(&format!("value {name}")).split(';'))
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(python, rust, "{name}: Python and Rust differ");
    }
    let units = line("units");
    for unit in [
        "file_name=",
        "window_start=s",
        "rms=m/s^2",
        "psd_total_power=(m/s^2)^2",
        "impact_frequency=Hz",
        "kurtosis=1",
    ] {
        assert!(units.contains(unit), "no '{unit}' in {units}");
    }
    // A healthy draw has its blades too: N f1 from the recording record's
    // blade count and the mean of the (drifting) speed series, not from
    // the label's set point.
    let lp = rec.speeds.iter().find(|s| s.spool == "lp").unwrap();
    let f1 = lp.rpm.iter().sum::<f64>() / lp.rpm.len() as f64 / 60.0;
    let blades: f64 = rec.info["blades"].parse().unwrap();
    let expected_impact = expected[0].features.get("impact_expected_inner").unwrap();
    assert!((expected_impact - blades * f1).abs() < 1e-9 * blades * f1);
}

#[test]
fn per_window_rows_in_channel_then_window_order() {
    let data = dataset("features_cli_windows", &["x.mcap"]);
    let file = data.join("x.mcap");
    let csv = data.parent().unwrap().join("w.csv");
    let run = rubsim(&[
        file.as_os_str(),
        "--out".as_ref(),
        csv.as_os_str(),
        "--per-window".as_ref(),
        "0.5".as_ref(),
        "--hop".as_ref(),
        "0.25".as_ref(),
        "--jobs".as_ref(),
        "2".as_ref(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let lines: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    // 2 s records: 1 + (2 - 0.5) / 0.25 = 7 windows per channel.
    assert_eq!(lines.len(), 4 * 7);
    for (i, l) in lines.iter().enumerate() {
        assert_eq!(l[col("window_index")], (i % 7).to_string());
        assert_eq!(
            l[col("window_start")].parse::<f64>().unwrap(),
            0.25 * (i % 7) as f64
        );
        assert_eq!(l[col("window_duration")], "0.5");
    }
    // Window 3 (0.75–1.25 s): its tach-derived speed against the time
    // average of the drifting 10 Hz speed series over the window
    // (trapezoids: the samples at 0.8 … 1.2 s and the series at the ends).
    let speed: f64 = lines[3][col("order_inner_speed")].parse().unwrap();
    let rec = rubsim::record::read(&file).unwrap();
    let lp = rec.speeds.iter().find(|s| s.spool == "lp").unwrap();
    let at = |t: f64| {
        let u = t * lp.sample_rate_hz;
        let k = u.floor() as usize;
        lp.rpm[k] + (u - k as f64) * (lp.rpm[k + 1] - lp.rpm[k])
    };
    let knots = [0.75, 0.8, 0.9, 1.0, 1.1, 1.2, 1.25];
    let area: f64 = (knots.windows(2))
        .map(|w| 0.5 * (at(w[0]) + at(w[1])) * (w[1] - w[0]))
        .sum();
    let f1 = area / 0.5 / 60.0;
    assert!(
        (speed - f1).abs() < 1e-3 * f1,
        "window tach speed {speed} Hz, f1 {f1} Hz"
    );
}

/// A refused run: non-zero exit, `needle` in the message, no output file
/// (nor partial) in `out`'s folder.
fn refused(args: &[&std::ffi::OsStr], out: &Path, needle: &str) {
    let run = rubsim(args);
    let err = String::from_utf8_lossy(&run.stderr);
    println!("{err}");
    assert!(!run.status.success(), "accepted: {args:?}");
    assert!(err.contains(needle), "'{needle}' not in: {err}");
    if let Some(dir) = out.parent().filter(|d| d.is_dir()) {
        let left: Vec<_> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .filter(|n| n.to_string_lossy().contains("out"))
            .collect();
        assert!(left.is_empty(), "left behind: {left:?}");
    }
}

#[test]
fn bad_inputs_are_named_and_leave_no_csv() {
    let data = dataset("features_cli_bad", &["good.mcap"]);
    let dir = data.parent().unwrap().to_path_buf();
    let out = dir.join("out.csv");
    let o = out.as_os_str();
    let flag = |s: &'static str| -> &std::ffi::OsStr { s.as_ref() };

    let missing = dir.join("missing.mcap");
    refused(
        &[missing.as_os_str(), flag("--out"), o],
        &out,
        &missing.display().to_string(),
    );

    let fake = dir.join("fake").join("notes.mcap");
    fs::create_dir_all(fake.parent().unwrap()).unwrap();
    fs::write(&fake, "not an MCAP file").unwrap();
    refused(
        &[fake.as_os_str(), flag("--out"), o],
        &out,
        &fake.display().to_string(),
    );
    // A folder with a bad file among good ones fails as a whole.
    fs::copy(&fake, data.join("z_bad.mcap")).unwrap();
    refused(&[data.as_os_str(), flag("--out"), o], &out, "z_bad.mcap");
    fs::remove_file(data.join("z_bad.mcap")).unwrap();

    let empty = dir.join("empty");
    fs::create_dir_all(&empty).unwrap();
    fs::write(empty.join("readme.txt"), "no recordings").unwrap();
    refused(&[empty.as_os_str(), flag("--out"), o], &out, "no *.mcap");

    let d = data.as_os_str();
    for (args, needle) in [
        (
            vec![flag("--per-window"), flag("0")],
            "invalid value '0' for '--per-window",
        ),
        (
            vec![flag("--per-window"), flag("NaN")],
            "invalid value 'NaN' for '--per-window",
        ),
        (
            vec![flag("--per-window"), flag("5")],
            "--per-window 5 s is longer",
        ),
        (
            vec![flag("--per-window"), flag("0.001")],
            "--per-window 0.001 s is 26 samples",
        ),
        (
            vec![flag("--per-window"), flag("0.5"), flag("--hop=-1")],
            "invalid value '-1' for '--hop",
        ),
        (vec![flag("--hop"), flag("0.5")], "--per-window"),
        (
            vec![flag("--jobs"), flag("0")],
            "invalid value '0' for '--jobs",
        ),
        (
            vec![flag("--envelope-band"), flag("500"), flag("100")],
            "--envelope-band 500 100",
        ),
        (
            vec![flag("--envelope-band"), flag("100"), flag("20000")],
            "Nyquist",
        ),
    ] {
        let mut all = vec![d, flag("--out"), o];
        all.extend(args);
        refused(&all, &out, needle);
    }

    let no_dir = dir.join("nowhere").join("out.csv");
    refused(
        &[d, flag("--out"), no_dir.as_os_str()],
        &no_dir,
        "does not exist",
    );
    let not_csv = dir.join("out.txt");
    refused(
        &[d, flag("--out"), not_csv.as_os_str()],
        &not_csv,
        "ending in .csv",
    );
}

#[test]
fn split_build_and_index_columns_follow_the_manifest() {
    let dir = scratch_dir("features_cli_manifest");
    let text = fs::read_to_string(root().join("scenarios/default.toml")).unwrap();
    let short: Vec<String> = (text.lines())
        .map(|l| match l {
            l if l.starts_with("settle =") => "settle = 0.1".into(),
            l if l.starts_with("duration =") => "duration = 0.25".into(),
            l => l.into(),
        })
        .collect();
    let scenario = dir.join("short.toml");
    fs::write(&scenario, short.join("\n")).unwrap();
    let data = dir.join("data");
    let generate = Command::new(env!("CARGO_BIN_EXE_rubsim"))
        .arg("generate")
        .arg(&scenario)
        .arg("--out")
        .arg(&data)
        .args(["--count", "4", "--split-ratios", "0.5,0.5,0"])
        .output()
        .unwrap();
    assert!(
        generate.status.success(),
        "{}",
        String::from_utf8_lossy(&generate.stderr)
    );
    let csv = dir.join("features.csv");
    let run = rubsim(&[data.as_os_str(), "--out".as_ref(), csv.as_os_str()]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let manifest = rubsim::dataset::manifest::read(&data).unwrap();
    let table = fs::read_to_string(&csv).unwrap();
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[..4], ["file_name", "split", "build", "index"]);
    let mut rows = 0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let row = manifest.iter().find(|r| r.file.path == f[0]).unwrap();
        assert_eq!(f[1], row.split.name(), "{line}");
        assert_eq!(f[2], row.build.to_string());
        assert_eq!(f[3], row.index.to_string());
        rows += 1;
    }
    assert_eq!(rows, 4 * 4, "4 recordings x 4 accelerometers");
}
