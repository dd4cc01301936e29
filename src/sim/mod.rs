//! The forced, nonlinear response of a model under unbalance and rub:
//! scenario files, the implicit modal Newmark integrator, steady-state
//! start and contact events.

pub mod background;
mod contact_modes;
pub mod events;
pub mod excitation;
pub mod integrator;
pub mod linear;
pub mod looseness;
pub mod output;
pub mod propagate;
pub mod psd;
pub mod scenario;
pub mod scheme;
pub mod speed;
pub mod transient;

pub use events::ContactEvent;
pub use integrator::{Integrator, RawOutput, StepPlan};
pub use output::{Channel, Response, SpoolTrack, simulate, simulate_in};
pub use scenario::Scenario;

/// Why a run produced no data.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The state stopped being finite or physically bounded.
    #[error(
        "scenario {scenario}: numerical blow-up at t = {time_s:.6} s ({detail}); nothing was written"
    )]
    BlowUp {
        /// Scenario name.
        scenario: String,
        /// Simulated time (s).
        time_s: f64,
        /// What went out of bounds.
        detail: String,
    },
    /// The rub response grows: a self-excited vibration, not a steady state.
    #[error(
        "scenario {scenario}: the rub response is growing (RMS of an output over the last quarter of the recording {growth:.3} × the first, limit integration.max_rms_growth = {limit}): a friction-driven self-excited vibration, not a steady state; nothing was written"
    )]
    SelfExcited {
        /// Scenario name.
        scenario: String,
        /// Largest RMS ratio of any output, last quarter over first (1).
        growth: f64,
        /// The allowed ratio (1).
        limit: f64,
    },
    /// The tach pulses of a spool could not be derived from its angle.
    #[error("tach pulses: {0}")]
    Tach(String),
    /// The resampling filter could not be built for the output rate.
    #[error("resampling to the output rate: {0}")]
    Resampling(String),
    /// A modal decomposition the run needs failed (the basis, or the
    /// linear response), named with the scenario and model.
    #[error("{0}")]
    Modal(String),
    /// The implicit contact solve failed.
    #[error(
        "scenario {scenario}: the contact Newton iteration did not converge at t = {time_s:.6} s; try a smaller time step"
    )]
    NoConvergence {
        /// Scenario name.
        scenario: String,
        /// Simulated time (s).
        time_s: f64,
    },
}

use crate::fe::SystemMatrices;
use crate::modal::{Basis, ReducedSystem};
use crate::model::DOF_PER_NODE;

/// Basis cutoff unless the scenario sets one: 1.2 × the output Nyquist
/// frequency, so every mode that shapes the written band is retained.
pub fn basis_cutoff_hz(s: &Scenario) -> f64 {
    s.integration
        .basis_cutoff_hz
        .unwrap_or(0.6 * s.integration.output_rate_hz)
}

/// Runs a scenario at the internal rate; `pad` (s) is kept before and
/// after the recording for the resampling filter.
pub fn run_raw(s: &Scenario, pad: f64, track_energy: bool) -> Result<RawOutput, SimError> {
    run_reduced(s, &default_basis(s)?, pad, track_energy)
}

/// The default simulation basis: undamped modes up to [`basis_cutoff_hz`],
/// plus attachment modes at the x and y DOF of every node a force acts on
/// (rub, unbalance, tones, background), so the static compliance where
/// forces act is exact.
pub fn default_basis(s: &Scenario) -> Result<ReducedSystem, SimError> {
    let system = SystemMatrices::assemble(&s.model);
    let nodes = (s.rub.iter())
        .flat_map(|r| [r.rotor_node, r.casing_node])
        .chain(s.unbalance.iter().map(|u| u.node))
        .chain(s.tones.iter().map(|t| t.node))
        .chain(s.background.iter().map(|b| b.node))
        .chain(s.transients.iter().flat_map(|t| t.nodes()))
        .chain(s.loose_mounts.iter().map(|m| m.node));
    let mut dofs: Vec<usize> = nodes
        .flat_map(|n| [DOF_PER_NODE * n, DOF_PER_NODE * n + 1])
        .collect();
    dofs.sort_unstable();
    dofs.dedup();
    ReducedSystem::with_attachments(&system, Basis::Cutoff(basis_cutoff_hz(s)), &dofs).map_err(
        |e| {
            SimError::Modal(format!(
                "scenario {}: model {}: modal analysis failed: {e}",
                s.name, s.model.name
            ))
        },
    )
}

/// Runs a scenario in a given reduced basis (e.g. the full one, to check
/// the default truncation).
pub fn run_reduced(
    s: &Scenario,
    reduced: &ReducedSystem,
    pad: f64,
    track_energy: bool,
) -> Result<RawOutput, SimError> {
    let plan = StepPlan::for_scenario(s, pad);
    Integrator::new(s, reduced, plan).run(-pad, track_energy)
}
