"""One rubsim recording, read lazily: only the topics asked for, through
the MCAP chunk and message indexes (``rubsim._mcap``).

A recording is a complete file, or a measured file ``NAME.mcap``
(accelerometers, tach, speeds; uncompressed) with its truth sidecar
``NAME.truth.mcap`` (truth signals, rub events and state, label,
parameters, scenario; zstd), which is opened only when something of the
truth is asked for. Units: accelerations m/s^2, forces N, times s, speeds
rpm; every channel's unit is in ``channels[topic]["unit"]``. Samples come
back bit-exact as float32 (the file stores packed float32).

>>> rec = Recording("rec_000005.mcap")                  # doctest: +SKIP
>>> x = rec.accel()              # {name: float32 array}, m/s^2
>>> rec.label["class"], rec.rub_state().mean()           # truth sidecar
"""

from __future__ import annotations

import json
import os

import numpy as np

from . import _wire
from ._mcap import McapFile

FORMAT_VERSION = "3"
EVENT_FIELDS = ("start_s", "end_s", "blade", "peak_force_n", "peak_penetration_m")
EVENT_DTYPE = np.dtype([(k, np.uint32 if k == "blade" else np.float64) for k in EVENT_FIELDS])


def truth_path(path) -> str:
    """The truth sidecar of a measured file: ``X.mcap`` -> ``X.truth.mcap``."""
    path = os.fspath(path)
    return (path[: -len(".mcap")] if path.endswith(".mcap") else path) + ".truth.mcap"


class _File:
    """One MCAP file of a recording: summary, channels by topic, records."""

    def __init__(self, path):
        self.mcap = McapFile(path)
        s = self.mcap.summary
        self.path = self.mcap.path
        self.by_topic = {c.topic: c for c in s.channels.values()}
        self.records = self.mcap.metadata()
        fmt = self.records.get("rubsim.format", {})
        if fmt.get("format_version") != FORMAT_VERSION:
            raise ValueError(
                f"{self.path}: format version {fmt.get('format_version')!r}; "
                f"this reader reads {FORMAT_VERSION}"
            )
        self.content = fmt.get("content")
        if self.content not in ("complete", "measured", "truth"):
            raise ValueError(f"{self.path}: content {self.content!r}")
        self.start_time_ns = int(fmt["start_time_ns"])

    def messages(self, topics):
        ids = [self.by_topic[t].id for t in topics]
        names = {c.id: c.topic for c in self.mcap.summary.channels.values()}
        for cid, log_time, data in self.mcap.messages(ids):
            yield names[cid], log_time, data


