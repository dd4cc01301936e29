//! The labelled MCAP recording format: one simulated run per file.
//!
//! # Layout (format version 1)
//! All messages are protobuf (`rubsim.*` schemas, one `FileDescriptorSet`
//! built in code), zstd-compressed 1 MiB chunks, interleaved in log-time
//! order; log times are ns since the Unix epoch, sample 0 of every signal at
//! [`Recording::start_time_ns`] (normally 2020-01-01T00:00:00Z).
//!
//! | topic | schema | messages |
//! | --- | --- | --- |
//! | `/accel/<name>`, `/truth/<name>` | `rubsim.SampleBlock` | 10 ms blocks of packed float32 samples |
//! | `<signal topic>/preview` | `rubsim.Sample` | one per sample at 1 kHz, low-passed (see `preview.rs`) |
//! | `/tach/<spool>` | `rubsim.TachPulse` | one per pulse, time in s |
//! | `/speed/<spool>` | `rubsim.RotorSpeed` | one per sample (e.g. 10 Hz), rpm |
//! | `/rub/events` | `rubsim.RubEvent` | one per contact episode, `foxglove.Event`-shaped |
//! | `/rub/state` | `rubsim.RubStateBlock` | 10 ms blocks of 0/1 contact bytes + duty fraction |
//!
//! Channel metadata ([`layout::key`]): `role`, `name`, `unit`,
//! `sample_rate_hz`, `count`, `block_samples`, previews' `source_topic` and
//! `filter`, sensor metadata as `sensor.<key>`. Metadata records:
//! `rubsim.label`, `rubsim.parameters`, `rubsim.format` (format version,
//! start time, block duration, preview rate, rubsim version); attachment
//! `scenario.json` (application/json). Block and preview sizes are
//! [`WriteOptions`].
//!
//! In Foxglove or Lichtblick, plot `/accel/<name>/preview.value` against
//! time, `/rub/state.duty` (contact fraction per block) and
//! `/speed/<spool>.rpm`; the full-rate blocks suit the Plot panel's
//! array-index mode and data loaders. Python: `tools/rubsim_mcap.py`.

mod error;
mod interleave;
pub mod layout;
mod messages;
mod parse;
mod preview;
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
pub use summary::{ChannelSummary, RecordingSummary, summary};
pub use writer::{WriteOptions, write, write_split, write_with};
