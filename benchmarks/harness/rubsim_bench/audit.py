"""Shortcut audit: could anything but the vibration tell the class?

For every recording of a built suite it collects what the measured file
says without its samples — the file size, message count and time span,
every field of every metadata record and every channel's metadata
(data.measured_fields) — plus the manifest's parameter-key count and the
suite's ``[audit] parameters`` (operating speed and κ by default). Each
field is set against each label view: every binary task's target over its
recordings, and each class against the rest. Its separation is
max(AUC, 1 - AUC) — for a field that is not a number throughout, the best
such value of "field equals v" over its values v, with "<absent>" a value.
A field above ``THRESHOLD`` is a warning and the audit fails.

A field without information gives 0.5 ± σ, σ = sqrt((n1 + n0 + 1) / (12
n1 n0)) (the AUC's standard deviation under no association, printed with
each view): 0.024 for 600 recordings split evenly, 0.04 at 200 — but
per-build fields (sensor realisations) count each build twice, so their
spread is about √2 larger.
"""

from __future__ import annotations

import math
import os
from fnmatch import fnmatch
from pathlib import Path

import numpy as np

from . import data, metrics
from .build import load_built

THRESHOLD = 0.6
ABSENT = "<absent>"


def collect(out, parameters) -> tuple:
    """(recording ids, {field: [value text or None per recording]})."""
    rows = data.read_manifest(Path(out) / "data")
    per_file = []
    for r in rows:
        f = data.measured_fields(os.path.join(out, "data", r["path"]))
        f["manifest.parameter_keys"] = str(len(r["parameters"]))
        for p in parameters:
            f[f"parameter.{p}"] = repr(data.as_number(r["parameters"].get(p)))
        per_file.append(f)
    names = sorted({k for f in per_file for k in f})
    return [data.recording_id(r) for r in rows], {k: [f.get(k) for f in per_file] for k in names}


def separation(values, y) -> float:
    """max(AUC, 1 - AUC) of a field against 0/1 labels (see the module doc)."""
    y = np.asarray(y)
    numbers = None
    if all(v is not None for v in values):
        try:
            numbers = np.array([float(v) for v in values])
        except ValueError:
            numbers = None
    if numbers is not None and np.all(np.isfinite(numbers)):
        a = metrics.auc(numbers, y)
        return max(a, 1.0 - a)
    texts = np.array([ABSENT if v is None else v for v in values])
    best = 0.5
    for v in np.unique(texts):
        a = metrics.auc((texts == v).astype(float), y)
        best = max(best, a, 1.0 - a)
    return best


def views(suite_json, rows_by_id, ids) -> dict:
    """name -> (positions into ids, 0/1 labels): each class against the
    rest, and each binary task's target over the recordings it includes."""
    out = {}
    classes = sorted({rows_by_id[i]["class"] for i in ids})
    for c in classes if len(classes) > 2 else classes[1:]:
        out[f"class {c} vs rest"] = (np.arange(len(ids)), np.array([rows_by_id[i]["class"] == c for i in ids], int))
    for info in {v["task"]: v for v in suite_json["tasks"].values() if v["kind"] == "binary"}.values():
        pos = [k for k, i in enumerate(ids)
               if not info["include_classes"] or any(fnmatch(rows_by_id[i]["class"], g) for g in info["include_classes"])]
        y = [int(any(fnmatch(str(rows_by_id[ids[k]][info["label"]]), g) for g in info["positive"])) for k in pos]
        out[f"task {info['task']}"] = (np.array(pos), np.array(y))
    return out


def run(out, extra=None) -> dict:
    """The audit of a built suite: {"threshold", "passed", "views": {view:
    {"n", "positives", "sigma"}}, "fields": [{"field", "view", "separation"}]}
    sorted by separation, largest first. ``extra`` adds fields
    ({name: values per recording}), e.g. to test the audit itself."""
    suite_json = load_built(out)
    ids, fields = collect(out, suite_json["audit_parameters"])
    fields.update(extra or {})
    rows_by_id = {data.recording_id(r): r for r in data.read_manifest(Path(out) / "data")}
    result_views, found = {}, []
    for view, (pos, y) in views(suite_json, rows_by_id, ids).items():
        n1, n0 = int(y.sum()), int(len(y) - y.sum())
        result_views[view] = {"n": len(y), "positives": n1,
                              "sigma": math.sqrt((n1 + n0 + 1) / (12 * n1 * n0)) if n1 and n0 else math.nan}
        for name, values in fields.items():
            found.append({"field": name, "view": view, "separation": separation([values[k] for k in pos], y)})
    found.sort(key=lambda f: (-f["separation"], f["field"], f["view"]))
    worst = {}
    for f in found:
        worst.setdefault(f["field"], f)
    flagged = [f for f in worst.values() if f["separation"] > THRESHOLD]
    return {"threshold": THRESHOLD, "passed": not flagged, "flagged": flagged, "views": result_views,
            "fields": sorted(worst.values(), key=lambda f: (-f["separation"], f["field"])),
            "field_count": len(fields), "recordings": len(ids)}
