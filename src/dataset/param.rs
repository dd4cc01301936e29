//! A scenario parameter: a fixed value or a distribution to draw from.
//! In TOML: `x = 3.0`, `x = { uniform = [lo, hi] }`,
//! `x = { log_uniform = [lo, hi] }`,
//! `x = { normal = { mean = m, std = s, low = a, high = b } }` (truncated to
//! [a, b], drawn exactly by the inverse CDF),
//! `x = { choice = { values = [...], weights = [...] } }`.

use rand::RngExt;
use rand::rngs::StdRng;
use serde::{Deserialize, Deserializer, Serialize};

use super::truncated_normal::{TruncatedNormal, window_probability};
use crate::input::{Checker, InputError};

/// Least probability the untruncated normal may give the window [low,
/// high]: below it the window is almost surely a mistake (1e-9: the mean
/// 6σ from the window).
pub const MIN_WINDOW_PROBABILITY: f64 = 1e-9;

/// A parameter as written.
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    Uniform(#[serde(deserialize_with = "pair")] [f64; 2]),
    /// Log-uniform on [lo, hi], 0 < lo.
    LogUniform(#[serde(deserialize_with = "pair")] [f64; 2]),
    /// Normal, truncated to [low, high].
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

/// `[lo, hi]`: exactly two numbers (serde's array reader would ignore a
/// third).
fn pair<'de, D: Deserializer<'de>>(deserializer: D) -> Result<[f64; 2], D::Error> {
    let v = Vec::<f64>::deserialize(deserializer)?;
    <[f64; 2]>::try_from(v.as_slice())
        .map_err(|_| serde::de::Error::invalid_length(v.len(), &"two numbers [lo, hi]"))
}

/// A number is a fixed value, a table a distribution; a table is read as
/// [`Dist`] so its own errors (an unknown distribution, a missing field)
/// reach the user instead of serde's "did not match any variant of
/// untagged enum".
impl<'de> Deserialize<'de> for Param {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Param;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "a number or a distribution table ({ uniform = [lo, hi] }, { log_uniform = \
                     [lo, hi] }, { normal = { mean, std, low, high } }, { choice = { values, \
                     weights } })",
                )
            }
            fn visit_f64<E>(self, v: f64) -> Result<Param, E> {
                Ok(Param::Fixed(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Param, E> {
                Ok(Param::Fixed(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Param, E> {
                Ok(Param::Fixed(v as f64))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<Param, A::Error> {
                Dist::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(Param::Drawn)
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

impl Param {
    /// The smallest and largest value a draw can take.
    pub fn bounds(&self) -> (f64, f64) {
        match self {
            Param::Fixed(v) => (*v, *v),
            Param::Drawn(Dist::Uniform([lo, hi]) | Dist::LogUniform([lo, hi])) => (*lo, *hi),
            Param::Drawn(Dist::Normal(n)) => (n.low, n.high),
            Param::Drawn(Dist::Choice(ch)) => ch
                .values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(*v), hi.max(*v))
                }),
        }
    }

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
                let p = window_probability(n.mean, n.std, n.low, n.high);
                if p.is_nan() || p < MIN_WINDOW_PROBABILITY {
                    return Err(c.fail(
                        &format!("{path}.normal"),
                        &format!("low {} high {} (probability {p:.1e})", n.low, n.high),
                        &format!(
                            "a window [low, high] that the normal (mean {}, std {}) hits with \
                             probability ≥ {MIN_WINDOW_PROBABILITY:e}",
                            n.mean, n.std
                        ),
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
                TruncatedNormal::new(n.mean, n.std, n.low, n.high).draw(rng.random::<f64>())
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
