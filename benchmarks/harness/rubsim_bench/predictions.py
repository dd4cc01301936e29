"""Predictions files: read, check, write.

A predictions CSV has a header with the columns ``id, task, score, label``
(in any order) and one row per test recording of each task it answers:

- binary task: ``score`` a finite number (higher = more likely the
  positive class; AUC uses it) and ``label`` 0 or 1 (balanced accuracy and
  macro-F1 use it);
- multiclass task: ``label`` one of the task's classes; ``score`` empty;
- regression task: ``score`` the predicted value in the task's unit;
  ``label`` empty.

A file may answer some tasks only, but every test id of each task it
answers. Any fault — an unknown column or task, an id that is not a test
recording of its task, a duplicate, a missing id, a score that is not a
finite number, a label outside the task's classes — is one
``PredictionError`` naming the line (or the id) before anything is scored.
"""

from __future__ import annotations

import csv
import io
import math

COLUMNS = ("id", "task", "score", "label")


class PredictionError(ValueError):
    """A predictions file that cannot be scored; the message names the line."""


def _number(text, where) -> float:
    try:
        v = float(text)
    except ValueError:
        raise PredictionError(f"{where}: score {text!r} is not a number") from None
    if not math.isfinite(v):
        raise PredictionError(f"{where}: score {text!r} is not a finite number")
    return v


def read(path, suite_json: dict, test_ids: dict) -> dict:
    """task -> {id: (score or None, label or None)}; ``test_ids`` maps each
    task id to its set of test recording ids."""
    with open(path, newline="", encoding="utf-8") as f:
        text = f.read()
    reader = csv.DictReader(io.StringIO(text))
    header = reader.fieldnames or []
    unknown = [c for c in header if c not in COLUMNS]
    if unknown or set(header) != set(COLUMNS):
        raise PredictionError(f"{path} line 1: header {header}: expected the columns {', '.join(COLUMNS)}"
                              + (f" (unknown: {', '.join(unknown)})" if unknown else ""))
    kinds = suite_json["tasks"]
    out: dict = {}
    first_line: dict = {}
    for row in reader:
        line = reader.line_num
        where = f"{path} line {line}"
        if None in row or any(v is None for v in row.values()):
            raise PredictionError(f"{where}: {len(header)} fields expected")
        task, rid = row["task"], row["id"]
        if task not in kinds:
            raise PredictionError(f"{where}: unknown task {task!r}; tasks: {', '.join(sorted(kinds))}")
        if rid not in test_ids[task]:
            raise PredictionError(f"{where}: id {rid!r} is not a test recording of task {task}")
        if (task, rid) in first_line:
            raise PredictionError(f"{where}: duplicate prediction for id {rid!r} of task {task} "
                                  f"(first at line {first_line[task, rid]})")
        first_line[task, rid] = line
        kind = kinds[task]["kind"]
        score = label = None
        if kind in ("binary", "regression"):
            score = _number(row["score"], where)
        if kind == "binary":
            if row["label"] not in ("0", "1"):
                raise PredictionError(f"{where}: label {row['label']!r}: a binary task's label is 0 or 1")
            label = row["label"]
        if kind == "multiclass":
            classes = kinds[task]["classes"]
            if row["label"] not in classes:
                raise PredictionError(f"{where}: label {row['label']!r} is not a class of task {task} "
                                      f"({', '.join(classes)})")
            label = row["label"]
        out.setdefault(task, {})[rid] = (score, label)
    if not out:
        raise PredictionError(f"{path}: no predictions")
    for task, preds in out.items():
        missing = sorted(test_ids[task] - set(preds))
        if missing:
            more = f" and {len(missing) - 1} more" if len(missing) > 1 else ""
            raise PredictionError(f"{path}: task {task}: no prediction for test id {missing[0]!r}{more}")
    return out


def write(path, rows) -> None:
    """Writes (task, id, score or None, label or None) rows; scores in
    Python's shortest round-trip form, so reading them back is exact."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(COLUMNS)
        for task, rid, score, label in rows:
            w.writerow([rid, task, "" if score is None else repr(float(score)), "" if label is None else label])
