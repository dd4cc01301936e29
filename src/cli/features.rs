//! `rubsim features`: the feature table of one recording or a folder of
//! them, rows in file-name, channel, window order, files in parallel.

use std::collections::{BTreeSet, HashMap};
use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::{Path, PathBuf};

use anyhow::{Context as _, bail};
use rayon::prelude::*;

use super::emit;
use crate::dataset::manifest::{self, MANIFEST};
use crate::features::Settings;
use crate::features::recording_rows::{FeatureRow, Windowing, rows};
use crate::features::row_table::{check_same_columns, write_columns_json, write_csv};
use crate::features::spectrum::FrequencyBand;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A recording (.mcap) or a folder: every *.mcap in it but the truth
    /// sidecars (*.truth.mcap), sorted by name.
    input: PathBuf,
    /// Output CSV; the column list goes beside it as NAME.columns.json.
    #[arg(long)]
    out: PathBuf,
    /// One row per window of this length (s) instead of per record.
    #[arg(long, value_name = "LEN_S", value_parser = super::values::seconds)]
    per_window: Option<f64>,
    /// Window hop (s); default: the window length (no overlap).
    #[arg(long, value_name = "HOP_S", requires = "per_window",
          value_parser = super::values::seconds)]
    hop: Option<f64>,
    /// Envelope band-pass (Hz) instead of the fast kurtogram's choice (the
    /// kurtogram columns are then left out).
    #[arg(long, num_args = 2, value_names = ["LOW_HZ", "HIGH_HZ"],
          value_parser = super::values::frequency_hz)]
    envelope_band: Option<Vec<f64>>,
    /// Worker threads; default: one per core.
    #[arg(long, value_parser = super::values::jobs)]
    jobs: Option<usize>,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let windowing = a.per_window.map(|length_s| Windowing {
        length_s,
        hop_s: a.hop.unwrap_or(length_s),
    });
    let settings = Settings {
        envelope_band: a.envelope_band.as_deref().map(envelope_band).transpose()?,
        ..Settings::for_recordings()
    };
    check_out(&a.out)?;
    let files = inputs(&a.input)?;
    let table = match a.jobs {
        None => table(&files, windowing, &settings)?,
        Some(j) => rayon::ThreadPoolBuilder::new()
            .num_threads(j)
            .build()?
            .install(|| table(&files, windowing, &settings))?,
    };
    let sidecar = write(&a.out, &table)?;
    emit(&format!(
        "{} rows from {} files; wrote {} and {}\n",
        table.len(),
        files.len(),
        a.out.display(),
        sidecar.display()
    ))
}

/// The band of `--envelope-band LOW HIGH`; the Nyquist limit is checked
/// per channel by the extractor.
fn envelope_band(edges: &[f64]) -> anyhow::Result<FrequencyBand> {
    let &[low_hz, high_hz] = edges else {
        bail!("--envelope-band takes two frequencies (Hz)");
    };
    if high_hz <= low_hz {
        bail!("--envelope-band {low_hz} {high_hz}: allowed: 0 ≤ LOW < HIGH, finite (Hz)");
    }
    Ok(FrequencyBand { low_hz, high_hz })
}

fn check_out(out: &Path) -> anyhow::Result<()> {
    if out.extension().is_none_or(|e| e != "csv") {
        bail!(
            "--out {}: allowed: a file name ending in .csv",
            out.display()
        );
    }
    if let Some(dir) = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty() && !d.is_dir())
    {
        bail!(
            "--out {}: folder {} does not exist",
            out.display(),
            dir.display()
        );
    }
    crate::atomic::check_target(out)?;
    crate::atomic::check_target(&out.with_extension("columns.json"))?;
    Ok(())
}

/// The recordings named by `input`: the file itself, or a folder's
/// `*.mcap` files but the truth sidecars, sorted by name.
pub(super) fn inputs(input: &Path) -> anyhow::Result<Vec<PathBuf>> {
    if input.is_file() {
        return Ok(vec![input.to_path_buf()]);
    }
    if !input.is_dir() {
        match std::fs::metadata(input) {
            Ok(meta) => bail!(
                "{}: is {}; allowed: a recording (.mcap) or a folder of them",
                input.display(),
                crate::bounded_read::kind_of(meta.file_type())
            ),
            Err(_) => bail!("{}: no such file or folder", input.display()),
        }
    }
    let mut files = Vec::new();
    for entry in std::fs::read_dir(input).with_context(|| format!("{}", input.display()))? {
        let path = entry
            .with_context(|| format!("{}", input.display()))?
            .path();
        let sidecar = path.to_string_lossy().ends_with(".truth.mcap");
        if path.is_file() && path.extension().is_some_and(|e| e == "mcap") && !sidecar {
            files.push(path);
        }
    }
    if files.is_empty() {
        bail!("{}: folder holds no *.mcap file", input.display());
    }
    files.sort_by(|a, b| a.file_name().cmp(&b.file_name()));
    Ok(files)
}

/// Rows of every file in order, read and extracted in parallel on the
/// current rayon pool; checked to share one column set.
pub(super) fn table(
    files: &[PathBuf],
    windowing: Option<Windowing>,
    settings: &Settings,
) -> anyhow::Result<Vec<FeatureRow>> {
    let splits = splits(files)?;
    let per_file: Vec<Vec<FeatureRow>> = files
        .par_iter()
        .map(|path| {
            let mut rows = file_rows(path, windowing, settings)?;
            if let Some(split) = splits.get(path) {
                rows.iter_mut().for_each(|r| r.key.split.clone_from(split));
            }
            Ok(rows)
        })
        .collect::<anyhow::Result<_>>()?;
    let table: Vec<FeatureRow> = per_file.into_iter().flatten().collect();
    check_same_columns(&table).map_err(anyhow::Error::msg)?;
    Ok(table)
}

/// The split of every file that the manifest of its folder lists (folders
/// without a `manifest.jsonl` give none).
fn splits(files: &[PathBuf]) -> anyhow::Result<HashMap<PathBuf, String>> {
    let folders: BTreeSet<&Path> = files.iter().filter_map(|f| f.parent()).collect();
    let mut out = HashMap::new();
    for folder in folders {
        if !folder.join(MANIFEST).is_file() {
            continue;
        }
        for row in manifest::read(folder)? {
            out.insert(folder.join(&row.file.path), row.split.name().to_owned());
        }
    }
    Ok(out)
}

fn file_rows(
    path: &Path,
    windowing: Option<Windowing>,
    settings: &Settings,
) -> anyhow::Result<Vec<FeatureRow>> {
    let rec = crate::record::read_signals(path, crate::record::Signals::Measured)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    rows(&name, &rec, windowing, settings).with_context(|| format!("{}", path.display()))
}

/// Writes the sidecar, then the CSV, each whole or not at all; returns the
/// sidecar's path.
fn write(out: &Path, table: &[FeatureRow]) -> anyhow::Result<PathBuf> {
    let sidecar = out.with_extension("columns.json");
    write_file(&sidecar, |w| write_columns_json(w, &table[0].features))?;
    write_file(out, |w| write_csv(w, table))?;
    Ok(sidecar)
}

/// Writes `path` atomically through `body`.
fn write_file(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> anyhow::Result<()> {
    crate::atomic::write_file(path, |file| {
        let mut w = BufWriter::new(file);
        body(&mut w).and_then(|()| w.flush())?;
        Ok::<_, anyhow::Error>(w.into_inner()?)
    })
    .with_context(|| format!("{}: cannot write", path.display()))
}
