//! The plain-data recording that the simulator fills and the writer stores.
//!
//! Times are seconds since the recording's start unless a name says `_ns`;
//! every signal carries its unit by name (SI: m/s², N, s; rotor speed in rpm).

use std::collections::BTreeMap;

/// 2020-01-01T00:00:00Z in ns since the Unix epoch: the start time of every
/// rubsim file, so viewers show a sane clock and files line up in time.
pub const DEFAULT_START_TIME_NS: u64 = 1_577_836_800_000_000_000;

/// One recording: one simulated run, one file.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Absolute time of sample 0 of every signal, ns since the Unix epoch
    /// (normally [`DEFAULT_START_TIME_NS`]).
    pub start_time_ns: u64,
    /// Accelerometer signals as a sensor chain would deliver them (m/s²).
    pub accel: Vec<Signal>,
    /// Ground-truth signals (clean acceleration m/s², contact force N, …),
    /// each at its own rate.
    pub truth: Vec<Signal>,
    /// Once-per-revolution tachometer pulses, one train per spool.
    pub tach: Vec<TachTrain>,
    /// Rotor speed of each spool as a time series (rpm).
    pub speeds: Vec<SpeedSeries>,
    /// Contact episodes, ordered by start time.
    pub rub_events: Vec<RubEvent>,
    /// Whether any blade touches the casing, sample by sample.
    pub rub_state: RubState,
    /// Facts that do not depend on the class (dataset, index, build, blade
    /// count, version): the measured file's `rubsim.recording` record.
    pub info: BTreeMap<String, String>,
    /// The file's label: class, severity, sampled parameters, seed, version.
    pub label: BTreeMap<String, String>,
    /// Flat scenario parameters (name → value with its unit in the name).
    pub parameters: BTreeMap<String, String>,
    /// The full nested scenario configuration, as JSON text.
    pub scenario_json: String,
}

impl Recording {
    /// The blade count N of the `rubsim.recording` record: `Ok(None)` when
    /// absent, an error naming the value when it is not a whole number.
    pub(crate) fn blade_count(&self) -> anyhow::Result<Option<usize>> {
        (self.info.get("blades"))
            .map(|b| {
                b.parse().map_err(|_| {
                    anyhow::anyhow!("rubsim.recording 'blades' = {b:?} is not a whole number")
                })
            })
            .transpose()
    }

    /// The non-empty `/speed/<spool>` series.
    pub(crate) fn speed_series(&self, spool: &str) -> Option<&SpeedSeries> {
        (self.speeds.iter()).find(|s| s.spool == spool && !s.rpm.is_empty())
    }

    /// The non-empty tach pulse train of `spool` (s).
    pub(crate) fn tach_pulses(&self, spool: &str) -> Option<&[f64]> {
        (self.tach.iter())
            .find(|t| t.spool == spool && !t.pulse_times_s.is_empty())
            .map(|t| t.pulse_times_s.as_slice())
    }
}

/// A uniformly sampled signal; sample `k` is at `k / sample_rate_hz` s.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Unique within its group (accel or truth); no `/`.
    pub name: String,
    /// Unit of the samples, e.g. `m/s^2` or `N`.
    pub unit: String,
    /// Sampling rate in Hz.
    pub sample_rate_hz: f64,
    /// The samples, in `unit`.
    pub samples: Vec<f32>,
    /// Sensor facts (position, direction, every sensor parameter), stored
    /// as given.
    pub metadata: BTreeMap<String, String>,
}

/// Tachometer pulse times of one spool.
#[derive(Debug, Clone, PartialEq)]
pub struct TachTrain {
    /// Spool name, e.g. `lp` or `hp`; no `/`.
    pub spool: String,
    /// Pulse times in s, non-decreasing, ≥ 0.
    pub pulse_times_s: Vec<f64>,
}

/// Rotor speed of one spool, uniformly sampled (so run-ups fit later).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedSeries {
    /// Spool name; no `/`.
    pub spool: String,
    /// Sampling rate in Hz (e.g. 10 Hz).
    pub sample_rate_hz: f64,
    /// Speed in rpm at each sample.
    pub rpm: Vec<f64>,
}

/// One blade-casing contact episode.
#[derive(Debug, Clone, PartialEq)]
pub struct RubEvent {
    /// Contact start in s.
    pub start_s: f64,
    /// Contact end in s (≥ `start_s`).
    pub end_s: f64,
    /// Index of the blade in contact.
    pub blade: u32,
    /// Largest normal contact force in the episode, N.
    pub peak_force_n: f64,
    /// Largest blade-tip penetration into the casing in the episode, m.
    pub peak_penetration_m: f64,
}

/// Contact flag per sample: true while any blade touches the casing.
#[derive(Debug, Clone, PartialEq)]
pub struct RubState {
    /// Sampling rate in Hz (normally the simulator's output rate).
    pub sample_rate_hz: f64,
    /// One flag per sample.
    pub in_contact: Vec<bool>,
}
