//! The labelled MCAP recording format: one simulated run per file.
//!
//! # Layout (format version 3)
//! All messages are protobuf (schemas compiled from `proto/` by build.rs:
//! `rubsim.*` and the well-known `foxglove.Log`), interleaved in log-time
//! order in 1 MiB chunks (zstd, except measured files: uncompressed, so
//! their size does not tell the class); log times are ns since the Unix
//! epoch, sample 0 of every signal at [`Recording::start_time_ns`]
//! (normally 2020-01-01T00:00:00Z).
//!
//! | topic | schema | messages |
//! | --- | --- | --- |
//! | `/accel/<name>`, `/truth/<name>` | `rubsim.SampleBlock` | 10 ms blocks of packed float32 samples |
//! | `<signal topic>/envelope` | `rubsim.Envelope` | min, max, RMS of each 1 ms window (`envelope.rs`) |
//! | `<signal topic>/sample` | `rubsim.Sample` | one per sample, only with [`WriteOptions::per_sample`] |
//! | `/tach/<spool>` | `rubsim.TachPulse` | one per pulse, time in s |
//! | `/speed/<spool>` | `rubsim.RotorSpeed` | one per sample (e.g. 10 Hz), rpm |
//! | `/rub/events` | `rubsim.RubEvent` | one per contact episode, typed fields |
//! | `/rub/log` | `foxglove.Log` | one line per contact episode, at its start |
//! | `/rub/state` | `rubsim.RubStateBlock` | 10 ms blocks of 0/1 contact bytes + duty fraction |
//! | `/rub/contact` | `rubsim.ContactWindow` | duty and any-contact flag of each 1 ms window |
//!
//! Measured files hold the accel, tach and speed topics; truth sidecars
//! the truth and rub topics. Channel metadata ([`layout::key`]): `role`,
//! `name`, `unit`, `sample_rate_hz`, `count`, `block_samples`, derived
//! channels' `source_topic` and `window`, sensor metadata as
//! `sensor.<key>`; none depends on the signal's values. Metadata records:
//! `rubsim.recording` (measured), `rubsim.label`, `rubsim.parameters`
//! (truth), `rubsim.format` (format version, content, start time, block
//! duration, envelope rate, per-sample flag, rubsim version); attachment
//! `scenario.json` (application/json, truth). Block and window sizes are
//! [`WriteOptions`].
//!
//! Viewers: `viewers/` holds a Foxglove/Lichtblick layout (envelopes,
//! speeds, contact duty, the rub log) and the Python package (`python/`)
//! converts a recording to a Rerun `.rrd` at full rate.

mod envelope;
mod error;
mod interleave;
pub mod layout;
mod messages;
mod parse;
mod reader;
mod recording;
mod schema;
mod streams;
mod summary;
mod validate;
mod writer;

pub use error::RecordError;
pub use layout::{Content, truth_path};
pub use reader::{Signals, read, read_signals};
pub use recording::{
    DEFAULT_START_TIME_NS, Recording, RubEvent, RubState, Signal, SpeedSeries, TachTrain,
};
pub use summary::{ChannelSummary, ChunkSummary, RecordingSummary, summary};
pub use writer::{WriteOptions, write, write_split, write_with};
