//! Writes a file all-or-nothing: into a temporary sibling, renamed into
//! place only on success, so no partial file ever has the final name and an
//! existing file there survives a failed write.

use std::fs::{self, File, OpenOptions};
use std::path::{Path, PathBuf};

use super::RecordError;

/// Creates a temporary file next to `path`, lets `write` fill it (handing
/// the file back), syncs it and renames it to `path`. On any error the
/// temporary file is removed.
pub(crate) fn write_atomically(
    path: &Path,
    write: impl FnOnce(File) -> Result<File, RecordError>,
) -> Result<(), RecordError> {
    let temp = temp_sibling(path)?;
    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temp)
        .map_err(io_error(&temp, "create temporary file"))?;
    let result = write(file)
        .and_then(|file| file.sync_all().map_err(io_error(&temp, "sync")))
        .and_then(|()| fs::rename(&temp, path).map_err(io_error(path, "rename into place")));
    if result.is_err() {
        // Best effort: the write error is the one to report.
        let _ = fs::remove_file(&temp);
    }
    result
}

/// `<dir>/.<name>.<pid>-<random>-<n>.tmp`: hidden, unique across writes,
/// processes and hosts, on the same file system.
fn temp_sibling(path: &Path) -> Result<PathBuf, RecordError> {
    let name = path.file_name().ok_or_else(|| RecordError::Invalid {
        path: path.to_owned(),
        what: "output path has no file name".into(),
    })?;
    let temp = format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        crate::atomic::unique_tag()
    );
    Ok(path.with_file_name(temp))
}

fn io_error(path: &Path, action: &'static str) -> impl FnOnce(std::io::Error) -> RecordError {
    let path = path.to_owned();
    move |source| RecordError::Io {
        path,
        action,
        source,
    }
}
