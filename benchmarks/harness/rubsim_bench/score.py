"""Scores predictions against a built suite's frozen test targets: the one
path for a user's file and for the shipped baselines' files.

Per task: binary — ROC AUC (score), balanced accuracy and macro-F1 (label),
and AUC against the negatives by severity grade and by sensor-noise
tertile; multiclass — balanced accuracy, macro-F1, confusion matrix;
regression — MAE. Every metric with a 95 % bootstrap interval over test
builds (metrics.py).
"""

from __future__ import annotations

from fnmatch import fnmatch
from pathlib import Path

import numpy as np

from . import data, metrics, predictions, tasks
from .build import load_built


class Suite:
    """What scoring needs of a built suite folder (no Rust involved)."""

    def __init__(self, out):
        self.out = Path(out)
        self.json = load_built(out)
        self.rows = tasks.read(self.out / "tasks.csv")
        self.test = {}
        for r in self.rows:
            if r.role == "test":
                self.test.setdefault(r.task, []).append(r)
        self.manifest = {data.recording_id(m): m for m in data.read_manifest(self.out / "data")}
        report = self.json.get("report", {})
        self.severity_label = report.get("severity_label", "severity_grade")
        self.snr_parameter = report.get("snr_parameter", "")

    def test_ids(self) -> dict:
        return {t: {r.id for r in rows} for t, rows in self.test.items()}

    def kind(self, task) -> str:
        return self.json["tasks"][task]["kind"]

    def noise(self, rid) -> float:
        """Mean of the manifest parameters matching the SNR parameter glob."""
        p = self.manifest[rid]["parameters"]
        vals = [data.as_number(v) for k, v in p.items() if fnmatch(k, self.snr_parameter)]
        return float(np.nanmean(vals)) if vals else float("nan")


def _binary(suite: Suite, task, rows, preds, weights) -> dict:
    y = np.array([int(r.target) for r in rows])
    s = np.array([preds[r.id][0] for r in rows])
    lab = np.array([int(preds[r.id][1]) for r in rows])
    out = {
        "auc": metrics.with_interval(lambda w: metrics.auc(s, y, w), weights),
        "balanced_accuracy": metrics.with_interval(lambda w: metrics.balanced_accuracy(y, lab, [0, 1], w), weights),
        "macro_f1": metrics.with_interval(lambda w: metrics.macro_f1(y, lab, [0, 1], w), weights),
        "roc": _roc(s, y),
    }
    grade = np.array([str(suite.manifest[r.id].get(suite.severity_label, "")) for r in rows])
    out["auc_by_severity"] = {g: metrics.auc(np.concatenate([s[y == 0], s[(y == 1) & (grade == g)]]),
                                             np.concatenate([np.zeros((y == 0).sum()), np.ones(((y == 1) & (grade == g)).sum())]))
                              for g in sorted(set(grade[y == 1]))}
    out["positives_by_severity"] = {g: int(((y == 1) & (grade == g)).sum()) for g in sorted(set(grade[y == 1]))}
    if suite.snr_parameter:
        noise = np.array([suite.noise(r.id) for r in rows])
        edges = np.nanpercentile(noise, [100 / 3, 200 / 3])
        bins = np.digitize(noise, edges)
        out["auc_by_noise"] = [{"low": float(np.nanmin(noise[bins == b])), "high": float(np.nanmax(noise[bins == b])),
                                "n": int((bins == b).sum()), "auc": metrics.auc(s[bins == b], y[bins == b])}
                               for b in range(3) if (bins == b).any()]
    return out


def _roc(s, y) -> dict:
    """ROC curve points (false and true positive rates) at every distinct score."""
    order = np.argsort(-s, kind="mergesort")
    s, y = s[order], y[order]
    keep = np.concatenate([np.flatnonzero(np.diff(s)), [len(s) - 1]])
    tp, fp = np.cumsum(y)[keep], np.cumsum(1 - y)[keep]
    return {"fpr": [0.0] + (fp / max(fp[-1], 1)).tolist(), "tpr": [0.0] + (tp / max(tp[-1], 1)).tolist()}


def _multiclass(suite: Suite, task, rows, preds, weights) -> dict:
    classes = suite.json["tasks"][task]["classes"]
    y = np.array([r.target for r in rows])
    lab = np.array([preds[r.id][1] for r in rows])
    return {
        "balanced_accuracy": metrics.with_interval(lambda w: metrics.balanced_accuracy(y, lab, classes, w), weights),
        "macro_f1": metrics.with_interval(lambda w: metrics.macro_f1(y, lab, classes, w), weights),
        "classes": classes,
        "confusion": metrics.confusion(y, lab, classes),
    }


def _regression(suite: Suite, task, rows, preds, weights) -> dict:
    y = np.array([float(r.target) for r in rows])
    p = np.array([preds[r.id][0] for r in rows])
    train = np.array([float(r.target) for r in suite.rows if r.task == task and r.role == "train"])
    return {
        "mae": metrics.with_interval(lambda w: metrics.mae(y, p, w), weights),
        "mae_of_train_median": metrics.mae(y, np.full(len(y), np.median(train))),
        "unit": suite.json["tasks"][task]["unit"],
        "truth": y.tolist(),
        "predicted": p.tolist(),
    }


SCORERS = {"binary": _binary, "multiclass": _multiclass, "regression": _regression}


def score_file(suite: Suite, path) -> dict:
    """task -> metrics of one predictions file (PredictionError if it is bad)."""
    preds = predictions.read(path, suite.json, suite.test_ids())
    boot = suite.json["bootstrap"]
    out = {}
    for task in sorted(preds):
        rows = suite.test[task]
        weights = metrics.resample_weights([r.build for r in rows], boot["resamples"], boot["seed"], task)
        out[task] = {"n_test": len(rows), "n_test_builds": len({r.build for r in rows}),
                     **SCORERS[suite.kind(task)](suite, task, rows, preds[task], weights)}
    return out
