//! One writer per dataset folder: while a `generate` writes a shard folder,
//! a second `generate` or a `merge` into it is refused with one line naming
//! the folder and the holder, and the first run ends exactly as a run
//! alone would.

use crate::dataset_support;

use std::path::Path;
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

use dataset_support::{assert_same_dir, generate, rubsim, run, scratch_dir, short_scenario};

/// 8 recordings of shard 1/2 at one thread: 7.5 s alone (2026-12-24), so
/// the second writer and the merge, refused within a second after the
/// first file, arrive while 7 recordings (≈ 6.5 s) are still to come.
const COUNT: &str = "16";
const SHARD: &str = "1/2";

fn generate_args<'a>(scenario: &'a Path, out: &'a Path) -> Vec<&'a std::ffi::OsStr> {
    vec![
        "generate".as_ref(),
        scenario.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--count".as_ref(),
        COUNT.as_ref(),
        "--shard".as_ref(),
        SHARD.as_ref(),
        "--jobs".as_ref(),
        "1".as_ref(),
    ]
}

/// Panics unless `o` is a refusal: exit code 1 and exactly one line naming
/// the folder and the holder (command, pid, host).
fn assert_refused(o: &Output, out: &Path, holder_pid: u32) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap();
    for word in [
        format!("--out {}: in use by another rubsim", out.display()),
        format!("rubsim generate, pid {holder_pid} on host {}", host.trim()),
        "nothing was changed".to_string(),
    ] {
        assert!(stderr.contains(&word), "stderr lacks {word:?}: {stderr}");
    }
}

#[test]
fn a_second_writer_is_refused_and_the_first_completes_unharmed() {
    let dir = scratch_dir("dataset_lock");
    let scenario = short_scenario(&dir);
    let reference = dir.join("reference");
    generate(
        &scenario,
        &reference,
        COUNT.parse().unwrap(),
        &["--shard", SHARD, "--jobs", "1"],
    );
    // Two complete shards of a small dataset, to merge into the busy folder.
    let (s0, s1) = (dir.join("small0"), dir.join("small1"));
    generate(&scenario, &s0, 2, &["--shard", "0/2"]);
    generate(&scenario, &s1, 2, &["--shard", "1/2"]);

    let out = dir.join("shard1");
    let mut first = rubsim()
        .args(generate_args(&scenario, &out))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !out.join("rec_000001.mcap").exists() {
        assert!(first.try_wait().unwrap().is_none(), "generate ended early");
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no file after 120 s"
        );
        std::thread::sleep(Duration::from_millis(10));
    }

    let second = run(&generate_args(&scenario, &out));
    assert_refused(&second, &out, first.id());
    let merged = run(&[
        "merge".as_ref(),
        out.as_os_str(),
        s0.as_os_str(),
        s1.as_os_str(),
    ]);
    assert_refused(&merged, &out, first.id());
    assert!(
        first.try_wait().unwrap().is_none(),
        "the first run had finished before the others tried: nothing was tested"
    );

    let o = first.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Same names and bytes as the run alone: no file lost, none extra (the
    // lock file is gone with its holder).
    assert_same_dir(&reference, &out);
}
