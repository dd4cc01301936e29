//! Files appear whole or not at all: written under a temporary name in the
//! same folder, synced, then renamed over the target (atomic on one file
//! system). A failed write leaves no partial file and keeps any previous
//! target.
//!
//! The rename replaces whatever has the target's name, so the target is
//! checked first: only a new path or a regular file is written. A device
//! node, FIFO, socket, directory or symbolic link at the target is refused
//! naming it: `--out /dev/null` must not turn the system's /dev/null into a
//! regular file, nor a symbolic link into a copy of what it pointed to.

use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::bounded_read::kind_of;

/// Why an atomic write failed.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// Something other than a regular file has the target's name.
    #[error(
        "{}: is {kind}; allowed: a new path or a regular file (nothing was written)",
        path.display()
    )]
    Target { path: PathBuf, kind: &'static str },
    /// A file-system operation failed.
    #[error("{}: cannot {action}: {source}", path.display())]
    Io {
        path: PathBuf,
        action: &'static str,
        source: std::io::Error,
    },
}

/// `<pid>-<random>-<n>`: a temporary-name tag unique per write, per process
/// and per host. The pid alone is not: two containers sharing a volume both
/// run rubsim as pid 1. The random part (64 bits from the OS, drawn once
/// per process) tells them apart; `n` counts this process's writes.
pub fn unique_tag() -> String {
    static PROCESS: OnceLock<u64> = OnceLock::new();
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let process = *PROCESS.get_or_init(rand::random);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    format!("{}-{process:016x}-{n}", std::process::id())
}

/// Creates a temporary file next to `path`, lets `write` fill it (handing
/// the file back), syncs it and renames it to `path`. On any error the
/// temporary file is removed and `path` is as it was.
pub fn write_file<E: From<WriteError>>(
    path: &Path,
    write: impl FnOnce(File) -> Result<File, E>,
) -> Result<(), E> {
    check_target(path)?;
    let temp = temp_sibling(path, "")?;
    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temp)
        .map_err(io_error(&temp, "create temporary file"))?;
    let result = write(file).and_then(|file| {
        file.sync_all().map_err(io_error(&temp, "sync"))?;
        Ok(rename(&temp, path)?)
    });
    if result.is_err() {
        // Best effort: the write error is the one to report.
        let _ = fs::remove_file(&temp);
    }
    result
}

/// The same for writers that open the file themselves by name (plotters,
/// which also picks the image format from the name): `write` receives a
/// temporary path ending in the target's extension.
pub fn write_with(
    path: &Path,
    write: impl FnOnce(&Path) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    check_target(path)?;
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let temp = temp_sibling(path, &ext)?;
    let result = write(&temp).and_then(|()| {
        let file = File::open(&temp).map_err(io_error(&temp, "reopen"))?;
        file.sync_all().map_err(io_error(&temp, "sync"))?;
        Ok(rename(&temp, path)?)
    });
    if result.is_err() {
        let _ = fs::remove_file(&temp);
    }
    result
}

/// Writes bytes to `path` atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_file(path, |mut file: File| {
        file.write_all(bytes).map_err(io_error(path, "write"))?;
        Ok::<_, WriteError>(file)
    })
}

/// Refuses a target that is neither absent nor a regular file. A symbolic
/// link is looked at itself (the rename would replace the link).
pub fn check_target(path: &Path) -> Result<(), WriteError> {
    match fs::symlink_metadata(path) {
        Ok(meta) if !meta.file_type().is_file() => Err(WriteError::Target {
            path: path.to_owned(),
            kind: kind_of(meta.file_type()),
        }),
        _ => Ok(()),
    }
}

fn rename(temp: &Path, path: &Path) -> Result<(), WriteError> {
    // Checked again just before: the target may have appeared meanwhile.
    check_target(path)?;
    fs::rename(temp, path).map_err(io_error(path, "rename into place"))
}

/// `<dir>/.<name>.<pid>-<n>.tmp<ext>`: hidden, unique, on the same file
/// system.
fn temp_sibling(path: &Path, ext: &str) -> Result<PathBuf, WriteError> {
    let name = path.file_name().ok_or_else(|| WriteError::Target {
        path: path.to_owned(),
        kind: "a path without a file name",
    })?;
    let temp = format!(".{}.{}.tmp{ext}", name.to_string_lossy(), unique_tag());
    Ok(path.with_file_name(temp))
}

fn io_error(path: &Path, action: &'static str) -> impl FnOnce(std::io::Error) -> WriteError {
    let path = path.to_owned();
    move |source| WriteError::Io {
        path,
        action,
        source,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_character_device_target_is_refused_and_left_alone() {
        let e = write_bytes(Path::new("/dev/null"), b"x").unwrap_err();
        assert!(
            e.to_string().contains("/dev/null: is a character device"),
            "{e}"
        );
        use std::os::unix::fs::FileTypeExt;
        let meta = fs::symlink_metadata("/dev/null").unwrap();
        assert!(meta.file_type().is_char_device());
    }
}
