//! Failed writes leave no file behind and never destroy an existing one;
//! bad input files give errors that name the file.

use crate::record_support;

use std::fs;
use std::path::Path;

use record_support::{scratch_dir, synthetic};
use rubsim::record::{self, RecordError};

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = (fs::read_dir(dir).unwrap())
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn missing_directory_is_a_clear_error() {
    let dir = scratch_dir("record_missing_dir");
    let path = dir.join("no_such_dir").join("run.mcap");
    let err = record::write(&path, &synthetic(1)).unwrap_err();
    let text = err.to_string();
    println!("{text}");
    assert!(matches!(err, RecordError::Io { .. }), "{err:?}");
    assert!(
        text.contains("no_such_dir") && text.contains("create temporary file"),
        "{text}"
    );
    assert!(entries(&dir).is_empty());
}

#[test]
fn a_directory_in_the_way_is_refused_and_kept() {
    // Only a new path or a regular file is replaced: a directory with the
    // target's name is refused before anything is written.
    let dir = scratch_dir("record_rename_fails");
    let target = dir.join("run.mcap");
    fs::create_dir(&target).unwrap();
    fs::write(target.join("keep.txt"), "precious").unwrap();
    let err = record::write(&target, &synthetic(1)).unwrap_err();
    println!("{err}");
    assert!(
        err.to_string()
            .contains("run.mcap: is a directory; allowed: a new path or a regular file"),
        "{err}"
    );
    assert_eq!(entries(&dir), ["run.mcap"]);
    assert_eq!(
        fs::read_to_string(target.join("keep.txt")).unwrap(),
        "precious"
    );
}

#[test]
fn invalid_recording_keeps_the_existing_file() {
    let dir = scratch_dir("record_invalid");
    let path = dir.join("run.mcap");
    fs::write(&path, "previous recording").unwrap();
    let mut rec = synthetic(1);
    rec.truth[1].name = rec.truth[0].name.clone();
    let err = record::write(&path, &rec).unwrap_err();
    println!("{err}");
    assert!(matches!(err, RecordError::Invalid { .. }), "{err:?}");
    assert!(err.to_string().contains("appears twice"), "{err}");
    rec = synthetic(1);
    rec.accel[0].sample_rate_hz = f64::NAN;
    let err = record::write(&path, &rec).unwrap_err();
    assert!(err.to_string().contains("sample_rate_hz = NaN"), "{err}");
    assert_eq!(fs::read_to_string(&path).unwrap(), "previous recording");
    assert_eq!(entries(&dir), ["run.mcap"]);
}

#[test]
fn garbage_and_truncated_files_are_errors_naming_the_file() {
    let dir = scratch_dir("record_bad_input");
    let garbage = dir.join("garbage.mcap");
    fs::write(&garbage, "not an mcap file at all").unwrap();
    for err in [
        record::read(&garbage).unwrap_err(),
        record::summary(&garbage).unwrap_err(),
    ] {
        assert!(err.to_string().contains("garbage.mcap"), "{err}");
    }
    let good = dir.join("good.mcap");
    record::write(&good, &synthetic(2)).unwrap();
    let bytes = fs::read(&good).unwrap();
    let truncated = dir.join("truncated.mcap");
    fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let err = record::read(&truncated).unwrap_err();
    println!("{err}");
    assert!(err.to_string().contains("truncated.mcap"), "{err}");
    assert!(record::read(&dir.join("absent.mcap")).is_err());
}

/// A byte flipped inside the first chunk's compressed data fails the
/// decompression or the chunk CRC, with either selection of signals: no
/// recording with silently wrong samples.
#[test]
fn a_corrupted_chunk_is_an_error_naming_the_file() {
    let dir = scratch_dir("record_corrupt_chunk");
    let good = dir.join("good.mcap");
    record::write(&good, &synthetic(2)).unwrap();
    let mut bytes = fs::read(&good).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let chunk = &summary.chunk_indexes[0];
    let middle = (chunk.compressed_data_offset().unwrap() + chunk.compressed_size / 2) as usize;
    bytes[middle] ^= 0x10;
    let bad = dir.join("corrupt.mcap");
    fs::write(&bad, &bytes).unwrap();
    for signals in [record::Signals::All, record::Signals::Measured] {
        let err = record::read_signals(&bad, signals).unwrap_err();
        println!("{signals:?}: {err}");
        let text = err.to_string();
        assert!(text.contains("corrupt.mcap"), "{text}");
        assert!(text.contains("CRC") || text.contains("ecompress"), "{text}");
    }
}

/// `good` rewritten record by record with every channel's metadata passed
/// through `edit` (valid MCAP, CRCs recomputed).
fn rewritten(
    good: &[u8],
    edit: impl Fn(&str, &mut std::collections::BTreeMap<String, String>),
) -> Vec<u8> {
    let summary = mcap::Summary::read(good).unwrap().unwrap();
    let mut out = mcap::WriteOptions::new()
        .create(std::io::Cursor::new(Vec::new()))
        .unwrap();
    let mut ids = std::collections::HashMap::new();
    for message in mcap::MessageStream::new(good).unwrap() {
        let message = message.unwrap();
        let channel = &message.channel;
        let id = *ids.entry(channel.id).or_insert_with(|| {
            let schema = channel.schema.as_ref().unwrap();
            let schema_id = out
                .add_schema(&schema.name, &schema.encoding, &schema.data)
                .unwrap();
            let mut metadata = channel.metadata.clone();
            edit(&channel.topic, &mut metadata);
            out.add_channel(
                schema_id,
                &channel.topic,
                &channel.message_encoding,
                &metadata,
            )
            .unwrap()
        });
        let header = mcap::records::MessageHeader {
            channel_id: id,
            sequence: message.sequence,
            log_time: message.log_time,
            publish_time: message.publish_time,
        };
        out.write_to_known_channel(&header, &message.data).unwrap();
    }
    for index in &summary.metadata_indexes {
        out.write_metadata(&mcap::read::metadata(good, index).unwrap())
            .unwrap();
    }
    for index in &summary.attachment_indexes {
        out.attach(&mcap::read::attachment(good, index).unwrap())
            .unwrap();
    }
    out.finish().unwrap();
    out.into_inner().into_inner()
}

/// A channel count in the metadata is checked against the file before any
/// memory is reserved for it: 10¹² samples declared in a small file is an
/// error naming the channel, not an allocation failure; the unedited
/// rewrite reads back (so the refusal is the count's).
#[test]
fn a_count_larger_than_the_file_is_refused_before_allocating() {
    let dir = scratch_dir("record_lying_count");
    let good = dir.join("good.mcap");
    record::write(&good, &synthetic(2)).unwrap();
    let bytes = fs::read(&good).unwrap();
    let same = dir.join("same.mcap");
    fs::write(&same, rewritten(&bytes, |_, _| {})).unwrap();
    assert_eq!(record::read(&same).unwrap(), record::read(&good).unwrap());
    let lying = dir.join("lying.mcap");
    let edited = rewritten(&bytes, |topic, metadata| {
        if topic.starts_with("/accel/") {
            metadata.insert("count".into(), "1000000000000".into());
        }
    });
    fs::write(&lying, edited).unwrap();
    let err = record::read(&lying).unwrap_err().to_string();
    println!("{err}");
    assert!(
        err.contains("lying.mcap")
            && err.contains("/accel/")
            && err.contains("count = 1000000000000 in its metadata, more than the"),
        "{err}"
    );
}
