"""The reference reader: one rubsim MCAP recording (format version 3) read
whole with the ``mcap`` library, every message decoded by
``mcap-protobuf-support`` from the descriptors embedded in the file.

It checks what the fast reader (``rubsim.recording``) skips: chunk and
data-section CRCs, every message of every topic, log-time order
(``tools/validate_mcap.py``). Slow (every message is decoded); use
``rubsim.Recording`` to load data.

A recording is one complete file, or a measured file (accelerometers,
tachometers, speeds; ``NAME.mcap``) with its truth sidecar
(``NAME.truth.mcap``: truth signals, rub events and state, label,
parameters, scenario); ``load`` reads the sidecar too when it is there.
Messages are read in one pass in file order with the protobuf decoder; the
label, parameters and scenario come from the metadata records and the
``scenario.json`` attachment. Samples come back bit-exact as float32 (the
file stores packed float32), tach times, speeds and event values as float64.
Units: accelerations m/s^2, forces N, times s, speeds rpm (every signal's
unit is also in ``Signal.unit``). Time 0 is ``start_time_ns`` (ns since the
Unix epoch).

    rec = rubsim.reference.load("run.mcap")
    x = rec.accel["a1"].samples          # np.float32 array
    y = rec.label["class"]
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np
from mcap.reader import NonSeekingReader, SeekingReader
from mcap_protobuf.decoder import DecoderFactory

FORMAT_VERSION = "3"
SENSOR_PREFIX = "sensor."


@dataclass
class Signal:
    """A uniformly sampled signal; sample k is at k / sample_rate_hz s."""

    name: str
    unit: str
    sample_rate_hz: float
    samples: np.ndarray
    metadata: dict = field(default_factory=dict)


@dataclass
class Recording:
    """Everything one file holds, as numpy arrays and dicts."""

    start_time_ns: int
    accel: dict  # name -> Signal (m/s^2)
    truth: dict  # name -> Signal (clean acceleration m/s^2, force N, ...)
    envelopes: dict  # source topic -> Signal of float32 (windows, 3): min, max, RMS
    per_sample: dict  # source topic -> Signal of float32 (per-sample messages, if written)
    tach: dict  # spool -> float64 pulse times, s
    speeds: dict  # spool -> Signal of float64 rpm
    rub_events: list  # dicts: start_s, end_s, blade, peak_force_n, peak_penetration_m
    rub_log: list  # (log time ns, foxglove.Log message) per contact
    rub_state: Signal  # uint8 0/1 per sample, unit "1"
    rub_contact: Signal  # float32 (windows, 2): duty, any-contact flag
    info: dict  # the rubsim.recording record: dataset, index, build, blades, ...
    label: dict  # empty for a measured file without its sidecar
    parameters: dict
    scenario: dict
    channels: dict  # topic -> channel metadata dict
    content: str  # "complete" or "measured"


def truth_path(path) -> str:
    """The truth sidecar of a measured file: ``X.mcap`` -> ``X.truth.mcap``."""
    path = str(path)
    return (path[: -len(".mcap")] if path.endswith(".mcap") else path) + ".truth.mcap"


def load(
    path,
    validate_crcs: bool = False,
    on_message: Optional[Callable[[str, int], None]] = None,
) -> Recording:
    """Reads the recording at ``path`` (with its truth sidecar, if any).

    ``validate_crcs`` checks chunk and data-section CRCs while reading;
    ``on_message(topic, log_time_ns)`` is called for every message in file
    order. Raises ValueError when the file is not a well-formed recording.
    """
    rec = load_file(path, validate_crcs, on_message)
    if rec.content == "truth":
        raise ValueError(f"{path}: a truth sidecar; load its measured recording")
    sidecar = truth_path(path)
    if rec.content == "measured" and os.path.exists(sidecar):
        truth = load_file(sidecar, validate_crcs, on_message)
        if truth.content != "truth" or truth.start_time_ns != rec.start_time_ns:
            raise ValueError(f"{sidecar}: not the truth sidecar of {path}")
        rec.truth, rec.rub_events, rec.rub_state = truth.truth, truth.rub_events, truth.rub_state
        rec.rub_log, rec.rub_contact = truth.rub_log, truth.rub_contact
        rec.label, rec.parameters, rec.scenario = truth.label, truth.parameters, truth.scenario
        rec.envelopes.update(truth.envelopes)
        rec.per_sample.update(truth.per_sample)
        rec.channels.update(truth.channels)
    return rec


def load_file(path, validate_crcs: bool = False, on_message=None) -> Recording:
    """Reads one file alone: a complete, measured or truth file."""
    with open(path, "rb") as f:
        seeking = SeekingReader(f)
        summary = seeking.get_summary()
        if summary is None:
            raise ValueError(f"{path}: no summary section")
        records = {m.name: dict(m.metadata) for m in seeking.iter_metadata()}
        attachments = {a.name: a.data for a in seeking.iter_attachments()}
    fmt = records.get("rubsim.format", {})
    if fmt.get("format_version") != FORMAT_VERSION:
        raise ValueError(
            f"{path}: format version {fmt.get('format_version')!r}, expected {FORMAT_VERSION}"
        )
    content = fmt.get("content")
    if content not in ("complete", "measured", "truth"):
        raise ValueError(f"{path}: content {content!r}")
    if content != "measured" and "scenario.json" not in attachments:
        raise ValueError(f"{path}: no scenario.json attachment")

    channels = {c.topic: dict(c.metadata) for c in summary.channels.values()}
    parts: dict = {topic: [] for topic in channels}
    with open(path, "rb") as f:
        reader = NonSeekingReader(f, validate_crcs=validate_crcs, decoder_factories=[DecoderFactory()])
        for _schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            if on_message is not None:
                on_message(channel.topic, message.log_time)
            parts[channel.topic].append((message.log_time, decoded))

    rec = Recording(
        start_time_ns=int(fmt["start_time_ns"]),
        accel={},
        truth={},
        envelopes={},
        per_sample={},
        tach={},
        speeds={},
        rub_events=[],
        rub_log=[],
        rub_state=Signal("rub_state", "1", 0.0, np.zeros(0, np.uint8)),
        rub_contact=Signal("rub_contact", "1", 0.0, np.zeros((0, 2), np.float32)),
        info=records.get("rubsim.recording", {}),
        label=records.get("rubsim.label", {}),
        parameters=records.get("rubsim.parameters", {}),
        scenario=json.loads(attachments["scenario.json"]) if "scenario.json" in attachments else {},
        channels=channels,
        content=content,
    )
    ordered = sorted(summary.channels.values(), key=lambda c: c.id)
    for topic, meta in ((c.topic, channels[c.topic]) for c in ordered):
        _add_channel(rec, topic, meta, parts[topic], path)
    return rec


def _add_channel(rec: Recording, topic: str, meta: dict, timed: list, path) -> None:
    role = meta["role"]
    count = int(meta["count"])
    messages = [m for _t, m in timed]
    if role in ("accel", "truth", "rub_state"):
        values = _blocks(messages, np.uint8 if role == "rub_state" else np.float32, topic, path)
    elif role == "envelope":
        values = np.array([(m.min, m.max, m.rms) for m in messages], dtype=np.float32).reshape(-1, 3)
    elif role == "sample":
        values = np.array([m.value for m in messages], dtype=np.float32)
    elif role == "rub_contact":
        values = np.array([(m.duty, m.contact) for m in messages], dtype=np.float32).reshape(-1, 2)
    elif role == "tach":
        values = np.array([m.time_s for m in messages], dtype=np.float64)
    elif role == "speed":
        values = np.array([m.rpm for m in messages], dtype=np.float64)
    elif role == "rub_events":
        values = [
            {
                "start_s": e.start_s,
                "end_s": e.end_s,
                "blade": e.blade,
                "peak_force_n": e.peak_force_n,
                "peak_penetration_m": e.peak_penetration_m,
            }
            for e in messages
        ]
    elif role == "rub_log":
        values = timed
    else:
        raise ValueError(f"{path}: {topic}: unknown role {role!r}")
    if len(values) != count:
        raise ValueError(f"{path}: {topic}: {len(values)} values, metadata says {count}")

    rate = float(meta["sample_rate_hz"]) if "sample_rate_hz" in meta else 0.0
    sensor = {k[len(SENSOR_PREFIX):]: v for k, v in meta.items() if k.startswith(SENSOR_PREFIX)}
    signal = Signal(meta.get("name", ""), meta["unit"], rate, values, sensor)
    if role == "accel":
        rec.accel[signal.name] = signal
    elif role == "truth":
        rec.truth[signal.name] = signal
    elif role == "envelope":
        rec.envelopes[meta["source_topic"]] = signal
    elif role == "sample":
        rec.per_sample[meta["source_topic"]] = signal
    elif role == "tach":
        rec.tach[signal.name] = values
    elif role == "speed":
        rec.speeds[signal.name] = signal
    elif role == "rub_events":
        rec.rub_events = values
    elif role == "rub_log":
        rec.rub_log = values
    elif role == "rub_contact":
        rec.rub_contact = signal
    else:
        rec.rub_state = signal


def _blocks(messages: list, dtype, topic: str, path) -> np.ndarray:
    """Concatenates block messages, checking that each starts where the last ended."""
    chunks = []
    filled = 0
    for m in messages:
        if m.first_sample != filled:
            raise ValueError(f"{path}: {topic}: block at sample {m.first_sample}, expected {filled}")
        data = m.in_contact if dtype == np.uint8 else m.samples
        chunk = np.frombuffer(data, dtype=np.uint8) if dtype == np.uint8 else np.asarray(data, dtype=dtype)
        chunks.append(chunk)
        filled += len(chunk)
    return np.concatenate(chunks) if chunks else np.zeros(0, dtype)
