//! What a default dataset gives away without any physics: nothing. On 100
//! recordings of `scenarios/default.toml` (0.5 s each after 0.5 s of
//! settling, for time), the
//! healthy-vs-rub AUC of the measured file's size, of the number of
//! parameter keys and of every channel-metadata value stays ≤ 0.6, and no
//! two recordings share their clean signals.

use crate::dataset_support;

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::sync::OnceLock;

use dataset_support::{run, scenario_with, scratch_dir};
use rubsim::dataset::manifest::{self, Row};

const COUNT: u64 = 100;

/// The dataset, generated once for this file's tests.
fn dataset() -> &'static Path {
    static DIR: OnceLock<std::path::PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = scratch_dir("dataset_leaks");
        let scenario = scenario_with(&dir, &[("settle", "0.5"), ("duration", "0.5")]);
        let out = dir.join("data");
        let count = COUNT.to_string();
        let o = run(&[
            "generate".as_ref(),
            scenario.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--count".as_ref(),
            count.as_ref(),
        ]);
        assert!(o.status.success());
        out
    })
}

/// Mann–Whitney AUC of `x` for positives `y` (ties count ½), folded to
/// ≥ 0.5: how well one threshold on x separates the classes either way.
fn auc(x: &[f64], y: &[bool]) -> f64 {
    let (mut wins, mut pairs) = (0.0_f64, 0.0_f64);
    for (a, ya) in x.iter().zip(y) {
        for (b, yb) in x.iter().zip(y) {
            if *ya && !*yb {
                pairs += 1.0;
                wins += match a.total_cmp(b) {
                    std::cmp::Ordering::Greater => 1.0,
                    std::cmp::Ordering::Equal => 0.5,
                    std::cmp::Ordering::Less => 0.0,
                };
            }
        }
    }
    let a = wins / pairs;
    a.max(1.0 - a)
}

/// A metadata value as a number: the value itself, or its rank among the
/// distinct texts for non-numbers.
fn as_numbers(values: &[String]) -> Vec<f64> {
    let distinct: BTreeSet<&String> = values.iter().collect();
    let rank = |v: &String| distinct.iter().position(|d| *d == v).unwrap() as f64;
    values
        .iter()
        .map(|v| v.parse::<f64>().unwrap_or_else(|_| rank(v)))
        .collect()
}

/// Every channel-metadata value of a measured file, by `topic:key`.
fn channel_metadata(path: &Path) -> BTreeMap<String, String> {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    (summary.channels.values())
        .flat_map(|c| {
            (c.metadata.iter()).map(move |(k, v)| (format!("{}:{k}", c.topic), v.clone()))
        })
        .collect()
}

fn rows() -> Vec<Row> {
    manifest::read(dataset()).unwrap()
}

#[test]
fn nothing_but_the_physics_tells_the_class() {
    let rows = rows();
    assert_eq!(rows.len() as u64, COUNT);
    let rub: Vec<bool> = rows.iter().map(|r| r.class != "healthy").collect();
    let rubs = rub.iter().filter(|r| **r).count();
    assert!((25..=75).contains(&rubs), "{rubs} rub recordings");
    let size: Vec<f64> = rows.iter().map(|r| r.file.bytes as f64).collect();
    let keys: Vec<f64> = rows.iter().map(|r| r.parameters.len() as f64).collect();
    let (size_auc, keys_auc) = (auc(&size, &rub), auc(&keys, &rub));
    println!("AUC: file size {size_auc:.3}, parameter keys {keys_auc:.3}");
    assert!(size_auc <= 0.6 && keys_auc <= 0.6);
    let meta: Vec<BTreeMap<String, String>> = rows
        .iter()
        .map(|r| channel_metadata(&dataset().join(&r.file.path)))
        .collect();
    let fields: BTreeSet<&String> = meta.iter().flat_map(|m| m.keys()).collect();
    assert!(
        meta.iter().all(|m| m.len() == fields.len()),
        "channel metadata keys differ"
    );
    let mut worst = (0.5, String::new());
    for field in fields {
        let values: Vec<String> = meta.iter().map(|m| m[field].clone()).collect();
        let a = auc(&as_numbers(&values), &rub);
        if a > worst.0 {
            worst = (a, field.clone());
        }
    }
    println!(
        "{} channel-metadata fields; the most telling: {} (AUC {:.3})",
        meta[0].len(),
        worst.1,
        worst.0
    );
    assert!(worst.0 <= 0.6);
}

#[test]
fn no_two_recordings_share_their_clean_signals() {
    let mut seen: BTreeMap<Vec<u32>, u64> = BTreeMap::new();
    for r in rows() {
        let rec = rubsim::record::read(&dataset().join(&r.file.path)).unwrap();
        for clean in rec.truth.iter().filter(|s| s.name.ends_with("_clean")) {
            // The first 4096 samples identify a signal: two different
            // realisations never agree on all of them bit for bit.
            let key: Vec<u32> = clean.samples[..4096].iter().map(|v| v.to_bits()).collect();
            if let Some(other) = seen.insert(key, r.index) {
                panic!("recordings {other} and {} share {}", r.index, clean.name);
            }
        }
    }
    println!("{} clean signals, all distinct", seen.len());
    assert_eq!(seen.len() as u64, 4 * COUNT);
}
