//! `rubsim generate` (a dataset directory, in parallel, resumable,
//! shardable) and `rubsim merge` (shard directories → one dataset).

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::bail;
use indicatif::{ProgressBar, ProgressStyle};

use super::emit;
use crate::dataset::generate::{Outcome, Plan, generate};
use crate::dataset::info::{DatasetInfo, Shard};
use crate::dataset::merge::merge;
use crate::dataset::split::{SplitBy, SplitRatios, SplitRule};
use crate::dataset::{DatasetScenario, Layout};

#[derive(Debug, clap::Args)]
pub struct GenerateArgs {
    /// Dataset scenario file (TOML).
    scenario: PathBuf,
    /// Dataset directory (created; an existing one of the same dataset is
    /// resumed).
    #[arg(long)]
    out: PathBuf,
    /// Recordings in the whole dataset (indices 0..N).
    #[arg(long, default_value_t = 100, value_parser = super::values::recordings)]
    count: u64,
    /// Worker threads (one recording each at a time).
    #[arg(long, default_value_t = default_jobs(), value_parser = super::values::jobs)]
    jobs: usize,
    /// Only shard I of N (0-based): the indices with index % N == I.
    #[arg(long)]
    shard: Option<Shard>,
    /// Fractions of builds for train,validation,test.
    #[arg(long, default_value = "0.7,0.15,0.15")]
    split_ratios: SplitRatios,
    /// Split by build (random groups) or by inner-spool speed (condition
    /// shift: slowest builds train, fastest test).
    #[arg(long, value_enum, default_value_t = SplitBy::Build)]
    split_by: SplitBy,
    /// Store each recording as one file with its truth and label, instead
    /// of a measured file (whose size never tells the class) and a truth
    /// sidecar.
    #[arg(long)]
    with_truth: bool,
}

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Merged dataset directory (created).
    out: PathBuf,
    /// Complete shard directories.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
}

fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

pub fn generate_cmd(a: GenerateArgs) -> anyhow::Result<()> {
    let scenario = DatasetScenario::load(&a.scenario)?;
    let plan = Plan {
        out: a.out,
        count: a.count,
        jobs: a.jobs,
        shard: a.shard,
        split: SplitRule {
            by: a.split_by,
            ratios: a.split_ratios,
        },
        layout: if a.with_truth {
            Layout::WithTruth
        } else {
            Layout::Split
        },
    };
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst))?;
    let bar = ProgressBar::hidden();
    let started = |total: u64, kept: u64| {
        bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:40} {pos}/{len} recordings  {per_sec}  ETA {eta}  {msg}",
            )
            .expect("valid template"),
        );
        bar.set_length(total);
        bar.set_position(kept);
        bar.reset_eta();
    };
    let outcome = generate(&scenario, &plan, &stop, started, &|| bar.inc(1))?;
    bar.finish_and_clear();
    match outcome {
        Outcome::Complete {
            info,
            kept,
            replaced,
        } => emit(&report(&info, kept, replaced, &plan.out)),
        Outcome::Interrupted { done, total } => bail!(
            "interrupted: {done} of {total} recordings are in {}; run the same command again to \
             resume (finished files are kept)",
            plan.out.display()
        ),
    }
}

pub fn merge_cmd(a: MergeArgs) -> anyhow::Result<()> {
    let info = merge(&a.out, &a.dirs)?;
    emit(&report(&info, 0, 0, &a.out))
}

/// One line per split: recordings, builds and classes.
fn report(info: &DatasetInfo, kept: u64, replaced: u64, out: &std::path::Path) -> String {
    let mut t = format!(
        "{}: {} recordings in {} ({} kept from an earlier run{})\n",
        info.identity.name,
        info.recordings,
        out.display(),
        kept,
        if replaced > 0 {
            format!(
                "; {replaced} found there were another dataset's, damaged or changed since the \
                 manifest, and were written anew"
            )
        } else {
            String::new()
        }
    );
    for (split, classes) in &info.classes_per_split {
        let builds = info.builds_per_split.get(split).copied().unwrap_or(0);
        let list: Vec<String> = classes.iter().map(|(c, n)| format!("{c} {n}")).collect();
        t.push_str(&format!(
            "  {split:<10} {:>6} recordings {builds:>5} builds: {}\n",
            info.splits[split],
            list.join(", ")
        ));
    }
    t
}
