"""Frozen tasks: for every (task, split) pair, which recordings train and
which test, with their targets, written once to ``tasks.csv``.

A task id is ``TASK/SPLIT`` (e.g. ``detection/speed_shift``). Columns of
``tasks.csv``: ``task, id, build, role, target`` with role ``train`` or
``test`` and the target as text (binary 0/1, a class or grade, a number in
the task's unit). The scorer reads the test targets from this file only.
"""

from __future__ import annotations

import csv
import io
from collections import Counter
from dataclasses import dataclass

from . import splits as splitting
from .data import recording_id
from .suite import Suite, SuiteError, Task


@dataclass
class TaskRow:
    task: str  # TASK/SPLIT
    id: str
    build: int
    role: str  # train | test
    target: str


def task_id(task: Task, split: str) -> str:
    return f"{task.name}/{split}"


def _check_labels(suite: Suite, rows) -> None:
    for t in suite.tasks:
        missing = [r["path"] for r in rows if t.label not in r]
        if missing:
            raise SuiteError(f"task {t.name}: label {t.label!r} is not a manifest column (e.g. {missing[0]}); "
                             f"columns: {', '.join(sorted(rows[0]))}")


def freeze(suite: Suite, rows, seed: int):
    """(task rows, skipped {split: reason}) of every task and split."""
    _check_labels(suite, rows)
    assigned, skipped = {}, {}
    for rule in suite.splits:
        try:
            assigned[rule.name] = splitting.assign(rule, rows, seed)
        except splitting.SplitSkipped as e:
            skipped[rule.name] = str(e)
    out = []
    for t in suite.tasks:
        for split in t.splits:
            if split in skipped:
                continue
            roles = assigned[split]
            picked = [r for r in rows if t.includes(r) and recording_id(r) in roles]
            tid = task_id(t, split)
            for role in ("train", "test"):
                targets = {str(t.target(r)) for r in picked if roles[recording_id(r)] == role}
                if t.kind != "regression" and len(targets) < 2:
                    raise SuiteError(f"task {tid}: the {role} recordings hold {len(targets)} class(es) "
                                     f"({sorted(targets)}); a larger count or other split fractions are needed")
            out.extend(TaskRow(tid, recording_id(r), int(r["build"]), roles[recording_id(r)], str(t.target(r)))
                       for r in picked)
    return out, skipped


def to_csv(rows) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["task", "id", "build", "role", "target"])
    for r in rows:
        w.writerow([r.task, r.id, r.build, r.role, r.target])
    return buf.getvalue()


def read(path) -> list:
    with open(path, newline="", encoding="utf-8") as f:
        return [TaskRow(r["task"], r["id"], int(r["build"]), r["role"], r["target"]) for r in csv.DictReader(f)]


def counts(rows, kinds) -> dict:
    """task -> {"train": n, "test": n, "test_targets": {target: n}} (no
    target counts for a regression task); ``kinds``: task -> kind."""
    out = {}
    for r in rows:
        c = out.setdefault(r.task, {"train": 0, "test": 0, "test_targets": Counter()})
        c[r.role] += 1
        if r.role == "test" and kinds[r.task] != "regression":
            c["test_targets"][r.target] += 1
    return {k: {**v, "test_targets": dict(sorted(v["test_targets"].items()))} for k, v in out.items()}
