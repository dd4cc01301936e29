//! Bad input to `generate` and `merge`: a clear error naming the value and
//! what is allowed, a non-zero exit, and nothing already written lost.

use crate::dataset_support;

use std::ffi::{OsStr, OsString};
use std::fs;
use std::path::Path;
use std::process::Output;

use dataset_support::{contents, generate, run, scratch_dir, short_scenario};

fn fails_with(o: &Output, words: &[&str]) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "expected a failure");
    for w in words {
        assert!(stderr.contains(w), "stderr lacks {w:?}: {stderr}");
    }
}

fn gen_args(scenario: &Path, out: &Path) -> Vec<OsString> {
    let args: [&OsStr; 6] = [
        "generate".as_ref(),
        scenario.as_ref(),
        "--out".as_ref(),
        out.as_ref(),
        "--count".as_ref(),
        "2".as_ref(),
    ];
    args.iter().map(|a| a.to_os_string()).collect()
}

fn merge(out: &Path, dirs: &[&Path]) -> Output {
    let mut args: Vec<&OsStr> = vec!["merge".as_ref(), out.as_ref()];
    args.extend(dirs.iter().map(|d| d.as_os_str()));
    run(&args)
}

#[test]
fn unknown_scenario_key_is_named() {
    let dir = scratch_dir("dataset_errors_key");
    let text = fs::read_to_string(short_scenario(&dir)).unwrap();
    let bad = dir.join("bad.toml");
    fs::write(
        &bad,
        text.replace(
            "recordings_per_build = 2",
            "recordings_per_build = 2\nrecordings_per_biuld = 3",
        ),
    )
    .unwrap();
    let out = dir.join("out");
    fails_with(
        &run(&gen_args(&bad, &out)),
        &[
            "recordings_per_biuld",
            "expected one of",
            "recordings_per_build",
        ],
    );
    assert!(!out.exists(), "nothing is created for a bad scenario");
}

#[test]
fn bad_shard_and_ratio_values_are_named() {
    let dir = scratch_dir("dataset_errors_shard");
    let scenario = short_scenario(&dir);
    let out = dir.join("out");
    for shard in ["3/2", "0/0", "1", "a/b"] {
        let mut args = gen_args(&scenario, &out);
        args.extend(["--shard".into(), shard.into()]);
        fails_with(&run(&args), &[shard, "allowed", "0 ≤ I < N"]);
    }
    let mut args = gen_args(&scenario, &out);
    args.extend(["--split-ratios".into(), "0.8,0.3,0.1".into()]);
    fails_with(&run(&args), &["0.8,0.3,0.1", "allowed"]);
    let mut args = gen_args(&scenario, &out);
    args.extend(["--jobs".into(), "0".into()]);
    fails_with(&run(&args), &["'0' for '--jobs", "allowed"]);
    assert!(!out.exists() || contents(&out).len() <= 1);
}

#[test]
fn a_different_dataset_is_never_overwritten() {
    let dir = scratch_dir("dataset_errors_other");
    let scenario = short_scenario(&dir);
    let out = dir.join("out");
    generate(&scenario, &out, 2, &["--jobs", "2"]);
    let before = contents(&out);
    // Another seed, same file name.
    fs::create_dir_all(dir.join("other")).unwrap();
    let other_scenario = dir.join("other/short.toml");
    let text = fs::read_to_string(&scenario).unwrap();
    fs::write(&other_scenario, text.replace("seed = 20190101", "seed = 7")).unwrap();
    fails_with(
        &run(&gen_args(&other_scenario, &out)),
        &["different dataset", "seed: 20190101 here, 7 requested"],
    );
    // Same scenario, another count or split rule: also another dataset.
    let mut args = gen_args(&scenario, &out);
    args[5] = "3".into();
    fails_with(
        &run(&args),
        &["different dataset", "count: 2 here, 3 requested"],
    );
    args = gen_args(&scenario, &out);
    args.extend(["--split-by".into(), "speed".into()]);
    fails_with(&run(&args), &["different dataset", "split"]);
    assert!(contents(&out) == before, "the existing dataset changed");

    let foreign = dir.join("foreign");
    fs::create_dir_all(&foreign).unwrap();
    fs::write(foreign.join("notes.txt"), "mine").unwrap();
    fails_with(
        &run(&gen_args(&scenario, &foreign)),
        &["not empty", "no dataset.json"],
    );
    assert_eq!(
        fs::read_to_string(foreign.join("notes.txt")).unwrap(),
        "mine"
    );
    assert_eq!(contents(&foreign).len(), 1);
}

#[test]
fn unwritable_outputs_are_refused() {
    let dir = scratch_dir("dataset_errors_unwritable");
    let scenario = short_scenario(&dir);
    let file = dir.join("a_file");
    fs::write(&file, "keep me").unwrap();
    fails_with(
        &run(&gen_args(&scenario, &file)),
        &["a_file", "not a directory", "allowed"],
    );
    let under = file.join("sub");
    fails_with(
        &run(&gen_args(&scenario, &under)),
        &["a_file/sub", "cannot create", "allowed"],
    );
    assert_eq!(fs::read_to_string(&file).unwrap(), "keep me");
}

#[test]
fn merge_refuses_incomplete_or_overlapping_shards() {
    let dir = scratch_dir("dataset_errors_merge");
    let scenario = short_scenario(&dir);
    let s0 = dir.join("s0");
    generate(&scenario, &s0, 2, &["--shard", "0/2"]);
    let out = dir.join("merged");
    fails_with(&merge(&out, &[&s0]), &["1 of 2 recordings missing", "[1]"]);
    fails_with(&merge(&out, &[&s0, &s0]), &["recording 0 is in both"]);
    assert!(!out.exists(), "a refused merge writes nothing");
    let bad = dir.join("bad");
    fs::create_dir_all(&bad).unwrap();
    fails_with(&merge(&out, &[&s0, &bad]), &["bad", "no dataset.json"]);
}

/// Fault draws of a dataset scenario that describe no fault: a closure
/// whose duration is not positive (it would end before it starts), a
/// defective bearing without rolling elements, no fault draw allowed. (Tip offsets are drawn one
/// per blade here; too many given offsets is `rubsim simulate`'s case,
/// tests/simulate_cli.rs.) Each names the file and the field; nothing is
/// written.
#[test]
fn impossible_fault_draws_are_named_and_write_nothing() {
    let dir = scratch_dir("dataset_errors_faults");
    let text = fs::read_to_string(short_scenario(&dir)).unwrap();
    for (name, from, to, field) in [
        (
            "closure",
            "duration_s = { log_uniform = [0.03, 0.3] }",
            "duration_s = { uniform = [-0.2, -0.1] }",
            "rub.closure.duration_s",
        ),
        (
            "bearing",
            "elements = 8\nelement_diameter = 6.75e-3",
            "elements = 0\nelement_diameter = 6.75e-3",
            "elements",
        ),
        (
            "redraws",
            "max_clipped_fraction = 1.0e-4",
            "max_clipped_fraction = 1.0e-4\nmax_fault_draws = 0",
            "max_fault_draws",
        ),
    ] {
        assert!(text.contains(from), "{name}: the default changed");
        let bad = dir.join(format!("{name}.toml"));
        fs::write(&bad, text.replace(from, to)).unwrap();
        let out = dir.join(format!("out_{name}"));
        fails_with(&run(&gen_args(&bad, &out)), &[bad.to_str().unwrap(), field]);
        assert!(!out.exists(), "{name}: wrote {}", out.display());
    }
}
