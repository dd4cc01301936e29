//! Protobuf messages of the recording, as prost structs. Their descriptors,
//! which the file embeds as schemas, are built from the same names and tags
//! in `schema.rs`. proto3 omits zero-valued scalars, so a -0.0 in a
//! single-value field (preview sample, pulse time) reads back as +0.0;
//! packed sample blocks keep every bit.

use prost::Name;

/// Package of every rubsim schema: schema names are `rubsim.<Message>`.
pub(crate) const PACKAGE: &str = "rubsim";

/// Gives each message its fully qualified schema name (`rubsim.<Message>`,
/// via `Name::full_name`).
macro_rules! named {
    ($($ty:ident),*) => {$(
        impl Name for $ty {
            const NAME: &'static str = stringify!($ty);
            const PACKAGE: &'static str = PACKAGE;
        }
    )*};
}
named!(
    SampleBlock,
    Sample,
    TachPulse,
    RotorSpeed,
    KeyValuePair,
    RubEvent,
    RubStateBlock
);

/// Consecutive samples of one signal, in the signal's unit.
#[derive(Clone, PartialEq, prost::Message)]
pub(crate) struct SampleBlock {
    /// Index of `samples[0]` in the whole signal (its time is index / rate).
    #[prost(uint64, tag = "1")]
    pub first_sample: u64,
    /// Samples, packed float32.
    #[prost(float, repeated, tag = "2")]
    pub samples: Vec<f32>,
}

/// One sample of a preview signal, at the message's log time.
#[derive(Clone, PartialEq, prost::Message)]
pub(crate) struct Sample {
    /// Value in the source signal's unit.
    #[prost(float, tag = "1")]
    pub value: f32,
}

/// One tachometer pulse (once per revolution).
#[derive(Clone, PartialEq, prost::Message)]
pub(crate) struct TachPulse {
    /// Pulse time in s since the recording start (exact; the log time is
    /// this rounded to ns).
    #[prost(double, tag = "1")]
    pub time_s: f64,
}

/// Rotor speed of one spool at the message's log time.
#[derive(Clone, PartialEq, prost::Message)]
pub(crate) struct RotorSpeed {
    /// Speed in rpm.
    #[prost(double, tag = "1")]
    pub rpm: f64,
}

/// A key with its value, as in `foxglove.KeyValuePair`.
#[derive(Clone, PartialEq, prost::Message)]
pub(crate) struct KeyValuePair {
    #[prost(string, tag = "1")]
    pub key: String,
    #[prost(string, tag = "2")]
    pub value: String,
}

/// A contact episode, shaped like `foxglove.Event` (absolute start/end
/// time and a metadata map) plus the same facts as typed fields, so that
/// they plot and decode without parsing text.
#[derive(Clone, PartialEq, prost::Message)]
pub(crate) struct RubEvent {
    /// Absolute start time (Unix epoch).
    #[prost(message, optional, tag = "1")]
    pub start_time: Option<prost_types::Timestamp>,
    /// Absolute end time (Unix epoch).
    #[prost(message, optional, tag = "2")]
    pub end_time: Option<prost_types::Timestamp>,
    /// `blade`, `peak_force_n`, `peak_penetration_m`, `start_s`, `end_s` as text.
    #[prost(message, repeated, tag = "3")]
    pub metadata: Vec<KeyValuePair>,
    /// Index of the blade in contact.
    #[prost(uint32, tag = "4")]
    pub blade: u32,
    /// Peak normal contact force, N.
    #[prost(double, tag = "5")]
    pub peak_force_n: f64,
    /// Peak blade-tip penetration, m.
    #[prost(double, tag = "6")]
    pub peak_penetration_m: f64,
    /// Start in s since the recording start (exact).
    #[prost(double, tag = "7")]
    pub start_s: f64,
    /// End in s since the recording start (exact).
    #[prost(double, tag = "8")]
    pub end_s: f64,
}

/// Contact flags of consecutive samples, and their duty fraction.
#[derive(Clone, PartialEq, prost::Message)]
pub(crate) struct RubStateBlock {
    /// Index of the first flag in the whole series.
    #[prost(uint64, tag = "1")]
    pub first_sample: u64,
    /// One byte per sample: 1 while any blade touches the casing, else 0.
    #[prost(bytes = "vec", tag = "2")]
    pub in_contact: Vec<u8>,
    /// Fraction of this block's samples in contact, 0..1: one value per
    /// block, so the Plot panel draws it against time.
    #[prost(float, tag = "3")]
    pub duty: f32,
}
