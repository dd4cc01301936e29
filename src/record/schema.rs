//! The protobuf schema data of every channel: the binary
//! `FileDescriptorSet` that build.rs compiles from `proto/` (no `protoc`;
//! the same compilation generates the structs of `messages.rs`).

/// MCAP schema encoding of the descriptor sets.
pub(crate) const SCHEMA_ENCODING: &str = "protobuf";
/// MCAP message encoding of every channel.
pub(crate) const MESSAGE_ENCODING: &str = "protobuf";

/// The encoded descriptor set of every rubsim message, `foxglove.Log` and
/// the `google.protobuf.Timestamp` they use: one set serves as the schema
/// data of every schema, the schema name picks the message.
pub(crate) fn descriptor_set() -> &'static [u8] {
    include_bytes!(concat!(env!("OUT_DIR"), "/descriptors.bin"))
}
