//! The top-level extractor on a rub-like record, the CSV table, and errors.

use rubsim::features::synthetic::rub_like;
use rubsim::features::{Context, FeatureError, extract, extract_frames, framing::Framing, table};

const FS: f64 = 25_600.0;
const F1: f64 = 40.0;
const F2: f64 = 64.0;

fn paper_context(inner_tach_s: Vec<f64>, outer_tach_s: Vec<f64>) -> Context {
    Context {
        blade_count: Some(6),
        inner_spool_hz: Some(F1),
        outer_spool_hz: Some(F2),
        inner_tach_s: Some(inner_tach_s),
        outer_tach_s: Some(outer_tach_s),
        ..Context::default()
    }
}

/// κ = 1.6 truth of `rub_like`: impacts at N·f1 = 240 Hz ringing 3 kHz,
/// 1× lines 1.0 (inner) and 0.6 (outer). Impact frequency within 0.1 %;
/// 1× amplitudes within 1 % (noise std 0.05 gives ~3e-4 per bin, and the
/// ringing adds little at 40 and 64 Hz). The kurtogram band must be
/// impulsive and clear of the 1× lines; with this little noise it may sit
/// on the ringing's broadband onset above 3 kHz rather than on 3 kHz itself
/// (both carry the impact rate; `features_impact` tests the resonance).
#[test]
fn rub_like_record_reads_its_truth() {
    let rec = rub_like(2.0, FS, F1, F2, 6, 3);
    let set = extract(
        &rec.signal,
        FS,
        &paper_context(rec.inner_tach_s, rec.outer_tach_s),
    )
    .unwrap();
    let get = |name: &str| set.get(name).unwrap_or_else(|| panic!("missing {name}"));
    let f_imp = get("impact_frequency");
    println!(
        "impact {f_imp:.4} Hz, deviation {:+.2e}",
        get("impact_deviation_inner")
    );
    assert!((f_imp / 240.0 - 1.0).abs() < 1e-3);
    assert_eq!(get("impact_expected_inner"), 240.0);
    assert_eq!(get("impact_expected_outer"), 384.0);
    let (low, high) = (get("envelope_band_low"), get("envelope_band_high"));
    println!(
        "envelope band {low}..{high} Hz, K = {:.2}",
        get("kurtogram_max_kurtosis")
    );
    assert!(low > 1000.0 && high > low && get("kurtogram_max_kurtosis") > 1.0);
    assert!((get("order_inner_speed") - F1).abs() < 1e-9);
    assert!((get("order_outer_speed") - F2).abs() < 1e-9);
    let (a1, a2) = (
        get("order_inner_1x_amplitude"),
        get("order_outer_1x_amplitude"),
    );
    println!("1x inner {a1:.5}, outer {a2:.5}");
    assert!((a1 - 1.0).abs() < 1e-2 && (a2 / 0.6 - 1.0).abs() < 1e-2);
    // Impacts modulated 50 % at (f2 − f1)/N = 4 Hz: sidebands of a quarter
    // of the 240 Hz line each, SER_1 = 2 · 0.25² = 0.125. The lines are
    // ~1e-2 against a per-bin noise of ~5e-4 (σ 0.05, Hann, 51200 samples):
    // ~5 % on each amplitude, so 15 % on the ratio of squares.
    for name in [
        "band_q6_1Fimp_peak_amplitude",
        "band_q6_1Fimp_m1D_peak_amplitude",
        "band_q6_1Fimp_p1D_peak_amplitude",
    ] {
        println!("{name} = {:.3e}", get(name));
    }
    println!("ser_q6_k1 = {:.4}", get("ser_q6_k1"));
    assert!((get("ser_q6_k1") / 0.125 - 1.0).abs() < 0.15);

    let mut names: Vec<&str> = set.features().iter().map(|f| f.name.as_str()).collect();
    println!("{} features", names.len());
    names.sort();
    names.dedup();
    assert_eq!(names.len(), set.len(), "feature names are unique");
    assert!(set.features().iter().all(|f| {
        f.name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
    }));
}

