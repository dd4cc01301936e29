//! Issue 2, check 5: every faulty model file in `tests/bad_models/` is
//! refused with a message naming the file, the field and what is allowed,
//! a non-zero exit and no panic.

use std::path::Path;
use std::process::Command;

fn rubsim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rubsim"))
        .args(args)
        .output()
        .expect("the rubsim binary runs")
}

#[test]
fn the_unbroken_base_of_the_corpus_is_accepted() {
    // Each bad file is this model with one fault: it must itself be valid,
    // or the corpus would test nothing.
    let dir = std::env::temp_dir().join(format!("rubsim-base-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = dir.join("base.toml");
    std::fs::copy("tests/bad_models/valid_base.toml.txt", &base).unwrap();
    let out = rubsim(&["modes", base.to_str().unwrap(), "--count", "2"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_bad_model_is_refused_with_a_clear_message() {
    let mut files: Vec<_> = std::fs::read_dir("tests/bad_models")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 15, "corpus of {} files", files.len());
    for file in &files {
        let path = file.to_str().unwrap();
        let expected: Vec<String> = std::fs::read_to_string(file)
            .unwrap()
            .lines()
            .filter_map(|l| l.strip_prefix("# expect: ").map(str::to_string))
            .collect();
        assert!(!expected.is_empty(), "{path} lists what its error must say");
        for command in [vec!["modes", path], vec!["campbell", path, "--steps", "3"]] {
            let out = rubsim(&command);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(
                out.status.code(),
                Some(1),
                "{path}: exit status, stderr: {stderr}"
            );
            assert!(!stderr.contains("panicked"), "{path}: panicked: {stderr}");
            assert!(
                stderr.contains(Path::new(path).to_str().unwrap()),
                "{path}: file not named: {stderr}"
            );
            for e in &expected {
                assert!(
                    stderr.contains(e.as_str()),
                    "{path}: message lacks `{e}`: {stderr}"
                );
            }
            assert!(out.stdout.is_empty(), "{path}: wrote output before failing");
        }
    }
}

#[test]
fn a_missing_model_file_is_an_error_not_a_panic() {
    let out = rubsim(&["modes", "no/such/model.toml"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr.contains("no/such/model.toml") && stderr.contains("cannot read"),
        "{stderr}"
    );
}

#[test]
fn bad_command_line_values_are_refused() {
    // Values a flag can never take are refused by the parser (exit 2,
    // naming the flag and the value); combinations by the command (exit 1).
    for (args, code, expect) in [
        (
            vec!["modes", "--ratio", "0"],
            2,
            "invalid value '0' for '--ratio",
        ),
        (
            vec!["modes", "--speed=-5"],
            2,
            "invalid value '-5' for '--speed",
        ),
        (
            vec!["campbell", "--from", "5000", "--to", "1000"],
            1,
            "--to = 1000",
        ),
        (
            vec!["campbell", "--steps", "1"],
            2,
            "invalid value '1' for '--steps",
        ),
        (
            vec!["campbell", "--steps", "3", "--out", "plot.jpg"],
            1,
            ".png or .svg",
        ),
    ] {
        let out = rubsim(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {stderr}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    }
}
