"""Builds a suite into a folder: the dataset (``rubsim generate``), its
feature table (``rubsim features``), the frozen tasks and ``suite.json``.

Layout of OUT::

    data/                 the dataset: rec_*.mcap, rec_*.truth.mcap, manifest.jsonl, dataset.json
    features.csv          rubsim features data/ (+ features.columns.json)
    tasks.csv             see tasks.py
    suite.json            identity and hashes, task kinds, counts, skipped splits

The dataset is byte-deterministic (rubsim's draws depend only on seed and
index), so ``manifest_sha256`` (sha256 of ``data/manifest.jsonl``, which
holds every file's sha256) identifies the data: two users who get the same
hash have the same recordings. A suite file may publish it; a build whose
hash differs says so (another rubsim version draws other data).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import time
from pathlib import Path

from . import data, tasks
from .suite import Suite, SuiteError


def rubsim_binary(explicit=None) -> str:
    """``explicit``, else ``$RUBSIM``, else the repository's release build,
    else ``rubsim`` on PATH."""
    for candidate in (explicit, os.environ.get("RUBSIM"), data.REPO / "target/release/rubsim"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    found = shutil.which("rubsim")
    if not found:
        raise SuiteError("no rubsim binary: build it (cargo build --release) or pass --rubsim PATH")
    return found


def sha256_file(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def mismatch_warning(manifest_sha: str, suite: Suite) -> str:
    """What a build whose manifest differs from the published one says: the
    rubsim that ran draws other data, and which commit draws the published."""
    text = (f"warning: manifest sha256 {manifest_sha} differs from the suite's published "
            f"{suite.manifest_sha256}: this rubsim draws other data than the published suite")
    if suite.built_with:
        text += (f"; the published data was built by rubsim at commit {suite.built_with}: "
                 f"`git worktree add ../rubsim-{suite.built_with[:7]} {suite.built_with}`, build it "
                 f"(cargo build --release) and pass its target/release/rubsim as --rubsim (or $RUBSIM)")
    return text


def _run(args, log) -> None:
    log(f"$ {' '.join(str(a) for a in args)}")
    done = subprocess.run([str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        raise SuiteError(f"{args[0]} {args[1]} failed ({done.returncode}): {done.stderr.strip()[-2000:]}")


def _task_kinds(suite: Suite, task_rows) -> dict:
    ids = sorted({r.task for r in task_rows})
    by_name = {t.name: t for t in suite.tasks}
    out = {}
    for tid in ids:
        t = by_name[tid.split("/", 1)[0]]
        targets = sorted({r.target for r in task_rows if r.task == tid})
        out[tid] = {"task": t.name, "split": tid.split("/", 1)[1], "kind": t.kind, "label": t.label,
                    "unit": t.unit, "classes": targets if t.kind != "regression" else [],
                    "positive": list(t.positive), "include_classes": list(t.classes)}
    return out


def build(suite: Suite, out, rubsim=None, jobs=None, log=print) -> dict:
    """Builds ``suite`` into ``out`` (resuming a dataset left there);
    returns the suite.json content."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    binary = rubsim_binary(rubsim)
    started = time.monotonic()
    jobs_args = ["--jobs", str(jobs)] if jobs else []
    _run([binary, "generate", suite.scenario, "--out", out / "data", "--count", suite.count, *jobs_args], log)
    generated = time.monotonic()
    _run([binary, "features", out / "data", "--out", out / "features.csv", *jobs_args, *suite.features_args], log)
    featured = time.monotonic()
    info = data.read_info(out / "data")
    rows = data.read_manifest(out / "data")
    task_rows, skipped = tasks.freeze(suite, rows, int(info["identity"]["seed"]))
    (out / "tasks.csv").write_text(tasks.to_csv(task_rows), encoding="utf-8")
    manifest_sha = sha256_file(out / "data" / "manifest.jsonl")
    kinds = _task_kinds(suite, task_rows)
    content = {
        "format": "rubsim-bench-suite/1",
        "suite": suite.name,
        "suite_file": suite.path.name,
        "suite_file_sha256": sha256_file(suite.path),
        "dataset_identity": info["identity"],
        "classes": info["classes"],
        "manifest_sha256": manifest_sha,
        "published_manifest_sha256": suite.manifest_sha256 or None,
        "published_built_with": suite.built_with or None,
        "manifest_matches_published": (manifest_sha == suite.manifest_sha256) if suite.manifest_sha256 else None,
        "tasks_sha256": sha256_file(out / "tasks.csv"),
        "features_sha256": sha256_file(out / "features.csv"),
        "tasks": kinds,
        "counts": tasks.counts(task_rows, {t: k["kind"] for t, k in kinds.items()}),
        "skipped_splits": skipped,
        "bootstrap": {"resamples": suite.bootstrap_resamples, "seed": suite.bootstrap_seed},
        "report": {"severity_label": suite.severity_label, "snr_parameter": suite.snr_parameter},
        "audit_parameters": list(suite.audit_parameters),
        "build_seconds": {"generate": round(generated - started, 1), "features": round(featured - generated, 1)},
    }
    (out / "suite.json").write_text(json.dumps(content, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    for name, reason in skipped.items():
        log(f"split {name} skipped: {reason}")
    if content["manifest_matches_published"] is False:
        log(mismatch_warning(manifest_sha, suite))
    log(f"suite {suite.name}: manifest sha256 {manifest_sha}, {len(rows)} recordings, "
        f"{len(content['tasks'])} tasks")
    return content


def load_built(out) -> dict:
    """suite.json of a built suite folder."""
    path = Path(out) / "suite.json"
    if not path.is_file():
        raise SuiteError(f"{out}: not a built suite (no suite.json); run `rubsim-bench build` first")
    return json.loads(path.read_text(encoding="utf-8"))
