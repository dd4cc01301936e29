//! Splits by group: no build in two splits, counts per split and class in
//! dataset.json, ratios as configured over many builds (binomial bound),
//! and the speed rule a clean condition shift.

use crate::dataset_support;

use std::collections::{BTreeMap, BTreeSet};

use dataset_support::{dataset_json, generate, manifest, scratch_dir, short_scenario};
use rubsim::dataset::split::{Split, SplitRatios, build_uniform, rank_split, split_of_uniform};

#[test]
fn build_split_ratios_hold_over_10000_builds() {
    let ratios: SplitRatios = "0.7,0.15,0.15".parse().unwrap();
    let n = 10_000u64;
    let mut counts = BTreeMap::new();
    for build in 0..n {
        *counts
            .entry(split_of_uniform(build_uniform(20190101, build), ratios))
            .or_insert(0u64) += 1;
    }
    for (split, p) in Split::ALL.iter().zip(ratios.0) {
        let got = counts[split] as f64;
        let sigma = (n as f64 * p * (1.0 - p)).sqrt();
        println!(
            "{}: {got} of {n} (expected {:.0} ± {sigma:.1})",
            split.name(),
            n as f64 * p
        );
        assert!((got - n as f64 * p).abs() < 4.0 * sigma, "{split:?}: {got}");
    }
    // Another seed gives another assignment.
    let moved = (0..n)
        .filter(|&b| {
            split_of_uniform(build_uniform(1, b), ratios)
                != split_of_uniform(build_uniform(20190101, b), ratios)
        })
        .count();
    assert!(moved > 3000, "{moved}");
}

#[test]
fn rank_split_takes_exact_fractions() {
    let ratios: SplitRatios = "0.6,0.2,0.2".parse().unwrap();
    let values: Vec<f64> = (0..1000).map(|k| ((k * 7919) % 1000) as f64).collect();
    let s = rank_split(&values, ratios);
    let count = |x| s.iter().filter(|v| **v == x).count();
    assert_eq!(
        (
            count(Split::Train),
            count(Split::Validation),
            count(Split::Test)
        ),
        (600, 200, 200)
    );
    for (v, split) in values.iter().zip(&s) {
        let want = if *v < 600.0 {
            Split::Train
        } else if *v < 800.0 {
            Split::Validation
        } else {
            Split::Test
        };
        assert_eq!(*split, want, "value {v}");
    }
}

#[test]
fn bad_ratios_are_refused() {
    for bad in ["0.7,0.2", "0.7,0.2,0.2", "a,b,c", "1.2,-0.1,-0.1"] {
        let e = bad.parse::<SplitRatios>().unwrap_err();
        assert!(e.contains(bad) && e.contains("allowed"), "{e}");
    }
}

/// Split per build from a manifest; panics if a build is in two splits.
fn split_of_builds(rows: &[serde_json::Value]) -> BTreeMap<u64, String> {
    let mut out = BTreeMap::new();
    for r in rows {
        let (b, s) = (
            r["build"].as_u64().unwrap(),
            r["split"].as_str().unwrap().to_string(),
        );
        let old = out.insert(b, s.clone());
        assert!(
            old.as_ref().is_none_or(|o| *o == s),
            "build {b} in {old:?} and {s}"
        );
    }
    out
}

#[test]
fn generated_splits_never_share_a_build_and_are_counted() {
    let dir = scratch_dir("dataset_split");
    let scenario = short_scenario(&dir);
    for by in ["build", "speed"] {
        let out = dir.join(by);
        generate(
            &scenario,
            &out,
            12,
            &[
                "--jobs",
                "2",
                "--split-by",
                by,
                "--split-ratios",
                "0.5,0.25,0.25",
            ],
        );
        let rows = manifest(&out);
        let builds = split_of_builds(&rows);
        let info = dataset_json(&out);
        let mut per_split: BTreeMap<String, BTreeMap<String, u64>> = BTreeMap::new();
        for r in &rows {
            *per_split
                .entry(r["split"].as_str().unwrap().into())
                .or_default()
                .entry(r["class"].as_str().unwrap().into())
                .or_default() += 1;
        }
        assert_eq!(
            info["classes_per_split"],
            serde_json::to_value(&per_split).unwrap()
        );
        println!("--split-by {by}: builds {builds:?}\n  classes per split {per_split:?}");
        if by == "speed" {
            let speeds = |split: &str| -> Vec<f64> {
                rows.iter()
                    .filter(|r| r["split"] == split)
                    .map(|r| {
                        r["parameters"]["operating.build_speed_rpm"]
                            .as_f64()
                            .unwrap()
                    })
                    .collect()
            };
            let max_train = speeds("train").into_iter().fold(f64::MIN, f64::max);
            let min_val = speeds("validation").into_iter().fold(f64::MAX, f64::min);
            let max_val = speeds("validation").into_iter().fold(f64::MIN, f64::max);
            let min_test = speeds("test").into_iter().fold(f64::MAX, f64::min);
            assert!(max_train < min_val && max_val < min_test);
            // 6 builds at 0.5/0.25/0.25 by rank: 3, 1 or 2, the rest.
            let n: BTreeSet<_> = builds.values().collect();
            assert_eq!(n.len(), 3);
        }
    }
}

#[test]
fn class_balance_per_split_follows_the_configured_weights() {
    // Classes are drawn per recording from the scenario's weights,
    // independently of the build's split, so within every split each class
    // share must match its weight within a binomial bound (4σ).
    let d = rubsim::dataset::DatasetScenario::load(std::path::Path::new("scenarios/default.toml"))
        .unwrap();
    let ratios: SplitRatios = "0.7,0.15,0.15".parse().unwrap();
    let all = d.file.classes.all();
    let total: f64 = all.iter().sum();
    let weights: Vec<(&str, f64)> = (rubsim::dataset::scenario::CLASS_NAMES.iter())
        .zip(all)
        .map(|(c, w)| (*c, w / total))
        .collect();
    let mut counts: BTreeMap<(Split, &str), f64> = BTreeMap::new();
    let mut totals: BTreeMap<Split, f64> = BTreeMap::new();
    for index in 0..6000u64 {
        let draw = rubsim::dataset::draw(&d, index).unwrap();
        let split = split_of_uniform(build_uniform(d.file.seed, draw.build), ratios);
        *counts.entry((split, draw.class.name())).or_insert(0.0) += 1.0;
        *totals.entry(split).or_insert(0.0) += 1.0;
    }
    for split in Split::ALL {
        let n = totals[&split];
        for &(class, p) in &weights {
            let got = counts.get(&(split, class)).copied().unwrap_or(0.0);
            let sigma = (n * p * (1.0 - p)).sqrt();
            println!(
                "{}: {class} {got} of {n} (expected {:.0} ± {sigma:.1})",
                split.name(),
                n * p
            );
            assert!(
                (got - n * p).abs() < 4.0 * sigma,
                "{split:?} {class}: {got} of {n}"
            );
        }
    }
}
