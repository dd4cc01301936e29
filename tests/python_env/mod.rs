//! The Python of `tools/python_env.sh`, which the reader tests compare
//! against: `$RUBSIM_PYTHON`, or `.venv/bin/python` in the crate. A test
//! that needs it fails (never skips) when it is missing.

use std::path::{Path, PathBuf};

/// The interpreter, or a failed test saying how to create it.
pub fn python() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = std::env::var_os("RUBSIM_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join(".venv/bin/python"));
    assert!(
        python.exists(),
        "no Python environment at {} (set RUBSIM_PYTHON or create .venv): run \
         `tools/python_env.sh .venv` in {}",
        python.display(),
        root.display()
    );
    python
}
