//! Protobuf messages of the recording: prost structs that build.rs
//! generates from `proto/rubsim/recording.proto` and `proto/foxglove/Log.proto`
//! (with their `prost::Name`, so schema names are `rubsim.<Message>` and
//! `foxglove.Log`). proto3 omits zero-valued plain scalars, so a -0.0 in a
//! `TachPulse` reads back as +0.0; packed sample blocks keep every bit, and
//! the `optional` fields of `Sample`, `Envelope` and `ContactWindow` stay
//! on the wire when zero (fixed-size messages).

/// The `rubsim` package.
#[allow(clippy::all, missing_docs)]
pub(crate) mod rubsim {
    include!(concat!(env!("OUT_DIR"), "/rubsim.rs"));
}

/// The well-known Foxglove schemas the recording uses.
#[allow(clippy::all, missing_docs)]
pub(crate) mod foxglove {
    include!(concat!(env!("OUT_DIR"), "/foxglove.rs"));
}

pub(crate) use foxglove::{Log, log::Level};
pub(crate) use rubsim::*;
