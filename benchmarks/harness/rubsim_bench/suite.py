"""A benchmark suite file: dataset scenario and size, split rules, tasks.

Nothing about the data is hard-coded here: class names, label keys and
parameter names come from the suite file and are checked against the
manifest when the suite is built (``tasks.freeze``). Format (TOML)::

    name = "rubsim-rub-v1"
    scenario = "../scenarios/default.toml"   # relative to the suite file
    count = 600                              # recordings
    manifest_sha256 = "…"                    # published hash of the built manifest (optional)
    built_with = "…"                         # the rubsim commit that built it (with manifest_sha256)

    [bootstrap]                              # confidence intervals
    resamples = 1000
    seed = 13

    [report]                                 # breakdowns of binary tasks' AUC
    severity_label = "severity_grade"        # by this manifest column (positives)
    snr_parameter = "sensor.*.noise_density_ug_per_rthz"   # by tertiles of their mean

    [audit]                                  # manifest parameters the audit adds
    parameters = ["operating.speed_rpm", "operating.ratio"]

    [[splits]]                               # see splits.py for the rules
    name = "iid"
    rule = "build_hash"
    test_fraction = 0.6

    [[tasks]]
    name = "detection"
    kind = "binary"                          # binary | multiclass | regression
    label = "class"                          # a manifest column
    positive = ["rub_*"]                     # binary: label values (globs) that are 1
    classes = ["rub_*"]                      # optional: only recordings of these classes
    splits = ["iid"]
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field
from fnmatch import fnmatch
from pathlib import Path

KINDS = ("binary", "multiclass", "regression")
RULES = ("build_hash", "parameter_rank", "label")


class SuiteError(ValueError):
    """A suite file that cannot be used; the message names the file and field."""


@dataclass(frozen=True)
class SplitRule:
    name: str
    rule: str
    test_fraction: float
    train_fraction: float = 0.0  # parameter_rank: the low fraction that trains
    parameter: str = ""  # parameter_rank: a manifest parameter name or glob
    label: str = ""  # label: a manifest column
    train_values: tuple = ()  # label: values (as text) whose builds train
    test_values: tuple = ()  # label: values whose builds test
    if_missing: str = "error"  # parameter_rank: "skip" when no parameter matches


@dataclass(frozen=True)
class Task:
    name: str
    kind: str
    label: str
    splits: tuple
    positive: tuple = ()  # binary: globs over label values
    classes: tuple = ()  # globs over `class`; empty: every recording
    unit: str = ""  # regression: unit of the label

    def includes(self, row) -> bool:
        """Whether a manifest row belongs to this task."""
        return not self.classes or any(fnmatch(row["class"], g) for g in self.classes)

    def target(self, row):
        """The row's target: 0/1 (binary), label text (multiclass), float (regression)."""
        value = row[self.label]
        if self.kind == "binary":
            return int(any(fnmatch(str(value), g) for g in self.positive))
        if self.kind == "multiclass":
            return str(value)
        return float(value)


@dataclass(frozen=True)
class Suite:
    path: Path
    name: str
    scenario: Path
    count: int
    splits: tuple
    tasks: tuple
    manifest_sha256: str = ""
    built_with: str = ""  # the rubsim git commit that built the published manifest
    bootstrap_resamples: int = 1000
    bootstrap_seed: int = 0
    features_args: tuple = field(default=())
    severity_label: str = "severity_grade"  # [report]: breakdown of binary tasks' AUC
    snr_parameter: str = ""  # [report]: parameter glob of the noise breakdown
    audit_parameters: tuple = ("operating.speed_rpm", "operating.ratio")  # [audit]


def _need(table, key, kind, where):
    if key not in table:
        raise SuiteError(f"{where}: missing `{key}`")
    value = table[key]
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise SuiteError(f"{where}: `{key}` = {value!r}: expected {kind.__name__}")
    return value


def _fraction(table, key, where, default=None):
    if key not in table and default is not None:
        return default
    v = _need(table, key, float, where)
    if not 0.0 <= v <= 1.0:
        raise SuiteError(f"{where}: `{key}` = {v}: allowed: 0 … 1")
    return v


