"""``report.md``, ``scores.json`` and the figures of scored predictions.

``scores.json``: {"suite": identity and hashes, "skipped_splits", "counts",
"predictions": {name: {task: metrics}}, "audit"}; the per-recording arrays
the figures use (ROC points, regression values) are left out of it, and a
metric without a value (an AUC of a subset with one class) is null.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from . import figures

HEAVY = ("roc", "truth", "predicted")


def _ci(m, digits=3, scale=1.0) -> str:
    if m is None:
        return ""
    v, lo, hi = (m["value"] * scale, m["low"] * scale, m["high"] * scale)
    if not math.isfinite(v):
        return "n/a"
    return f"{v:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def _finite(x):
    """``x`` with every non-finite float as None: JSON has no NaN."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def _light(scores: dict) -> dict:
    return {name: {task: {k: v for k, v in m.items() if k not in HEAVY} for task, m in per.items()}
            for name, per in scores.items()}


def _table(suite_json, scores) -> list:
    lines = ["| task / split | test (builds) | predictions | AUC | balanced accuracy | macro-F1 | MAE |",
             "| --- | ---: | --- | --- | --- | --- | --- |"]
    for task, info in suite_json["tasks"].items():
        for name, per in scores.items():
            m = per.get(task)
            if m is None:
                continue
            unit, scale = figures.unit_of(info["label"]) if info["kind"] == "regression" else ("", 1.0)
            mae = f"{_ci(m.get('mae'), 2, scale)} {unit}".strip() if "mae" in m else ""
            lines.append(f"| {task} | {m['n_test']} ({m['n_test_builds']}) | {name} | {_ci(m.get('auc'))} | "
                         f"{_ci(m.get('balanced_accuracy'))} | {_ci(m.get('macro_f1'))} | {mae} |")
    return lines


def _breakdowns(suite_json, scores) -> list:
    lines = []
    binary = [t for t, i in suite_json["tasks"].items() if i["kind"] == "binary"]
    for task in binary:
        per = {name: s[task] for name, s in scores.items() if task in s}
        if not per:
            continue
        grades = sorted({g for m in per.values() for g in m["auc_by_severity"]})
        first = next(iter(per.values()))
        counts = ", ".join(f"{g}: {first['positives_by_severity'][g]}" for g in grades)
        lines += ["", f"**{task}**: AUC against all negatives by severity grade of the positives "
                  f"(positives per grade {counts})", "",
                  "| predictions | " + " | ".join(f"grade {g}" for g in grades) + " |",
                  "| --- |" + " ---: |" * len(grades)]
        for name, m in per.items():
            lines.append(f"| {name} | " + " | ".join(f"{m['auc_by_severity'].get(g, math.nan):.3f}" for g in grades) + " |")
        if "auc_by_noise" in first:
            bins = first["auc_by_noise"]
            lines += ["", f"**{task}**: AUC by tertile of the mean sensor noise density", "",
                      "| predictions | " + " | ".join(f"{b['low']:.1f}–{b['high']:.1f} (n = {b['n']})" for b in bins) + " |",
                      "| --- |" + " ---: |" * len(bins)]
            for name, m in per.items():
                lines.append(f"| {name} | " + " | ".join(f"{b['auc']:.3f}" for b in m["auc_by_noise"]) + " |")
    return lines


def _audit(audit) -> list:
    if audit is None:
        return []
    status = "passed" if audit["passed"] else "FAILED"
    lines = ["", "## Shortcut audit", "",
             f"{status}: {audit['field_count']} fields of {audit['recordings']} recordings (measured-file "
             f"metadata, file size, message count and span, manifest parameter-key count, speed, κ) against "
             f"each label view; threshold max(AUC, 1 − AUC) > {audit['threshold']}.", "",
             "| view | n | positives | σ of a field without information |", "| --- | ---: | ---: | ---: |"]
    for v, info in audit["views"].items():
        lines.append(f"| {v} | {info['n']} | {info['positives']} | {info['sigma']:.3f} |")
    lines += ["", "Largest separations (each field's worst view):", "", "| field | view | max(AUC, 1 − AUC) |",
              "| --- | --- | ---: |"]
    for f in audit["fields"][:15]:
        lines.append(f"| `{f['field']}` | {f['view']} | {f['separation']:.3f} |")
    for f in audit["flagged"]:
        lines.append(f"\nwarning: `{f['field']}` separates {f['view']} at {f['separation']:.3f}")
    return lines


