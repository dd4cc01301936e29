//! Interrupted generation resumes to exactly the uninterrupted result:
//! after `kill -9` (no chance to clean up) and after Ctrl-C (SIGINT: the
//! file in hand is finished, the exit is non-zero with a resume hint).

use crate::dataset_support;

use std::fs;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use dataset_support::{assert_same_dir, generate, manifest, rubsim, scratch_dir, short_scenario};

const COUNT: u64 = 8;

fn finished_files(dir: &Path) -> usize {
    fs::read_dir(dir).map_or(0, |d| {
        d.filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            let name = name.to_string_lossy();
            // A recording is finished when its measured file is there (its
            // truth sidecar is written first).
            name.starts_with("rec_") && name.ends_with(".mcap") && !name.ends_with(".truth.mcap")
        })
        .count()
    })
}

fn spawn(scenario: &Path, out: &Path) -> Child {
    rubsim()
        .args([
            "generate".as_ref(),
            scenario.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ])
        .args(["--count", &COUNT.to_string(), "--jobs", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits until `out` holds at least one finished recording.
fn wait_for_first_file(child: &mut Child, out: &Path) {
    let start = Instant::now();
    while finished_files(out) == 0 {
        assert!(child.try_wait().unwrap().is_none(), "generate ended early");
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no file after 120 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn kill_9_then_rerun_equals_an_uninterrupted_run() {
    let dir = scratch_dir("dataset_resume_kill");
    let scenario = short_scenario(&dir);
    let reference = dir.join("reference");
    generate(&scenario, &reference, COUNT, &["--jobs", "1"]);

    let out = dir.join("killed");
    let mut child = spawn(&scenario, &out);
    wait_for_first_file(&mut child, &out);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let present = finished_files(&out);
    println!("killed with {present} of {COUNT} files written");
    assert!(
        present < COUNT as usize,
        "the kill came too late to test anything"
    );
    assert!(!out.join("manifest.jsonl").exists());
    // The killed run's lock file stays behind, unlocked: it must not block.
    assert!(out.join(".rubsim.lock").exists());
    // What a kill can leave besides: a temporary file; and damage a kept
    // file to check that files are verified, not just counted.
    fs::write(out.join(".rec_000007.mcap.99999-0.tmp"), b"partial").unwrap();
    let first = out.join("rec_000000.mcap");
    let bytes = fs::read(&first).unwrap();
    fs::write(&first, &bytes[..bytes.len() / 2]).unwrap();

    generate(&scenario, &out, COUNT, &["--jobs", "2"]);
    assert_same_dir(&reference, &out);
    assert_eq!(manifest(&out).len(), COUNT as usize);
}

/// A kill during the very first write (the incomplete `dataset.json`, before
/// its rename) leaves only the lock file and that write's temporary file: the
/// folder is still this run's, so the rerun must take it up. (A Slurm
/// requeue landing there made CI's cluster check fail.)
#[test]
fn a_kill_before_dataset_json_is_in_place_still_resumes() {
    let dir = scratch_dir("dataset_resume_first_write");
    let scenario = short_scenario(&dir);
    let reference = dir.join("reference");
    generate(&scenario, &reference, 2, &["--jobs", "1"]);

    let out = dir.join("killed_early");
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join(".rubsim.lock"), b"").unwrap();
    fs::write(
        out.join(".dataset.json.4242-00000000deadbeef-0.tmp"),
        b"{\"ide",
    )
    .unwrap();
    generate(&scenario, &out, 2, &["--jobs", "1"]);
    assert_same_dir(&reference, &out);
}

#[test]
fn ctrl_c_stops_cleanly_and_says_how_to_resume() {
    let dir = scratch_dir("dataset_resume_sigint");
    let scenario = short_scenario(&dir);
    let out = dir.join("interrupted");
    let mut child = spawn(&scenario, &out);
    wait_for_first_file(&mut child, &out);
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    println!("{stderr}");
    assert!(!o.status.success(), "an interrupted run must exit non-zero");
    assert!(
        stderr.contains("run the same command again to resume"),
        "{stderr}"
    );
    let present = finished_files(&out);
    assert!(present < COUNT as usize);
    let temporaries = fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with('.')
        })
        .count();
    assert_eq!(temporaries, 0, "a clean stop leaves no temporary file");

    generate(&scenario, &out, COUNT, &["--jobs", "2"]);
    let reference = dir.join("reference");
    generate(&scenario, &reference, COUNT, &["--jobs", "2"]);
    assert_same_dir(&reference, &out);
    println!("SIGINT after ≥ 1 file: {present} of {COUNT} kept, resumed to the reference");
}
