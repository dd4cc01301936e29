//! `rubsim inspect --json` parsed: topics with message counts, chunk and
//! compression facts per file, lines over the whole band, the impact line
//! only for a file labelled as a rub, "no label" without the truth; a
//! missing file is one error naming it.

use crate::dataset_support;

use std::fs;
use std::path::Path;

use dataset_support::{rubsim, scratch_dir, short_scenario};
use serde_json::Value;

fn inspect(file: &Path, extra: &[&str]) -> Value {
    let out = rubsim()
        .arg("inspect")
        .arg(file)
        .arg("--json")
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn record(scenario: &Path, index: u64, out: &Path) {
    let o = rubsim()
        .args([
            "record".as_ref(),
            scenario.as_os_str(),
            "--index".as_ref(),
            index.to_string().as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn strongest(report: &Value) -> f64 {
    (report["lines"].as_array().unwrap().iter())
        .flat_map(|c| {
            c["lines"]
                .as_array()
                .unwrap()
                .iter()
                .map(|l| l[1].as_f64().unwrap())
        })
        .fold(0.0, f64::max)
}

#[test]
fn json_report_of_rub_healthy_and_unlabelled_files() {
    let dir = scratch_dir("inspect_cli");
    let scenario = short_scenario(&dir);
    let (rub, healthy) = (dir.join("rub.mcap"), dir.join("healthy.mcap"));
    record(&scenario, 10, &rub);
    record(&scenario, 0, &healthy);

    let r = inspect(&rub, &[]);
    assert_eq!(r["label"]["class"], "rub_multi_point");
    let files = r["files"].as_array().unwrap();
    assert_eq!(files.len(), 2);
    let (measured, truth) = (&files[0], &files[1]);
    assert_eq!(measured["content"], "measured");
    assert_eq!(measured["chunks"]["compressions"], serde_json::json!([""]));
    assert_eq!(
        measured["chunks"]["stored_bytes"],
        measured["chunks"]["uncompressed_bytes"]
    );
    assert_eq!(truth["chunks"]["compressions"], serde_json::json!(["zstd"]));
    assert!(
        truth["chunks"]["stored_bytes"].as_u64() < truth["chunks"]["uncompressed_bytes"].as_u64()
    );
    for f in files {
        let topics = f["topics"].as_array().unwrap();
        let total: u64 = topics.iter().map(|t| t["messages"].as_u64().unwrap()).sum();
        assert_eq!(total, f["message_count"].as_u64().unwrap());
        let size = fs::metadata(f["path"].as_str().unwrap()).unwrap().len();
        assert_eq!(f["bytes"].as_u64(), Some(size));
    }
    let topic = |name: &str| {
        (files.iter())
            .flat_map(|f| f["topics"].as_array().unwrap())
            .find(|t| t["topic"] == name)
            .unwrap_or_else(|| panic!("no {name}"))
            .clone()
    };
    // 0.25 s at 25.6 kHz in 10 ms blocks; 1 kHz envelope windows
    assert_eq!(topic("/accel/casing_44_x")["messages"], 25);
    assert_eq!(topic("/accel/casing_44_x/envelope")["messages"], 250);
    let events = topic("/rub/events")["messages"].as_u64().unwrap();
    assert!(events > 0);
    assert_eq!(topic("/rub/log")["messages"].as_u64(), Some(events));
    let impact = &r["impact"];
    assert_eq!(impact["lines"].as_array().unwrap().len(), 4);
    // Whole band by default: the strongest line is at least the strongest
    // below 1.2 kHz (the former default), and every line below Nyquist.
    let below = inspect(&rub, &["--max-freq", "1200"]);
    assert!(strongest(&r) >= strongest(&below));
    for c in r["lines"].as_array().unwrap() {
        assert_eq!(c["lines"].as_array().unwrap().len(), 12);
        assert!(
            c["lines"]
                .as_array()
                .unwrap()
                .iter()
                .all(|l| l[0].as_f64().unwrap() <= 12_800.0)
        );
    }

    let h = inspect(&healthy, &[]);
    assert_eq!(h["label"]["class"], "healthy");
    assert!(h["impact"].is_null());
    assert!(h["impact_note"].as_str().unwrap().contains("healthy"));
    let text = rubsim().arg("inspect").arg(&healthy).output().unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(!text.contains("impact frequency"), "{text}");

    // The measured file alone: no label, no impact claimed.
    let alone = dir.join("alone.mcap");
    fs::copy(&rub, &alone).unwrap();
    let u = inspect(&alone, &[]);
    assert!(u["label"].is_null() && u["impact"].is_null() && u["truth_file"].is_null());
    assert!(u["impact_note"].as_str().unwrap().contains("no label"));
    assert_eq!(u["files"].as_array().unwrap().len(), 1);
}

#[test]
fn per_sample_complete_file_lists_a_message_per_sample() {
    let dir = scratch_dir("inspect_per_sample");
    let scenario = short_scenario(&dir);
    let out = dir.join("full.mcap");
    let o = rubsim()
        .arg("record")
        .arg(&scenario)
        .args(["--index", "0", "--with-truth", "--per-sample", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = inspect(&out, &[]);
    assert_eq!(r["content"], "complete");
    let files = r["files"].as_array().unwrap();
    assert_eq!(files.len(), 1);
    let topics = files[0]["topics"].as_array().unwrap();
    let per_sample: Vec<&Value> = topics.iter().filter(|t| t["role"] == "sample").collect();
    // 4 accelerometers + 6 truth signals, 0.25 s at 25.6 kHz each
    assert_eq!(per_sample.len(), 10);
    for t in per_sample {
        assert_eq!(
            (t["messages"].as_u64(), t["count"].as_u64()),
            (Some(6400), Some(6400))
        );
    }
}

#[test]
fn a_missing_file_is_one_error_naming_it() {
    let dir = scratch_dir("inspect_missing");
    let missing = dir.join("nope.mcap");
    let out = rubsim().arg("inspect").arg(&missing).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    println!("{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("nope.mcap"));
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
}
