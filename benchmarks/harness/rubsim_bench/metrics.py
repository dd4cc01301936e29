"""Metrics with case weights, and bootstrap confidence intervals that
resample engine builds (recordings of one build share speeds, unbalance and
sensors, so they are not independent draws).

Every metric takes weights: a bootstrap resample is the test set with each
build's recordings weighted by how often the build was drawn, which is
exact and avoids copying arrays. The resamples of a task are drawn from a
seed derived from (bootstrap seed, task id), so every predictions file of
a task sees the same resamples (paired intervals) and adding one changes
no other's numbers.
"""

from __future__ import annotations

import hashlib

import numpy as np


def auc(scores, y, w=None) -> float:
    """ROC AUC: P(score of a positive > score of a negative), ties counting
    1/2 (the Mann–Whitney statistic), weighted; NaN without both classes."""
    scores, y = np.asarray(scores, float), np.asarray(y, int)
    w = np.ones(len(y)) if w is None else np.asarray(w, float)
    wp, wn = w * (y == 1), w * (y == 0)
    if wp.sum() == 0 or wn.sum() == 0:
        return float("nan")
    order = np.argsort(scores, kind="mergesort")
    s, wp, wn = scores[order], wp[order], wn[order]
    # Group equal scores: each positive beats the negatives strictly below
    # and ties half of those equal.
    edges = np.flatnonzero(np.diff(s)) + 1
    starts = np.concatenate([[0], edges])
    neg_group = np.add.reduceat(wn, starts)
    pos_group = np.add.reduceat(wp, starts)
    below = np.concatenate([[0.0], np.cumsum(neg_group)[:-1]])
    return float(np.sum(pos_group * (below + 0.5 * neg_group)) / (wp.sum() * wn.sum()))


def balanced_accuracy(truth, pred, classes, w=None) -> float:
    """Mean over the classes present in ``truth`` of their weighted recall."""
    truth, pred = np.asarray(truth), np.asarray(pred)
    w = np.ones(len(truth)) if w is None else np.asarray(w, float)
    recalls = [np.sum(w * (truth == c) * (pred == c)) / np.sum(w * (truth == c))
               for c in classes if np.sum(w * (truth == c)) > 0]
    return float(np.mean(recalls)) if recalls else float("nan")


def macro_f1(truth, pred, classes, w=None) -> float:
    """Mean over ``classes`` of F1 = 2 TP / (2 TP + FP + FN), weighted
    (a class never predicted nor present counts 0, as it cannot occur
    among a task's classes)."""
    truth, pred = np.asarray(truth), np.asarray(pred)
    w = np.ones(len(truth)) if w is None else np.asarray(w, float)
    f1 = []
    for c in classes:
        tp = np.sum(w * (truth == c) * (pred == c))
        fp = np.sum(w * (truth != c) * (pred == c))
        fn = np.sum(w * (truth == c) * (pred != c))
        f1.append(2 * tp / (2 * tp + fp + fn) if tp + fp + fn > 0 else 0.0)
    return float(np.mean(f1))


def mae(truth, pred, w=None) -> float:
    truth, pred = np.asarray(truth, float), np.asarray(pred, float)
    w = np.ones(len(truth)) if w is None else np.asarray(w, float)
    return float(np.sum(w * np.abs(truth - pred)) / np.sum(w))


def confusion(truth, pred, classes) -> list:
    """Counts [truth][pred] in ``classes`` order."""
    index = {c: k for k, c in enumerate(classes)}
    m = np.zeros((len(classes), len(classes)), int)
    for t, p in zip(truth, pred):
        m[index[t], index[p]] += 1
    return m.tolist()


def resample_weights(builds, resamples: int, seed: int, task: str) -> np.ndarray:
    """(resamples, n) weights: row b counts how often each recording's build
    was drawn when the test set's builds are drawn with replacement."""
    builds = np.asarray(builds)
    unique, inverse = np.unique(builds, return_inverse=True)
    digest = hashlib.sha256(f"{seed}|{task}".encode()).digest()
    rng = np.random.default_rng(int.from_bytes(digest[:8], "big"))
    draws = rng.integers(0, len(unique), size=(resamples, len(unique)))
    per_build = np.stack([np.bincount(d, minlength=len(unique)) for d in draws])
    return per_build[:, inverse].astype(float)


def with_interval(metric, weights) -> dict:
    """{"value", "low", "high"}: the metric on the test set and the 2.5 and
    97.5 percentiles over the resamples (NaN resamples, e.g. one class
    only, left out)."""
    value = metric(None)
    boot = np.array([metric(w) for w in weights])
    boot = boot[np.isfinite(boot)]
    low, high = (np.percentile(boot, [2.5, 97.5]) if len(boot) else (np.nan, np.nan))
    return {"value": value, "low": float(low), "high": float(high)}
