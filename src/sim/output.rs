//! From the internal grid to the output rate: every signal is low-pass
//! filtered (flat to 0.4 f_out, ≥ 100 dB down from the output Nyquist
//! frequency f_out/2) and decimated by the integer oversampling, so nothing
//! above the output Nyquist frequency folds back. Output sample k is the
//! filtered signal at t = k / f_out exactly (the linear-phase filter is
//! applied centred), over the recording 0 ≤ t < duration.

use std::f64::consts::TAU;

use serde::Serialize;

use super::excitation::SpoolRef;
use crate::sensor::tach::{TachSpec, tach_pulses_from_angle};

use super::{ContactEvent, RawOutput, Scenario, SimError, StepPlan, basis_cutoff_hz};
use crate::modal::ReducedSystem;
use crate::sensor::fir::{Decimator, lowpass_decimator};

/// Passband edge of the resampling filter, as a fraction of f_out.
const PASSBAND: f64 = 0.4;
/// Stopband attenuation of the resampling filter (dB).
const ATTENUATION_DB: f64 = 100.0;

/// One output signal.
#[derive(Debug, Clone, Serialize)]
pub struct Channel {
    /// Name, e.g. `node44_x_acceleration`.
    pub name: String,
    /// SI unit.
    pub unit: String,
    /// Samples at the output rate, the first at t = 0.
    pub samples: Vec<f64>,
}

/// A simulated response at the output rate.
#[derive(Debug, Clone, Serialize)]
pub struct Response {
    /// Scenario name.
    pub scenario: String,
    /// Output sample rate (Hz).
    pub sample_rate_hz: f64,
    /// Internal time step (s).
    pub time_step_s: f64,
    /// Retained undamped modes, and the highest of their frequencies (Hz).
    pub basis_modes: usize,
    /// Frequency up to which modes are retained (Hz).
    pub basis_cutoff_hz: f64,
    /// Probe signals.
    pub channels: Vec<Channel>,
    /// Total rub force on the rotor, x and y (N), resampled like the probes.
    pub rub_force: [Channel; 2],
    /// Contact events in the recording (times in s from its start).
    pub events: Vec<ContactEvent>,
    /// Largest Newton iteration count of any step.
    pub max_newton_iterations: usize,
    /// The true motion of the inner and the outer spool over the recording:
    /// speed series and tach pulses, for order tracking and waterfalls.
    pub spools: [SpoolTrack; 2],
}

/// One spool's true motion over the recording.
#[derive(Debug, Clone, Serialize)]
pub struct SpoolTrack {
    /// `inner` or `outer`.
    pub spool: String,
    /// True speed at each output sample (rpm); sample k at k /
    /// `sample_rate_hz` (s).
    pub speed_rpm: Vec<f64>,
    /// Once-per-revolution pulse times (s): the exact times at which the
    /// shaft angle θ(t) − θ(0) reaches 2πn, n ≥ 1, over the recording (a
    /// key at the probe at t = 0, no jitter).
    pub pulse_times_s: Vec<f64>,
    /// (θ(T) − θ(0)) / 2π: revolutions over the recording (1).
    pub revolutions: f64,
}

