"""viewers/foxglove-layout.json names only topics and fields that a
default-scenario recording (measured file + truth sidecar) has."""

import json

from google.protobuf import descriptor_pb2
from mcap.reader import make_reader

from conftest import ROOT
from rubsim import Dataset, truth_path


def _fields(path):
    """topic -> field names of its schema's message."""
    out = {}
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    for channel in summary.channels.values():
        schema = summary.schemas[channel.schema_id]
        package, _, name = schema.name.rpartition(".")
        fds = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
        message = next(m for f in fds.file if f.package == package for m in f.message_type if m.name == name)
        out[channel.topic] = {fld.name for fld in message.field}
    return out


def test_layout_paths_exist(dataset):
    layout = json.loads((ROOT / "viewers/foxglove-layout.json").read_text())
    ds = Dataset(dataset)
    fields = {**_fields(ds.path(0)), **_fields(truth_path(ds.path(0)))}
    paths = [p["value"] for panel in layout["configById"].values() for p in panel.get("paths", [])]
    assert len(paths) == 4 * 3 + 2 + 3
    for value in paths:
        topic, _, field = value.rpartition(".")
        assert field in fields.get(topic, ()), value
    logs = [panel["topicToRender"] for panel in layout["configById"].values() if "topicToRender" in panel]
    assert logs == ["/rub/log"] and "/rub/log" in fields
    # every panel in the mosaic has a config and vice versa
    def leaves(node):
        return [node] if isinstance(node, str) else leaves(node["first"]) + leaves(node["second"])
    assert sorted(leaves(layout["layout"])) == sorted(layout["configById"])
