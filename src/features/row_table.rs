//! The feature table of many recordings: CSV with the [`RowKey`] columns
//! (file, split, build, index, channel, label, window) before the features, and its sidecar JSON
//! listing every column's name, unit, meaning and type ("text" or
//! "number"). One header row of names; units live only in the sidecar, so
//! `numpy.genfromtxt(names=True)` reads the file as it is (the file column
//! is `file_name`: genfromtxt renames a column called `file`).

use std::io::{self, Write};

use serde::Serialize;

use super::feature_set::FeatureSet;
use super::recording_rows::{FeatureRow, RowKey};
use super::table::csv_field;

/// One column of the sidecar.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Column {
    pub name: String,
    pub unit: String,
    pub meaning: String,
    /// "text" or "number".
    #[serde(rename = "type")]
    pub kind: &'static str,
}

/// The key columns, in CSV order: (name, unit, type, meaning).
const KEY_COLUMNS: [(&str, &str, &str, &str); 10] = [
    ("file_name", "", "text", "recording file name (no folder)"),
    (
        "split",
        "",
        "text",
        "dataset split (train, validation, test) from the folder's manifest; empty without one",
    ),
    (
        "build",
        "1",
        "number",
        "engine build (group id) from the recording record; empty if unknown",
    ),
    (
        "index",
        "1",
        "number",
        "recording index in its dataset, from the recording record; empty if unknown",
    ),
    ("channel", "", "text", "accelerometer channel name"),
    ("class", "", "text", "label 'class' of the recording"),
    (
        "severity_grade",
        "1",
        "number",
        "label 'severity_grade': 0 no contact, 1 incipient, 2 light, 3 moderate, 4 severe (docs/scenarios.md)",
    ),
    (
        "window_index",
        "1",
        "number",
        "window number, 0 for the whole record",
    ),
    (
        "window_start",
        "s",
        "number",
        "window start from the record's first sample",
    ),
    (
        "window_duration",
        "s",
        "number",
        "window length (the record's duration without windowing)",
    ),
];

fn key_values(k: &RowKey) -> [String; 10] {
    [
        csv_field(&k.file),
        csv_field(&k.split),
        csv_field(&k.build),
        csv_field(&k.index),
        csv_field(&k.channel),
        csv_field(&k.class),
        csv_field(&k.severity_grade),
        k.window_index.to_string(),
        k.window_start_s.to_string(),
        k.window_duration_s.to_string(),
    ]
}

/// Every column of a table whose first row's features are `first`.
pub fn columns(first: &FeatureSet) -> Vec<Column> {
    let keys = KEY_COLUMNS
        .iter()
        .map(|(name, unit, kind, meaning)| Column {
            name: (*name).into(),
            unit: (*unit).into(),
            meaning: (*meaning).into(),
            kind,
        });
    let features = first.features().iter().map(|f| Column {
        name: f.name.clone(),
        unit: f.unit.clone(),
        meaning: f.meaning.clone(),
        kind: "number",
    });
    keys.chain(features).collect()
}

/// An error naming the first row whose feature names or units differ from
/// the first row's (a recording without tach, say).
pub fn check_same_columns(rows: &[FeatureRow]) -> Result<(), String> {
    let Some(first) = rows.first() else {
        return Err("no rows".into());
    };
    let signature = |r: &FeatureRow| -> Vec<(String, String)> {
        (r.features.features().iter())
            .map(|f| (f.name.clone(), f.unit.clone()))
            .collect()
    };
    let reference = signature(first);
    match rows.iter().find(|r| signature(r) != reference) {
        Some(r) => Err(format!(
            "{} channel {}: its feature columns differ from those of {} channel {} \
             (a different context: tach, label); cannot share one table",
            r.key.file, r.key.channel, first.key.file, first.key.channel
        )),
        None => Ok(()),
    }
}

/// Writes `rows` (checked by [`check_same_columns`]) as CSV; numbers in
/// Rust's shortest round-trip form (NaN as "NaN").
pub fn write_csv<W: Write>(mut out: W, rows: &[FeatureRow]) -> io::Result<()> {
    check_same_columns(rows).map_err(|m| io::Error::new(io::ErrorKind::InvalidInput, m))?;
    let header: Vec<String> = columns(&rows[0].features)
        .iter()
        .map(|c| csv_field(&c.name))
        .collect();
    writeln!(out, "{}", header.join(","))?;
    for row in rows {
        let values = key_values(&row.key)
            .into_iter()
            .chain(row.features.features().iter().map(|f| f.value.to_string()));
        writeln!(out, "{}", values.collect::<Vec<_>>().join(","))?;
    }
    out.flush()
}

/// Writes the sidecar: `{"columns": [{"name", "unit", "meaning", "type"}, …]}`.
pub fn write_columns_json<W: Write>(out: W, first: &FeatureSet) -> io::Result<()> {
    #[derive(Serialize)]
    struct Columns {
        columns: Vec<Column>,
    }
    serde_json::to_writer_pretty(
        out,
        &Columns {
            columns: columns(first),
        },
    )?;
    Ok(())
}
