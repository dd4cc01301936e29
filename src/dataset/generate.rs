//! Many recordings of a dataset scenario into one directory, in parallel,
//! resumable: recordings already there are re-verified by reading them
//! (CRC checks; the seed, scenario, version and index they record; the
//! earlier manifest's checksums) and kept; missing or foreign ones are
//! drawn and written. Every file
//! depends only on (scenario, index), so the result is the same whatever
//! the thread count, the sharding or the interruptions.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, bail};
use rayon::prelude::*;

use super::info::{DatasetInfo, Identity, Shard};
use super::manifest::{FileEntry, Row};
use super::outdir::{file_name, finish, prepare};
use super::recorder::{Layout, record_to};
use super::scenario::DatasetScenario;
use super::split::{Split, SplitRule, assign};
use crate::record::WriteOptions;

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
    /// How each recording is stored.
    pub layout: Layout,
}

/// How a run ended.
#[derive(Debug)]
pub enum Outcome {
    /// Every recording is present; the manifest is written.
    Complete {
        /// The final description.
        info: Box<DatasetInfo>,
        /// Recordings kept from an earlier run.
        kept: u64,
        /// Recordings found in the folder but not kept (another dataset's,
        /// damaged, or differing from the earlier manifest): written anew.
        replaced: u64,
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
    let identity = Identity::new(d, plan.count, plan.shard, plan.split, plan.layout)?;
    let scenario_hash = identity.scenario_sha256.clone();
    let base = DatasetInfo::new(d, identity)?;
    let _lock = prepare(&plan.out, &base, "rubsim generate")?;
    let earlier = earlier_rows(&plan.out);
    let splits = assign(d, plan.split, plan.count)?;
    let split_of = |index: u64| splits[(index / d.file.recordings_per_build) as usize];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.jobs)
        .build()?;
    let all = indices(plan);
    let expect = Expected {
        scenario_sha256: &scenario_hash,
        layout: plan.layout,
        earlier: &earlier,
    };
    let existing: Vec<(u64, Option<Row>)> = pool.install(|| {
        all.par_iter()
            .map(|&i| (i, verified(&plan.out, d, i, split_of(i), &expect)))
            .collect()
    });
    let replaced = all
        .iter()
        .zip(&existing)
        .filter(|(i, (_, row))| row.is_none() && present(&plan.out, **i))
        .count() as u64;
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
                let row = write_one(&plan.out, d, i, split_of(i), plan.layout);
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
        replaced,
    })
}

/// What a kept recording must match.
struct Expected<'a> {
    scenario_sha256: &'a str,
    layout: Layout,
    /// Rows of the manifest an earlier complete run left, by index.
    earlier: &'a BTreeMap<u64, Row>,
}

/// The rows of a manifest already in `out`, if it has one that reads.
fn earlier_rows(out: &Path) -> BTreeMap<u64, Row> {
    super::manifest::read(out)
        .map(|rows| rows.into_iter().map(|r| (r.index, r)).collect())
        .unwrap_or_default()
}

/// Whether recording `index`'s file is in `out` (a sidecar alone is an
/// interrupted write, not a recording).
fn present(out: &Path, index: u64) -> bool {
    out.join(file_name(index)).exists()
}

/// The row of an existing recording `index`, if it reads back whole (chunk
/// CRCs; its sidecar too), was written for this dataset (its recording
/// record names this seed, scenario, version and index), in this layout,
/// and matches the earlier manifest's checksums where there is one.
fn verified(
    out: &Path,
    d: &DatasetScenario,
    index: u64,
    split: Split,
    expect: &Expected,
) -> Option<Row> {
    let name = file_name(index);
    let path = out.join(&name);
    let rec = crate::record::read(&path).ok()?;
    let info = |k: &str| rec.info.get(k).map(String::as_str);
    let own = info("seed") == Some(d.file.seed.to_string().as_str())
        && info("scenario_sha256") == Some(expect.scenario_sha256)
        && info("rubsim_version") == Some(env!("CARGO_PKG_VERSION"))
        && info("index") == Some(index.to_string().as_str());
    if !own {
        return None;
    }
    let (file, truth) = entries(out, &name, expect.layout).ok()?;
    let row = Row::new(&rec, file, truth, d.file.seed, split).ok()?;
    let agrees = expect
        .earlier
        .get(&index)
        .is_none_or(|old| old.file == row.file && old.truth == row.truth);
    agrees.then_some(row)
}

/// The manifest entries of recording `name` in `layout`; a complete file
/// must have no sidecar beside it, a split one must have one.
fn entries(
    out: &Path,
    name: &str,
    layout: Layout,
) -> anyhow::Result<(FileEntry, Option<FileEntry>)> {
    let sidecar = crate::record::truth_path(Path::new(name));
    let sidecar = sidecar.to_string_lossy();
    let file = FileEntry::of(out, name)?;
    match (layout, out.join(sidecar.as_ref()).exists()) {
        (Layout::Split, true) => Ok((file, Some(FileEntry::of(out, &sidecar)?))),
        (Layout::WithTruth, false) => Ok((file, None)),
        (layout, _) => bail!("{name}: not stored as {layout:?}"),
    }
}

/// Draws, simulates and writes recording `index`; its manifest row.
fn write_one(
    out: &Path,
    d: &DatasetScenario,
    index: u64,
    split: Split,
    layout: Layout,
) -> anyhow::Result<Row> {
    let name = file_name(index);
    let rec = record_to(d, index, &out.join(&name), layout, &WriteOptions::default())
        .with_context(|| format!("recording {index}"))?;
    let (file, truth) = entries(out, &name, layout)?;
    Row::new(&rec, file, truth, d.file.seed, split)
}
