//! `rubsim bench`: the timings quoted in BENCHMARKS.md, as medians.

use std::fmt::Write as _;
use std::time::Instant;

use super::{DEFAULT_MODEL, emit};
use crate::fe::SystemMatrices;
use crate::modal::{Basis, Campbell, DEFAULT_BASIS, DEFAULT_BRANCHES, ReducedSystem};
use crate::model::Model;
use crate::sim::{Integrator, Scenario, StepPlan, default_basis, simulate};

/// The paper's κ = 1.6 rub case, built in so the benchmark runs anywhere.
const FIG10: &str = include_str!("../../scenarios/paper_fig10_rub_k1.6.toml");
/// The default dataset scenario, for the features benchmark's recordings.
const DEFAULT_DATASET: &str = include_str!("../../scenarios/default.toml");
use crate::units::rad_per_s_from_rpm;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which benchmark.
    #[arg(value_enum, default_value_t = Which::Modal)]
    which: Which,
    /// Repetitions per figure (the median is reported).
    #[arg(long, default_value_t = 21)]
    repeats: usize,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Which {
    /// Assembly, modal solves and the Campbell diagram of the default model.
    Modal,
    /// Rub transient of the paper's κ = 1.6 case (Fig. 10): steps per
    /// second and wall time of a 2 s recording at 25.6 kHz.
    Transient,
    /// `rubsim features` on 2 s, 25.6 kHz, 4-channel recordings of the
    /// default dataset scenario: read MCAP + extract, recordings/s.
    Features,
    /// Cost curve of the κ = 1.6 rub case: `simulate` wall time against
    /// the recorded duration (1–16 s) and against mesh refinement (×1, ×2,
    /// ×4 elements at 2 s).
    Cost,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    if a.repeats == 0 {
        anyhow::bail!("--repeats = 0: allowed: an integer ≥ 1");
    }
    match a.which {
        Which::Modal => modal(a.repeats),
        Which::Transient => transient(a.repeats),
        Which::Features => features(a.repeats),
        Which::Cost => cost(a.repeats),
    }
}

/// Median wall time of `repeats` runs of `f` (s).
fn median_seconds(repeats: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..repeats)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn modal(repeats: usize) -> anyhow::Result<()> {
    let model = Model::from_toml(DEFAULT_MODEL, std::path::Path::new("drbc.toml"))?;
    let system = SystemMatrices::assemble(&model);
    let reduced = ReducedSystem::new(&system, DEFAULT_BASIS)?;
    let full = ReducedSystem::new(&system, Basis::Full)?;
    let speed = rad_per_s_from_rpm(6000.0);
    // Each timed operation runs once here, so the timed runs cannot fail.
    reduced.modes_at(speed, 1.6, DEFAULT_BRANCHES)?;
    full.modes_at(speed, 1.6, DEFAULT_BRANCHES)?;
    let speeds: Vec<f64> = (0..100).map(|k| 15000.0 * k as f64 / 99.0).collect();
    let few = repeats.div_ceil(4).max(3);
    let rows = [
        (
            "assembly of M, K, C, G (248 DOF)",
            repeats,
            median_seconds(repeats, || {
                SystemMatrices::assemble(&model);
            }),
        ),
        (
            "reduced basis: undamped modes + projection (once per model)",
            few,
            median_seconds(few, || {
                let _ = ReducedSystem::new(&system, DEFAULT_BASIS);
            }),
        ),
        (
            "one modal solve at speed, reduced basis",
            repeats,
            median_seconds(repeats, || {
                let _ = reduced.modes_at(speed, 1.6, DEFAULT_BRANCHES);
            }),
        ),
        (
            "one modal solve at speed, full basis (496 states)",
            few,
            median_seconds(few, || {
                let _ = full.modes_at(speed, 1.6, DEFAULT_BRANCHES);
            }),
        ),
        (
            "100-speed Campbell diagram, model to critical speeds",
            few,
            median_seconds(few, || {
                let s = SystemMatrices::assemble(&model);
                let r = ReducedSystem::new(&s, DEFAULT_BASIS).expect("solved above");
                let _ = Campbell::compute(&r, &speeds, 1.6, DEFAULT_BRANCHES);
            }),
        ),
    ];
    let mut text = String::new();
    writeln!(
        text,
        "model {}: {} DOF, reduced basis {} modes (≤ {:.0} Hz), {} branches, {} threads",
        model.name,
        model.dof_count(),
        reduced.size(),
        reduced.highest_frequency_hz(),
        DEFAULT_BRANCHES,
        rayon::current_num_threads()
    )?;
    writeln!(text, "| operation | runs | median |")?;
    writeln!(text, "| --- | ---: | ---: |")?;
    for (name, runs, t) in rows {
        writeln!(text, "| {name} | {runs} | {:.3} ms |", 1e3 * t)?;
    }
    emit(&text)
}