/// Same names on every record with the same context (CSV columns), and the
/// table round-trips: header = names, JSON lists name, unit and meaning.
#[test]
fn frames_write_a_csv_table_with_sidecar() {
    let rec = rub_like(2.0, FS, F1, F2, 6, 4);
    let ctx = Context {
        blade_count: Some(6),
        inner_spool_hz: Some(F1),
        outer_spool_hz: Some(F2),
        ..Context::default()
    };
    let rows = extract_frames(
        &rec.signal,
        FS,
        &ctx,
        &Framing::new(12_800, 12_800).unwrap(),
    )
    .unwrap();
    assert_eq!(rows.len(), 4);
    let dir = std::env::temp_dir().join(format!("rubsim-features-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("features.csv");
    let json = table::write_table(&csv, &rows).unwrap();
    assert_eq!(json, dir.join("features.columns.json"));
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 5);
    let header: Vec<&str> = lines[0].split(',').collect();
    let names: Vec<&str> = rows[0].features().iter().map(|f| f.name.as_str()).collect();
    assert_eq!(header, names);
    let first: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(first[1], rows[0].get("rms").unwrap());
    let columns: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let columns = columns["columns"].as_array().unwrap();
    assert_eq!(columns.len(), names.len());
    assert_eq!(columns[1]["name"], "rms");
    assert_eq!(columns[1]["unit"], "m");
    assert!(
        columns
            .iter()
            .all(|c| !c["meaning"].as_str().unwrap().is_empty())
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Bad input is an error naming the parameter, never a clamp or a panic.
#[test]
fn bad_parameters_are_errors() {
    let rec = rub_like(0.5, FS, F1, F2, 6, 5);
    let x = &rec.signal;
    let ctx = Context::default();
    let err = |fs: f64, signal: &[f64], ctx: &Context| extract(signal, fs, ctx).unwrap_err();

    for fs in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            err(fs, x, &ctx),
            FeatureError::InvalidParameter {
                name: "sample_rate_hz",
                ..
            }
        ));
    }
    let mut nan = x.clone();
    nan[77] = f64::NAN;
    assert!(matches!(
        err(FS, &nan, &ctx),
        FeatureError::NonFinite { index: 77, .. }
    ));
    assert!(matches!(
        err(FS, &x[..10], &ctx),
        FeatureError::TooShort {
            len: 10,
            min: 64,
            ..
        }
    ));

    let mut above = Context::default();
    above.settings.envelope_band = Some(rubsim::features::spectrum::FrequencyBand {
        low_hz: 2000.0,
        high_hz: 13_000.0,
    });
    let e = err(FS, x, &above);
    assert!(matches!(
        e,
        FeatureError::InvalidBand {
            high_hz: 13_000.0,
            nyquist_hz: 12_800.0,
            ..
        }
    ));
    println!("{e}");
    let mut inverted = Context::default();
    inverted.settings.envelope_band = Some(rubsim::features::spectrum::FrequencyBand {
        low_hz: 3000.0,
        high_hz: 2000.0,
    });
    assert!(matches!(
        err(FS, x, &inverted),
        FeatureError::InvalidBand { low_hz: 3000.0, .. }
    ));

    let mut deep = Context::default();
    deep.settings.kurtogram_max_level = 12;
    let e = err(FS, x, &deep);
    println!("{e}");
    assert!(matches!(e, FeatureError::TooShort { .. }));

    let same_spools = Context {
        inner_spool_hz: Some(40.0),
        outer_spool_hz: Some(40.0),
        ..Context::default()
    };
    assert!(matches!(
        err(FS, x, &same_spools),
        FeatureError::InvalidParameter { value: 0.0, .. }
    ));

    let too_many = Context {
        blade_count: Some(6),
        inner_spool_hz: Some(F1),
        outer_spool_hz: Some(F2),
        settings: rubsim::features::Settings {
            harmonics: 60,
            ..Default::default()
        },
        ..Context::default()
    };
    let e = err(FS, x, &too_many);
    println!("{e}");
    assert!(matches!(e, FeatureError::InvalidBand { .. }));

    let backwards = Context {
        inner_tach_s: Some(vec![0.0, 0.025, 0.02]),
        ..Context::default()
    };
    let e = err(FS, x, &backwards);
    println!("{e}");
    assert!(matches!(
        e,
        FeatureError::NotIncreasing {
            name: "inner_tach_s",
            index: 2,
            ..
        }
    ));

    assert!(matches!(
        Framing::new(1024, 0),
        Err(FeatureError::InvalidParameter { name: "hop", .. })
    ));
    let e = extract_frames(x, FS, &ctx, &Framing::new(1 << 20, 1).unwrap()).unwrap_err();
    assert!(matches!(e, FeatureError::TooShort { min: 1_048_576, .. }));
    assert!(table::write_csv(Vec::new(), &[]).is_err());
}