impl SpoolTrack {
    /// The track of `spool` in `s` at `rate` (Hz) over its recording.
    ///
    /// ```
    /// use std::path::Path;
    /// use rubsim::sim::{Scenario, output::SpoolTrack, excitation::SpoolRef};
    /// let text = "name = \"x\"\n[operating]\nratio = 1.5\n[operating.profile]\n\
    ///     kind = \"ramp\"\nfrom_rpm = 600.0\nto_rpm = 1200.0\nstart_s = 0.0\nend_s = 2.0\n\
    ///     [integration]\nduration = 2.0\noutput_rate_hz = 1000.0";
    /// let file = toml::from_str(text).unwrap();
    /// let model = rubsim::model::Model::from_toml(rubsim::cli::DEFAULT_MODEL, Path::new("m.toml")).unwrap();
    /// let s = Scenario::check(file, model, Path::new("x.toml")).unwrap();
    /// let inner = SpoolTrack::of(&s, SpoolRef::Inner, 1000.0).unwrap();
    /// // 600 → 1200 rpm over 2 s: 30 revolutions, 30 pulses (the last at T).
    /// assert!((inner.revolutions - 30.0).abs() < 1e-9);
    /// assert!((29..=30).contains(&inner.pulse_times_s.len()));
    /// // Half-way up the ramp, at t = 1 s: 900 rpm.
    /// assert!((inner.speed_rpm[1000] - 900.0).abs() < 1e-9);
    /// ```
    pub fn of(s: &Scenario, spool: SpoolRef, rate: f64) -> Result<SpoolTrack, SimError> {
        let speeds = s.speeds();
        let profile = speeds.of(spool);
        let duration = s.integration.duration;
        let samples = (duration * rate).round() as usize;
        let key = TachSpec {
            key_angle_rad: 0.0,
            jitter_s: 0.0,
        };
        let pulse_times_s = tach_pulses_from_angle(|t| profile.angle(t), duration, &key, 0)
            .map_err(|e| SimError::Tach(format!("scenario {}: {e}", s.name)))?;
        Ok(SpoolTrack {
            spool: match spool {
                SpoolRef::Inner => "inner",
                SpoolRef::Outer => "outer",
            }
            .into(),
            speed_rpm: profile.rpm_samples(rate, samples),
            pulse_times_s,
            revolutions: (profile.angle(duration) - profile.angle(0.0)) / TAU,
        })
    }
}

/// Simulates a scenario and resamples it to the output rate.
pub fn simulate(s: &Scenario) -> Result<Response, SimError> {
    simulate_in(s, &super::default_basis(s)?)
}

/// Simulates in a given basis (e.g. the full one, to check the default).
pub fn simulate_in(s: &Scenario, reduced: &ReducedSystem) -> Result<Response, SimError> {
    let rate = s.integration.output_rate_hz;
    let decimator = output_decimator(rate, StepPlan::for_scenario(s, 0.0).oversampling)?;
    let pad_samples = decimator.edge_outputs() + 1;
    let raw = super::run_reduced(s, reduced, pad_samples as f64 / rate, false)?;
    let samples = (s.integration.duration * rate).round() as usize;
    let resample = |x: &[f64]| -> Vec<f64> { window(&decimator, x, pad_samples, samples) };
    let channels = raw_channels(s, &raw)
        .map(|(name, unit, x)| Channel {
            name,
            unit: unit.to_string(),
            samples: resample(x),
        })
        .collect::<Vec<_>>();
    let force = |k: usize| Channel {
        name: format!("rub_force_{}", ["x", "y"][k]),
        unit: "N".into(),
        samples: resample(&raw.rub_force[k]),
    };
    Ok(Response {
        scenario: s.name.clone(),
        sample_rate_hz: rate,
        time_step_s: raw.plan.time_step,
        basis_modes: reduced.size(),
        basis_cutoff_hz: basis_cutoff_hz(s),
        channels,
        rub_force: [force(0), force(1)],
        events: raw.events,
        max_newton_iterations: raw.max_newton_iterations,
        spools: [
            SpoolTrack::of(s, SpoolRef::Inner, rate)?,
            SpoolTrack::of(s, SpoolRef::Outer, rate)?,
        ],
    })
}

/// The resampling filter from `oversampling × rate` down to `rate` (Hz).
pub fn output_decimator(rate: f64, oversampling: usize) -> Result<Decimator, SimError> {
    lowpass_decimator(
        rate * oversampling as f64,
        oversampling,
        PASSBAND * rate,
        0.5 * rate,
        ATTENUATION_DB,
    )
    .map_err(|e| SimError::Resampling(e.to_string()))
}

fn raw_channels<'a>(
    s: &'a Scenario,
    raw: &'a RawOutput,
) -> impl Iterator<Item = (String, &'static str, &'a [f64])> {
    s.outputs
        .iter()
        .zip(&raw.probes)
        .map(|(p, x)| (p.name(), p.unit(), x.as_slice()))
}

/// Filters and decimates, then keeps `count` samples after `skip` padding.
fn window(decimator: &Decimator, x: &[f64], skip: usize, count: usize) -> Vec<f64> {
    decimator
        .process(x)
        .into_iter()
        .skip(skip)
        .take(count)
        .collect()
}
