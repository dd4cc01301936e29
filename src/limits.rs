//! Documented ceilings on the work and memory an input may ask for.
//!
//! Every size that an input file, a recording or the command line implies
//! (degrees of freedom, integration steps, recordings, Campbell speeds,
//! bytes read) is estimated before anything is allocated and compared with
//! one of these limits, so no input can reach an allocation failure, an
//! overflow or a run that never ends. Each limit has a default sized for
//! the 24 GiB, 2-core machines rubsim is developed on and can be raised
//! through its environment variable (`RUBSIM_MAX_…=N`) on a larger
//! machine; docs/limits.md lists them.

use std::fmt;

/// One limit: a name, a default and the variable that overrides it.
#[derive(Debug, Clone, Copy)]
pub struct Limit {
    /// Environment variable that overrides the default, e.g. `RUBSIM_MAX_DOF`.
    pub env: &'static str,
    /// The default value.
    pub default: u64,
    /// Unit of the value, in words (`degrees of freedom`, `bytes`, …).
    pub unit: &'static str,
}

/// Lateral degrees of freedom of a model (4 per node): the modal solve
/// holds 6 dense n × n matrices and is O(n³); 4000 DOF need ≈ 0.8 GB and
/// about a minute per solve on one core.
pub const MAX_DOF: Limit = Limit {
    env: "RUBSIM_MAX_DOF",
    default: 4000,
    unit: "degrees of freedom",
};

/// Internal integration steps of one run (settle + recording + filter
/// pads): every probe is kept at the internal rate, 8 bytes per step, so
/// 2e7 steps of 8 probes are 1.3 GB (the default dataset scenario needs
/// 3.3e5).
pub const MAX_STEPS: Limit = Limit {
    env: "RUBSIM_MAX_STEPS",
    default: 20_000_000,
    unit: "integration steps",
};

/// Samples one run holds: integration steps times (probes + 2 rub-force
/// components) at the internal rate, 8 bytes each (2e8: 1.6 GB); for a
/// dataset recording also a measured and a truth series per sensor at the
/// output rate. A dataset run has two probes per radial sensor, one per x
/// or y sensor.
pub const MAX_RUN_SAMPLES: Limit = Limit {
    env: "RUBSIM_MAX_RUN_SAMPLES",
    default: 200_000_000,
    unit: "samples",
};

/// Blades of one rubbing row: the contact force is evaluated for every
/// blade at every step (real rows have tens to about a hundred blades).
pub const MAX_BLADES: Limit = Limit {
    env: "RUBSIM_MAX_BLADES",
    default: 1000,
    unit: "blades",
};

/// Recordings of one dataset (`generate --count`): the plan and manifest
/// hold a row per recording.
pub const MAX_RECORDINGS: Limit = Limit {
    env: "RUBSIM_MAX_RECORDINGS",
    default: 10_000_000,
    unit: "recordings",
};

/// Speeds of one Campbell diagram (`campbell --steps`), each one damped
/// eigenproblem.
pub const MAX_CAMPBELL_SPEEDS: Limit = Limit {
    env: "RUBSIM_MAX_CAMPBELL_SPEEDS",
    default: 10_000,
    unit: "speeds",
};

/// Size of a model or scenario file (TOML): real ones are a few kB.
pub const MAX_TOML_BYTES: Limit = Limit {
    env: "RUBSIM_MAX_TOML_BYTES",
    default: 4 << 20,
    unit: "bytes",
};

/// Size of a recording (MCAP) or dataset file read whole into memory: a
/// 2 s recording of the default scenario is about 1.5 MB.
pub const MAX_READ_BYTES: Limit = Limit {
    env: "RUBSIM_MAX_READ_BYTES",
    default: 2 << 30,
    unit: "bytes",
};

/// Why a limit refused an input, or why its override could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LimitError {
    /// The input needs more than the limit allows.
    #[error(
        "{what} needs {needed} {unit}, above the limit of {limit} {unit}; raise it with the \
         environment variable {env}=N if the machine can take it (docs/limits.md)"
    )]
    Exceeded {
        /// What was estimated, naming the input.
        what: String,
        /// The estimate.
        needed: Needed,
        /// The limit in force.
        limit: u64,
        /// Its unit.
        unit: &'static str,
        /// Its variable.
        env: &'static str,
    },
    /// The environment variable holds no whole number.
    #[error("environment variable {env} = {value:?}: allowed: a whole number ≥ 1")]
    BadOverride {
        /// The variable.
        env: &'static str,
        /// What it holds.
        value: String,
    },
}

/// An estimate, exact or too large for any integer type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needed {
    /// A count.
    Count(u64),
    /// More than `u64::MAX` (or not finite).
    Unbounded,
}

impl fmt::Display for Needed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Needed::Count(n) => write!(f, "{n}"),
            Needed::Unbounded => f.write_str("more than 1.8e19"),
        }
    }
}

impl Limit {
    /// The limit in force: the environment override, else the default.
    pub fn value(&self) -> Result<u64, LimitError> {
        match std::env::var(self.env) {
            Err(_) => Ok(self.default),
            Ok(text) => match text.trim().parse::<u64>() {
                Ok(v) if v >= 1 => Ok(v),
                _ => Err(LimitError::BadOverride {
                    env: self.env,
                    value: text,
                }),
            },
        }
    }

    /// Checks an integer estimate for `what` (which names the input).
    pub fn check(&self, what: impl fmt::Display, needed: u64) -> Result<(), LimitError> {
        self.refuse_above(what, Needed::Count(needed))
    }

    /// Checks an estimate computed in floating point (it may be huge, or
    /// not finite when an input makes a step zero).
    pub fn check_f64(&self, what: impl fmt::Display, needed: f64) -> Result<(), LimitError> {
        let needed = if needed.is_finite() && needed < u64::MAX as f64 {
            Needed::Count(needed.max(0.0).ceil() as u64)
        } else {
            Needed::Unbounded
        };
        self.refuse_above(what, needed)
    }

    fn refuse_above(&self, what: impl fmt::Display, needed: Needed) -> Result<(), LimitError> {
        let limit = self.value()?;
        match needed {
            Needed::Count(n) if n <= limit => Ok(()),
            _ => Err(LimitError::Exceeded {
                what: what.to_string(),
                needed,
                limit,
                unit: self.unit,
                env: self.env,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_at_the_limit_pass_and_above_it_are_refused_naming_the_variable() {
        assert!(MAX_BLADES.check("rub.blades", 1000).is_ok());
        let e = MAX_BLADES.check("rub.blades", 1001).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("rub.blades needs 1001 blades")
                && text.contains("limit of 1000")
                && text.contains("RUBSIM_MAX_BLADES"),
            "{text}"
        );
        assert!(MAX_STEPS.check_f64("run", f64::INFINITY).is_err());
        assert!(MAX_STEPS.check_f64("run", 1e30).is_err());
        assert!(MAX_STEPS.check_f64("run", f64::NAN).is_err());
        assert!(MAX_STEPS.check_f64("run", 19_999_999.5).is_ok());
        assert!(MAX_STEPS.check_f64("run", 20_000_000.5).is_err());
    }
}