def _split(t, where) -> SplitRule:
    name = _need(t, "name", str, where)
    where = f"{where} ({name})"
    rule = _need(t, "rule", str, where)
    if rule not in RULES:
        raise SuiteError(f"{where}: rule {rule!r}: allowed: {', '.join(RULES)}")
    test = _fraction(t, "test_fraction", where)
    if rule == "build_hash":
        return SplitRule(name, rule, test)
    if rule == "parameter_rank":
        train = _fraction(t, "train_fraction", where)
        if train + test > 1.0 + 1e-12:
            raise SuiteError(f"{where}: train_fraction + test_fraction = {train + test}: allowed: ≤ 1")
        missing = t.get("if_missing", "error")
        if missing not in ("error", "skip"):
            raise SuiteError(f"{where}: if_missing {missing!r}: allowed: error, skip")
        return SplitRule(name, rule, test, train, _need(t, "parameter", str, where), if_missing=missing)
    train_values = tuple(str(v) for v in _need(t, "train_values", list, where))
    test_values = tuple(str(v) for v in _need(t, "test_values", list, where))
    if set(train_values) & set(test_values):
        raise SuiteError(f"{where}: train_values and test_values share {sorted(set(train_values) & set(test_values))}")
    return SplitRule(name, rule, test, label=_need(t, "label", str, where),
                     train_values=train_values, test_values=test_values)


def _task(t, where, split_names) -> Task:
    name = _need(t, "name", str, where)
    where = f"{where} ({name})"
    kind = _need(t, "kind", str, where)
    if kind not in KINDS:
        raise SuiteError(f"{where}: kind {kind!r}: allowed: {', '.join(KINDS)}")
    splits = tuple(_need(t, "splits", list, where))
    unknown = [s for s in splits if s not in split_names]
    if unknown or not splits:
        raise SuiteError(f"{where}: splits {unknown or '[]'}: allowed: {', '.join(split_names)}")
    positive = tuple(t.get("positive", ()))
    if kind == "binary" and not positive:
        raise SuiteError(f"{where}: a binary task needs `positive` (label values, globs)")
    return Task(name, kind, _need(t, "label", str, where), splits, positive,
                tuple(t.get("classes", ())), t.get("unit", ""))


def _built_with(t, where) -> str:
    """The commit that built the published manifest: a git hash (7–40 hex
    digits), only beside ``manifest_sha256`` (main may change the bytes
    rubsim draws; this commit reproduces the published ones)."""
    if "built_with" not in t:
        return ""
    commit = _need(t, "built_with", str, where)
    if not re.fullmatch(r"[0-9a-f]{7,40}", commit):
        raise SuiteError(f"{where}: `built_with` = {commit!r}: allowed: a git commit hash, 7 to 40 lower-case hex digits")
    if not t.get("manifest_sha256"):
        raise SuiteError(f"{where}: `built_with` = {commit!r} without `manifest_sha256`: it names what built that hash")
    return commit


def load(path) -> Suite:
    """Reads and checks a suite file; SuiteError names what is wrong."""
    path = Path(path).resolve()
    try:
        with open(path, "rb") as f:
            t = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SuiteError(f"{path}: {e}") from None
    where = str(path)
    splits = tuple(_split(s, f"{where} [[splits]] {k + 1}") for k, s in enumerate(t.get("splits", [])))
    names = [s.name for s in splits]
    if not splits or len(set(names)) != len(names):
        raise SuiteError(f"{where}: [[splits]]: at least one, names unique (have {names})")
    tasks = tuple(_task(x, f"{where} [[tasks]] {k + 1}", names) for k, x in enumerate(t.get("tasks", [])))
    if not tasks or len({x.name for x in tasks}) != len(tasks):
        raise SuiteError(f"{where}: [[tasks]]: at least one, names unique")
    count = _need(t, "count", int, where)
    if count < 2:
        raise SuiteError(f"{where}: count = {count}: allowed: ≥ 2")
    scenario = (path.parent / _need(t, "scenario", str, where)).resolve()
    if not scenario.is_file():
        raise SuiteError(f"{where}: scenario {scenario}: no such file")
    boot, report, audit = t.get("bootstrap", {}), t.get("report", {}), t.get("audit", {})
    return Suite(path, _need(t, "name", str, where), scenario, count, splits, tasks,
                 t.get("manifest_sha256", ""), _built_with(t, where), int(boot.get("resamples", 1000)),
                 int(boot.get("seed", 0)), tuple(t.get("features_args", ())),
                 report.get("severity_label", "severity_grade"), report.get("snr_parameter", ""),
                 tuple(audit.get("parameters", ("operating.speed_rpm", "operating.ratio"))))
