//! Bad specifications and inputs return the right error, whose message
//! names the field, the value and what is allowed; specs and realisations
//! round-trip through serde and reject unknown fields.

use rubsim::sensor::{
    HighPassSpec, NoiseSpec, ResonanceSpec, STANDARD_GRAVITY_M_S2, SensorError, SensorRealisation,
    SensorSpec, acquire, lowpass_decimator, standard_output_rates,
};

const FS_OUT: f64 = 25_600.0;
const FS_IN: f64 = 4.0 * FS_OUT;

fn ok_spec() -> SensorSpec {
    SensorSpec::ideal(FS_OUT, 0.1 / STANDARD_GRAVITY_M_S2)
}

fn noise(density: Option<f64>, snr_db: Option<f64>) -> Option<NoiseSpec> {
    Some(NoiseSpec {
        density_ug_per_rthz: density,
        snr_db,
        pink_corner_hz: None,
        mains: None,
    })
}

fn run(spec: &SensorSpec) -> SensorError {
    run_at(spec, FS_IN, &[0.0; 64])
}

fn run_at(spec: &SensorSpec, fs_in: f64, clean: &[f64]) -> SensorError {
    let e = acquire(clean, fs_in, spec, 0).unwrap_err();
    println!("{e}");
    e
}

fn out_of_range(e: SensorError) -> String {
    match e {
        SensorError::OutOfRange { field, .. } => field,
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

#[test]
fn negative_noise_density() {
    let spec = SensorSpec {
        noise: noise(Some(-1.0), None),
        ..ok_spec()
    };
    let e = run(&spec);
    assert_eq!(
        e.to_string(),
        "sensor.noise.density_ug_per_rthz = -1: allowed: finite and ≥ 0 (µg/√Hz)"
    );
    assert_eq!(out_of_range(e), "sensor.noise.density_ug_per_rthz");
}

#[test]
fn noise_level_both_or_neither() {
    let both = SensorSpec {
        noise: noise(Some(1.0), Some(20.0)),
        ..ok_spec()
    };
    assert!(matches!(
        run(&both),
        SensorError::NoiseLevelAmbiguous {
            density_ug_per_rthz: 1.0,
            snr_db: 20.0
        }
    ));
    let neither = SensorSpec {
        noise: noise(None, None),
        ..ok_spec()
    };
    assert_eq!(run(&neither), SensorError::NoiseLevelMissing);
    // SNR of a silent signal is undefined.
    let snr = SensorSpec {
        noise: noise(None, Some(20.0)),
        ..ok_spec()
    };
    assert_eq!(run(&snr), SensorError::SnrOfSilentSignal { snr_db: 20.0 });
}

#[test]
fn resonance_quality_factor_and_frequency() {
    for q in [0.0, -3.0, f64::NAN] {
        let spec = SensorSpec {
            resonance: Some(ResonanceSpec {
                frequency_hz: 28_000.0,
                quality_factor: q,
            }),
            ..ok_spec()
        };
        assert_eq!(out_of_range(run(&spec)), "sensor.resonance.quality_factor");
    }
    // 28 kHz cannot be represented at 51.2 kHz (Nyquist 25.6 kHz).
    let spec = SensorSpec {
        resonance: Some(ResonanceSpec {
            frequency_hz: 28_000.0,
            quality_factor: 20.0,
        }),
        ..ok_spec()
    };
    assert_eq!(
        run_at(&spec, 2.0 * FS_OUT, &[0.0; 64]),
        SensorError::ResonanceAboveNyquist {
            frequency_hz: 28_000.0,
            nyquist_hz: 25_600.0
        }
    );
}

#[test]
fn high_pass_above_passband_or_bad_order() {
    for corner_hz in [10_240.0, 20_000.0, 0.0, -1.0] {
        let spec = SensorSpec {
            high_pass: Some(HighPassSpec {
                corner_hz,
                order: 1,
            }),
            ..ok_spec()
        };
        assert_eq!(
            run(&spec),
            SensorError::HighPassAbovePassband {
                corner_hz,
                passband_hz: 0.4 * FS_OUT
            }
        );
    }
    let spec = SensorSpec {
        high_pass: Some(HighPassSpec {
            corner_hz: 0.5,
            order: 3,
        }),
        ..ok_spec()
    };
    assert_eq!(out_of_range(run(&spec)), "sensor.high_pass.order");
}

#[test]
fn adc_bits_and_range() {
    for bits in [0, 33] {
        let mut spec = ok_spec();
        spec.adc.bits = bits;
        assert_eq!(out_of_range(run(&spec)), "sensor.adc.bits");
    }
    let mut spec = ok_spec();
    spec.adc.full_scale_v = 0.0;
    assert_eq!(out_of_range(run(&spec)), "sensor.adc.full_scale_v");
}

#[test]
fn output_rate_on_the_ladder_unless_allowed() {
    assert_eq!(
        standard_output_rates(),
        &[12_800.0, 25_600.0, 51_200.0, 102_400.0]
    );
    let spec = SensorSpec {
        output_rate_hz: 10_000.0,
        ..ok_spec()
    };
    assert_eq!(
        run_at(&spec, 40_000.0, &[0.0; 64]),
        SensorError::UnsupportedOutputRate { rate_hz: 10_000.0 }
    );
    let allowed = SensorSpec {
        allow_nonstandard_rate: true,
        ..spec
    };
    let out = acquire(&[0.0; 64], 40_000.0, &allowed, 0).unwrap();
    assert_eq!((out.sample_rate_hz, out.samples.len()), (10_000.0, 16));
}

#[test]
fn input_rate_must_be_an_integer_multiple() {
    for fs_in in [30_000.0, 12_800.0, 25_600.0 * 2.5] {
        assert!(matches!(
            run_at(&ok_spec(), fs_in, &[0.0; 64]),
            SensorError::NotIntegerMultiple { .. }
        ));
    }
    for fs_in in [f64::INFINITY, 0.0, f64::NAN] {
        assert_eq!(out_of_range(run_at(&ok_spec(), fs_in, &[0.0; 64])), "fs_in");
    }
    // Within 1e-9 relative of an integer is an integer (1/Δt rounding).
    assert!(acquire(&[0.0; 64], 4.0 * FS_OUT * (1.0 + 1e-13), &ok_spec(), 0).is_ok());
}

#[test]
fn sensitivity_and_tolerance() {
    let spec = SensorSpec {
        sensitivity_v_per_m_s2: -0.01,
        ..ok_spec()
    };
    assert_eq!(out_of_range(run(&spec)), "sensor.sensitivity_v_per_m_s2");
    let spec = SensorSpec {
        sensitivity_tolerance: 0.5,
        ..ok_spec()
    };
    assert_eq!(out_of_range(run(&spec)), "sensor.sensitivity_tolerance");
}

#[test]
fn bad_input_signal() {
    assert_eq!(run_at(&ok_spec(), FS_IN, &[]), SensorError::EmptyInput);
    // NaN ≠ NaN: match on the index.
    assert!(matches!(
        run_at(&ok_spec(), FS_IN, &[0.0, 1.0, f64::NAN]),
        SensorError::NonFiniteInput { index: 2, .. }
    ));
}

#[test]
fn decimator_parameters() {
    let field = |r: Result<_, SensorError>| out_of_range(r.unwrap_err());
    assert_eq!(
        field(lowpass_decimator(1e5, 0, 1e3, 2e3, 90.0)),
        "fir.factor"
    );
    assert_eq!(
        field(lowpass_decimator(1e5, 2, 3e3, 2e3, 90.0)),
        "fir.stopband_hz"
    );
    assert_eq!(
        field(lowpass_decimator(1e5, 2, 1e3, 6e4, 90.0)),
        "fir.stopband_hz"
    );
    assert_eq!(
        field(lowpass_decimator(1e5, 2, 1e3, 2e3, 10.0)),
        "fir.attenuation_db"
    );
    assert_eq!(
        field(lowpass_decimator(-1.0, 2, 1e3, 2e3, 90.0)),
        "fir.input_rate_hz"
    );
    // 1 Hz of transition at 1 MHz would need ~5e6 taps.
    assert_eq!(
        field(lowpass_decimator(1e6, 1000, 400.0, 401.0, 90.0)),
        "fir.stopband_hz"
    );
}

/// A scenario's TOML round-trips; unknown fields are refused.
#[test]
fn serde_round_trip_and_unknown_fields() {
    let text = r#"
        sensitivity_v_per_m_s2 = 0.0102
        sensitivity_tolerance = 0.02
        output_rate_hz = 25600
        [resonance]
        frequency_hz = 28000
        quality_factor = 20
        [high_pass]
        corner_hz = 0.5
        order = 1
        [noise]
        density_ug_per_rthz = 20
        [adc]
        full_scale_v = 5
        bits = 24
    "#;
    let spec: SensorSpec = toml::from_str(text).unwrap();
    assert_eq!(spec.anti_alias.attenuation_db, 90.0);
    let again: SensorSpec = toml::from_str(&toml::to_string(&spec).unwrap()).unwrap();
    assert_eq!(again, spec);
    let typo = text.replace("density_ug_per_rthz", "density_ug");
    let e = toml::from_str::<SensorSpec>(&typo).unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("unknown field `density_ug`"));

    let out = acquire(&[1.0; 400], FS_IN, &spec, 5).unwrap();
    let json = serde_json::to_string(&out.realisation).unwrap();
    println!("{json}");
    let back: SensorRealisation = serde_json::from_str(&json).unwrap();
    assert_eq!(back, out.realisation);
}
