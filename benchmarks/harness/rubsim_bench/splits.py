"""Split rules: which recordings of a dataset train and which test.

Every rule assigns whole engine builds (a build's recordings share speeds,
unbalance, tones and sensors; only fault and noise differ), so a model never
meets in the test set the engine it was fitted on. Each rule is a
deterministic function of the manifest and the rule:

- ``build_hash``: u = first 8 bytes of sha256("rubsim-bench|SPLIT|SEED|BUILD")
  as a big-endian integer / 2^64; test if u < test_fraction (i.i.d. builds).
- ``parameter_rank``: builds ranked by a manifest parameter (its mean over
  the build's recordings; a glob such as ``sensor.*.noise_density_ug_per_rthz``
  ranks by the mean of the matched parameters' normalised ranks); with rank
  r of n (ties by build id), (r + 0.5)/n < train_fraction trains and
  ≥ 1 - test_fraction tests; builds between are left out, so every test
  value lies above every training value. ``if_missing = "skip"`` skips the
  split when no parameter matches (e.g. structural parameters a scenario
  does not draw).
- ``label``: a build with a recording whose label is in ``test_values``
  and none in ``train_values`` tests, the reverse trains, one with both is
  left out; a build with neither (e.g. two healthy recordings) goes by
  ``build_hash`` at test_fraction.
"""

from __future__ import annotations

import hashlib
from collections import defaultdict
from fnmatch import fnmatch

import numpy as np

from .data import as_number, recording_id
from .suite import SplitRule, SuiteError


class SplitSkipped(Exception):
    """A split that does not apply to this dataset; the message says why."""


def _hash_unit(split: str, seed: int, build: int) -> float:
    digest = hashlib.sha256(f"rubsim-bench|{split}|{seed}|{build}".encode()).digest()
    return int.from_bytes(digest[:8], "big") / 2.0**64


def _by_hash(rule: SplitRule, builds, seed) -> dict:
    return {b: "test" if _hash_unit(rule.name, seed, b) < rule.test_fraction else "train" for b in builds}


def _build_values(rows, keys) -> dict:
    """build -> key -> mean of the key over the build's recordings (NaN skipped)."""
    acc = defaultdict(lambda: defaultdict(list))
    for r in rows:
        for k in keys:
            v = as_number(r["parameters"].get(k))
            if not np.isnan(v):
                acc[r["build"]][k].append(v)
    return {b: {k: float(np.mean(v)) for k, v in per.items()} for b, per in acc.items()}


def _by_rank(rule: SplitRule, rows) -> dict:
    names = sorted({k for r in rows for k in r["parameters"]})
    keys = [k for k in names if fnmatch(k, rule.parameter)]
    if not keys:
        msg = f"split {rule.name}: no manifest parameter matches {rule.parameter!r}"
        if rule.if_missing == "skip":
            raise SplitSkipped(msg)
        raise SuiteError(msg)
    values = _build_values(rows, keys)
    builds = sorted({r["build"] for r in rows})
    lacking = [b for b in builds if set(values.get(b, {})) != set(keys)]
    if lacking:
        raise SuiteError(f"split {rule.name}: build {lacking[0]} has no value of {sorted(set(keys) - set(values.get(lacking[0], {})))}")
    score = {b: 0.0 for b in builds}
    for k in keys:
        order = sorted(builds, key=lambda b: (values[b][k], b))
        for r, b in enumerate(order):
            score[b] += r / max(len(builds) - 1, 1) / len(keys)
    order = sorted(builds, key=lambda b: (score[b], b))
    out = {}
    for r, b in enumerate(order):
        p = (r + 0.5) / len(order)
        if p < rule.train_fraction:
            out[b] = "train"
        elif p >= 1.0 - rule.test_fraction:
            out[b] = "test"
    return out


def _by_label(rule: SplitRule, rows, seed) -> dict:
    per_build = defaultdict(set)
    for r in rows:
        if rule.label not in r:
            raise SuiteError(f"split {rule.name}: the manifest has no column {rule.label!r}")
        per_build[r["build"]].add(str(r[rule.label]))
    hashed = _by_hash(rule, per_build, seed)
    out = {}
    for b, values in per_build.items():
        train, test = bool(values & set(rule.train_values)), bool(values & set(rule.test_values))
        if train and not test:
            out[b] = "train"
        elif test and not train:
            out[b] = "test"
        elif not train and not test:
            out[b] = hashed[b]
    return out


def assign(rule: SplitRule, rows, seed: int) -> dict:
    """recording id -> "train" or "test" (left-out recordings absent).
    Raises SplitSkipped for a skipped split, SuiteError for a bad one."""
    if rule.rule == "build_hash":
        by_build = _by_hash(rule, {r["build"] for r in rows}, seed)
    elif rule.rule == "parameter_rank":
        by_build = _by_rank(rule, rows)
    else:
        by_build = _by_label(rule, rows, seed)
    return {recording_id(r): by_build[r["build"]] for r in rows if r["build"] in by_build}
