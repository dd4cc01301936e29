//! The protobuf schema of every rubsim message, as a binary
//! `FileDescriptorSet` built in code (no `protoc`). Field names, numbers and
//! types mirror the prost structs in `messages.rs`.

use prost::{Message, Name};
use prost_types::field_descriptor_proto::{Label, Type};
use prost_types::{DescriptorProto, FieldDescriptorProto, FileDescriptorProto, FileDescriptorSet};

use super::messages::{
    KeyValuePair, PACKAGE, RotorSpeed, RubEvent, RubStateBlock, Sample, SampleBlock, TachPulse,
};

/// MCAP schema encoding of the descriptor sets.
pub(crate) const SCHEMA_ENCODING: &str = "protobuf";
/// MCAP message encoding of every channel.
pub(crate) const MESSAGE_ENCODING: &str = "protobuf";

const TIMESTAMP_FILE: &str = "google/protobuf/timestamp.proto";
const TIMESTAMP_TYPE: &str = ".google.protobuf.Timestamp";

/// The encoded descriptor set holding every rubsim message (and the
/// well-known `google.protobuf.Timestamp` it uses): one set serves as the
/// schema data of every rubsim schema, the schema name picks the message.
pub(crate) fn descriptor_set() -> Vec<u8> {
    FileDescriptorSet {
        file: vec![timestamp_file(), rubsim_file()],
    }
    .encode_to_vec()
}

fn rubsim_file() -> FileDescriptorProto {
    use Label::{Optional as One, Repeated as Many};
    let kv_type = format!(".{}", KeyValuePair::full_name());
    FileDescriptorProto {
        name: Some("rubsim/recording.proto".into()),
        package: Some(PACKAGE.into()),
        dependency: vec![TIMESTAMP_FILE.into()],
        syntax: Some("proto3".into()),
        message_type: vec![
            message::<SampleBlock>(vec![
                field("first_sample", 1, Type::Uint64, One, None),
                field("samples", 2, Type::Float, Many, None),
            ]),
            message::<Sample>(vec![field("value", 1, Type::Float, One, None)]),
            message::<TachPulse>(vec![field("time_s", 1, Type::Double, One, None)]),
            message::<RotorSpeed>(vec![field("rpm", 1, Type::Double, One, None)]),
            message::<KeyValuePair>(vec![
                field("key", 1, Type::String, One, None),
                field("value", 2, Type::String, One, None),
            ]),
            message::<RubEvent>(vec![
                field("start_time", 1, Type::Message, One, Some(TIMESTAMP_TYPE)),
                field("end_time", 2, Type::Message, One, Some(TIMESTAMP_TYPE)),
                field("metadata", 3, Type::Message, Many, Some(&kv_type)),
                field("blade", 4, Type::Uint32, One, None),
                field("peak_force_n", 5, Type::Double, One, None),
                field("peak_penetration_m", 6, Type::Double, One, None),
                field("start_s", 7, Type::Double, One, None),
                field("end_s", 8, Type::Double, One, None),
            ]),
            message::<RubStateBlock>(vec![
                field("first_sample", 1, Type::Uint64, One, None),
                field("in_contact", 2, Type::Bytes, One, None),
                field("duty", 3, Type::Float, One, None),
            ]),
        ],
        ..Default::default()
    }
}

/// `google/protobuf/timestamp.proto`, which decoders need in the set.
fn timestamp_file() -> FileDescriptorProto {
    FileDescriptorProto {
        name: Some(TIMESTAMP_FILE.into()),
        package: Some("google.protobuf".into()),
        syntax: Some("proto3".into()),
        message_type: vec![DescriptorProto {
            name: Some("Timestamp".into()),
            field: vec![
                field("seconds", 1, Type::Int64, Label::Optional, None),
                field("nanos", 2, Type::Int32, Label::Optional, None),
            ],
            ..Default::default()
        }],
        ..Default::default()
    }
}

fn message<M: Name>(field: Vec<FieldDescriptorProto>) -> DescriptorProto {
    DescriptorProto {
        name: Some(M::NAME.into()),
        field,
        ..Default::default()
    }
}

fn field(
    name: &str,
    number: i32,
    ty: Type,
    label: Label,
    type_name: Option<&str>,
) -> FieldDescriptorProto {
    FieldDescriptorProto {
        name: Some(name.into()),
        number: Some(number),
        label: Some(label as i32),
        r#type: Some(ty as i32),
        type_name: type_name.map(Into::into),
        ..Default::default()
    }
}
