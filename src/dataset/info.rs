//! `dataset.json`: what a dataset directory holds (its identity: scenario
//! hash, seed, count, shard, split rule) and, once complete, its counts per
//! class and split. The identity decides whether a directory may be
//! resumed or merged; anything else about it is descriptive.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::Path;
use std::str::FromStr;

use anyhow::Context;
use serde::{Deserialize, Serialize};

use super::manifest::{Row, sha256_hex};
use super::recorder::Layout;
use super::scenario::DatasetScenario;
use super::split::{SplitRule, counts_per_split};

/// File name of the description inside a dataset directory.
pub const DATASET_JSON: &str = "dataset.json";
/// Format tag of `dataset.json`.
pub const FORMAT: &str = "rubsim-dataset/1";

/// Shard I of N (0-based): the indices with index % N == I.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 0 ≤ index < count.
    pub index: u64,
    /// Number of shards, ≥ 1.
    pub count: u64,
}

impl Shard {
    /// Whether recording `i` belongs to this shard.
    pub fn holds(self, i: u64) -> bool {
        i % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "--shard {s}: allowed: I/N with whole numbers N ≥ 1 and 0 ≤ I < N (0-based), \
                 e.g. 0/4 … 3/4"
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// What makes two directories the same dataset (or shards of it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identity {
    /// rubsim version: another version may draw or write other bytes.
    pub rubsim_version: String,
    /// Dataset family name.
    pub name: String,
    /// Dataset seed.
    pub seed: u64,
    /// sha256 of the scenario as canonical JSON plus its file name (the
    /// name is recorded in every file).
    pub scenario_sha256: String,
    /// Recordings in the whole dataset (indices 0..count).
    pub count: u64,
    /// The shard this directory holds; absent: all of it.
    pub shard: Option<Shard>,
    /// Split rule.
    pub split: SplitRule,
    /// How each recording is stored.
    pub layout: Layout,
}

impl Identity {
    /// The identity of generating `count` recordings of `d`.
    pub fn new(
        d: &DatasetScenario,
        count: u64,
        shard: Option<Shard>,
        split: SplitRule,
        layout: Layout,
    ) -> anyhow::Result<Identity> {
        Ok(Identity {
            rubsim_version: env!("CARGO_PKG_VERSION").into(),
            name: d.file.name.clone(),
            seed: d.file.seed,
            scenario_sha256: scenario_sha256(d)?,
            count,
            shard,
            split,
            layout,
        })
    }

    /// The fields where `requested` differs from this (existing) identity,
    /// with both values.
    pub fn differences(&self, requested: &Identity) -> anyhow::Result<Vec<String>> {
        let (a, b) = (
            serde_json::to_value(self)?,
            serde_json::to_value(requested)?,
        );
        let (a, b) = (a.as_object().unwrap(), b.as_object().unwrap());
        Ok(a.iter()
            .filter(|(k, v)| b.get(*k) != Some(*v))
            .map(|(k, v)| format!("{k}: {v} here, {} requested", b[k]))
            .collect())
    }
}

/// sha256 (hex) of the scenario as canonical JSON plus its file name: what
/// every recording of it records, so a file can be told to belong to it.
pub fn scenario_sha256(d: &DatasetScenario) -> anyhow::Result<String> {
    let name = d.path.file_name().map(|n| n.to_string_lossy().into_owned());
    let text = serde_json::to_string(&serde_json::json!({
        "file_name": name,
        "scenario": d.file,
    }))?;
    Ok(sha256_hex(text.as_bytes()))
}

/// The whole of `dataset.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DatasetInfo {
    /// [`FORMAT`].
    pub format: String,
    /// What the directory is.
    pub identity: Identity,
    /// The split rule in words.
    pub split_rule: String,
    /// The scenario as parsed (JSON).
    pub scenario: serde_json::Value,
    /// Scenario file name.
    pub scenario_file: Option<String>,
    /// Whether every recording of the identity is present and in the
    /// manifest.
    pub complete: bool,
    /// Recordings in the manifest.
    pub recordings: u64,
    /// Counts per class.
    pub classes: BTreeMap<String, u64>,
    /// Counts per split.
    pub splits: BTreeMap<String, u64>,
    /// Builds per split.
    pub builds_per_split: BTreeMap<String, u64>,
    /// Counts per class within each split.
    pub classes_per_split: BTreeMap<String, BTreeMap<String, u64>>,
}

impl DatasetInfo {
    /// The description of a dataset of `d` still being generated: no rows.
    pub fn new(d: &DatasetScenario, identity: Identity) -> anyhow::Result<DatasetInfo> {
        Ok(DatasetInfo {
            format: FORMAT.into(),
            split_rule: identity.split.to_string(),
            identity,
            scenario: serde_json::to_value(&d.file)?,
            scenario_file: d.path.file_name().map(|n| n.to_string_lossy().into_owned()),
            complete: false,
            recordings: 0,
            classes: BTreeMap::new(),
            splits: BTreeMap::new(),
            builds_per_split: BTreeMap::new(),
            classes_per_split: BTreeMap::new(),
        })
    }

    /// The same description, complete, counting `rows`.
    pub fn with_rows(&self, rows: &[Row]) -> DatasetInfo {
        let mut classes = BTreeMap::new();
        let mut splits = BTreeMap::new();
        let mut builds = BTreeMap::<String, BTreeSet<u64>>::new();
        for r in rows {
            *classes.entry(r.class.clone()).or_default() += 1;
            *splits.entry(r.split.name().to_string()).or_default() += 1;
            builds
                .entry(r.split.name().into())
                .or_default()
                .insert(r.build);
        }
        DatasetInfo {
            complete: true,
            recordings: rows.len() as u64,
            classes,
            splits,
            builds_per_split: builds
                .into_iter()
                .map(|(k, v)| (k, v.len() as u64))
                .collect(),
            classes_per_split: counts_per_split(rows.iter().map(|r| (r.split, r.class.as_str()))),
            ..self.clone()
        }
    }

    /// Reads `dir/dataset.json`, if there is one.
    pub fn read(dir: &Path) -> anyhow::Result<Option<DatasetInfo>> {
        let path = dir.join(DATASET_JSON);
        if !path.exists() {
            return Ok(None);
        }
        let bytes = crate::bounded_read::read_whole(&path, &crate::limits::MAX_READ_BYTES)
            .with_context(|| format!("{}", path.display()))?;
        let info = serde_json::from_slice(&bytes).with_context(|| {
            format!(
                "{}: not a rubsim dataset description ({FORMAT})",
                path.display()
            )
        })?;
        Ok(Some(info))
    }

    /// Writes `dir/dataset.json` atomically.
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        let mut text = serde_json::to_string_pretty(self)?;
        text.push('\n');
        Ok(crate::atomic::write_bytes(
            &dir.join(DATASET_JSON),
            text.as_bytes(),
        )?)
    }
}
