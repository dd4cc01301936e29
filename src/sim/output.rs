//! From the internal grid to the output rate: every signal is low-pass
//! filtered (flat to 0.4 f_out, ≥ 100 dB down from the output Nyquist
//! frequency f_out/2) and decimated by the integer oversampling, so nothing
//! above the output Nyquist frequency folds back. Output sample k is the
//! filtered signal at t = k / f_out exactly (the linear-phase filter is
//! applied centred), over the recording 0 ≤ t < duration.

use serde::Serialize;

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
