"""A rubsim dataset directory (``rubsim generate``) as numpy arrays.

The manifest (``manifest.jsonl``) gives every label without opening a
file; signals are read lazily, file by file, straight into one
preallocated array, and only the topics asked for (``rubsim.Recording``).

>>> ds = Dataset("data/", split="train")            # doctest: +SKIP
>>> x = ds.accel()                  # float32 (N, channels, samples), m/s^2
>>> ds.labels["peak_contact_force_n"]               # float64 (N,), N
>>> w = ds.windows(4096, 2048)      # windows with their contact labels
>>> w.x.shape, w.labels["contact_fraction"]

Splits are by engine build (the ``build`` label): windows are cut inside
one file, so they never cross files, builds or splits. As a script:
``python -m rubsim.dataset DIR [--split S] [--digest] [--window L H]``.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from dataclasses import dataclass

import numpy as np

from .recording import Recording

MANIFEST = "manifest.jsonl"
DATASET_JSON = "dataset.json"
SPLITS = ("train", "validation", "test")
# The classes of rubsim (`class_id` indexes this): healthy, the two rub
# classes, and five faults that look like rub (confusers, not rubs).
CLASSES = (
    "healthy",
    "rub_single_point",
    "rub_multi_point",
    "unbalance_change",
    "misalignment",
    "mount_looseness",
    "bearing_defect",
    "foreign_object",
)
# Manifest fields that become label arrays: name -> dtype. Units in the
# names (incursion µm, peak force N, penetration m, arc degrees, times s);
# fractions and impacts per revolution 1. Onset and first contact are NaN
# where the recording has none.
LABEL_FIELDS = {
    "index": np.int64,
    "split": str,
    "build": np.int64,
    "class": str,
    "severity_grade": np.int64,
    "incursion_depth_um": np.float64,
    "peak_contact_force_n": np.float64,
    "peak_penetration_m": np.float64,
    "blades_touched": np.int64,
    "contact_duty_fraction": np.float64,
    "revolution_fraction": np.float64,
    "contact_arc_deg": np.float64,
    "impacts_per_revolution": np.float64,
    "onset_time_s": np.float64,
    "first_contact_s": np.float64,
    "fault_draw": np.int64,
    "clipped_samples": np.int64,
    "seed": np.int64,
}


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


@dataclass
class Windows:
    """Fixed-length windows cut inside each file."""

    x: np.ndarray  # float32 (M, channels, length), m/s^2
    file_of: np.ndarray  # int64 (M,): the recording (row of the dataset) of each window
    start: np.ndarray  # int64 (M,): first sample of each window
    labels: dict  # name -> (M,) array: the file's labels, plus contact_fraction, in_contact


class Dataset:
    """The recordings of one dataset directory, or of one split of it.

    ``verify`` checks each file's sha256 against the manifest before
    reading it (this reads every file whole).
    """

    def __init__(self, directory, split=None, verify=False):
        if split is not None and split not in SPLITS:
            raise ValueError(f"split {split!r}: allowed: {', '.join(SPLITS)}")
        self.directory = os.fspath(directory)
        self.info = read_info(directory)
        self.rows = [r for r in read_manifest(directory) if split is None or r["split"] == split]
        self.verify = verify
        self.channels = [s["name"] for s in self.info["scenario"]["sensors"]]
        self.labels = {k: np.array([r.get(k, 0) for r in self.rows], t) for k, t in LABEL_FIELDS.items()}
        unknown = sorted({str(c) for c in self.labels["class"]} - set(CLASSES))
        if unknown:
            raise ValueError(
                f"{os.path.join(self.directory, MANIFEST)}: class {unknown[0]!r}: allowed: "
                f"{', '.join(CLASSES)} (a dataset of a newer rubsim: update this package)"
            )
        self.labels["class_id"] = np.array([CLASSES.index(c) for c in self.labels["class"]], np.int64)
        # 1 for the rub classes, 0 for healthy and every confuser
        self.labels["rub"] = np.array([c.startswith("rub_") for c in self.labels["class"]], np.int64)
        names = sorted({k for r in self.rows for k in r["parameters"]})
        # null in the manifest: not applicable to the recording's class -> NaN
        self.parameters = {
            k: np.array([np.nan if r["parameters"].get(k) is None else r["parameters"][k] for r in self.rows])
            for k in names
        }

    def __len__(self):
        return len(self.rows)

    def select(self, ks) -> "Dataset":
        """The recordings ``ks`` (row numbers) of this dataset, in that order."""
        ks = np.asarray(ks, np.int64)
        out = object.__new__(Dataset)
        out.__dict__.update(self.__dict__)
        out.rows = [self.rows[k] for k in ks]
        out.labels = {k: v[ks] for k, v in self.labels.items()}
        out.parameters = {k: v[ks] for k, v in self.parameters.items()}
        return out

    def path(self, k: int) -> str:
        return os.path.join(self.directory, self.rows[k]["path"])

    def recording(self, k: int) -> Recording:
        """Recording ``k`` (row order), checked against the manifest if ``verify``."""
        if self.verify:
            for entry in [self.rows[k]] + ([self.rows[k]["truth"]] if "truth" in self.rows[k] else []):
                path = os.path.join(self.directory, entry["path"])
                with open(path, "rb") as f:
                    if hashlib.sha256(f.read()).hexdigest() != entry["sha256"]:
                        raise ValueError(f"{path}: sha256 differs from the manifest (corrupted or replaced)")
        return Recording(self.path(k))

    def accel(self, channels=None) -> np.ndarray:
        """float32 (N, channels, samples) of the accelerometers (m/s^2), in
        ``channels`` order (default: all, in the scenario's order)."""
        channels = list(self.channels if channels is None else channels)
        if not self.rows:
            return np.zeros((0, len(channels), 0), np.float32)
        out = None
        for k in range(len(self.rows)):
            with self.recording(k) as rec:
                counts = {rec.count(f"/accel/{c}") for c in channels}
                if len(counts) != 1:
                    raise ValueError(f"{rec.path}: channels differ in length")
                if out is None:
                    out = np.empty((len(self.rows), len(channels), counts.pop()), np.float32)
                elif counts.pop() != out.shape[2]:
                    raise ValueError(f"{rec.path}: recordings differ in length")
                rec.accel_into(out[k], channels)
        return out

    @property
    def sample_rate_hz(self) -> float:
        """The accelerometers' rate (Hz), from the first recording."""
        with Recording(self.path(0)) as rec:
            return rec.sample_rate_hz(f"/accel/{self.channels[0]}")

    def rub_state(self) -> np.ndarray:
        """uint8 (N, samples): contact flag per sample (from the truth sidecars)."""
        states = []
        for k in range(len(self.rows)):
            with self.recording(k) as rec:
                states.append(rec.rub_state())
        return np.stack(states) if states else np.zeros((0, 0), np.uint8)

    def tach(self) -> list:
        """Per recording, spool -> float64 tach pulse times (s)."""
        out = []
        for k in range(len(self.rows)):
            with self.recording(k) as rec:
                out.append(rec.tach())
        return out

    def windows(self, length: int, hop: int, x=None) -> Windows:
        """Windows of ``length`` samples every ``hop`` inside each file, with
        the file's labels and two window labels from ``/rub/state``:
        ``contact_fraction`` (share of the window's samples in contact) and
        ``in_contact`` (any). ``x``: the array of :meth:`accel`, if loaded."""
        if length < 1 or hop < 1:
            raise ValueError(f"length {length}, hop {hop}: allowed: whole numbers >= 1")
        x = self.accel() if x is None else x
        n, c, s = x.shape
        starts = np.arange(0, max(s - length + 1, 0), hop, dtype=np.int64)
        file_of = np.repeat(np.arange(n, dtype=np.int64), len(starts))
        start = np.tile(starts, n)
        if n == 0 or len(starts) == 0:
            windows = np.zeros((0, c, length), np.float32)
        else:
            windows = np.stack([x[:, :, k : k + length] for k in starts], axis=1).reshape(-1, c, length)
        labels = {k: v[file_of] for k, v in self.labels.items()}
        fraction = np.zeros(len(file_of))
        if n and len(starts):
            state = self.rub_state()
            if state.shape[1] != s:
                raise ValueError("rub state and accelerometers differ in length")
            cumulative = np.concatenate([np.zeros((n, 1)), np.cumsum(state, axis=1)], axis=1)
            fraction = ((cumulative[:, starts + length] - cumulative[:, starts]) / length).reshape(-1)
        labels["contact_fraction"] = fraction
        labels["in_contact"] = fraction > 0
        return Windows(windows, file_of, start, labels)


def _main(argv) -> int:
    import argparse

    p = argparse.ArgumentParser(prog="python -m rubsim.dataset", description=__doc__.splitlines()[0])
    p.add_argument("directory")
    p.add_argument("--split", choices=SPLITS)
    p.add_argument("--digest", action="store_true",
                   help="one JSON line per file: sha256 of each accelerometer's little-endian float32 bytes")
    p.add_argument("--window", type=int, nargs=2, metavar=("LENGTH", "HOP"))
    a = p.parse_args(argv)
    ds = Dataset(a.directory, a.split)
    x = ds.accel()
    if a.digest:
        for k, row in enumerate(ds.rows):
            digests = {name: hashlib.sha256(x[k, c].astype("<f4").tobytes()).hexdigest()
                       for c, name in enumerate(ds.channels)}
            print(json.dumps({"index": row["index"], "split": row["split"], "accel": digests}))
    else:
        print(f"{a.directory}: x {x.shape} {x.dtype}")
        for split in SPLITS:
            sel = ds.labels["split"] == split
            names, counts = np.unique(ds.labels["class"][sel], return_counts=True)
            print(f"  {split}: {int(sel.sum())} recordings, {dict(zip(map(str, names), map(int, counts)))}")
    if a.window:
        w = ds.windows(*a.window, x=x)
        print(json.dumps({"windows": len(w.x), "shape": list(w.x.shape),
                          "files": sorted(set(w.file_of.tolist())),
                          "in_contact": int(w.labels["in_contact"].sum())}))
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
