//! One writer per dataset folder. `generate` and `merge` hold an advisory
//! lock on `.rubsim.lock` in the folder from before their first check until
//! the manifest is final, so a second writer (another terminal, a requeued
//! Slurm task, a replacement pod started while the old one still runs) is
//! refused before it touches anything — in particular before it removes
//! "stale" temporary files that are the first writer's files in progress.
//!
//! The lock is the operating system's (`flock` on Linux, which NFS clients
//! forward to the server), so it dies with its process: a `kill -9` leaves
//! at most an unlocked file, which the next run simply takes over. The file
//! names its holder (pid and host) for the refusal message, and is removed
//! when the holder finishes, so a finished dataset folder holds only data.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{Context, bail};

/// The lock file's name inside a dataset folder (hidden, never a recording).
pub const LOCK_FILE: &str = ".rubsim.lock";

/// The lock on a dataset folder, released (and its file removed) on drop.
#[derive(Debug)]
pub struct DirLock {
    path: PathBuf,
    /// Holds the lock while open.
    _file: File,
}

/// Locks the existing folder `dir` for this process, or fails naming the
/// folder and the holder. `what` (e.g. `rubsim generate`) is recorded for
/// the message another process would print.
pub fn lock(dir: &Path, what: &str) -> anyhow::Result<DirLock> {
    let path = dir.join(LOCK_FILE);
    loop {
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .with_context(|| format!("--out {}: cannot create {LOCK_FILE}", dir.display()))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => bail!(
                "--out {}: in use by another rubsim ({}); allowed: one writer per dataset \
                 folder, wait for it to finish or stop it (nothing was changed)",
                dir.display(),
                holder(&path)
            ),
            Err(TryLockError::Error(e)) => {
                bail!("--out {}: cannot lock {LOCK_FILE}: {e}", dir.display())
            }
        }
        // The previous holder removes the file as it releases it; if that
        // happened between our open and our lock, we hold an orphan: retry.
        if !still_at(&file, &path) {
            continue;
        }
        file.set_len(0)
            .and_then(|()| file.rewind())
            .and_then(|()| {
                writeln!(
                    file,
                    "{what}, pid {} on host {}",
                    std::process::id(),
                    host()
                )
            })
            .with_context(|| format!("--out {}: cannot write {LOCK_FILE}", dir.display()))?;
        return Ok(DirLock { path, _file: file });
    }
}

impl Drop for DirLock {
    /// Removes the file while still holding the lock, then unlocks by
    /// closing it.
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Whether `path` is still the file `file` was opened as.
#[cfg(unix)]
fn still_at(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// Elsewhere an open file cannot be replaced under its name.
#[cfg(not(unix))]
fn still_at(_file: &File, _path: &Path) -> bool {
    true
}

/// What the holder wrote into the lock file. It locks before it writes, so
/// an empty file means it is just starting: wait for it briefly.
fn holder(path: &Path) -> String {
    for _ in 0..20 {
        let mut text = String::new();
        let read = File::open(path).and_then(|mut f| f.read_to_string(&mut text));
        if read.is_ok() && !text.trim().is_empty() {
            return text.trim().to_string();
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    format!("holder unknown: {} is empty", path.display())
}

/// This machine's (or container's) host name: the kernel's, else
/// `$HOSTNAME`; read without a C call because it is only for messages.
fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "unknown".to_string())
}
