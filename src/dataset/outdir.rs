//! The dataset directory: file names from indices only, the lock and the
//! checks before anything is written (another writer, a file in the way,
//! another dataset, a foreign folder), stale temporary files, and the final
//! manifest + description.

use std::path::Path;

use anyhow::{Context, bail};

use super::info::DatasetInfo;
use super::lock::{DirLock, LOCK_FILE, lock};
use super::manifest::{MANIFEST, Row, to_jsonl};

/// `rec_000123.mcap`: the file of recording `index`.
pub fn file_name(index: u64) -> String {
    format!("rec_{index:06}.mcap")
}

/// Makes `out` ready for `info`: creates it, locks it for this process
/// (`what`, e.g. `rubsim generate`, names the holder to others), and checks
/// that it is empty or already holds this very dataset (then it is
/// resumed). Writes `info` (incomplete) first so an interrupted directory
/// is still recognised, and removes stale temporary files: safe only under
/// the lock, as another writer's files in progress look the same. Keep the
/// returned lock until the manifest is written.
pub fn prepare(out: &Path, info: &DatasetInfo, what: &str) -> anyhow::Result<DirLock> {
    let identity = &info.identity;
    let allowed = "allowed: a new or empty directory, or one holding this same dataset";
    if out.exists() && !out.is_dir() {
        bail!(
            "--out {}: exists and is not a directory; {allowed}",
            out.display()
        );
    }
    std::fs::create_dir_all(out).with_context(|| {
        format!(
            "--out {}: cannot create the directory; {allowed}",
            out.display()
        )
    })?;
    let held = lock(out, what)?;
    match DatasetInfo::read(out)? {
        Some(old) => {
            let diff = old.identity.differences(identity)?;
            if !diff.is_empty() {
                bail!(
                    "--out {}: holds a different dataset ({}); {allowed} (nothing was changed)",
                    out.display(),
                    diff.join("; ")
                );
            }
        }
        None => {
            let entries = std::fs::read_dir(out)
                .with_context(|| format!("--out {}: cannot list", out.display()))?;
            // A kill during this function's first write leaves the lock
            // and that write's temporary file: still an empty folder.
            let others = entries
                .filter(|e| {
                    e.as_ref().map_or(true, |e| {
                        let name = e.file_name();
                        name != LOCK_FILE && !is_temporary(&name.to_string_lossy())
                    })
                })
                .count();
            if others > 0 {
                bail!(
                    "--out {}: not empty and has no dataset.json; {allowed} (nothing was changed)",
                    out.display()
                );
            }
        }
    }
    info.write(out)
        .with_context(|| format!("--out {}: cannot write", out.display()))?;
    remove_stale_temporaries(out)?;
    Ok(held)
}

/// Removes temporary files of interrupted writes.
pub fn remove_stale_temporaries(out: &Path) -> anyhow::Result<()> {
    for entry in std::fs::read_dir(out)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if is_temporary(&name) {
            std::fs::remove_file(entry.path())
                .with_context(|| format!("{}: cannot remove stale temporary file", name))?;
        }
    }
    Ok(())
}

/// A temporary file of an interrupted write (a hidden name ending `.tmp`,
/// or holding `.partial-`): such files never carry a final name.
fn is_temporary(name: &str) -> bool {
    name.starts_with('.') && (name.ends_with(".tmp") || name.contains(".partial-"))
}

/// Writes the manifest (rows sorted by index) and the final `dataset.json`,
/// each atomically.
pub fn finish(out: &Path, base: &DatasetInfo, rows: &mut [Row]) -> anyhow::Result<DatasetInfo> {
    rows.sort_by_key(|r| r.index);
    crate::atomic::write_bytes(&out.join(MANIFEST), to_jsonl(rows)?.as_bytes())?;
    let info = base.with_rows(rows);
    info.write(out)?;
    Ok(info)
}
