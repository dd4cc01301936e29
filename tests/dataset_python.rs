//! The Python loader (`python -m rubsim.dataset`, the package in `python/`) reads a generated dataset
//! and its float32 arrays equal the Rust reader's bit for bit; its windows
//! stay inside files and its split filter follows the manifest. Needs the
//! environment of `tools/python_env.sh` at `$RUBSIM_PYTHON` or
//! `.venv/bin/python`; fails without it.

use crate::dataset_support;

use crate::python_env;
use python_env::python;
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use dataset_support::{generate, manifest, scratch_dir, short_scenario};
use rubsim::dataset::manifest::sha256_hex;

fn loader(dir: &Path, extra: &[&str]) -> String {
    let o = Command::new(python())
        .args(["-m", "rubsim.dataset"])
        .arg(dir)
        .args(extra)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    println!("{stdout}{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "python -m rubsim.dataset failed");
    stdout
}

#[test]
fn python_loader_arrays_equal_the_rust_reader() {
    let dir = scratch_dir("dataset_python");
    let scenario = short_scenario(&dir);
    let out = dir.join("data");
    generate(
        &scenario,
        &out,
        6,
        &["--jobs", "2", "--split-ratios", "0.5,0.5,0"],
    );
    let rows = manifest(&out);

    let lines = loader(&out, &["--digest"]);
    let digests: Vec<serde_json::Value> = lines
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(digests.len(), rows.len());
    for (d, row) in digests.iter().zip(&rows) {
        assert_eq!(d["index"], row["index"]);
        let rec = rubsim::record::read(&out.join(row["path"].as_str().unwrap())).unwrap();
        assert_eq!(rec.accel.len(), d["accel"].as_object().unwrap().len());
        for s in &rec.accel {
            let bytes: Vec<u8> = s.samples.iter().flat_map(|v| v.to_le_bytes()).collect();
            assert_eq!(
                d["accel"][&s.name],
                sha256_hex(&bytes),
                "{} {}",
                row["path"],
                s.name
            );
        }
    }

    let train: Vec<&serde_json::Value> = rows.iter().filter(|r| r["split"] == "train").collect();
    let lines = loader(
        &out,
        &["--split", "train", "--digest", "--window", "4096", "2048"],
    );
    let mut parsed: Vec<serde_json::Value> = lines
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let windows = parsed.pop().unwrap();
    let indices: Vec<&serde_json::Value> = parsed.iter().map(|d| &d["index"]).collect();
    let want: Vec<&serde_json::Value> = train.iter().map(|r| &r["index"]).collect();
    assert_eq!(indices, want);
    // 0.25 s at 25.6 kHz = 6400 samples: windows at 0 and 2048 only.
    assert_eq!(windows["windows"], 2 * train.len());
    assert_eq!(
        windows["shape"],
        serde_json::json!([2 * train.len(), 4, 4096])
    );
    let per_split: BTreeMap<&str, usize> = rows.iter().fold(BTreeMap::new(), |mut m, r| {
        *m.entry(r["split"].as_str().unwrap()).or_default() += 1;
        m
    });
    println!("6 recordings, per split {per_split:?}: Python = Rust for every accelerometer");
}
