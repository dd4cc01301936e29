//! Feature tables: a CSV file, one row per [`FeatureSet`] under a header of
//! column names, and a sidecar JSON (`NAME.columns.json` beside `NAME.csv`)
//! listing each column's name, unit and meaning.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::feature_set::{Feature, FeatureSet};

/// Write `rows` as CSV. All rows must have the same columns in the same
/// order; values use Rust's shortest round-trip form (NaN as "NaN").
pub fn write_csv<W: Write>(mut out: W, rows: &[FeatureSet]) -> io::Result<()> {
    let Some(first) = rows.first() else {
        return Err(invalid("no rows to write".into()));
    };
    let header: Vec<String> = first
        .features()
        .iter()
        .map(|f| csv_field(&f.name))
        .collect();
    writeln!(out, "{}", header.join(","))?;
    for (r, row) in rows.iter().enumerate() {
        check_columns(first, row, r)?;
        let values: Vec<String> = row.features().iter().map(|f| f.value.to_string()).collect();
        writeln!(out, "{}", values.join(","))?;
    }
    out.flush()
}

/// Write the column list of `columns` as JSON: `{"columns": [{"name",
/// "unit", "meaning"}, …]}`.
pub fn write_columns_json<W: Write>(out: W, columns: &FeatureSet) -> io::Result<()> {
    #[derive(Serialize)]
    struct Columns<'a> {
        columns: &'a [Feature],
    }
    serde_json::to_writer_pretty(
        out,
        &Columns {
            columns: columns.features(),
        },
    )?;
    Ok(())
}

/// Write `rows` to `csv_path` and the column JSON beside it; returns the
/// JSON's path.
pub fn write_table(csv_path: &Path, rows: &[FeatureSet]) -> io::Result<PathBuf> {
    write_csv(BufWriter::new(File::create(csv_path)?), rows)?;
    let json_path = csv_path.with_extension("columns.json");
    let mut json = BufWriter::new(File::create(&json_path)?);
    write_columns_json(&mut json, &rows[0])?;
    json.flush()?;
    Ok(json_path)
}

fn check_columns(first: &FeatureSet, row: &FeatureSet, r: usize) -> io::Result<()> {
    if row.len() != first.len() {
        return Err(invalid(format!(
            "row {r} has {} columns, the header {}",
            row.len(),
            first.len()
        )));
    }
    match first
        .features()
        .iter()
        .zip(row.features())
        .position(|(a, b)| a.name != b.name)
    {
        Some(c) => Err(invalid(format!(
            "row {r} column {c} is '{}', the header's is '{}'",
            row.features()[c].name,
            first.features()[c].name
        ))),
        None => Ok(()),
    }
}

/// Quote a CSV field (header or text value) if it holds a comma, quote or
/// line break.
pub(crate) fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn invalid(message: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, message)
}
