//! `rubsim modes`: the modes at one speed, as a table or JSON.

use serde::Serialize;

use std::fmt::Write as _;

use super::{ModelArg, emit, load_model, modal, values};
use crate::fe::SystemMatrices;
use crate::modal::{Basis, Mode, ReducedSystem, Whirl};
use crate::units::rad_per_s_from_rpm;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelArg,
    /// Inner-spool speed Ω1 (rpm).
    #[arg(long, default_value_t = 0.0, value_parser = values::rpm)]
    speed: f64,
    /// Speed ratio κ = Ω2/Ω1.
    #[arg(long, default_value_t = 1.6, value_parser = values::ratio)]
    ratio: f64,
    /// Number of modes to list.
    #[arg(long, default_value_t = 10, value_parser = values::listed)]
    count: usize,
    /// Solve in the full basis instead of the reduced one.
    #[arg(long)]
    full: bool,
    /// Print JSON (with mode shapes) instead of a table.
    #[arg(long)]
    json: bool,
}

/// One mode as written in JSON; the shape lists every DOF in the order
/// node 1 [x, y, θa, θb], node 2 …, translations relative, rotations in 1/m.
#[derive(Serialize)]
struct ModeRecord {
    index: usize,
    frequency_hz: f64,
    damping_ratio: f64,
    whirl: Whirl,
    forward_fraction: f64,
    shape_re: Vec<f64>,
    shape_im: Vec<f64>,
}

#[derive(Serialize)]
struct Report {
    model: String,
    speed_rpm: f64,
    ratio: f64,
    basis_modes: usize,
    modes: Vec<ModeRecord>,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let mut text = String::new();
    let model = load_model(a.model.model.as_deref())?;
    let system = SystemMatrices::assemble(&model);
    let basis = if a.full {
        Basis::Full
    } else {
        crate::modal::DEFAULT_BASIS
    };
    let reduced = modal(&model, ReducedSystem::new(&system, basis))?;
    let modes = modal(
        &model,
        reduced.modes_at(rad_per_s_from_rpm(a.speed), a.ratio, a.count),
    )?;
    if a.json {
        let report = Report {
            model: model.name.clone(),
            speed_rpm: a.speed,
            ratio: a.ratio,
            basis_modes: reduced.size(),
            modes: modes
                .iter()
                .enumerate()
                .map(|(i, m)| record(i, m))
                .collect(),
        };
        writeln!(text, "{}", serde_json::to_string_pretty(&report)?)?;
    } else {
        writeln!(
            text,
            "model {}: {} DOF, {} basis modes, Ω1 = {} rpm, κ = {}",
            model.name,
            model.dof_count(),
            reduced.size(),
            a.speed,
            a.ratio
        )?;
        writeln!(
            text,
            "{:>4} {:>12} {:>10} {:>9} {:>8}",
            "mode", "freq (Hz)", "zeta (%)", "whirl", "fwd"
        )?;
        for (i, m) in modes.iter().enumerate() {
            writeln!(
                text,
                "{:>4} {:>12.4} {:>10.4} {:>9} {:>8.3}",
                i + 1,
                m.frequency_hz,
                100.0 * m.damping_ratio,
                format!("{:?}", m.whirl).to_lowercase(),
                m.forward_fraction
            )?;
        }
    }
    emit(&text)
}

fn record(index: usize, m: &Mode) -> ModeRecord {
    ModeRecord {
        index: index + 1,
        frequency_hz: m.frequency_hz,
        damping_ratio: m.damping_ratio,
        whirl: m.whirl,
        forward_fraction: m.forward_fraction,
        shape_re: m.shape.iter().map(|v| v.re).collect(),
        shape_im: m.shape.iter().map(|v| v.im).collect(),
    }
}
