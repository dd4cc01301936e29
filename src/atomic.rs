//! Files appear whole or not at all: written under a temporary name in the
//! same folder, then renamed over the target (atomic on one filesystem).
//! A failed write leaves no partial file and keeps any previous target.

use std::path::{Path, PathBuf};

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
    path.with_file_name(format!(".{stem}.partial-{}{ext}", std::process::id()))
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
