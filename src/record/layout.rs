//! Names shared by writer and reader: topics, channel-metadata keys,
//! metadata-record and attachment names, and the sample → log-time map.

use std::path::{Path, PathBuf};

/// Version of this layout, stored in the `rubsim.format` metadata record.
/// 2: the `content` of a file (complete, or a measured recording with its
/// truth sidecar) and the `rubsim.recording` record. 3: min/max/RMS
/// envelopes instead of low-passed previews, optional per-sample topics,
/// `/rub/log` (`foxglove.Log`) and `/rub/contact`.
pub const FORMAT_VERSION: &str = "3";

/// Metadata record: facts about the recording that do not depend on its
/// class (dataset, index, build, blade count, rubsim version): what an
/// engine-monitoring system knows without being told the diagnosis.
pub const RECORDING_RECORD: &str = "rubsim.recording";

/// What one file holds, stored as `content` in the `rubsim.format` record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Content {
    /// Everything in one file: measured channels, truth, label.
    Complete,
    /// The measured channels only (accelerometers, tachometers, speeds),
    /// stored uncompressed so the file's size is the same for every class;
    /// its truth sidecar is [`truth_path`] of it.
    Measured,
    /// The ground truth of a measured file: truth signals, rub events and
    /// state, label, parameters and the scenario.
    Truth,
}

impl Content {
    /// The name stored in the file.
    pub fn name(self) -> &'static str {
        match self {
            Content::Complete => "complete",
            Content::Measured => "measured",
            Content::Truth => "truth",
        }
    }

    /// The content named `name`, if any.
    pub fn from_name(name: &str) -> Option<Content> {
        [Content::Complete, Content::Measured, Content::Truth]
            .into_iter()
            .find(|c| c.name() == name)
    }

    /// Whether a file of this content holds the measured channels.
    pub fn has_measured(self) -> bool {
        self != Content::Truth
    }

    /// Whether a file of this content holds the truth and label.
    pub fn has_truth(self) -> bool {
        self != Content::Measured
    }
}

/// The truth sidecar of a measured file: `rec_000001.mcap` →
/// `rec_000001.truth.mcap`, in the same folder.
pub fn truth_path(measured: &Path) -> PathBuf {
    let stem = measured
        .file_stem()
        .map_or_else(Default::default, |s| s.to_os_string());
    let mut name = stem;
    name.push(".truth.mcap");
    measured.with_file_name(name)
}

/// Metadata record: the label (class, severity, sampled parameters, seed, version).
pub const LABEL_RECORD: &str = "rubsim.label";
/// Metadata record: flat scenario parameters.
pub const PARAMETERS_RECORD: &str = "rubsim.parameters";
/// Metadata record: layout facts (`format_version`, `start_time_ns`, …).
pub const FORMAT_RECORD: &str = "rubsim.format";
/// Attachment holding the full nested scenario configuration.
pub const SCENARIO_ATTACHMENT: &str = "scenario.json";
/// Media type of [`SCENARIO_ATTACHMENT`].
pub const SCENARIO_MEDIA_TYPE: &str = "application/json";

/// Channel-metadata keys. Values are text; numbers are written with Rust's
/// shortest round-trip formatting, so they parse back bit-exact.
pub mod key {
    /// What the channel carries: one of the `role` constants.
    pub const ROLE: &str = "role";
    /// Signal name, or spool name for tach and speed channels.
    pub const NAME: &str = "name";
    /// Unit of the channel's values (`m/s^2`, `N`, `s`, `rpm`, `1`; for rub
    /// events `s, N, m`: times, force, penetration).
    pub const UNIT: &str = "unit";
    /// Rate of the channel's samples in Hz (absent for tach and events).
    pub const SAMPLE_RATE_HZ: &str = "sample_rate_hz";
    /// Total number of values: samples, pulses or events.
    pub const COUNT: &str = "count";
    /// Samples per block message (block channels only).
    pub const BLOCK_SAMPLES: &str = "block_samples";
    /// Topic an envelope, per-sample or contact channel was derived from.
    pub const SOURCE_TOPIC: &str = "source_topic";
    /// What one envelope or contact window holds.
    pub const WINDOW: &str = "window";
    /// Prefix of the caller's sensor metadata keys (`sensor.position`, …).
    pub const SENSOR_PREFIX: &str = "sensor.";
}

/// Values of [`key::ROLE`].
pub mod role {
    /// Accelerometer signal, full rate, blocks.
    pub const ACCEL: &str = "accel";
    /// Ground-truth signal, full rate, blocks.
    pub const TRUTH: &str = "truth";
    /// Min/max/RMS envelope of an accel or truth signal.
    pub const ENVELOPE: &str = "envelope";
    /// An accel or truth signal with one message per sample.
    pub const SAMPLE: &str = "sample";
    /// Tachometer pulses of one spool.
    pub const TACH: &str = "tach";
    /// Rotor speed of one spool.
    pub const SPEED: &str = "speed";
    /// Rub contact episodes.
    pub const RUB_EVENTS: &str = "rub_events";
    /// Rub contact episodes as `foxglove.Log` lines.
    pub const RUB_LOG: &str = "rub_log";
    /// Contact flags in blocks.
    pub const RUB_STATE: &str = "rub_state";
    /// Contact duty and flag per envelope window.
    pub const RUB_CONTACT: &str = "rub_contact";
}

/// Topic of a full-rate signal: `/accel/<name>` or `/truth/<name>`.
pub fn signal_topic(role: &str, name: &str) -> String {
    format!("/{role}/{name}")
}

/// Topic of a signal's envelope: `<source topic>/envelope`.
pub fn envelope_topic(source_topic: &str) -> String {
    format!("{source_topic}/envelope")
}

/// Topic of a signal's per-sample messages: `<source topic>/sample`.
pub fn sample_topic(source_topic: &str) -> String {
    format!("{source_topic}/sample")
}

/// Topic of a spool's tach pulses: `/tach/<spool>`.
pub fn tach_topic(spool: &str) -> String {
    format!("/tach/{spool}")
}

/// Topic of a spool's rotor speed: `/speed/<spool>`.
pub fn speed_topic(spool: &str) -> String {
    format!("/speed/{spool}")
}

/// Topic of the rub events.
pub const RUB_EVENTS_TOPIC: &str = "/rub/events";
/// Topic of the rub events as `foxglove.Log` lines.
pub const RUB_LOG_TOPIC: &str = "/rub/log";
/// Topic of the rub contact state.
pub const RUB_STATE_TOPIC: &str = "/rub/state";
/// Topic of the contact state per envelope window.
pub const RUB_CONTACT_TOPIC: &str = "/rub/contact";

/// Log time in ns of sample `index` of a series at `rate_hz` that starts
/// at `start_ns`, rounded to the nearest ns.
pub fn sample_time_ns(start_ns: u64, index: usize, rate_hz: f64) -> u64 {
    seconds_to_ns(start_ns, index as f64 / rate_hz)
}

/// Log time in ns of `t_s` seconds after `start_ns`, rounded to the nearest
/// ns (`t_s` ≥ 0, checked by the writer's validation).
pub fn seconds_to_ns(start_ns: u64, t_s: f64) -> u64 {
    start_ns + (t_s * 1e9).round() as u64
}
