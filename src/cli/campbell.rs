//! `rubsim campbell`: Campbell diagram, critical speeds, plot and JSON.

use std::path::PathBuf;

use std::fmt::Write as _;

use super::{ModelArg, emit, load_model, modal, values};
use crate::fe::SystemMatrices;
use crate::modal::{Basis, Campbell, DEFAULT_BASIS, DEFAULT_BRANCHES, ReducedSystem};
use crate::plot::{CampbellFigure, format_of, save};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelArg,
    /// Lowest inner-spool speed (rpm).
    #[arg(long, default_value_t = 0.0, value_parser = values::rpm)]
    from: f64,
    /// Highest inner-spool speed (rpm).
    #[arg(long, default_value_t = 15000.0, value_parser = values::rpm)]
    to: f64,
    /// Number of speeds, both ends included.
    #[arg(long, default_value_t = 100, value_parser = values::campbell_speeds)]
    steps: usize,
    /// Speed ratio κ = Ω2/Ω1.
    #[arg(long, default_value_t = 1.6, value_parser = values::ratio)]
    ratio: f64,
    /// Number of branches (lowest modes at the first speed) to follow.
    #[arg(long, default_value_t = DEFAULT_BRANCHES, value_parser = values::listed)]
    branches: usize,
    /// Solve in the full basis instead of the reduced one.
    #[arg(long)]
    full: bool,
    /// Plot file, `.png` or `.svg`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the diagram as JSON instead of the critical-speed table.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let mut text = String::new();
    if a.to <= a.from {
        anyhow::bail!(
            "--to = {}: allowed: a speed above --from = {} (rpm)",
            a.to,
            a.from
        );
    }
    if let Some(out) = &a.out {
        format_of(out)?;
        crate::atomic::check_target(out)?;
    }
    let model = load_model(a.model.model.as_deref())?;
    let system = SystemMatrices::assemble(&model);
    let basis = if a.full { Basis::Full } else { DEFAULT_BASIS };
    let reduced = modal(&model, ReducedSystem::new(&system, basis))?;
    let speeds: Vec<f64> = (0..a.steps)
        .map(|k| a.from + (a.to - a.from) * k as f64 / (a.steps - 1) as f64)
        .collect();
    let campbell = modal(
        &model,
        Campbell::compute(&reduced, &speeds, a.ratio, a.branches),
    )?;
    if let Some(out) = &a.out {
        let figure = CampbellFigure {
            campbell: &campbell,
            title: model.name.clone(),
        };
        save(out, &figure)?;
    }
    if a.json {
        writeln!(text, "{}", serde_json::to_string_pretty(&campbell)?)?;
    } else {
        writeln!(
            text,
            "model {}: κ = {}, {} speeds {}–{} rpm, {} basis modes (≤ {:.0} Hz)",
            model.name,
            a.ratio,
            a.steps,
            a.from,
            a.to,
            reduced.size(),
            reduced.highest_frequency_hz()
        )?;
        writeln!(
            text,
            "{:>12} {:>12} {:>10} {:>7} {:>9}",
            "speed (rpm)", "freq (Hz)", "line", "branch", "whirl"
        )?;
        for k in &campbell.critical_speeds {
            writeln!(
                text,
                "{:>12.1} {:>12.3} {:>10} {:>7} {:>9}",
                k.speed_rpm,
                k.frequency_hz,
                serde_json::to_value(k.excitation)?.as_str().unwrap_or(""),
                k.branch + 1,
                serde_json::to_value(k.whirl)?.as_str().unwrap_or("")
            )?;
        }
        if let Some(out) = &a.out {
            writeln!(text, "plot: {}", out.display())?;
        }
    }
    emit(&text)
}
