//! Joins complete shard directories into one dataset directory. Checks
//! before copying anything: same dataset (identity apart from the shard),
//! every index of 0..count exactly once, each row in its own shard, each
//! file's (recording and sidecar) size and sha256 as its manifest says. Files are copied (the
//! shards stay intact) through temporary names, so an interrupted merge
//! can simply be run again.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use super::info::DatasetInfo;
use super::manifest::{self, FileEntry, Row, sha256_hex};
use super::outdir::{finish, prepare};

/// Merges the shard directories `dirs` into `out`; the final description.
pub fn merge(out: &Path, dirs: &[PathBuf]) -> anyhow::Result<DatasetInfo> {
    let Some(first_dir) = dirs.first() else {
        bail!("no shard directories given; allowed: one or more dataset directories");
    };
    let first = complete_info(first_dir)?;
    let mut base = first.with_rows(&[]);
    base.identity.shard = None;
    base.complete = false;
    let mut rows: BTreeMap<u64, (Row, &Path)> = BTreeMap::new();
    for dir in dirs {
        let info = complete_info(dir)?;
        let mut identity = info.identity.clone();
        identity.shard = None;
        let diff = identity.differences(&base.identity)?;
        if !diff.is_empty() {
            bail!(
                "{}: not a shard of the same dataset as {} ({})",
                dir.display(),
                first_dir.display(),
                diff.join("; ")
            );
        }
        for row in manifest::read(dir)? {
            if info.identity.shard.is_some_and(|s| !s.holds(row.index)) {
                bail!(
                    "{}: recording {} does not belong to shard {}",
                    dir.display(),
                    row.index,
                    info.identity.shard.unwrap()
                );
            }
            for f in row.files() {
                check_file(dir, f)?;
            }
            if let Some((_, other)) = rows.get(&row.index) {
                bail!(
                    "recording {} is in both {} and {}; allowed: shards with disjoint indices",
                    row.index,
                    other.display(),
                    dir.display()
                );
            }
            rows.insert(row.index, (row, dir));
        }
    }
    let missing: Vec<u64> = (0..base.identity.count)
        .filter(|i| !rows.contains_key(i))
        .collect();
    if !missing.is_empty() {
        bail!(
            "{} of {} recordings missing from the shards (first: {:?}); merge needs every shard",
            missing.len(),
            base.identity.count,
            &missing[..missing.len().min(8)]
        );
    }
    let _lock = prepare(out, &base, "rubsim merge")?;
    for (row, dir) in rows.values() {
        for f in row.files() {
            copy_file(dir, out, f)?;
        }
    }
    let mut rows: Vec<Row> = rows.into_values().map(|(r, _)| r).collect();
    finish(out, &base, &mut rows)
}

/// The description of a complete dataset directory.
fn complete_info(dir: &Path) -> anyhow::Result<DatasetInfo> {
    let info = DatasetInfo::read(dir)?.with_context(|| {
        format!(
            "{}: no dataset.json; not a dataset directory",
            dir.display()
        )
    })?;
    if !info.complete {
        bail!(
            "{}: incomplete (generation was interrupted); run the same `rubsim generate` again \
             to finish it",
            dir.display()
        );
    }
    Ok(info)
}

/// Fails unless `dir/f.path` has the manifest's size and sha256.
fn check_file(dir: &Path, f: &FileEntry) -> anyhow::Result<()> {
    let path = dir.join(&f.path);
    let bytes = crate::bounded_read::read_whole(&path, &crate::limits::MAX_READ_BYTES)
        .with_context(|| format!("{}", path.display()))?;
    if bytes.len() as u64 != f.bytes || sha256_hex(&bytes) != f.sha256 {
        bail!(
            "{}: size or sha256 differs from its manifest row (corrupted or replaced)",
            path.display()
        );
    }
    Ok(())
}

/// Copies a checked file into `out` unless an identical one is there.
fn copy_file(dir: &Path, out: &Path, f: &FileEntry) -> anyhow::Result<()> {
    let target = out.join(&f.path);
    if check_file(out, f).is_ok() {
        return Ok(());
    }
    let source = dir.join(&f.path);
    crate::atomic::write_file(&target, |mut file| {
        let (mut from, _) = crate::bounded_read::open_regular(&source)
            .with_context(|| format!("{}", source.display()))?;
        std::io::copy(&mut from, &mut file)
            .with_context(|| format!("{}: cannot copy", target.display()))?;
        Ok::<_, anyhow::Error>(file)
    })
}
