//! Many recordings of a dataset scenario into one directory, in parallel,
//! resumable: files already there are re-verified by reading them (CRC
//! checks, index) and kept; missing ones are drawn and written. Every file
//! depends only on (scenario, index), so the result is the same whatever
//! the thread count, the sharding or the interruptions.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, bail};
use rayon::prelude::*;

use super::info::{DatasetInfo, Identity, Shard};
use super::manifest::Row;
use super::outdir::{file_name, finish, prepare};
use super::recorder::record_to;
use super::scenario::DatasetScenario;
use super::split::{Split, SplitRule, assign};

/// What to generate and where.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Dataset directory.
    pub out: PathBuf,
    /// Recordings in the whole dataset (indices 0..count).
    pub count: u64,
    /// Worker threads.
    pub jobs: usize,
    /// Only this shard's indices; absent: all.
    pub shard: Option<Shard>,
    /// Split rule.
    pub split: SplitRule,
}

/// How a run ended.
#[derive(Debug)]
pub enum Outcome {
    /// Every recording is present; the manifest is written.
    Complete {
        /// The final description.
        info: Box<DatasetInfo>,
        /// Files kept from an earlier run.
        kept: u64,
    },
    /// `stop` was raised: `done` of `total` files exist, no manifest yet.
    Interrupted {
        /// Files present.
        done: u64,
        /// Files of the plan.
        total: u64,
    },
}

/// The indices of the plan, ascending.
pub fn indices(plan: &Plan) -> Vec<u64> {
    (0..plan.count)
        .filter(|&i| plan.shard.is_none_or(|s| s.holds(i)))
        .collect()
}

/// Runs the plan. `started(total, kept)` is called once the existing files
/// are checked, `done()` after each new file; raising `stop` makes the
/// workers finish the file in hand and start no other.
pub fn generate(
    d: &DatasetScenario,
    plan: &Plan,
    stop: &AtomicBool,
    started: impl FnOnce(u64, u64),
    done: &(dyn Fn() + Sync),
) -> anyhow::Result<Outcome> {
    if plan.jobs == 0 {
        bail!("--jobs 0: allowed: 1 or more worker threads");
    }
    let identity = Identity::new(d, plan.count, plan.shard, plan.split)?;
    let base = DatasetInfo::new(d, identity)?;
    let _lock = prepare(&plan.out, &base, "rubsim generate")?;
    let splits = assign(d, plan.split, plan.count)?;
    let split_of = |index: u64| splits[(index / d.file.recordings_per_build) as usize];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.jobs)
        .build()?;
    let all = indices(plan);
    let existing: Vec<(u64, Option<Row>)> = pool.install(|| {
        all.par_iter()
            .map(|&i| (i, verified(&plan.out, d, i, split_of(i))))
            .collect()
    });
    let mut rows: Vec<Row> = existing.iter().filter_map(|(_, r)| r.clone()).collect();
    let todo: Vec<u64> = existing
        .iter()
        .filter(|(_, r)| r.is_none())
        .map(|(i, _)| *i)
        .collect();
    let kept = rows.len() as u64;
    started(all.len() as u64, kept);
    let failed = AtomicBool::new(false);
    let new: Vec<anyhow::Result<Option<Row>>> = pool.install(|| {
        todo.par_iter()
            .map(|&i| {
                if stop.load(Ordering::SeqCst) || failed.load(Ordering::SeqCst) {
                    return Ok(None);
                }
                let row = write_one(&plan.out, d, i, split_of(i));
                failed.fetch_or(row.is_err(), Ordering::SeqCst);
                done();
                row.map(Some)
            })
            .collect()
    });
    for r in new {
        rows.extend(r?);
    }
    if (rows.len() as u64) < all.len() as u64 {
        return Ok(Outcome::Interrupted {
            done: rows.len() as u64,
            total: all.len() as u64,
        });
    }
    let info = finish(&plan.out, &base, &mut rows)?;
    Ok(Outcome::Complete {
        info: Box::new(info),
        kept,
    })
}

/// The row of an existing file of recording `index`, if it reads back
/// whole (chunk CRCs) and is that recording of this dataset.
fn verified(out: &Path, d: &DatasetScenario, index: u64, split: Split) -> Option<Row> {
    let name = file_name(index);
    let path = out.join(&name);
    let rec = crate::record::read(&path).ok()?;
    let bytes = std::fs::read(&path).ok()?;
    let row = Row::new(&rec, &name, d.file.seed, split, &bytes).ok()?;
    (row.index == index).then_some(row)
}

/// Draws, simulates and writes recording `index`; its manifest row.
fn write_one(out: &Path, d: &DatasetScenario, index: u64, split: Split) -> anyhow::Result<Row> {
    let name = file_name(index);
    let path = out.join(&name);
    let rec = record_to(d, index, &path).with_context(|| format!("recording {index}"))?;
    let bytes =
        std::fs::read(&path).with_context(|| format!("{}: cannot read back", path.display()))?;
    Row::new(&rec, &name, d.file.seed, split, &bytes)
}
