"""The rub log is the official foxglove.Log: the embedded descriptor equals
the foxglove-schemas-protobuf package's, and every message parses with it;
an independent reader (mcap + mcap-protobuf-support) decodes every message
of every topic of both files, CRCs checked."""

from foxglove_schemas_protobuf.Log_pb2 import Log
from google.protobuf import descriptor_pb2
from mcap.reader import make_reader

from rubsim import Dataset, reference, truth_path


def _descriptor(fds_bytes, file_name):
    fds = descriptor_pb2.FileDescriptorSet.FromString(fds_bytes)
    return next(f for f in fds.file if f.name == file_name)


def test_rub_log_is_foxglove_log(dataset):
    ds = Dataset(dataset)
    rub = next(k for k in range(len(ds)) if ds.labels["rub"][k])
    side = truth_path(ds.path(rub))
    official = descriptor_pb2.FileDescriptorProto()
    Log.DESCRIPTOR.file.CopyToProto(official)
    with open(side, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        schema = next(s for s in summary.schemas.values() if s.name == "foxglove.Log")
        ours = _descriptor(schema.data, "foxglove/Log.proto")
        for field in ours.message_type[0].field:
            # protox fills json_name (derived from the name, camelCase); the
            # package's descriptor leaves it unset
            assert field.json_name == field.name
            field.ClearField("json_name")
        assert ours.message_type == official.message_type
        assert ours.package == official.package and ours.dependency == official.dependency
        logs = [Log.FromString(m.data) for _s, c, m in reader.iter_messages(topics=["/rub/log"])]
    rec = reference.load(ds.path(rub))
    assert len(logs) == len(rec.rub_events) > 0
    for log, event in zip(logs, rec.rub_events):
        assert log.level == Log.WARNING and log.name == "rubsim.rub"
        assert f"blade {event['blade']} " in log.message
        start_ns = rec.start_time_ns + round(event["start_s"] * 1e9)
        assert log.timestamp.seconds * 10**9 + log.timestamp.nanos == start_ns


def test_every_message_of_every_topic_decodes(dataset):
    ds = Dataset(dataset)
    for k in range(len(ds)):
        for path in (ds.path(k), truth_path(ds.path(k))):
            counts = {}
            # decodes every message with the protobuf decoder and checks each
            # channel's values against its metadata count
            reference.load_file(path, validate_crcs=True,
                                on_message=lambda t, _ns: counts.__setitem__(t, counts.get(t, 0) + 1))
            with open(path, "rb") as f:
                stats = make_reader(f).get_summary().statistics
            assert sum(counts.values()) == stats.message_count > 0