def write(folder, suite_json, scores: dict, audit=None, skipped_baselines=None, timings=None) -> dict:
    """Writes report.md, scores.json and the PNGs into ``folder``; returns scores.json's content."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    made = []
    for task_name in dict.fromkeys(i["task"] for i in suite_json["tasks"].values()):
        evals = {t: i for t, i in suite_json["tasks"].items() if i["task"] == task_name}
        kind = next(iter(evals.values()))["kind"]
        if kind == "binary":
            per_split = {i["split"]: {n: s[t] for n, s in scores.items() if t in s} for t, i in evals.items()}
            per_split = {k: v for k, v in per_split.items() if v}
            if per_split:
                made += figures.binary_figures(folder, task_name, per_split, suite_json["report"]["snr_parameter"])
        for t, i in evals.items():
            per = {n: s[t] for n, s in scores.items() if t in s}
            if per and kind == "multiclass":
                made.append(figures.confusion_figure(folder, t, per))
            if per and kind == "regression":
                made.append(figures.regression_figure(folder, t, i["label"], per))
    identity = {k: suite_json[k] for k in ("suite", "suite_file", "manifest_sha256", "published_manifest_sha256",
                                           "manifest_matches_published", "tasks_sha256", "features_sha256",
                                           "dataset_identity", "classes")}
    identity["published_built_with"] = suite_json.get("published_built_with")
    content = {"suite": identity, "skipped_splits": suite_json["skipped_splits"], "counts": suite_json["counts"],
               "predictions": _light(scores), "skipped_baselines": skipped_baselines or {},
               "audit": audit, "timings_s": timings or {}, "figures": made}
    (folder / "scores.json").write_text(json.dumps(_finite(content), indent=1, sort_keys=True, allow_nan=False) + "\n",
                                        encoding="utf-8")
    ident = suite_json["dataset_identity"]
    lines = [f"# Benchmark report: {suite_json['suite']}", "",
             f"- suite file `{suite_json['suite_file']}`; dataset `{ident['name']}`, seed {ident['seed']}, "
             f"{ident['count']} recordings, rubsim {ident['rubsim_version']}; classes "
             + ", ".join(f"{k} {v}" for k, v in suite_json["classes"].items()),
             f"- manifest sha256 `{suite_json['manifest_sha256']}`"
             + ("" if suite_json["published_manifest_sha256"] is None else
                (" (= the published hash)" if suite_json["manifest_matches_published"] else
                 f" (**differs from the published `{suite_json['published_manifest_sha256']}`**"
                 + ("" if not suite_json.get("published_built_with") else
                    f", which rubsim commit `{suite_json['published_built_with']}` builds")
                 + ")")),
             f"- tasks.csv sha256 `{suite_json['tasks_sha256']}`, features.csv sha256 `{suite_json['features_sha256']}`"]
    for split, reason in suite_json["skipped_splits"].items():
        lines.append(f"- split `{split}` skipped: {reason}")
    for name, reason in (skipped_baselines or {}).items():
        lines.append(f"- baseline `{name}` skipped: {reason}")
    if timings:
        lines.append("- wall time: " + ", ".join(f"{k} {v:.0f} s" for k, v in timings.items()))
    lines += ["", "## Scores", "", "Value [95 % interval over test builds, bootstrap]. Binary tasks: AUC from the "
              "score, balanced accuracy and macro-F1 from the label.", ""]
    lines += _table(suite_json, scores)
    lines += ["", "## Binary tasks by severity and by sensor noise"] + _breakdowns(suite_json, scores)
    lines += _audit(audit)
    lines += ["", "## Figures", ""] + [f"- [{m}]({m})" for m in made]
    (folder / "report.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return content
