//! The paper's Section 3 cases as scenarios: the repository's
//! `scenarios/paper_fig*.toml` files, built into the binary so that
//! `rubsim reproduce` runs from any folder, each with the probes its
//! figures need and the edits a claim asks for (another e1, a start from
//! rest, the inner rotor's damping doubled).

use std::path::Path;

use crate::model::Model;
use crate::sim::scenario::{Direction, InitialState, ProbeSpec, Quantity, ScenarioFile};
use crate::sim::{Response, Scenario, SimError, simulate};

/// Fig. 9: healthy, κ = 1.6.
pub const FIG09: &str = include_str!("../../scenarios/paper_fig09_healthy_k1.6.toml");
/// Figs. 10–12: rub, κ = 1.6, kc = 4e7 N/m^1.5, e1 = 0.2 mm.
pub const FIG10: &str = include_str!("../../scenarios/paper_fig10_rub_k1.6.toml");
/// Fig. 13: healthy, κ = 1.1.
pub const FIG13: &str = include_str!("../../scenarios/paper_fig13_healthy_k1.1.toml");
/// Figs. 14–15: rub, κ = 1.1.
pub const FIG14: &str = include_str!("../../scenarios/paper_fig14_rub_k1.1.toml");
/// Fig. 17: kc = 5e6, 2e7, 2e8 N/m^1.5 at e1 = 0.1 mm.
pub const FIG17: [(&str, &str); 3] = [
    (
        "5e6",
        include_str!("../../scenarios/paper_fig17_kc_5e6.toml"),
    ),
    (
        "2e7",
        include_str!("../../scenarios/paper_fig17_kc_2e7.toml"),
    ),
    (
        "2e8",
        include_str!("../../scenarios/paper_fig17_kc_2e8.toml"),
    ),
];

/// The casing nodes compared in Fig. 12 (the paper does not list them):
/// the bearing nodes 42 (bearing 1, to the inner rotor), 50 (bearing 2),
/// 62 (bearing 4) and the mount nodes 44 and 60.
pub const FIG12_NODES: [usize; 5] = [42, 44, 50, 60, 62];

/// Factor on the inner rotor's Rayleigh damping that makes Fig. 17(c)
/// (kc = 2e8 N/m^1.5, μ = 0.3) computable (docs/model.md, `damping_scale`).
pub const INNER_DAMPING_SCALE: f64 = 2.0;

/// x and y of `quantity` at `node`.
pub fn xy(node: usize, quantity: Quantity) -> [ProbeSpec; 2] {
    [Direction::X, Direction::Y].map(|direction| ProbeSpec {
        node,
        direction,
        quantity,
    })
}

/// The probes of Figs. 9, 10, 13, 14: acceleration and displacement, x
/// and y, of disk 1 (node 4) and of the casing at the rub (node 44).
pub fn rotor_and_casing() -> Vec<ProbeSpec> {
    [4, 44]
        .iter()
        .flat_map(|&n| {
            xy(n, Quantity::Acceleration)
                .into_iter()
                .chain(xy(n, Quantity::Displacement))
        })
        .collect()
}

/// A scenario from the built-in text, with `edit` applied to the parsed
/// file; the built-in DRBC model.
pub fn scenario(text: &str, edit: impl FnOnce(&mut ScenarioFile)) -> anyhow::Result<Scenario> {
    let mut file: ScenarioFile = toml::from_str(text)?;
    edit(&mut file);
    let model = Model::from_toml(
        crate::cli::DEFAULT_MODEL,
        Path::new("scenarios/models/drbc.toml (built in)"),
    )?;
    let name = format!("{} (built in)", file.name);
    Ok(Scenario::check(file, model, Path::new(&name))?)
}

/// Starts the run at rest, recording from t = 0 for `duration` s: the
/// lightly damped modes ring down at their damped natural frequencies.
pub fn from_rest(file: &mut ScenarioFile, duration: f64) {
    file.name = format!("{}_from_rest", file.name);
    file.integration.initial_state = InitialState::Rest;
    file.integration.settle = 0.0;
    file.integration.duration = duration;
}

/// Multiplies the Rayleigh damping of the component `name` by `factor`.
pub fn scale_damping(s: &mut Scenario, name: &str, factor: f64) -> anyhow::Result<()> {
    let c = (s.model.components.iter_mut())
        .find(|c| c.name == name)
        .ok_or_else(|| anyhow::anyhow!("the built-in model has no component {name}"))?;
    c.damping_scale *= factor;
    Ok(())
}

/// A run, or the time at which it blew up (s): a blow-up is a result
/// the report states, not an error.
pub enum Outcome {
    /// The run completed.
    Done(Box<Response>),
    /// The state diverged at this simulated time (s, from the recording's
    /// start; negative while settling).
    BlowUp(f64),
}

/// Simulates `s`; a numerical blow-up is an [`Outcome`], any other
/// failure an error.
pub fn run(s: &Scenario) -> anyhow::Result<Outcome> {
    match simulate(s) {
        Ok(r) => Ok(Outcome::Done(Box::new(r))),
        Err(SimError::BlowUp { time_s, .. }) => Ok(Outcome::BlowUp(time_s)),
        Err(e) => Err(e.into()),
    }
}

/// Simulates `s`, which must complete.
pub fn run_ok(s: &Scenario) -> anyhow::Result<Response> {
    Ok(simulate(s)?)
}
