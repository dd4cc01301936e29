//! Files appear whole or not at all: written under a temporary name in the
//! same folder, then renamed over the target (atomic on one filesystem).
//! A failed write leaves no partial file and keeps any previous target.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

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

/// The temporary sibling used while `path` is written: hidden, marked
/// partial, with the same extension (writers that pick a format by
/// extension still work).
fn temporary(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!(".{stem}.partial-{}{ext}", unique_tag()))
}

/// Writes `path` through `write`, which receives the temporary path.
pub fn write_with(
    path: &Path,
    write: impl FnOnce(&Path) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let tmp = temporary(path);
    let result = write(&tmp).and_then(|()| {
        std::fs::rename(&tmp, path)
            .map_err(|e| anyhow::anyhow!("{}: cannot rename into place: {e}", path.display()))
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Writes bytes to `path` atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_with(path, |tmp| {
        std::fs::write(tmp, bytes)
            .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))
    })
}
