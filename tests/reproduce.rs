//! `rubsim reproduce`: the numbers of a fresh run against the committed
//! `docs/reproduction/numbers.json`, every claim with a verdict, and a bad
//! `--out` refused before anything is written.
//!
//! Tolerance: the run is deterministic (fixed inputs, no random draws,
//! runs in parallel but each on its own), so on one machine the numbers
//! are bit-identical. The relative tolerance 1e-9 leaves room only for
//! what another CPU's SIMD path may change in the last digits of a sum
//! (~1e-13 relative on these runs' outputs); numbers that would be
//! rounding residue (the floor between the lines of an exactly periodic
//! spectrum, the content of a linear orbit above its lines) are held at a
//! documented level in `rubsim::reproduce::measure` so they compare too.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

const RELATIVE: f64 = 1e-9;
const VERDICTS: [&str; 3] = ["reproduced", "reproduced in part", "deviation"];

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rubsim-repro-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn reproduce(out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rubsim"))
        .args(["reproduce", "--out", out.to_str().unwrap()])
        .output()
        .unwrap()
}

fn json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

fn valid_verdict(v: &str) -> bool {
    VERDICTS.contains(&v) || v.starts_with("reproduced within ")
}

#[test]
fn reproduce_matches_the_committed_numbers_and_judges_every_claim() {
    let dir = tmp("ok");
    let out = dir.join("reproduction");
    let run = reproduce(&out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (fresh, committed) = (
        json(&out.join("numbers.json")),
        json(Path::new("docs/reproduction/numbers.json")),
    );
    let (a, b) = (
        fresh["numbers"].as_object().unwrap(),
        committed["numbers"].as_object().unwrap(),
    );
    let keys = |m: &serde_json::Map<String, Value>| m.keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(a), keys(b), "the set of numbers changed");
    let mut worst = 0.0_f64;
    for (key, x) in a {
        let (x, y) = (x.as_f64().unwrap(), b[key].as_f64().unwrap());
        let scale = x.abs().max(y.abs());
        let diff = if scale == 0.0 {
            0.0
        } else {
            (x - y).abs() / scale
        };
        worst = worst.max(diff);
        assert!(diff <= RELATIVE, "{key}: {x} against the committed {y}");
    }
    println!(
        "{} numbers, largest relative difference {worst:.1e}",
        a.len()
    );

    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let claims = fresh["claims"].as_array().unwrap();
    assert_eq!(claims.len(), committed["claims"].as_array().unwrap().len());
    // Every part of the paper's Section 3 has claims.
    for prefix in [
        "T2.", "F8.", "F9.", "F10.", "F11.", "F12.", "F13.", "F14.", "F15.", "T3.", "F16.", "F17.",
    ] {
        assert!(
            claims
                .iter()
                .any(|c| c["id"].as_str().unwrap().starts_with(prefix)),
            "no claim {prefix}*"
        );
    }
    for (c, k) in claims.iter().zip(committed["claims"].as_array().unwrap()) {
        let (id, verdict) = (c["id"].as_str().unwrap(), c["verdict"].as_str().unwrap());
        assert_eq!(id, k["id"].as_str().unwrap());
        assert_eq!(
            verdict,
            k["verdict"].as_str().unwrap(),
            "{id}: verdict changed"
        );
        assert!(valid_verdict(verdict), "{id}: verdict {verdict:?}");
        assert!(
            !c["numbers"].as_array().unwrap().is_empty(),
            "{id}: no number beside the claim"
        );
        if verdict == "deviation" || verdict == "reproduced in part" {
            assert!(!c["reason"].as_str().unwrap().is_empty(), "{id}: no reason");
        }
        let row = report
            .lines()
            .find(|l| l.starts_with(&format!("| {id} |")))
            .unwrap_or_else(|| panic!("{id}: not in report.md"));
        assert!(row.contains(&format!("| {verdict} |")), "{id}: {row}");
    }
    // Every figure the report shows was written.
    for line in report.lines().filter(|l| l.starts_with("![")) {
        let file = line.rsplit_once("](").unwrap().1.trim_end_matches(')');
        let len = std::fs::metadata(out.join(file))
            .map(|m| m.len())
            .unwrap_or(0);
        assert!(len > 1000, "{file}: missing or empty");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_out_that_is_a_file_is_refused_and_nothing_is_written() {
    let dir = tmp("file");
    let out = dir.join("taken");
    std::fs::write(&out, b"keep me").unwrap();
    let run = reproduce(&out);
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("--out") && stderr.contains("not a directory"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(&out).unwrap(), b"keep me");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(left.len(), 1, "something else was written");
    let _ = std::fs::remove_dir_all(&dir);
}
