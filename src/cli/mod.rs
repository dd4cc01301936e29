//! The `rubsim` command line: one module per subcommand.

mod bench;
mod campbell;
mod features;
mod generate;
mod inspect;
mod modes;
mod record;
mod reproduce;
mod simulate;
mod values;
mod waterfall;

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand};

use crate::model::Model;

/// The default DRBC model, built in so the binary works from any folder.
pub const DEFAULT_MODEL: &str = include_str!("../../scenarios/models/drbc.toml");

/// Synthetic blade-casing rub vibration data from the DRBC model.
#[derive(Debug, Parser)]
#[command(name = "rubsim", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Damped natural frequencies, damping ratios and whirl at one speed.
    Modes(modes::Args),
    /// Campbell diagram over a speed range, with critical speeds.
    Campbell(campbell::Args),
    /// Simulate one scenario: plots and a JSON summary of spectral peaks.
    Simulate(simulate::Args),
    /// One draw of a dataset scenario as a labelled MCAP recording.
    Record(record::RecordArgs),
    /// Label, topics, chunks and strongest lines of a recording (text or JSON).
    Inspect(inspect::Args),
    /// Feature table (CSV + column JSON) of a recording or a folder of them.
    Features(features::Args),
    /// Waterfall and order-tracked map of one accelerometer (PNG or SVG).
    Waterfall(waterfall::Args),
    /// Many recordings of a dataset scenario: parallel, resumable, sharded.
    Generate(generate::GenerateArgs),
    /// Joins complete shard directories into one dataset directory.
    Merge(generate::MergeArgs),
    /// Timing benchmarks (figures for BENCHMARKS.md).
    Bench(bench::Args),
    /// Every case of the paper's Section 3: report.md, numbers.json, figures.
    Reproduce(reproduce::Args),
}

impl Cli {
    /// Runs the chosen subcommand.
    pub fn run(self) -> anyhow::Result<()> {
        match self.command {
            Command::Modes(a) => modes::run(a),
            Command::Campbell(a) => campbell::run(a),
            Command::Simulate(a) => simulate::run(a),
            Command::Record(a) => record::record(a),
            Command::Inspect(a) => inspect::run(a),
            Command::Features(a) => features::run(a),
            Command::Waterfall(a) => waterfall::run(a),
            Command::Generate(a) => generate::generate_cmd(a),
            Command::Merge(a) => generate::merge_cmd(a),
            Command::Bench(a) => bench::run(a),
            Command::Reproduce(a) => reproduce::run(a),
        }
    }
}

/// Loads the named model file, or the built-in default model.
fn load_model(path: Option<&Path>) -> anyhow::Result<Model> {
    Ok(match path {
        Some(p) => Model::load(p)?,
        None => Model::from_toml(
            DEFAULT_MODEL,
            Path::new("scenarios/models/drbc.toml (built in)"),
        )?,
    })
}

/// A modal result, or an error naming the model and its file.
fn modal<T>(model: &Model, result: Result<T, crate::modal::ModalError>) -> anyhow::Result<T> {
    result.map_err(|e| {
        anyhow::anyhow!(
            "{}: model {}: modal analysis failed: {e}",
            model.file.display(),
            model.name
        )
    })
}

/// Model-file argument shared by the modal subcommands.
#[derive(Debug, clap::Args)]
struct ModelArg {
    /// Model file (TOML); default: the built-in DRBC model.
    model: Option<PathBuf>,
}

/// Writes command output to stdout; a closed pipe (`rubsim … | head`) ends
/// the output quietly instead of panicking.
fn emit(text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}
