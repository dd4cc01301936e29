//! The benchmark harness (`benchmarks/harness`, Python package
//! `rubsim_bench`) end to end on `benchmarks/rubsim-rub-tiny.toml`'s rules
//! and tasks (80 recordings of the default scenario, shortened for time:
//! [`tiny_suite`]): `rubsim-bench run` builds, fits the
//! baselines, audits and reports; the impact frequency holds on the
//! dataset's own rub draws; the harness's Python tests pass on the built
//! suite; and two builds of a suite give the same hashes. Needs the
//! environment of `tools/python_env.sh` (fails without it).

use crate::dataset_support;
use crate::python_env;

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use dataset_support::{csv_rows, scenario_with, scratch_dir, short_scenario};
use python_env::python;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `python -m ARGS` with the test's rubsim binary, printing the output.
fn harness(args: &[&dyn AsRef<std::ffi::OsStr>], env: &[(&str, &Path)]) -> Output {
    let mut c = Command::new(python());
    c.env("RUBSIM", env!("CARGO_BIN_EXE_rubsim"));
    for (k, v) in env {
        c.env(k, v);
    }
    let o = c.args(args).output().unwrap();
    println!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap()
}

/// `benchmarks/rubsim-rub-tiny.toml` on the default scenario with 0.5 s of
/// settling and 1 s recorded (3 s in the default): half the CPU time. On
/// these records (2026-12-24) 48 of the rub rows have prominent impact
/// lines, all 48 within 1 % of N f1 (50 and 49 on full-length records),
/// and the envelope rule's grade-4 AUC is 1.0 over 4 rubs.
fn tiny_suite(dir: &Path) -> PathBuf {
    let scenario = scenario_with(dir, &[("settle", "0.5"), ("duration", "1.0")]);
    let text = fs::read_to_string(root().join("benchmarks/rubsim-rub-tiny.toml")).unwrap();
    let line = "scenario = \"../scenarios/default.toml\"";
    assert!(text.contains(line), "the tiny suite names another scenario");
    let text = text.replacen(
        line,
        &format!("scenario = {:?}", scenario.to_str().unwrap()),
        1,
    );
    let path = dir.join("tiny.toml");
    fs::write(&path, text).unwrap();
    path
}

#[test]
fn tiny_suite_builds_scores_and_passes_the_harness_tests() {
    let dir = scratch_dir("benchmark_suite");
    let out = dir.join("tiny");
    let suite = tiny_suite(&dir);
    let out_s = out.to_str().unwrap();
    let o = harness(
        &[
            &"-m",
            &"rubsim_bench",
            &"run",
            &suite,
            &"--out",
            &out_s,
            &"--jobs",
            &"2",
        ],
        &[],
    );
    // Exit 1 is a failed shortcut audit: at 40 recordings a field without
    // information reaches 0.5 ± 0.09 (σ of the AUC), so random per-build
    // fields cross 0.6; the audit is judged on the default suite.
    let code = o.status.code();
    assert!(
        code == Some(0) || code == Some(1),
        "rubsim-bench run: {code:?}"
    );
    let suite_json = json(&out.join("suite.json"));
    let scores = json(&out.join("report/scores.json"));
    let tasks = suite_json["tasks"].as_object().unwrap();
    assert!(tasks.contains_key("detection/iid") && tasks.contains_key("incursion_depth/iid"));
    // Skipped while the scenario draws no structural parameter per build;
    // a task of it once it does.
    match suite_json["skipped_splits"]["unseen_engine"].as_str() {
        Some(reason) => assert!(reason.contains("structure.*"), "{reason}"),
        None => assert!(tasks.contains_key("detection/unseen_engine")),
    }
    for (baseline, binary_only) in [
        ("rms", true),
        ("impact_band", true),
        ("envelope", true),
        ("linear", false),
        ("random_forest", false),
    ] {
        let per = scores["predictions"][baseline].as_object().unwrap();
        for (task, info) in tasks {
            let applies = !binary_only || info["kind"] == "binary";
            assert_eq!(per.contains_key(task), applies, "{baseline} {task}");
        }
    }
    // The envelope rule sees the severe rubs: grade 4 (incursion ≥ 15 % of
    // the clearance) against every negative, AUC 1.000 on the 600 recordings
    // of rubsim-rub-v1 (BENCHMARKS.md); the incipient ones it does not
    // (0.59 there), which is the point of the grades.
    let env = &scores["predictions"]["envelope"]["detection/iid"];
    let severe = env["positives_by_severity"]["4"].as_u64().unwrap_or(0);
    let severe_auc = env["auc_by_severity"]["4"].as_f64().unwrap_or(f64::NAN);
    println!("envelope rule detection/iid: grade-4 AUC {severe_auc} over {severe} rubs");
    assert!(severe >= 3, "{severe} grade-4 rubs in the i.i.d. test set");
    assert!(severe_auc >= 0.95, "{severe_auc}");

    impact_frequency_holds_on_the_rub_draws(&out);

    let o = harness(
        &[
            &"-m",
            &"unittest",
            &"discover",
            &"-s",
            &root().join("benchmarks/harness/tests"),
            &"-t",
            &root().join("benchmarks/harness"),
        ],
        &[("RUBSIM_BENCH_DIR", &out)],
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "harness tests failed");
    assert!(!stderr.contains("skipped"), "no harness test may skip here");
}

