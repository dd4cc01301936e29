//! Shared by the `dataset_*` tests: a short scenario, the binary, scratch
//! directories and directory comparison.
// Each test binary uses a different part of this module.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Rows of a CSV written by `rubsim features` (no quoted fields), as
/// column → text.
pub fn csv_rows(path: &Path) -> Vec<BTreeMap<String, String>> {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            (header.iter().map(|h| h.to_string()))
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect()
}

/// The speed-drift lines of `scenarios/default.toml`'s `[operating]`.
pub const DEFAULT_DRIFT: &str = "drift_percent = { uniform = [0.05, 0.5] }\n\
                                 drift_bandwidth_hz = { uniform = [0.2, 2.0] }\n";

/// A scenario text (`scenarios/default.toml` or an edit of it) with its
/// speed-drift lines replaced by `lines` ("" for a constant speed).
pub fn with_drift(text: &str, lines: &str) -> String {
    assert!(text.contains(DEFAULT_DRIFT), "the default's drift changed");
    text.replacen(DEFAULT_DRIFT, lines, 1)
}

/// `scenarios/default.toml` at a constant speed (no drift), written into
/// `dir` as `default.toml`; its path. For checks of what a constant speed
/// makes exact (a line on its bin, a revolution count).
pub fn constant_speed_default(dir: &Path) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = fs::read_to_string(root.join("scenarios/default.toml")).unwrap();
    let path = dir.join("default.toml");
    fs::write(&path, with_drift(&text, "")).unwrap();
    path
}

/// A fresh, empty directory for one test under cargo's target tmp dir.
pub fn scratch_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(test);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

/// `scenarios/default.toml` with 0.25 s recorded after 0.1 s settling,
/// written into `dir`; its path.
pub fn short_scenario(dir: &Path) -> PathBuf {
    scenario_with(dir, &[("settle", "0.1"), ("duration", "0.25")])
}

/// `scenarios/default.toml` with the top-level `key = value` lines of
/// `[integration]` (or any section) given in `edits` replaced, written into
/// `dir`; its path.
pub fn scenario_with(dir: &Path, edits: &[(&str, &str)]) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = fs::read_to_string(root.join("scenarios/default.toml")).unwrap();
    let mut done = vec![false; edits.len()];
    let text = text
        .lines()
        .map(|l| {
            let key = l.split('=').next().unwrap_or("").trim();
            match edits.iter().position(|(k, _)| *k == key) {
                Some(i) if !done[i] => {
                    done[i] = true;
                    format!("{key} = {}", edits[i].1)
                }
                _ => l.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(done.iter().all(|d| *d), "not all of {edits:?} found");
    let path = dir.join("short.toml");
    fs::write(&path, text).unwrap();
    path
}

/// The rubsim binary.
pub fn rubsim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rubsim"))
}

/// Runs rubsim with `args`, printing its output.
pub fn run<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Output {
    let out = rubsim()
        .args(args.iter().map(|a| a.as_ref()))
        .output()
        .unwrap();
    println!(
        "rubsim {:?}\n{}{}",
        args.iter().map(|a| a.as_ref()).collect::<Vec<_>>(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Runs `rubsim generate SCENARIO --out OUT --count N` plus `extra`; panics
/// unless it succeeds.
pub fn generate(scenario: &Path, out: &Path, count: u64, extra: &[&str]) {
    let n = count.to_string();
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> =
        vec![&"generate", &scenario, &"--out", &out, &"--count", &n];
    for e in extra {
        args.push(e);
    }
    let o = run(&args);
    assert!(o.status.success(), "rubsim generate failed");
}

/// Every file of a directory (name → bytes).
pub fn contents(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

/// Panics unless two directories hold the same names with the same bytes.
pub fn assert_same_dir(a: &Path, b: &Path) {
    let (ca, cb) = (contents(a), contents(b));
    assert_eq!(
        ca.keys().collect::<Vec<_>>(),
        cb.keys().collect::<Vec<_>>(),
        "{} and {} hold different files",
        a.display(),
        b.display()
    );
    for (name, bytes) in &ca {
        assert!(
            bytes == &cb[name],
            "{name} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

/// The manifest rows as JSON values.
pub fn manifest(dir: &Path) -> Vec<serde_json::Value> {
    fs::read_to_string(dir.join("manifest.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// `dataset.json` as a JSON value.
pub fn dataset_json(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(dir.join("dataset.json")).unwrap()).unwrap()
}
