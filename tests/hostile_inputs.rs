//! Issue 15: a corpus of bad inputs a hostile user would try: extreme
//! numbers that pass a sign check, unbounded work, physically meaningless
//! models, late-failing scenarios, special files in place of inputs and
//! outputs, corrupted recordings and non-finite command-line numbers.
//!
//! Each case runs the real binary and must fail with the expected exit
//! code (2 for a flag the parser refuses, 1 otherwise) and exactly one
//! line on stderr that names the file, field or flag and what is allowed;
//! no panic, no ANSI escape, no line of a file that is not an input, no
//! stdout, nothing new in the scratch folder and the file already there
//! unchanged. Every case fails before any simulation, so the corpus runs
//! in a few seconds.

use std::ffi::OsString;
use std::fs;
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Path, PathBuf};
use std::process::Command;

/// One bad input.
struct Case {
    name: &'static str,
    args: Vec<OsString>,
    /// Expected exit code.
    code: i32,
    /// Text the one error line must contain.
    expect: Vec<String>,
    /// Environment variables set for the run (limit overrides).
    env: Vec<(&'static str, &'static str)>,
}

/// The scratch folder, its inputs and the cases built in it.
struct Corpus {
    dir: PathBuf,
    cases: Vec<Case>,
}

fn os(parts: &[&dyn AsRef<std::ffi::OsStr>]) -> Vec<OsString> {
    parts.iter().map(|p| p.as_ref().to_os_string()).collect()
}

/// The tiny valid model of tests/bad_models (5 nodes, two bearings).
fn base_model() -> String {
    fs::read_to_string("tests/bad_models/valid_base.toml.txt").unwrap()
}

/// `scenarios/default.toml`, shortened (0.1 s settle, 0.25 s recorded).
fn base_scenario() -> String {
    fs::read_to_string("scenarios/default.toml")
        .unwrap()
        .replace("settle = 1.0 ", "settle = 0.1 ")
        .replace("duration = 2.0 ", "duration = 0.25 ")
}

fn edited(text: &str, edits: &[(&str, &str)]) -> String {
    let mut t = text.to_string();
    for (old, new) in edits {
        assert!(t.contains(old), "the base lacks {old:?}");
        t = t.replacen(old, new, 1);
    }
    t
}

fn mkfifo(path: &Path) {
    let ok = Command::new("mkfifo").arg(path).status().unwrap().success();
    assert!(ok, "mkfifo {}", path.display());
}

impl Corpus {
    fn new() -> Corpus {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hostile_inputs");
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(dir.join("in")).unwrap();
        fs::write(dir.join("keep.txt"), "existing data").unwrap();
        Corpus {
            dir,
            cases: Vec::new(),
        }
    }

    fn input(&self, name: &str, text: impl AsRef<[u8]>) -> PathBuf {
        let path = self.dir.join("in").join(name);
        fs::write(&path, text).unwrap();
        path
    }