/// The built-in κ = 1.6 rub case on the default model with every beam
/// element split into `refinement` (1: as built): its one node reference,
/// the rub's casing node (1-based; the probes follow the rub), moved with
/// the mesh.
fn fig10(refinement: usize) -> anyhow::Result<Scenario> {
    let path = std::path::Path::new("scenarios/paper_fig10_rub_k1.6.toml");
    let model = Model::from_toml(DEFAULT_MODEL, std::path::Path::new("drbc.toml"))?;
    let mut file: crate::sim::scenario::ScenarioFile = crate::input::parse_toml(FIG10, path)?;
    if let Some(rub) = file.rub.as_mut() {
        rub.casing_node = model.refined_node(rub.casing_node - 1, refinement) + 1;
    }
    Ok(Scenario::check(file, model.refined(refinement), path)?)
}

fn transient(repeats: usize) -> anyhow::Result<()> {
    let mut scenario = fig10(1)?;
    scenario.integration.duration = 2.0;
    let system = SystemMatrices::assemble(&scenario.model);
    let mut text = String::new();
    let few = repeats.div_ceil(4).max(3);
    writeln!(
        text,
        "scenario {}: 2 s recorded after {} s settling, output {} Hz",
        scenario.name, scenario.integration.settle, scenario.integration.output_rate_hz
    )?;
    writeln!(
        text,
        "| basis | modes | Δt | steps | median run | steps/s |"
    )?;
    writeln!(text, "| --- | ---: | ---: | ---: | ---: | ---: |")?;
    for (label, reduced, runs) in [
        (
            "default (modes ≤ 1.2 × output Nyquist + attachment modes)",
            default_basis(&scenario)?,
            repeats.min(7),
        ),
        ("full order", ReducedSystem::new(&system, Basis::Full)?, 1),
    ] {
        let plan = StepPlan::for_scenario(&scenario, 0.0);
        let integrator = Integrator::new(&scenario, &reduced, plan);
        let t = median_seconds(runs, || {
            integrator
                .run(0.0, false)
                .expect("the benchmark scenario runs");
        });
        writeln!(
            text,
            "| {label} | {} | {:.3} µs | {} | {:.3} s | {:.0} |",
            reduced.size(),
            1e6 * plan.time_step,
            plan.steps,
            t,
            plan.steps as f64 / t
        )?;
    }
    let wall = median_seconds(few, || {
        simulate(&scenario).expect("the benchmark scenario runs");
    });
    writeln!(
        text,
        "wall time of `simulate` (model to resampled 2 s recording, one thread): {wall:.3} s (median of {few})"
    )?;
    emit(&text)
}

