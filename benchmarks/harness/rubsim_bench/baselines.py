"""The shipped baselines. Each fits on a task's training recordings and
writes a predictions CSV for its test recordings, which the scorer reads
like any user's file.

Rules on the feature table (binary tasks only; the score is thresholded
where it gives the best balanced accuracy on the training recordings):

- ``rms``: mean over channels of the RMS acceleration: what an overall
  vibration monitor sees.
- ``impact_band``: mean over channels of the power in the bands around
  k·N·f1 (k = 1 … 4, ± |f2 - f1|/2: columns ``band_q1_kFimp_power``) over
  the total power: the energy ratio at the blade-passing impact frequency.
- ``envelope``: largest over channels of ``impact_line_prominence``, how
  far the envelope lines k·N·f1 stand above their local background (ln).

Models on the feature table (every task; features of all channels side by
side, log10 of the columns that are positive and span more than two
decades, missing values set to the training median, standardised):

- ``linear``: logistic regression (C = 1); regression tasks: ridge with α
  chosen from 10^-1 … 10^4 by leave-one-out on the training set (with
  about a thousand features and a hundred recordings a fixed small α
  interpolates and extrapolates wildly).
- ``random_forest``: 300 trees (regression: a regression forest), seeded.

A regression target that is positive on every training recording (a
depth, a force) is fitted as log10 and predicted back as 10^y: its draws
span decades, and a prediction can then not be negative. Predictions are
kept inside the training targets' range: beyond it a linear model only
extrapolates (one feature far out of range sent a ridge prediction to
2.5 m on the tiny suite).

``cnn`` (cnn.py) on raw windows when torch is installed.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from . import data, predictions, tasks
from .build import load_built

RULES = {
    "rms": "RMS threshold",
    "impact_band": "impact-band energy ratio at N·f1",
    "envelope": "envelope-spectrum rule at N·f1",
}
MODELS = {"linear": "logistic regression / ridge", "random_forest": "random forest"}
TITLES = {**RULES, **MODELS, "cnn": "1D-CNN on raw windows"}


def rule_score(name, table: data.FeatureTable) -> np.ndarray:
    """The rule's score of every recording of ``table`` (higher = rub)."""
    if name == "rms":
        return table.column("rms").mean(axis=1)
    if name == "impact_band":
        names = {c.split(":", 1)[1] for c in table.columns}
        carriers = sorted(n for n in names if re.fullmatch(r"band_q1_\d+Fimp_power", n))
        if not carriers:
            raise KeyError("feature table has no band_q1_kFimp_power column")
        ratio = sum(table.column(c) for c in carriers) / table.column("psd_total_power")
        return ratio.mean(axis=1)
    prominence = np.nan_to_num(table.column("impact_line_prominence"), nan=-np.inf)
    return prominence.max(axis=1)


def best_threshold(scores, y) -> float:
    """The cut (midpoint between adjacent distinct scores) with the best
    balanced accuracy on (scores, y); ties: the lowest cut."""
    s = np.unique(scores[np.isfinite(scores)])
    cuts = np.concatenate([[s[0] - 1.0], 0.5 * (s[1:] + s[:-1])]) if len(s) > 1 else s
    pos, neg = y == 1, y == 0

    def ba(c):
        return 0.5 * (np.mean(scores[pos] > c) + np.mean(scores[neg] <= c))

    return float(max(cuts, key=lambda c: (ba(c), -c)))


def _prepare(x_train, x_test):
    """Model inputs: log10 of wide positive columns, training-median fill,
    constant columns dropped, standardised by the training set."""
    x_train, x_test = x_train.copy(), x_test.copy()
    with np.errstate(all="ignore"):
        finite = np.where(np.isfinite(x_train), x_train, np.nan)
        lo, hi = np.nanmin(finite, axis=0), np.nanmax(finite, axis=0)
        wide = (lo > 0) & (hi / lo > 100)
    for x in (x_train, x_test):
        x[~np.isfinite(x)] = np.nan
        x[:, wide] = np.log10(np.where(x[:, wide] > 0, x[:, wide], np.nan))
    median = np.nanmedian(x_train, axis=0)
    median[~np.isfinite(median)] = 0.0
    for x in (x_train, x_test):
        bad = np.isnan(x)
        x[bad] = np.take(median, np.nonzero(bad)[1])
    std = x_train.std(axis=0)
    keep = std > 0
    mean = x_train.mean(axis=0)
    return (x_train[:, keep] - mean[keep]) / std[keep], (x_test[:, keep] - mean[keep]) / std[keep]