    /// An output path that must still not exist after the case.
    fn out(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    fn case(&mut self, name: &'static str, args: Vec<OsString>, code: i32, expect: &[&str]) {
        self.cases.push(Case {
            name,
            args,
            code,
            expect: expect.iter().map(|s| s.to_string()).collect(),
            env: Vec::new(),
        });
    }

    /// `rubsim modes` on the base model with one edit.
    fn model(&mut self, name: &'static str, edit: (&str, &str), expect: &[&str]) {
        let path = self.input(&format!("{name}.toml"), edited(&base_model(), &[edit]));
        let mut words = vec![path.to_str().unwrap()];
        words.extend(expect);
        self.case(name, os(&[&"modes", &path]), 1, &words);
    }

    /// `rubsim generate` of the short default scenario with edits: refused
    /// on load, no dataset folder created.
    fn scenario(&mut self, name: &'static str, edits: &[(&str, &str)], expect: &[&str]) {
        let path = self.input(&format!("{name}.toml"), edited(&base_scenario(), edits));
        let out = self.out(&format!("{name}_dataset"));
        let mut words = vec![path.to_str().unwrap()];
        words.extend(expect);
        let args = os(&[&"generate", &path, &"--out", &out, &"--count", &"2"]);
        self.case(name, args, 1, &words);
    }
}

/// A short valid recording, and its bytes.
fn recording(dir: &Path) -> (PathBuf, Vec<u8>) {
    let scenario = dir.join("in").join("for_recording.toml");
    fs::write(&scenario, base_scenario()).unwrap();
    let out = dir.join("in").join("good.mcap");
    let run = Command::new(env!("CARGO_BIN_EXE_rubsim"))
        .args([
            "record".as_ref(),
            scenario.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let bytes = fs::read(&out).unwrap();
    (out, bytes)
}

fn build() -> Corpus {
    let mut c = Corpus::new();
    let allowed = "allowed";

    // Models: finite but extreme values that used to reach the modal solve.
    c.model(
        "length_1e-200",
        ("length = 0.4", "length = 1e-200"),
        &[
            "components[0].sections[0].length` = 1e-200",
            "from 1e-4 to 1e3 (m)",
        ],
    );
    c.model(
        "diameter_1e100",
        ("outer_diameter = 0.02", "outer_diameter = 1e100"),
        &["sections[0].outer_diameter` = 1e100", "(m)"],
    );
    c.model(
        "density_1e-300",
        ("density = 7800.0", "density = 1e-300"),
        &["materials.steel.density` = 1e-300", "(kg/m³)"],
    );
    c.model(
        "modulus_1e300",
        ("youngs_modulus = 2.0e11", "youngs_modulus = 1e300"),
        &["materials.steel.youngs_modulus` = 1e300", "(Pa)"],
    );
    c.model(
        "rayleigh_beta_1e300",
        ("beta = 1e-6", "beta = 1e300"),
        &["damping.beta` = 1e300", "from 0 to 1e0 (s)"],
    );
    c.model(
        "rayleigh_alpha_1e300",
        ("alpha = 1.0", "alpha = 1e300"),
        &["damping.alpha` = 1e300", "(1/s)"],
    );
    c.model(
        "support_stiffness_1e300",
        ("stiffness = 1e6", "stiffness = 1e300"),
        &["supports[0].stiffness` = 1e300", "(N/m)"],
    );
    c.model(
        "disk_thickness_1e200",
        ("thickness = 0.01", "thickness = 1e200"),
        &["disks[0].thickness` = 1e200", "(m)"],
    );
    c.model(
        "axial_start_1e300",
        (
            "kind = \"inner_rotor\"",
            "kind = \"inner_rotor\"\naxial_start = 1e300",
        ),
        &["components[0].axial_start` = 1e300", "(m)"],
    );
    // Models: unbounded work.
    c.model(
        "elements_1e11",
        ("elements = 4", "elements = 100000000000"),
        &[
            "sections[0].elements` = 100000000000",
            "at most 4000 elements",
        ],
    );
    c.model(
        "dof_above_the_limit",
        ("elements = 4", "elements = 1200"),
        &[
            "sections[0].elements` = 1200",
            "4804 degrees of freedom, above the limit of 4000",
            "RUBSIM_MAX_DOF",
        ],
    );
    c.model(
        "model_blades_1e6",
        (
            "[[supports]]",
            "[[blade_rows]]\nname = \"row\"\nnode = 3\ncount = 1000000\nblade_mass = 0.01\n\
             radius = 0.05\n[[supports]]",
        ),
        &["blade_rows[0].count` = 1000000", "RUBSIM_MAX_BLADES"],
    );
    // Models: duplicate names.
    c.model(
        "duplicate_support_name",
        ("name = \"bearing_rear\"", "name = \"bearing\""),
        &[
            "supports[1].name` = \"bearing\"",
            "a name no other support has",
        ],
    );
    c.model(
        "duplicate_disk_name",
        (
            "[[supports]]",
            "[[disks]]\nname = \"disk\"\nnode = 2\nouter_diameter = 0.1\ninner_diameter = 0.02\n\
             thickness = 0.01\nmaterial = \"steel\"\n[[supports]]",
        ),
        &["disks[1].name` = \"disk\"", "a name no other disk has"],
    );
    c.model(
        "duplicate_blade_row_name",
        (
            "[[supports]]",
            "[[blade_rows]]\nname = \"r\"\nnode = 3\ncount = 6\nblade_mass = 0.01\nradius = 0.05\n\
             [[blade_rows]]\nname = \"r\"\nnode = 2\ncount = 6\nblade_mass = 0.01\nradius = 0.05\n\
             [[supports]]",
        ),
        &[
            "blade_rows[1].name` = \"r\"",
            "a name no other blade row has",
        ],
    );
    // Models: the parser's messages are one line and short.
    let huge = format!("name = \"tiny\"\nx = \"{}\"\n", "a".repeat(5 << 20));
    let path = c.input("five_megabytes.toml", &huge);
    let words = [
        path.to_str().unwrap(),
        "above the limit",
        "RUBSIM_MAX_TOML_BYTES",
    ];
    c.case("five_megabyte_model", os(&[&"modes", &path]), 1, &words);
    let long_value = edited(
        &base_model(),
        &[(
            "elements = 4",
            &format!("elements = \"{}\"", "9".repeat(1 << 20)),
        )],
    );
    let path = c.input("long_value.toml", long_value);
    let words = [
        path.to_str().unwrap(),
        "components[0].sections[0].elements",
        "…",
    ];
    c.case("megabyte_long_value", os(&[&"modes", &path]), 1, &words);
    let path = c.input("latin1.toml", b"name = \"caf\xe9\"\n".as_slice());
    let words = [path.to_str().unwrap(), "not UTF-8"];
    c.case("non_utf8_model", os(&[&"modes", &path]), 1, &words);
    // Models: special files instead of a model file.
    let words = ["/dev/zero", "a character device", "a regular file"];
    c.case(
        "model_is_dev_zero",
        os(&[&"modes", &"/dev/zero"]),
        1,
        &words,
    );
    let fifo = c.dir.join("in").join("fifo.toml");
    mkfifo(&fifo);
    let words = [fifo.to_str().unwrap(), "a FIFO", "a regular file"];
    c.case("model_is_a_fifo", os(&[&"modes", &fifo]), 1, &words);
    let folder = c.dir.join("in");
    let words = [folder.to_str().unwrap(), "a directory"];
    c.case("model_is_a_folder", os(&[&"modes", &folder]), 1, &words);

    // Physically meaningless: a structure that floats, or pivots.
    let floating = edited(
        &base_model(),
        &[
            (
                "[[supports]]\nname = \"bearing\"",
                "[[xsupports]]\nname = \"bearing\"",
            ),
            (
                "[[supports]]\nname = \"bearing_rear\"",
                "[[xsupports]]\nname = \"bearing_rear\"",
            ),
        ],
    );
    let floating = floating.split("[[xsupports]]").next().unwrap().to_string()
        + "[damping]\nkind = \"rayleigh\"\nalpha = 1.0\nbeta = 1e-6\n";
    c.input("floating.toml", floating);
    let pivot = edited(
        &base_model(),
        &[(
            "stiffness = 1e6\ndamping = 10.0\n[[supports]]\nname = \"bearing_rear\"\nnode = 5\nstiffness = 1e6",
            "stiffness = 1e6\ndamping = 10.0\n[[supports]]\nname = \"bearing_rear\"\nnode = 5\nstiffness = 0.0",
        )],
    );
    c.input("pivot.toml", pivot);
    for (name, model) in [
        ("floating_engine", "floating.toml"),
        ("pivoting_shaft", "pivot.toml"),
    ] {
        let text = format!(
            "name = \"{name}\"\nmodel = \"{model}\"\n[operating]\nspeed_rpm = 2400.0\nratio = 1.6\n\
             [[unbalance]]\ndisk = \"disk\"\neccentricity = 1e-4\n[integration]\nsettle = 0.0\n\
             duration = 0.1\n[[outputs]]\nnode = 3\ndirection = \"x\"\nquantity = \"displacement\"\n"
        );
        let scenario = c.input(&format!("{name}.toml"), text);
        let out = c.out(&format!("{name}_out"));
        let args = os(&[&"simulate", &scenario, &"--out", &out]);
        let words = [
            model,
            "supports",
            "component \"shaft\" free to move as a rigid body in x",
            "at two or more axial positions",
        ];
        c.case(
            if name == "floating_engine" {
                "floating_engine"
            } else {
                "pivoting_shaft"
            },
            args,
            1,
            &words,
        );
    }

    // Dataset scenarios: unbounded work, refused before a folder exists.
    c.scenario(
        "speed_1e6_rpm",
        &[(
            "speed_rpm = { uniform = [2100.0, 2700.0] }",
            "speed_rpm = { uniform = [2100.0, 1e6] }",
        )],
        &["integration.steps_per_dent", "RUBSIM_MAX_STEPS"],
    );
    c.scenario(
        "steps_per_dent_1e18",
        &[(
            "steps_per_dent = 64",
            "steps_per_dent = 1000000000000000000",
        )],
        &[
            "integration.steps_per_dent",
            "above the limit",
            "RUBSIM_MAX_STEPS",
        ],
    );
    c.scenario(
        "duration_1e9_s",
        &[("duration = 0.25 ", "duration = 1e9 ")],
        &["integration", "RUBSIM_MAX_STEPS"],
    );
    c.scenario(
        "run_samples_above_a_lowered_limit",
        &[],
        &[
            "the run's outputs at the internal rate needs",
            "limit of 100000 samples",
        ],
    );
    c.cases.last_mut().unwrap().env = vec![("RUBSIM_MAX_RUN_SAMPLES", "100000")];
    c.scenario(
        "oversampling_beyond_the_filters",
        &[("steps_per_dent = 64", "steps_per_dent = 4096")],
        &["integration", "taps"],
    );
    c.scenario(
        "blades_1e6",
        &[(
            "[rub]\nblade_row = \"blades\"",
            "[rub]\nblade_row = \"blades\"\nblades = 1000000",
        )],
        &["rub.blades` = 1000000", "RUBSIM_MAX_BLADES"],
    );
    // Dataset scenarios: no sample, endless draws, late failures.
    c.scenario(
        "duration_gives_no_sample",
        &[("duration = 0.25 ", "duration = 1e-9 ")],
        &["integration.duration` = 1e-9", "at least one output sample"],
    );
    c.scenario(
        "normal_window_of_no_probability",
        &[(
            "restitution = { uniform = [0.8, 0.95] }",
            "restitution = { normal = { mean = 0.9, std = 0.01, low = 0.9399, high = 0.93990000001 } }",
        )],
        &["rub.restitution.normal", "probability ≥ 1e-9"],
    );
    c.scenario(
        "tach_key_angle_7_rad",
        &[("key_angle_rad = 0.0", "key_angle_rad = 7.0")],
        &["tach", "tach.key_angle_rad = 7", "< 2π"],
    );
    c.scenario(
        "tach_jitter_reorders_pulses",
        &[("jitter_s = 2.0e-6", "jitter_s = 0.01")],
        &["tach.jitter_s` = 0.01", "pulses stay in order"],
    );
    // At the fastest spool any draw can reach: 2700 rpm × 1.015 × 1.7 × 1.01
    // at the 0.5 % drift's peak (× 1.028), 4839 rpm. 1.28 ms is under 0.1 ×
    // the pulse period at the set points' bounds (1.31 ms), over it there
    // (1.24 ms).
    c.scenario(
        "tach_jitter_reorders_pulses_at_the_fastest_draw",
        &[("jitter_s = 2.0e-6", "jitter_s = 1.28e-3")],
        &["tach.jitter_s` = 0.00128", "pulses stay in order"],
    );
    c.scenario(
        "snr_noise_of_a_silent_engine",
        &[
            (
                "eccentricity = { log_uniform = [1.0e-4, 4.0e-4] }",
                "eccentricity = 0.0",
            ),
            (
                "eccentricity = { log_uniform = [1.5e-4, 4.5e-4] }",
                "eccentricity = 0.0",
            ),
            (
                "noise_density_ug_per_rthz = { log_uniform = [10.0, 40.0] }",
                "",
            ),
            (
                "noise = { density_ug_per_rthz = 20.0 }",
                "noise = { snr_db = 40.0 }",
            ),
        ],
        &["sensors[0].chain.noise.snr_db", "silent"],
    );
    c.scenario(
        "misspelt_distribution",
        &[(
            "friction = { uniform = [0.1, 0.3] }",
            "friction = { unifrom = [0.1, 0.3] }",
        )],
        &["rub.friction", "unknown variant `unifrom`", "uniform"],
    );
    c.scenario(
        "three_number_uniform",
        &[(
            "friction = { uniform = [0.1, 0.3] }",
            "friction = { uniform = [0.1, 0.2, 0.3] }",
        )],
        &["rub.friction.uniform", "line"],
    );
    let traversal = edited(
        &base_scenario(),
        &[(
            "seed = 20190101",
            "seed = 20190101\nmodel = \"../../../../../../../../../../etc/passwd\"",
        )],
    );
    let path = c.input("path_traversal.toml", traversal);
    let out = c.out("path_traversal_dataset");
    let args = os(&[&"generate", &path, &"--out", &out]);
    c.case(
        "model_path_traversal",
        args,
        1,
        &["etc/passwd", "line 1, column"],
    );

    // The command line: non-finite, huge and zero numbers, at parse time.
    let model = c.input("tiny.toml", base_model());
    for (name, args, flag) in [
        ("speed_nan", vec!["modes", "--speed", "NaN"], "'--speed"),
        ("ratio_inf", vec!["modes", "--ratio", "inf"], "'--ratio"),
        ("speed_1e300", vec!["modes", "--speed", "1e300"], "'--speed"),
        ("modes_count_0", vec!["modes", "--count", "0"], "'--count"),
        (
            "campbell_to_1e300",
            vec!["campbell", "--to", "1e300"],
            "'--to",
        ),
        (
            "campbell_steps_1e6",
            vec!["campbell", "--steps", "1000000"],
            "'--steps",
        ),
        (
            "features_window_inf",
            vec!["features", "x", "--out", "x.csv", "--per-window", "inf"],
            "'--per-window",
        ),
        (
            "simulate_max_freq_nan",
            vec!["simulate", "x", "--out", "x", "--max-freq", "nan"],
            "'--max-freq",
        ),
        (
            "inspect_peaks_huge",
            vec!["inspect", "x", "--peaks", "99999999999999999999"],
            "'--peaks",
        ),
        (
            "generate_count_0",
            vec!["generate", "x", "--out", "x", "--count", "0"],
            "'--count",
        ),
        (
            "generate_count_u64_max",
            vec![
                "generate",
                "x",
                "--out",
                "x",
                "--count",
                "18446744073709551615",
            ],
            "RUBSIM_MAX_RECORDINGS",
        ),
        (
            "generate_jobs_nan",
            vec!["generate", "x", "--out", "x", "--jobs", "NaN"],
            "'--jobs",
        ),
    ] {
        c.case(
            name,
            os(&args
                .iter()
                .map(|a| a as &dyn AsRef<std::ffi::OsStr>)
                .collect::<Vec<_>>()),
            2,
            &[flag, allowed],
        );
    }
    let args = os(&[
        &"campbell",
        &model,
        &"--steps",
        &"3",
        &"--branches",
        &"1000",
    ]);
    let words = [
        model.to_str().unwrap(),
        "modes (damping ratio < 0.5) remain for 1000 branches",
        "ask for fewer branches",
    ];
    c.case("campbell_more_branches_than_modes", args, 1, &words);

    // Outputs that are not regular files.
    let scenario = c.input("valid.toml", base_scenario());
    let fifo_out = c.dir.join("in").join("fifo.mcap");
    mkfifo(&fifo_out);
    let args = os(&[&"record", &scenario, &"--out", &fifo_out]);
    let words = ["fifo.mcap: is a FIFO", "a new path or a regular file"];
    c.case("record_into_a_fifo", args, 1, &words);
    let args = os(&[&"record", &scenario, &"--out", &"/dev/null"]);
    let words = [
        "/dev/null: is a character device",
        "a new path or a regular file",
    ];
    c.case("record_into_dev_null", args, 1, &words);
    let fifo_png = c.dir.join("in").join("fifo.png");
    mkfifo(&fifo_png);
    let args = os(&[&"campbell", &model, &"--steps", &"3", &"--out", &fifo_png]);
    c.case(
        "campbell_plot_into_a_fifo",
        args,
        1,
        &["fifo.png: is a FIFO"],
    );
    let link = c.dir.join("in").join("link.mcap");
    std::os::unix::fs::symlink("/dev/null", &link).unwrap();
    let args = os(&[&"record", &scenario, &"--out", &link]);
    c.case(
        "record_onto_a_symlink",
        args,
        1,
        &["link.mcap: is a symbolic link"],
    );

    // Recordings: special files, flipped bytes in the header, the
    // summary and the footer.
    let (good, bytes) = recording(&c.dir);
    let args = os(&[&"inspect", &"/dev/zero"]);
    c.case(
        "inspect_dev_zero",
        args,
        1,
        &["/dev/zero", "a character device"],
    );
    let fifo_in = c.dir.join("in").join("fifo_in.mcap");
    mkfifo(&fifo_in);
    let args = os(&[&"inspect", &fifo_in]);
    c.case("inspect_a_fifo", args, 1, &["fifo_in.mcap", "a FIFO"]);
    let args = os(&[&"features", &fifo_in, &"--out", &c.out("fifo_features.csv")]);
    c.case(
        "features_of_a_fifo",
        args,
        1,
        &["fifo_in.mcap: is a FIFO", allowed],
    );
    let summary_start = u64::from_le_bytes(bytes[bytes.len() - 37 + 9..][..8].try_into().unwrap());
    let library = bytes.windows(7).position(|w| w == b"rubsim/").unwrap();
    for (name, at, expect) in [
        (
            "flipped_header_byte",
            library + 2,
            "Data section CRC failed",
        ),
        (
            "flipped_summary_byte",
            summary_start as usize + 20,
            "Summary section CRC failed",
        ),
        (
            "flipped_footer_byte",
            bytes.len() - 37 + 20,
            "Summary section CRC failed",
        ),
    ] {
        let mut bad = bytes.clone();
        bad[at] ^= 0x01;
        let path = c.input(&format!("{name}.mcap"), bad);
        let words = [path.to_str().unwrap(), expect];
        c.case(name, os(&[&"inspect", &path]), 1, &words);
    }
    fs::remove_file(good).unwrap();
    c
}

/// Names and kinds of what is in `dir` (not following links), recursively,
/// with the bytes of regular files.
fn snapshot(dir: &Path) -> Vec<(PathBuf, String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut entries: Vec<_> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        let meta = fs::symlink_metadata(&path).unwrap();
        let kind = format!("{:?}", meta.file_type());
        if meta.is_dir() {
            out.push((path.clone(), kind, Vec::new()));
            out.extend(snapshot(&path));
        } else if meta.is_file() {
            out.push((path.clone(), kind, fs::read(&path).unwrap()));
        } else {
            out.push((path, kind, Vec::new()));
        }
    }
    out
}

#[test]
fn every_hostile_input_is_refused_with_one_clear_line_and_nothing_written() {
    let corpus = build();
    let null_before = fs::metadata("/dev/null").unwrap();
    let passwd_first_line = fs::read_to_string("/etc/passwd")
        .ok()
        .and_then(|t| t.lines().next().map(str::to_string));
    let mut failures = Vec::new();
    for case in &corpus.cases {
        let before = snapshot(&corpus.dir);
        let run = Command::new(env!("CARGO_BIN_EXE_rubsim"))
            .args(&case.args)
            .envs(case.env.iter().copied())
            .current_dir(&corpus.dir)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        let mut wrong = Vec::new();
        if run.status.code() != Some(case.code) {
            wrong.push(format!(
                "exit {:?}, expected {}",
                run.status.code(),
                case.code
            ));
        }
        if stderr.trim_end().lines().count() != 1 || !stderr.starts_with("error: ") {
            wrong.push("not one `error:` line".into());
        }
        if stderr.len() > 2500 {
            wrong.push(format!("{} bytes of error", stderr.len()));
        }
        if stderr.contains("panicked") || stderr.contains('\x1b') {
            wrong.push("panic or ANSI escape".into());
        }
        if let Some(line) = passwd_first_line.as_deref().filter(|l| stderr.contains(l)) {
            wrong.push(format!("echoes /etc/passwd: {line}"));
        }
        for e in &case.expect {
            if !stderr.contains(e.as_str()) {
                wrong.push(format!("lacks {e:?}"));
            }
        }
        if !run.stdout.is_empty() {
            wrong.push("wrote to stdout".into());
        }
        if snapshot(&corpus.dir) != before {
            wrong.push("the scratch folder changed".into());
        }
        if !wrong.is_empty() {
            let short: String = stderr.chars().take(400).collect();
            failures.push(format!(
                "{}: {}\n    stderr: {short}",
                case.name,
                wrong.join("; ")
            ));
        }
    }
    let null_after = fs::metadata("/dev/null").unwrap();
    assert!(null_after.file_type().is_char_device());
    assert_eq!(
        (null_before.ino(), null_before.rdev()),
        (null_after.ino(), null_after.rdev()),
        "/dev/null was replaced"
    );
    assert_eq!(
        fs::read_to_string(corpus.dir.join("keep.txt")).unwrap(),
        "existing data"
    );
    println!("{} hostile inputs", corpus.cases.len());
    assert!(corpus.cases.len() >= 40, "{} cases", corpus.cases.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
