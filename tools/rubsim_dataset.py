"""Load a rubsim dataset directory (``rubsim generate``) into numpy arrays.

Needs only numpy, mcap and mcap-protobuf-support (tools/python_env.sh); each
file is read with ``rubsim_mcap.py`` next to this file. PyTorch is optional:
``TorchDataset`` exists only when ``import torch`` works.

    import rubsim_dataset as rd
    train = rd.load("data/", split="train")
    train.x                    # float32 (N, channels, samples), m/s^2
    train.labels["class_id"]   # int64 (N,), see CLASSES
    train.parameters["operating.speed_rpm"]   # float64 (N,), NaN if absent
    xw, file_of_window, start = rd.windows(train, length=4096, hop=2048)

Splits are by engine build (the ``build`` column): windows are cut inside
one file, so they never cross files, builds or splits.

As a script: ``python tools/rubsim_dataset.py DIR [--split S] [--digest]``
prints a summary, or with --digest one JSON line per file with the sha256
of every accelerometer's float32 samples (little-endian bytes).
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from dataclasses import dataclass

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rubsim_mcap  # noqa: E402

MANIFEST = "manifest.jsonl"
DATASET_JSON = "dataset.json"
SPLITS = ("train", "validation", "test")
CLASSES = ("healthy", "rub_single_point", "rub_multi_point")


@dataclass
class Dataset:
    """Recordings of one dataset directory (or one split of it)."""

    x: np.ndarray  # float32 (N, channels, samples), accelerations m/s^2
    channels: list  # accelerometer names, the order of axis 1
    sample_rate_hz: float
    rows: list  # manifest rows (dicts), in the order of axis 0
    labels: dict  # name -> (N,) array: class, class_id, severity_grade, build, index, split, fault_draw
    parameters: dict  # name -> float64 (N,), NaN where a recording has no such parameter
    info: dict  # dataset.json


def read_manifest(directory) -> list:
    """The manifest rows of a dataset directory, sorted by index."""
    with open(os.path.join(directory, MANIFEST)) as f:
        return [json.loads(line) for line in f if line.strip()]


def read_info(directory) -> dict:
    """``dataset.json``; raises ValueError unless the dataset is complete."""
    with open(os.path.join(directory, DATASET_JSON)) as f:
        info = json.load(f)
    if not info.get("complete"):
        raise ValueError(f"{directory}: incomplete dataset; rerun `rubsim generate` to finish it")
    return info


def _check_hash(path, row) -> None:
    with open(path, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    if digest != row["sha256"]:
        raise ValueError(f"{path}: sha256 differs from the manifest (corrupted or replaced)")


def load(directory, split=None, verify=True) -> Dataset:
    """Loads every recording of ``directory``, or only those of ``split``.

    ``verify`` checks each file's sha256 against the manifest first.
    """
    if split is not None and split not in SPLITS:
        raise ValueError(f"split {split!r}: allowed: {', '.join(SPLITS)}")
    info = read_info(directory)
    rows = [r for r in read_manifest(directory) if split is None or r["split"] == split]
    channels = [s["name"] for s in info["scenario"]["sensors"]]
    arrays, rate = [], None
    for row in rows:
        path = os.path.join(directory, row["path"])
        if verify:
            _check_hash(path, row)
        rec = rubsim_mcap.load(path)
        signals = [rec.accel[name] for name in channels]
        rates = {s.sample_rate_hz for s in signals}
        if rate is None:
            rate = rates.pop()
        if rates - {rate} or {len(s.samples) for s in signals} != {len(signals[0].samples)}:
            raise ValueError(f"{path}: channels differ in rate or length")
        arrays.append(np.stack([s.samples for s in signals]))
    if arrays and len({a.shape for a in arrays}) != 1:
        raise ValueError(f"{directory}: recordings differ in length")
    x = np.stack(arrays) if arrays else np.zeros((0, len(channels), 0), np.float32)
    names = sorted({k for r in rows for k in r["parameters"]})
    parameters = {
        k: np.array([r["parameters"].get(k, np.nan) for r in rows], np.float64) for k in names
    }
    labels = {
        "class": np.array([r["class"] for r in rows]),
        "class_id": np.array([CLASSES.index(r["class"]) for r in rows], np.int64),
        "severity_grade": np.array([r["severity_grade"] for r in rows], np.int64),
        "build": np.array([r["build"] for r in rows], np.int64),
        "index": np.array([r["index"] for r in rows], np.int64),
        "split": np.array([r["split"] for r in rows]),
        "fault_draw": np.array([r.get("fault_draw", 0) for r in rows], np.int64),
    }
    return Dataset(x, channels, rate or 0.0, rows, labels, parameters, info)


def windows(ds: Dataset, length: int, hop: int):
    """Fixed-length windows cut inside each file (never across files).

    Returns (windows float32 (M, channels, length), file_of_window int64
    (M,) indexing ``ds.rows``/``ds.labels``, start sample int64 (M,)).
    A file shorter than ``length`` gives no window.
    """
    if length < 1 or hop < 1:
        raise ValueError(f"length {length}, hop {hop}: allowed: whole numbers >= 1")
    n, c, s = ds.x.shape
    starts = np.arange(0, max(s - length + 1, 0), hop, dtype=np.int64)
    if n == 0 or len(starts) == 0:
        return np.zeros((0, c, length), np.float32), np.zeros(0, np.int64), np.zeros(0, np.int64)
    out = np.stack([ds.x[:, :, k : k + length] for k in starts], axis=1)
    file_of = np.repeat(np.arange(n, dtype=np.int64), len(starts))
    return out.reshape(n * len(starts), c, length), file_of, np.tile(starts, n)


try:
    import torch
except ImportError:  # torch is optional
    torch = None

if torch is not None:

    class TorchDataset(torch.utils.data.Dataset):
        """(x float32 tensor (channels, samples), class_id) per recording, or
        per window when ``length`` (and ``hop``, default ``length``) is given."""

        def __init__(self, ds: Dataset, length=None, hop=None):
            if length is None:
                self.x, self.file_of = ds.x, np.arange(len(ds.rows))
            else:
                self.x, self.file_of, _ = windows(ds, length, hop or length)
            self.y = ds.labels["class_id"][self.file_of]

        def __len__(self):
            return len(self.x)

        def __getitem__(self, k):
            return torch.from_numpy(np.ascontiguousarray(self.x[k])), int(self.y[k])


def _main(argv) -> int:
    import argparse

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("directory")
    p.add_argument("--split", choices=SPLITS)
    p.add_argument("--digest", action="store_true")
    p.add_argument("--window", type=int, nargs=2, metavar=("LENGTH", "HOP"))
    a = p.parse_args(argv)
    ds = load(a.directory, a.split)
    if a.digest:
        for k, row in enumerate(ds.rows):
            digests = {
                name: hashlib.sha256(ds.x[k, c].astype("<f4").tobytes()).hexdigest()
                for c, name in enumerate(ds.channels)
            }
            print(json.dumps({"index": row["index"], "split": row["split"], "accel": digests}))
    else:
        print(f"{a.directory}: x {ds.x.shape} {ds.x.dtype} at {ds.sample_rate_hz} Hz")
        for split in SPLITS:
            sel = ds.labels["split"] == split
            names, counts = np.unique(ds.labels["class"][sel], return_counts=True)
            classes = {str(c): int(n) for c, n in zip(names, counts)}
            print(f"  {split}: {int(sel.sum())} recordings, {classes}")
    if a.window:
        xw, file_of, start = windows(ds, *a.window)
        print(json.dumps({"windows": len(xw), "shape": list(xw.shape),
                          "files": sorted(set(file_of.tolist()))}))
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
