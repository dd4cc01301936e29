//! Train / validation / test assignment by engine build (group), never by
//! file, so no build's recordings sit in two splits. Every rule is a
//! deterministic function of the dataset seed, the builds and the ratios.

use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::draw::draw;
use super::scenario::DatasetScenario;

/// One of the three splits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Split {
    /// Fitted on.
    Train,
    /// Tuned on.
    Validation,
    /// Reported on.
    Test,
}

impl Split {
    /// All splits, in order.
    pub const ALL: [Split; 3] = [Split::Train, Split::Validation, Split::Test];

    /// The name used in the manifest.
    pub fn name(self) -> &'static str {
        match self {
            Split::Train => "train",
            Split::Validation => "validation",
            Split::Test => "test",
        }
    }
}

/// Fractions of builds for train, validation and test (each in [0, 1],
/// summing to 1 within 1e-9).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SplitRatios(pub [f64; 3]);

impl FromStr for SplitRatios {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let allowed = "allowed: three fractions train,validation,test in [0, 1] summing to 1, \
                       e.g. 0.7,0.15,0.15";
        let parts: Vec<f64> = s
            .split(',')
            .map(|p| p.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| format!("--split-ratios {s}: {allowed}"))?;
        let ratios: [f64; 3] = parts
            .try_into()
            .map_err(|_| format!("--split-ratios {s}: {allowed}"))?;
        let in_range = ratios.iter().all(|r| (0.0..=1.0).contains(r));
        if !in_range || (ratios.iter().sum::<f64>() - 1.0).abs() > 1e-9 {
            return Err(format!("--split-ratios {s}: {allowed}"));
        }
        Ok(SplitRatios(ratios))
    }
}

/// What a split is drawn from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum SplitBy {
    /// Random by build: a hash of (seed, build) → uniform in [0, 1) →
    /// split by the cumulative ratios (i.i.d. builds).
    Build,
    /// Condition shift: builds ranked by inner-spool speed; the slowest
    /// fraction train, the next validation, the fastest test.
    Speed,
}

/// A complete split rule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SplitRule {
    /// What the split follows.
    pub by: SplitBy,
    /// Fractions of builds.
    pub ratios: SplitRatios,
}

impl fmt::Display for SplitRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [a, b, c] = self.ratios.0;
        match self.by {
            SplitBy::Build => write!(
                f,
                "by build: u = top 53 bits of the first 8 bytes (big-endian) of sha256(\"rubsim-split\" \
                 || seed u64 LE || build u64 LE) / 2^53; train if u < {a}, validation if u < {a} + {b}, else test"
            ),
            SplitBy::Speed => write!(
                f,
                "by speed: builds ranked by their nominal inner-spool speed (ties by build id); the lowest {a} \
                 of builds train, the next {b} validation, the highest {c} test"
            ),
        }
    }
}

/// Uniform in [0, 1) from (seed, build): the top 53 bits of sha256's
/// first 8 bytes, so every value is an exact f64.
pub fn build_uniform(seed: u64, build: u64) -> f64 {
    let mut h = Sha256::new();
    h.update(b"rubsim-split");
    h.update(seed.to_le_bytes());
    h.update(build.to_le_bytes());
    let d = h.finalize();
    let x = u64::from_be_bytes(d[..8].try_into().expect("sha256 has 32 bytes"));
    (x >> 11) as f64 / (1u64 << 53) as f64
}

/// The split of a value u in [0, 1) under the cumulative ratios.
pub fn split_of_uniform(u: f64, ratios: SplitRatios) -> Split {
    let [a, b, _] = ratios.0;
    if u < a {
        Split::Train
    } else if u < a + b {
        Split::Validation
    } else {
        Split::Test
    }
}

/// The split of every build of a dataset of `count` recordings.
pub fn assign(d: &DatasetScenario, rule: SplitRule, count: u64) -> anyhow::Result<Vec<Split>> {
    let per_build = d.file.recordings_per_build;
    let builds = count.div_ceil(per_build);
    match rule.by {
        SplitBy::Build => Ok((0..builds)
            .map(|b| split_of_uniform(build_uniform(d.file.seed, b), rule.ratios))
            .collect()),
        SplitBy::Speed => {
            let speeds = (0..builds)
                .map(|b| {
                    let p = draw(d, b * per_build)?.parameters;
                    Ok(p["operating.build_speed_rpm"].parse::<f64>()?)
                })
                .collect::<anyhow::Result<Vec<f64>>>()?;
            Ok(rank_split(&speeds, rule.ratios))
        }
    }
}

/// Splits items by rank of their value: rank r of n goes by (r + 0.5) / n.
pub fn rank_split(values: &[f64], ratios: SplitRatios) -> Vec<Split> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]).then(i.cmp(&j)));
    let mut out = vec![Split::Train; values.len()];
    let n = values.len() as f64;
    for (rank, &i) in order.iter().enumerate() {
        out[i] = split_of_uniform((rank as f64 + 0.5) / n, ratios);
    }
    out
}

/// Counts of `key` values per split.
pub fn counts_per_split<'a>(
    rows: impl Iterator<Item = (Split, &'a str)>,
) -> BTreeMap<String, BTreeMap<String, u64>> {
    let mut out: BTreeMap<String, BTreeMap<String, u64>> = BTreeMap::new();
    for (split, key) in rows {
        *out.entry(split.name().into())
            .or_default()
            .entry(key.into())
            .or_default() += 1;
    }
    out
}