/// A line prominence no healthy row of the default suite reaches but 0.5 %.
const PROMINENT: f64 = 2.0;

/// `impact_frequency` within 1 % of N·f1 on the rub rows of the tiny
/// suite's feature table whose impact lines stand out of the engine
/// background: `impact_line_prominence` ≥ 2.0, above 99.5 % of the healthy
/// rows of rubsim-rub-v1 (4 of 844 reach it; their 99th percentile is
/// 1.86). Measured there: 312 of 316 such rub rows (98.7 %), grade 1
/// included (16 of 16). Bounds: ≥ 95 % of all such rows, ≥ 90 % per channel
/// with ≥ 10 rows. Rubs below the background have no line to find
/// (docs/features.md gives the rates over every rub).
fn impact_frequency_holds_on_the_rub_draws(out: &Path) {
    let rows = csv_rows(&out.join("features.csv"));
    let mut per: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for r in rows.iter().filter(|r| r["class"].starts_with("rub")) {
        let prominence: f64 = r["impact_line_prominence"].parse().unwrap();
        if prominence.is_nan() || prominence < PROMINENT {
            continue;
        }
        let dev: f64 = r["impact_deviation_inner"].parse().unwrap();
        let e = per.entry(r["channel"].clone()).or_default();
        e.0 += usize::from(dev.abs() < 0.01);
        e.1 += 1;
    }
    println!("impact frequency within 1 % of N f1 on prominent rub rows per channel: {per:?}");
    let (hits, total) = per.values().fold((0, 0), |(h, t), (a, b)| (h + a, t + b));
    assert!(total >= 30, "{total} prominent rub rows");
    assert!(hits as f64 >= 0.95 * total as f64, "{hits} of {total}");
    for (channel, (h, t)) in &per {
        if *t >= 10 {
            assert!(*h as f64 >= 0.90 * *t as f64, "{channel}: {h} of {t}");
        }
    }
}

/// The suite TOML of a 24-recording build of the short default scenario
/// (0.25 s records): detection on an i.i.d. split only.
fn micro_suite(dir: &Path) -> PathBuf {
    let scenario = short_scenario(dir);
    let text = format!(
        "name = \"micro\"\nscenario = {:?}\ncount = 24\n\n[[splits]]\nname = \"iid\"\n\
         rule = \"build_hash\"\ntest_fraction = 0.3\n\n[[tasks]]\nname = \"detection\"\n\
         kind = \"binary\"\nlabel = \"class\"\npositive = [\"rub_*\"]\nsplits = [\"iid\"]\n",
        scenario.to_str().unwrap()
    );
    let path = dir.join("micro.toml");
    fs::write(&path, text).unwrap();
    path
}

/// Two clean builds (one and two worker threads) of the same suite give the
/// same manifest, task and feature hashes: the suite's published identity.
#[test]
fn two_builds_of_a_suite_give_the_same_hashes() {
    let dir = scratch_dir("benchmark_suite_twice");
    let suite = micro_suite(&dir);
    let mut hashes = Vec::new();
    for jobs in ["1", "2"] {
        let out = dir.join(format!("jobs{jobs}"));
        let out_s = out.to_str().unwrap();
        let o = harness(
            &[
                &"-m",
                &"rubsim_bench",
                &"build",
                &suite,
                &"--out",
                &out_s,
                &"--jobs",
                &jobs,
            ],
            &[],
        );
        assert!(o.status.success(), "build with --jobs {jobs}");
        let s = json(&out.join("suite.json"));
        let manifest = fs::read(out.join("data/manifest.jsonl")).unwrap();
        assert_eq!(
            s["manifest_sha256"],
            rubsim::dataset::manifest::sha256_hex(&manifest)
        );
        hashes.push(["manifest_sha256", "tasks_sha256", "features_sha256"].map(|k| s[k].clone()));
    }
    println!("hashes {:?}", hashes[0]);
    assert_eq!(hashes[0], hashes[1]);
}
