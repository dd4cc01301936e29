//! A scenario parameter: a fixed value or a distribution to draw from.
//! In TOML: `x = 3.0`, `x = { uniform = [lo, hi] }`,
//! `x = { log_uniform = [lo, hi] }`,
//! `x = { normal = { mean = m, std = s, low = a, high = b } }` (truncated by
//! redrawing), `x = { choice = { values = [...], weights = [...] } }`.

use rand::RngExt;
use rand::rngs::StdRng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::input::{Checker, InputError};

/// A parameter as written.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum Param {
    /// A fixed value.
    Fixed(f64),
    /// A distribution.
    Drawn(Dist),
}

/// The distributions a parameter can follow.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Dist {
    /// Uniform on [lo, hi].
    Uniform([f64; 2]),
    /// Log-uniform on [lo, hi], 0 < lo.
    LogUniform([f64; 2]),
    /// Normal, truncated to [low, high] by redrawing.
    Normal(NormalSpec),
    /// One of `values`, with relative `weights` (equal if absent).
    Choice(ChoiceSpec),
}

/// A truncated normal.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NormalSpec {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (> 0).
    pub std: f64,
    /// Lower bound.
    pub low: f64,
    /// Upper bound.
    pub high: f64,
}

/// A weighted choice.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ChoiceSpec {
    /// The values.
    pub values: Vec<f64>,
    /// Relative weights, one per value (≥ 0, not all 0).
    #[serde(default)]
    pub weights: Vec<f64>,
}

impl Param {
    /// Checks the parameter and that every value it can take lies in
    /// `[low, high]` (`allowed` describes that range, with its unit).
    pub fn check(
        &self,
        c: &Checker,
        path: &str,
        low: f64,
        high: f64,
        allowed: &str,
    ) -> Result<(), InputError> {
        let inside = |p: &str, v: f64| c.within(p, v, low, high, allowed);
        match self {
            Param::Fixed(v) => inside(path, *v),
            Param::Drawn(Dist::Uniform([lo, hi])) | Param::Drawn(Dist::LogUniform([lo, hi])) => {
                let kind = if matches!(self, Param::Drawn(Dist::Uniform(_))) {
                    "uniform"
                } else {
                    "log_uniform"
                };
                inside(&format!("{path}.{kind}[0]"), *lo)?;
                inside(&format!("{path}.{kind}[1]"), *hi)?;
                if lo > hi {
                    return Err(c.fail(
                        &format!("{path}.{kind}"),
                        &format!("[{lo}, {hi}]"),
                        "low ≤ high",
                    ));
                }
                if kind == "log_uniform" && *lo <= 0.0 {
                    return Err(c.fail(
                        &format!("{path}.log_uniform[0]"),
                        &lo.to_string(),
                        "> 0 (log-uniform)",
                    ));
                }
                Ok(())
            }
            Param::Drawn(Dist::Normal(n)) => {
                c.positive(
                    &format!("{path}.normal.std"),
                    n.std,
                    "same unit as the mean",
                )?;
                c.finite(&format!("{path}.normal.mean"), n.mean)?;
                inside(&format!("{path}.normal.low"), n.low)?;
                inside(&format!("{path}.normal.high"), n.high)?;
                if n.low >= n.high {
                    return Err(c.fail(
                        &format!("{path}.normal"),
                        &format!("low {} high {}", n.low, n.high),
                        "low < high",
                    ));
                }
                if n.mean < n.low - 5.0 * n.std || n.mean > n.high + 5.0 * n.std {
                    return Err(c.fail(
                        &format!("{path}.normal.mean"),
                        &n.mean.to_string(),
                        "within 5 std of [low, high]",
                    ));
                }
                Ok(())
            }
            Param::Drawn(Dist::Choice(ch)) => {
                if ch.values.is_empty() {
                    return Err(c.fail(
                        &format!("{path}.choice.values"),
                        "[]",
                        "at least one value",
                    ));
                }
                for (i, v) in ch.values.iter().enumerate() {
                    inside(&format!("{path}.choice.values[{i}]"), *v)?;
                }
                if !ch.weights.is_empty() {
                    if ch.weights.len() != ch.values.len() {
                        return Err(c.fail(
                            &format!("{path}.choice.weights"),
                            &format!("{} weights", ch.weights.len()),
                            &format!("one weight per value ({})", ch.values.len()),
                        ));
                    }
                    for (i, w) in ch.weights.iter().enumerate() {
                        c.non_negative(
                            &format!("{path}.choice.weights[{i}]"),
                            *w,
                            "relative weight",
                        )?;
                    }
                    if ch.weights.iter().sum::<f64>() <= 0.0 {
                        return Err(c.fail(
                            &format!("{path}.choice.weights"),
                            "all 0",
                            "at least one weight > 0",
                        ));
                    }
                }
                Ok(())
            }
        }
    }

    /// The largest value the parameter can take.
    pub fn largest(&self) -> f64 {
        match self {
            Param::Fixed(v) => *v,
            Param::Drawn(Dist::Uniform([_, hi]) | Dist::LogUniform([_, hi])) => *hi,
            Param::Drawn(Dist::Normal(n)) => n.high,
            Param::Drawn(Dist::Choice(ch)) => ch.values.iter().copied().fold(f64::MIN, f64::max),
        }
    }

    /// Draws a value. A fixed parameter consumes no random number, so
    /// fixing one parameter leaves the draws of the others unchanged.
    pub fn draw(&self, rng: &mut StdRng) -> f64 {
        match self {
            Param::Fixed(v) => *v,
            Param::Drawn(Dist::Uniform([lo, hi])) => lo + (hi - lo) * rng.random::<f64>(),
            Param::Drawn(Dist::LogUniform([lo, hi])) => {
                (lo.ln() + (hi.ln() - lo.ln()) * rng.random::<f64>()).exp()
            }
            Param::Drawn(Dist::Normal(n)) => {
                let normal = Normal::new(n.mean, n.std).expect("checked: std > 0");
                loop {
                    let v = normal.sample(rng);
                    if (n.low..=n.high).contains(&v) {
                        return v;
                    }
                }
            }
            Param::Drawn(Dist::Choice(ch)) => {
                let weights: Vec<f64> = if ch.weights.is_empty() {
                    vec![1.0; ch.values.len()]
                } else {
                    ch.weights.clone()
                };
                let mut u = rng.random::<f64>() * weights.iter().sum::<f64>();
                for (v, w) in ch.values.iter().zip(&weights) {
                    if u < *w {
                        return *v;
                    }
                    u -= w;
                }
                *ch.values.last().expect("checked: not empty")
            }
        }
    }
}
