//! A claim of the paper, rubsim's numbers beside it and a verdict. Every
//! number the report prints is a [`Number`] of some claim (or a setting),
//! so `numbers.json` holds all of them at full precision and the report
//! only rounds them for reading.

use serde::Serialize;

/// How rubsim's result stands against a claim.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Verdict {
    /// The claim holds in rubsim as the paper states it.
    Reproduced,
    /// A value of the paper matched within this relative error (%).
    ReproducedWithin {
        /// Largest relative error (%).
        percent: f64,
    },
    /// Part of the claim holds; the reason says which part does not.
    InPart,
    /// The claim does not hold in rubsim; the reason says why.
    Deviation,
}

impl Verdict {
    /// The verdict as the report prints it.
    pub fn text(&self) -> String {
        match self {
            Verdict::Reproduced => "reproduced".into(),
            Verdict::ReproducedWithin { percent } => format!("reproduced within {percent:.2} %"),
            Verdict::InPart => "reproduced in part".into(),
            Verdict::Deviation => "deviation".into(),
        }
    }

    /// `Reproduced` if `holds`, else `Deviation`.
    pub fn holds(holds: bool) -> Verdict {
        if holds {
            Verdict::Reproduced
        } else {
            Verdict::Deviation
        }
    }

    /// Within `limit` % of the paper: `ReproducedWithin` the error
    /// rounded up to 0.01 % (so the printed bound holds); else `Deviation`.
    pub fn within(errors_percent: &[f64], limit: f64) -> Verdict {
        let worst = errors_percent.iter().map(|e| e.abs()).fold(0.0, f64::max);
        if worst <= limit {
            Verdict::ReproducedWithin {
                percent: (worst * 100.0).ceil() / 100.0,
            }
        } else {
            Verdict::Deviation
        }
    }
}

/// How far `value` is from `reference`, in % of it: an error against the
/// paper's number, or a growth over a sweep.
pub fn percent_off(value: f64, reference: f64) -> f64 {
    100.0 * (value / reference - 1.0)
}

/// One number rubsim measured, with its unit and the decimals the report
/// prints it with.
#[derive(Debug, Clone, Serialize)]
pub struct Number {
    /// Key in `numbers.json`, unique over the report (`fig10.rms_node44`).
    pub key: String,
    /// What it is, as the report names it.
    pub label: String,
    /// Value, in `unit`.
    pub value: f64,
    /// Unit (`Hz`, `m/s²`, `dB re 1 m/s²`, `%`, `1`, …).
    pub unit: &'static str,
    /// Decimals printed in the report.
    #[serde(skip)]
    pub decimals: usize,
}

impl Number {
    /// A number named `key` (`label` for the report).
    pub fn new(key: &str, label: &str, value: f64, unit: &'static str, decimals: usize) -> Number {
        Number {
            key: key.into(),
            label: label.into(),
            value,
            unit,
            decimals,
        }
    }

    /// `label value unit`, rounded for reading: `decimals` decimals, more
    /// for a value below 1 so that it keeps three significant digits.
    pub fn text(&self) -> String {
        let unit = match self.unit {
            "1" => String::new(),
            "%" => " %".into(),
            u => format!(" {u}"),
        };
        let v = self.value;
        let decimals = if v != 0.0 && v.abs() < 1.0 && v.is_finite() {
            let significant = (2.0 - v.abs().log10().floor()) as usize;
            self.decimals.max(significant.min(12))
        } else {
            self.decimals
        };
        format!("{} {v:.decimals$}{unit}", self.label)
    }
}

/// A claim of the paper's Section 3 and how rubsim stands against it.
#[derive(Debug, Clone, Serialize)]
pub struct Claim {
    /// Short id, unique (`T2.1`, `F10.impact`).
    pub id: String,
    /// Where the paper says it (`Table 2`, `Sec. 3.2, Fig. 10(d)`).
    pub source: String,
    /// The claim, as the paper makes it.
    pub statement: String,
    /// The paper's value or wording.
    pub paper: String,
    /// rubsim's numbers.
    pub numbers: Vec<Number>,
    /// The verdict.
    pub verdict: Verdict,
    /// One line: why (always given for a deviation or a partial result).
    pub reason: String,
    /// The figures of the report that show it (file names).
    pub figures: Vec<String>,
}

impl Claim {
    /// A claim without numbers yet.
    pub fn new(id: &str, source: &str, statement: &str, paper: &str) -> Claim {
        Claim {
            id: id.into(),
            source: source.into(),
            statement: statement.into(),
            paper: paper.into(),
            numbers: Vec::new(),
            verdict: Verdict::Deviation,
            reason: String::new(),
            figures: Vec::new(),
        }
    }

    /// Adds a number (its key prefixed by the claim's id).
    pub fn number(
        mut self,
        key: &str,
        label: &str,
        value: f64,
        unit: &'static str,
        decimals: usize,
    ) -> Claim {
        let key = format!("{}.{key}", self.id);
        self.numbers
            .push(Number::new(&key, label, value, unit, decimals));
        self
    }

    /// Sets the verdict and its reason.
    pub fn verdict(mut self, verdict: Verdict, reason: impl Into<String>) -> Claim {
        self.verdict = verdict;
        self.reason = reason.into();
        self
    }

    /// Names the figures that show it.
    pub fn figures(mut self, names: &[&str]) -> Claim {
        self.figures = names.iter().map(|n| n.to_string()).collect();
        self
    }
}
