"""Everything the benchmark reads from a dataset directory, in one module.

The manifest, ``dataset.json`` and the recordings come through the
``rubsim`` package (``python/``). Only measured files are opened
(``rec_*.mcap``), never the truth sidecars: what a diagnostic algorithm
may see.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import rubsim
from rubsim import dataset as rubsim_dataset

# The checkout this harness belongs to (its rubsim binary, its suites).
REPO = Path(__file__).resolve().parents[3]

# Columns of `rubsim features` that identify a row or carry its label: never
# inputs of a model.
KEY_COLUMNS = ("file_name", "split", "build", "index", "channel", "class", "severity_grade",
               "window_index", "window_start", "window_duration")


def read_manifest(dataset_dir) -> list:
    """Manifest rows sorted by index (each a dict, see docs/datasets.md)."""
    return rubsim_dataset.read_manifest(dataset_dir)


def read_info(dataset_dir) -> dict:
    """``dataset.json``; ValueError unless the dataset is complete."""
    return rubsim_dataset.read_info(dataset_dir)


def recording_id(row) -> str:
    """The id of a recording in tasks and predictions: its file stem (``rec_000123``)."""
    return Path(row["path"]).stem


@dataclass
class FeatureTable:
    """One row per recording: every channel's features side by side."""

    ids: list  # recording ids, sorted
    columns: list  # "channel:feature" names of the columns of x
    x: np.ndarray  # float64 (recordings, channels * features)

    def column(self, feature: str) -> np.ndarray:
        """(recordings, channels) values of one feature on every channel."""
        picks = [j for j, c in enumerate(self.columns) if c.split(":", 1)[1] == feature]
        if not picks:
            raise KeyError(f"feature table has no column {feature!r}")
        return self.x[:, picks]

    def rows(self, ids) -> np.ndarray:
        """Rows of ``ids`` (in that order)."""
        where = {r: k for k, r in enumerate(self.ids)}
        return self.x[[where[i] for i in ids]]


def read_feature_table(csv_path) -> FeatureTable:
    """Reads a ``rubsim features`` CSV (one row per recording and channel)
    into a per-recording table; key and label columns are dropped."""
    with open(csv_path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        names = [c for c in reader.fieldnames if c not in KEY_COLUMNS]
        per_file: dict = {}
        channels: list = []
        for row in reader:
            if row["window_index"] != "0":
                raise ValueError(f"{csv_path}: per-window tables are not a suite's feature table")
            if row["channel"] not in channels:
                channels.append(row["channel"])
            per_file.setdefault(Path(row["file_name"]).stem, {})[row["channel"]] = [
                float(row[c]) for c in names
            ]
    ids = sorted(per_file)
    for i in ids:
        if list(per_file[i]) != channels:
            raise ValueError(f"{csv_path}: {i} has channels {list(per_file[i])}, expected {channels}")
    x = np.array([[v for ch in channels for v in per_file[i][ch]] for i in ids], np.float64)
    columns = [f"{ch}:{c}" for ch in channels for c in names]
    return FeatureTable(ids, columns, x.reshape(len(ids), len(columns)))


def measured_fields(path) -> dict:
    """What a measured file tells without decoding a message: every field of
    its metadata records (``record.field``), every channel's metadata
    (``topic.field``), the message count and time span, and its size. Values
    are strings, as stored (numbers as text)."""
    from mcap.reader import make_reader

    out = {"file.bytes": str(os.path.getsize(path))}
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        for m in reader.iter_metadata():
            for k, v in m.metadata.items():
                out[f"{m.name}.{k}"] = v
    for channel in summary.channels.values():
        for k, v in channel.metadata.items():
            out[f"{channel.topic}.{k}"] = v
    stats = summary.statistics
    out["file.message_count"] = str(stats.message_count)
    out["file.duration_s"] = repr((stats.message_end_time - stats.message_start_time) * 1e-9)
    return out


def accelerations(dataset_dir, row):
    """(channel names, float32 (channels, samples) m/s^2, sample rate Hz) of
    a recording's measured file."""
    with rubsim.Recording(os.path.join(dataset_dir, row["path"])) as rec:
        accel = rec.accel()
        names = list(accel)
        rate = rec.sample_rate_hz(f"/accel/{names[0]}")
    return names, np.stack([accel[n] for n in names]), rate


def as_number(value) -> float:
    """A manifest value as float: None (not applicable) is NaN."""
    return math.nan if value is None else float(value)