def model_predict(name, kind, x_train, y_train, x_test, seed):
    """(scores or None, labels or None) of a feature-table model on x_test."""
    from sklearn.ensemble import RandomForestClassifier, RandomForestRegressor
    from sklearn.linear_model import LogisticRegression, RidgeCV

    a, b = _prepare(x_train, x_test)
    if kind == "regression":
        model = RidgeCV(alphas=np.logspace(-1, 4, 11)) if name == "linear" else RandomForestRegressor(
            n_estimators=300, random_state=seed, n_jobs=1)
        y = y_train.astype(float)
        if np.all(y > 0):
            p = 10.0 ** model.fit(a, np.log10(y)).predict(b)
        else:
            p = model.fit(a, y).predict(b)
        return np.clip(p, y.min(), y.max()), None
    model = LogisticRegression(C=1.0, max_iter=5000) if name == "linear" else RandomForestClassifier(
        n_estimators=300, random_state=seed, n_jobs=1)
    model.fit(a, y_train)
    if kind == "binary":
        p = model.predict_proba(b)[:, list(model.classes_).index("1")]
        return p, (p >= 0.5).astype(int).astype(str)
    return None, model.predict(b)


def _task_data(rows, task):
    train = [r for r in rows if r.task == task and r.role == "train"]
    test = [r for r in rows if r.task == task and r.role == "test"]
    return train, test


def run(out, names=None, log=print) -> dict:
    """Writes OUT/predictions/NAME.csv for every baseline (models seeded by
    the suite's ``[bootstrap] seed``); returns {name: path or the reason it
    was skipped}."""
    out = Path(out)
    suite_json = load_built(out)
    seed = suite_json["bootstrap"]["seed"]
    rows = tasks.read(out / "tasks.csv")
    table = data.read_feature_table(out / "features.csv")
    (out / "predictions").mkdir(exist_ok=True)
    where = {rid: k for k, rid in enumerate(table.ids)}
    done = {}
    for name in names or list(TITLES):
        lines = []
        if name == "cnn":
            from . import cnn

            reason = cnn.unavailable()
            if reason:
                log(f"baseline cnn skipped: {reason}")
                done[name] = reason
                continue
            manifest = data.read_manifest(out / "data")
        rule = rule_score(name, table) if name in RULES else None
        for task, info in suite_json["tasks"].items():
            train, test = _task_data(rows, task)
            ids_train, ids_test = [r.id for r in train], [r.id for r in test]
            y = np.array([r.target for r in train])
            if name in RULES:
                if info["kind"] != "binary":
                    continue
                s_test = rule[[where[i] for i in ids_test]]
                cut = best_threshold(rule[[where[i] for i in ids_train]], y.astype(int))
                scores, labels = s_test, (s_test > cut).astype(int).astype(str)
            elif name in MODELS:
                scores, labels = model_predict(name, info["kind"], table.rows(ids_train), y,
                                               table.rows(ids_test), seed)
            else:
                if info["kind"] == "regression":
                    continue
                scores, labels = cnn.fit_predict(out / "data", manifest, info["kind"], ids_train, y,
                                                 ids_test, seed)
            for k, rid in enumerate(ids_test):
                lines.append((task, rid, None if scores is None else scores[k],
                              None if labels is None else labels[k]))
        path = out / "predictions" / f"{name}.csv"
        predictions.write(path, lines)
        done[name] = str(path)
        log(f"baseline {name}: {len(lines)} predictions -> {path}")
    return done