class Recording:
    """A recording opened for lazy reads; a context manager (closes files)."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self._main = _File(self.path)
        self._sidecar = None
        if self._main.content == "truth":
            self.close()
            raise ValueError(f"{self.path}: a truth sidecar; open its measured recording")
        self._sidecar_checked = self._main.content == "complete"

    def close(self):
        for f in (self._main, self._sidecar):
            if f is not None:
                f.mcap.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- the files -----------------------------------------------------
    def _truth(self) -> _File:
        """The file holding the truth: this one, or the sidecar (opened now)."""
        if self._main.content == "complete":
            return self._main
        if self._sidecar is None:
            side = truth_path(self.path)
            if not os.path.exists(side):
                raise FileNotFoundError(f"{self.path}: no truth sidecar {side} (a measured file alone)")
            f = _File(side)
            if f.content != "truth" or f.start_time_ns != self._main.start_time_ns:
                f.mcap.close()
                raise ValueError(f"{side}: not the truth sidecar of {self.path}")
            self._sidecar = f
        return self._sidecar

    def _file_of(self, topic) -> _File:
        if topic in self._main.by_topic:
            return self._main
        f = self._truth()
        if topic not in f.by_topic:
            raise KeyError(f"{self.path}: no topic {topic}")
        return f

    @property
    def has_truth(self) -> bool:
        """Whether the truth is there (a complete file, or the sidecar exists)."""
        return self._main.content == "complete" or os.path.exists(truth_path(self.path))

    @property
    def bytes_read(self) -> int:
        """Bytes read from the file(s) so far."""
        return sum(f.mcap.bytes_read for f in (self._main, self._sidecar) if f is not None)

    @property
    def file_bytes(self) -> int:
        """Size of the files opened so far."""
        return sum(f.mcap.size for f in (self._main, self._sidecar) if f is not None)

    # -- facts ---------------------------------------------------------
    @property
    def start_time_ns(self) -> int:
        return self._main.start_time_ns

    @property
    def info(self) -> dict:
        """The ``rubsim.recording`` record: dataset, index, build, blades, ..."""
        return self._main.records.get("rubsim.recording", {})

    @property
    def label(self) -> dict:
        """The ``rubsim.label`` record (from the truth)."""
        return self._truth().records["rubsim.label"]

    @property
    def parameters(self) -> dict:
        """The ``rubsim.parameters`` record (from the truth)."""
        return self._truth().records["rubsim.parameters"]

    @property
    def scenario(self) -> dict:
        """The scenario configuration (``scenario.json`` attachment of the truth)."""
        f = self._truth()
        return json.loads(f.mcap.attachment("scenario.json"))

    def channels(self, truth: bool = False) -> dict:
        """Topic -> channel metadata (the measured topics; with ``truth``, the truth's too)."""
        out = {t: dict(c.metadata) for t, c in self._main.by_topic.items()}
        if truth and self._main.content == "measured":
            out.update({t: dict(c.metadata) for t, c in self._truth().by_topic.items()})
        return out

    def _names(self, role, names):
        f = self._main if role in ("accel", "tach", "speed") else self._truth()
        have = [c.metadata.get("name", "") for c in sorted(f.by_topic.values(), key=lambda c: c.id)
                if c.metadata.get("role") == role]
        if names is None:
            return have
        missing = [n for n in names if n not in have]
        if missing:
            raise KeyError(f"{self.path}: no {role} channel {missing}; there are {have}")
        return list(names)

    # -- arrays --------------------------------------------------------
    def count(self, topic) -> int:
        """The number of values (samples, pulses, events) of a topic."""
        return int(self._file_of(topic).by_topic[topic].metadata["count"])

    def accel_into(self, out: np.ndarray, names) -> None:
        """Reads the accelerometers ``names`` into the rows of the float32
        array ``out`` (len(names), samples): no intermediate copies."""
        self._blocks_into({f"/accel/{n}": row for n, row in zip(self._names("accel", names), out)}, np.float32)

    def _blocks_into(self, outs: dict, dtype) -> None:
        """Fills each array of ``outs`` (topic -> array of its count) from
        its block messages, checking that blocks follow without gaps."""
        f = self._file_of(next(iter(outs)))
        for t, out in outs.items():
            if len(out) != self.count(t):
                raise ValueError(f"{self.path}: {t}: {self.count(t)} values, array of {len(out)}")
        filled = dict.fromkeys(outs, 0)
        size = np.dtype(dtype).itemsize
        for topic, _time, data in f.messages(list(outs)):
            first, payload = _wire.block(data)
            n = len(payload) // size
            if first != filled[topic] or filled[topic] + n > len(outs[topic]):
                raise ValueError(f"{self.path}: {topic}: block at sample {first}, expected {filled[topic]}")
            outs[topic][first : first + n] = np.frombuffer(payload, dtype=dtype)
            filled[topic] += n
        for topic, n in filled.items():
            if n != len(outs[topic]):
                raise ValueError(f"{self.path}: {topic}: {n} values, metadata says {len(outs[topic])}")

    def _signals(self, role, names) -> dict:
        names = self._names(role, names)
        outs = {f"/{role}/{n}": np.empty(self.count(f"/{role}/{n}"), np.float32) for n in names}
        if outs:
            self._blocks_into(outs, np.float32)
        return {n: outs[f"/{role}/{n}"] for n in names}

    def accel(self, names=None) -> dict:
        """Accelerometer samples, name -> float32 array (m/s^2), in channel order."""
        return self._signals("accel", names)

    def truth(self, names=None) -> dict:
        """Ground-truth signals, name -> float32 array (clean m/s^2, force N)."""
        return self._signals("truth", names)

    def sample_rate_hz(self, topic: str) -> float:
        """The ``sample_rate_hz`` of a channel."""
        return float(self._file_of(topic).by_topic[topic].metadata["sample_rate_hz"])

    def _values(self, topic, decode, dtype) -> np.ndarray:
        f = self._file_of(topic)
        values = np.array([decode(d) for _t, _lt, d in f.messages([topic])], dtype)
        if len(values) != self.count(topic):
            raise ValueError(f"{self.path}: {topic}: {len(values)} values, metadata says {self.count(topic)}")
        return values

    def tach(self) -> dict:
        """Tach pulse times per spool, spool -> float64 array (s)."""
        return {s: self._values(f"/tach/{s}", _wire.time_value, np.float64) for s in self._names("tach", None)}

    def speeds(self) -> dict:
        """Rotor speed per spool, spool -> float64 array (rpm) at its ``sample_rate_hz``."""
        return {s: self._values(f"/speed/{s}", _wire.time_value, np.float64) for s in self._names("speed", None)}

    def envelope(self, topic: str) -> np.ndarray:
        """The envelope of a signal topic: float32 (windows, 3) of min, max, RMS."""
        t = f"{topic}/envelope"
        return self._values(t, lambda d: _wire.floats(d, 3), np.float32).reshape(-1, 3)

    def rub_state(self) -> np.ndarray:
        """Contact flag per sample (uint8 0/1) at ``sample_rate_hz("/rub/state")``."""
        out = np.empty(self.count("/rub/state"), np.uint8)
        self._blocks_into({"/rub/state": out}, np.uint8)
        return out

    def rub_log(self) -> list:
        """The ``/rub/log`` lines (``foxglove.Log``): (log time ns, text) per contact."""
        return [(t, bytes(_wire.fields(d).get(3, [b""])[-1]).decode())
                for _topic, t, d in self._truth().messages(["/rub/log"])]

    def rub_events(self) -> np.ndarray:
        """Contact episodes: structured array of EVENT_FIELDS (s, s, -, N, m)."""
        rows = [_wire.rub_event(d) for _t, _lt, d in self._truth().messages(["/rub/events"])]
        if len(rows) != self.count("/rub/events"):
            raise ValueError(f"{self.path}: /rub/events: {len(rows)} events, metadata says {self.count('/rub/events')}")
        return np.array(rows, EVENT_DTYPE)
