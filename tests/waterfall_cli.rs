//! `rubsim waterfall` on a short generated recording (0.25 s, constant
//! speed): a PNG and an SVG are written, the same bytes on a second run;
//! a missing file, an unknown channel, a bad `--out` extension and a
//! `--max-frequency` above Nyquist and a recording without tach pulses exit
//! non-zero naming the value, and leave nothing in the output folder.

use crate::dataset_support;

use std::fs;
use std::path::Path;

use dataset_support::{rubsim, scratch_dir, short_scenario};

fn waterfall(args: &[&std::ffi::OsStr]) -> std::process::Output {
    let out = rubsim().arg("waterfall").args(args).output().unwrap();
    println!("{}", String::from_utf8_lossy(&out.stderr));
    out
}

fn record(scenario: &Path, index: u64, out: &Path) {
    let o = rubsim()
        .args(["record".as_ref(), scenario.as_os_str(), "--index".as_ref()])
        .arg(index.to_string())
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Non-zero exit, `needle` in the message, `out_dir` still empty.
fn refused(args: &[&std::ffi::OsStr], out_dir: &Path, needle: &str) {
    let run = waterfall(args);
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "accepted: {args:?}");
    assert!(err.contains(needle), "'{needle}' not in: {err}");
    assert_eq!(fs::read_dir(out_dir).unwrap().count(), 0, "left files");
}

#[test]
fn writes_the_figure_and_refuses_bad_input() {
    let dir = scratch_dir("waterfall_cli");
    let scenario = short_scenario(&dir);
    let rec = dir.join("rub.mcap");
    record(&scenario, 10, &rec);
    let out_dir = dir.join("out");
    fs::create_dir_all(&out_dir).unwrap();
    let png = out_dir.join("w.png");
    let ok = waterfall(&[rec.as_os_str(), "--out".as_ref(), png.as_os_str()]);
    assert!(ok.status.success());
    let bytes = fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    // 1600 × 1400 pixels (the IHDR chunk's width and height).
    assert_eq!(&bytes[16..24], &[0, 0, 6, 64, 0, 0, 5, 120]);
    // Drawn, not blank: a white 1600 × 1400 PNG compresses to a few kB,
    // this figure's colour maps to ~190 kB.
    assert!(bytes.len() > 50_000, "{} B", bytes.len());
    let again = out_dir.join("again.png");
    let svg = out_dir.join("w.svg");
    for (out, channel) in [(&again, "casing_44_x"), (&svg, "casing_60_y")] {
        let run = waterfall(&[
            rec.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--channel".as_ref(),
            channel.as_ref(),
        ]);
        assert!(run.status.success());
    }
    assert_eq!(
        fs::read(&again).unwrap(),
        bytes,
        "first channel is casing_44_x"
    );
    let text = fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("casing_60_y"));
    for f in [&png, &again, &svg] {
        fs::remove_file(f).unwrap();
    }

    let missing = dir.join("missing.mcap");
    refused(
        &[missing.as_os_str(), "--out".as_ref(), png.as_os_str()],
        &out_dir,
        "missing.mcap",
    );
    refused(
        &[
            rec.as_os_str(),
            "--out".as_ref(),
            png.as_os_str(),
            "--channel".as_ref(),
            "casing_99".as_ref(),
        ],
        &out_dir,
        "--channel casing_99: no such accelerometer channel; allowed: casing_44_x, casing_44_y",
    );
    let jpg = out_dir.join("w.jpg");
    refused(
        &[rec.as_os_str(), "--out".as_ref(), jpg.as_os_str()],
        &out_dir,
        "w.jpg: output file extension: allowed: .png or .svg",
    );
    refused(
        &[
            rec.as_os_str(),
            "--out".as_ref(),
            png.as_os_str(),
            "--max-frequency".as_ref(),
            "20000".as_ref(),
        ],
        &out_dir,
        "--max-frequency 20000 Hz: allowed: at most the Nyquist frequency",
    );
    let mut without = rubsim::record::read(&rec).unwrap();
    without.tach.clear();
    let no_tach = dir.join("no_tach.mcap");
    rubsim::record::write(&no_tach, &without).unwrap();
    refused(
        &[no_tach.as_os_str(), "--out".as_ref(), png.as_os_str()],
        &out_dir,
        "no_tach.mcap: no tach pulses of the inner spool (/tach/lp)",
    );
}