/// `simulate` of the built-in κ = 1.6 rub case (its 1 s settling kept)
/// for recordings of 1–16 s, then at 2 s on meshes refined ×1, ×2, ×4:
/// median wall time and its share per recorded second, which stays flat
/// where the cost grows linearly.
fn cost(repeats: usize) -> anyhow::Result<()> {
    let base = fig10(1)?;
    let runs = repeats.min(5);
    let mut text = String::new();
    writeln!(
        text,
        "scenario {}: {} s settling, output {} Hz; median of {runs} runs, one thread",
        base.name, base.integration.settle, base.integration.output_rate_hz
    )?;
    writeln!(
        text,
        "| recorded | mesh | DOF | basis | wall | per recorded second |"
    )?;
    writeln!(text, "| ---: | ---: | ---: | ---: | ---: | ---: |")?;
    let cases =
        ([1.0, 2.0, 4.0, 8.0, 16.0].map(|d| (d, 1)).into_iter()).chain([(2.0, 2), (2.0, 4)]);
    for (duration, refinement) in cases {
        let mut s = fig10(refinement)?;
        s.integration.duration = duration;
        let basis = default_basis(&s)?.size();
        let t = median_seconds(runs, || {
            simulate(&s).expect("the benchmark scenario runs");
        });
        writeln!(
            text,
            "| {duration} s | × {refinement} | {} | {basis} | {t:.3} s | {:.3} s |",
            s.model.dof_count(),
            t / duration
        )?;
    }
    emit(&text)
}

/// Copies of each simulated recording in the features benchmark's folder:
/// enough files to keep 2 workers busy.
const FEATURE_COPIES: usize = 16;

/// Simulates a healthy and a rub draw of the built-in default dataset
/// scenario, copies each [`FEATURE_COPIES`] times into a scratch folder and
/// times the `rubsim features` table on 1 and 2 threads.
fn features(repeats: usize) -> anyhow::Result<()> {
    use crate::dataset::{Class, DatasetScenario, Layout, draw, record_to};
    use crate::features::Settings;
    use crate::record::truth_path;
    let dir = std::env::temp_dir().join(format!("rubsim-bench-features-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let scenario_path = dir.join("default.toml");
    std::fs::write(&scenario_path, DEFAULT_DATASET)?;
    let scenario = DatasetScenario::load(&scenario_path)?;
    let rub = (0..1000)
        .find(|&i| draw(&scenario, i).is_ok_and(|d| d.class != Class::Healthy))
        .ok_or_else(|| anyhow::anyhow!("no rub draw in the first 1000"))?;
    let mut files = Vec::new();
    for index in [0, rub] {
        let source = dir.join(format!("source_{index}.mcap"));
        record_to(
            &scenario,
            index,
            &source,
            Layout::Split,
            &Default::default(),
        )?;
        for copy in 0..FEATURE_COPIES {
            let path = dir.join(format!("r{index:04}_{copy:02}.mcap"));
            std::fs::copy(&source, &path)?;
            std::fs::copy(truth_path(&source), truth_path(&path))?;
            files.push(path);
        }
        std::fs::remove_file(truth_path(&source))?;
        std::fs::remove_file(&source)?;
    }
    files.sort();
    let settings = Settings::for_recordings();
    let table = super::features::table(&files, None, &settings)?;
    let per_recording = table.len() / files.len() * table[0].features.len();
    let mut text = String::new();
    writeln!(
        text,
        "{} recordings (indices 0 and {rub} of the default dataset scenario, {} copies each): \
         {} channels, {} features per channel, {per_recording} per recording",
        files.len(),
        FEATURE_COPIES,
        table.len() / files.len(),
        table[0].features.len()
    )?;
    writeln!(
        text,
        "| threads | runs | median per batch | per recording | recordings/s |"
    )?;
    writeln!(text, "| ---: | ---: | ---: | ---: | ---: |")?;
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let t = median_seconds(repeats, || {
            pool.install(|| super::features::table(&files, None, &settings))
                .expect("the benchmark recordings extract");
        });
        writeln!(
            text,
            "| {threads} | {repeats} | {:.3} s | {:.2} ms | {:.0} |",
            t,
            1e3 * t / files.len() as f64,
            files.len() as f64 / t
        )?;
    }
    let read = median_seconds(repeats, || {
        for f in &files {
            crate::record::read_signals(f, crate::record::Signals::Measured)
                .expect("the benchmark recordings read");
        }
    });
    writeln!(
        text,
        "of which reading the MCAP files alone (1 thread): {:.2} ms per recording",
        1e3 * read / files.len() as f64
    )?;
    std::fs::remove_dir_all(&dir)?;
    emit(&text)
}
