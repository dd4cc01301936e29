//! The manifest: one JSON line per recording (`manifest.jsonl`), sorted by
//! index, with everything a loader needs to pick files without opening
//! them: label, severity, every sampled parameter, group, split, hash.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::Context;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::draw::NOT_APPLICABLE;
use super::split::Split;
use crate::record::Recording;

/// File name of the manifest inside a dataset directory.
pub const MANIFEST: &str = "manifest.jsonl";

/// A file of the dataset as the manifest lists it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileEntry {
    /// File name relative to the dataset directory.
    pub path: String,
    /// sha256 of the file (hex).
    pub sha256: String,
    /// File size (bytes).
    pub bytes: u64,
}

impl FileEntry {
    /// The entry of the file at `dir/name`, read whole.
    pub fn of(dir: &Path, name: &str) -> anyhow::Result<FileEntry> {
        let path = dir.join(name);
        let bytes =
            std::fs::read(&path).with_context(|| format!("{}: cannot read", path.display()))?;
        Ok(FileEntry {
            path: name.into(),
            sha256: sha256_hex(&bytes),
            bytes: bytes.len() as u64,
        })
    }
}

/// One recording of the dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Recording index (selects the draw).
    pub index: u64,
    /// The recording (measured, or complete with the truth).
    #[serde(flatten)]
    pub file: FileEntry,
    /// Its truth sidecar (split layout); absent for complete files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truth: Option<FileEntry>,
    /// Health class (`healthy`, `rub_single_point`, `rub_multi_point`).
    pub class: String,
    /// Ordinal severity 0–4 (`dataset::Severity`): 0 no contact, 1
    /// incipient, 2 light, 3 moderate, 4 severe.
    pub severity_grade: u8,
    /// Deepest blade-tip penetration (µm).
    pub incursion_depth_um: f64,
    /// Peak blade-casing contact force (N).
    pub peak_contact_force_n: f64,
    /// Peak penetration (m).
    pub peak_penetration_m: f64,
    /// Distinct blades that touched.
    pub blades_touched: u64,
    /// Fraction of samples in contact.
    pub contact_duty_fraction: f64,
    /// Fraction of whole inner-spool revolutions with contact.
    pub revolution_fraction: f64,
    /// Casing arc touched (degrees).
    pub contact_arc_deg: f64,
    /// Contact events per inner-spool revolution.
    pub impacts_per_revolution: f64,
    /// When the longest blade's static interference turns positive (s);
    /// null if it never does in the recording.
    pub onset_time_s: Option<f64>,
    /// First contact (s); null without contact.
    pub first_contact_s: Option<f64>,
    /// Which fault draw was kept: 0 the first, k the k-th redraw after
    /// diverging, growing, too-deep or clipping draws.
    pub fault_draw: u64,
    /// Samples at the ADC's end codes, all channels (1).
    pub clipped_samples: u64,
    /// Dataset seed.
    pub seed: u64,
    /// Engine build (group id).
    pub build: u64,
    /// Split of the build.
    pub split: Split,
    /// Every sampled parameter, units in the names; null where it does not
    /// apply to the recording's class (the same keys in every row).
    pub parameters: BTreeMap<String, Option<f64>>,
}

impl Row {
    /// The row of a recording written as `file` (and `truth`).
    pub fn new(
        rec: &Recording,
        file: FileEntry,
        truth: Option<FileEntry>,
        seed: u64,
        split: Split,
    ) -> anyhow::Result<Row> {
        let path = file.path.clone();
        let label = |k: &str| -> anyhow::Result<&str> {
            rec.label
                .get(k)
                .map(String::as_str)
                .with_context(|| format!("{path}: label has no `{k}`"))
        };
        let number = |k: &str| -> anyhow::Result<f64> {
            label(k)?
                .parse()
                .with_context(|| format!("{path}: label `{k}` is not a number"))
        };
        let optional = |k: &str| -> anyhow::Result<Option<f64>> {
            Ok(match label(k)? {
                NOT_APPLICABLE => None,
                _ => Some(number(k)?),
            })
        };
        let parameters = rec
            .label
            .iter()
            .filter_map(|(k, v)| k.strip_prefix("param.").map(|k| (k, v)))
            .map(|(k, v)| {
                let x = match v.as_str() {
                    NOT_APPLICABLE => None,
                    v => Some(v.parse().with_context(|| {
                        format!("{path}: parameter `{k}` = {v} is not a number")
                    })?),
                };
                Ok((k.to_string(), x))
            })
            .collect::<anyhow::Result<_>>()?;
        Ok(Row {
            index: label("index")?.parse()?,
            class: label("class")?.into(),
            severity_grade: label("severity_grade")?.parse()?,
            incursion_depth_um: number("incursion_depth_um")?,
            peak_contact_force_n: number("peak_contact_force_n")?,
            peak_penetration_m: number("peak_penetration_m")?,
            blades_touched: label("blades_touched")?.parse()?,
            contact_duty_fraction: number("contact_duty_fraction")?,
            revolution_fraction: number("revolution_fraction")?,
            contact_arc_deg: number("contact_arc_deg")?,
            impacts_per_revolution: number("impacts_per_revolution")?,
            onset_time_s: optional("onset_time_s")?,
            first_contact_s: optional("first_contact_s")?,
            fault_draw: label("fault_draw")?.parse()?,
            clipped_samples: label("clipped_samples")?.parse()?,
            seed,
            build: label("build")?.parse()?,
            split,
            parameters,
            file,
            truth,
        })
    }

    /// Every file of the row: the recording, then its sidecar.
    pub fn files(&self) -> impl Iterator<Item = &FileEntry> {
        std::iter::once(&self.file).chain(&self.truth)
    }
}

/// sha256 of bytes, lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The manifest text of rows (sorted by index by the caller).
pub fn to_jsonl(rows: &[Row]) -> anyhow::Result<String> {
    let mut text = String::new();
    for r in rows {
        text.push_str(&serde_json::to_string(r)?);
        text.push('\n');
    }
    Ok(text)
}

/// Reads `dir/manifest.jsonl`.
pub fn read(dir: &Path) -> anyhow::Result<Vec<Row>> {
    let path = dir.join(MANIFEST);
    let bytes = crate::bounded_read::read_whole(&path, &crate::limits::MAX_READ_BYTES)
        .with_context(|| format!("{}: cannot read the manifest", path.display()))?;
    let text = String::from_utf8_lossy(&bytes);
    text.lines()
        .enumerate()
        .map(|(k, line)| {
            serde_json::from_str(line)
                .with_context(|| format!("{} line {}: not a manifest row", path.display(), k + 1))
        })
        .collect()
}
