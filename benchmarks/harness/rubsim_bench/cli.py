"""Command line: ``rubsim-bench`` (or ``python -m rubsim_bench``).

    rubsim-bench build SUITE.toml --out DIR [--rubsim PATH] [--jobs J]
    rubsim-bench baselines DIR [--only NAME ...]
    rubsim-bench audit DIR
    rubsim-bench score DIR PREDICTIONS.csv ... [--report FOLDER]
    rubsim-bench run SUITE.toml --out DIR [--rubsim PATH] [--jobs J]

``run`` is build + baselines + audit + score of every baseline, report in
DIR/report. ``score`` checks every predictions file before it writes
anything: a bad file is one error line naming its line (exit 2) and no
report. Exit 1: the audit failed (``audit``, ``run``).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from . import audit, baselines, build, report, score, suite
from .predictions import PredictionError


def _score_all(out, paths) -> dict:
    s = score.Suite(out)
    return {Path(p).stem: score.score_file(s, p) for p in paths}


def _audit_line(result) -> str:
    top = result["fields"][0]
    state = "passed" if result["passed"] else "FAILED"
    return (f"shortcut audit {state}: {result['field_count']} fields, largest max(AUC, 1-AUC) "
            f"{top['separation']:.3f} ({top['field']}, {top['view']})")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="rubsim-bench", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    for name in ("build", "run"):
        c = sub.add_parser(name)
        c.add_argument("suite")
        c.add_argument("--out", required=True)
        c.add_argument("--rubsim")
        c.add_argument("--jobs", type=int)
    c = sub.add_parser("baselines")
    c.add_argument("dir")
    c.add_argument("--only", nargs="+", choices=list(baselines.TITLES))
    c = sub.add_parser("audit")
    c.add_argument("dir")
    c = sub.add_parser("score")
    c.add_argument("dir")
    c.add_argument("predictions", nargs="+")
    c.add_argument("--report")
    a = p.parse_args(argv)
    try:
        if a.command == "build":
            build.build(suite.load(a.suite), a.out, a.rubsim, a.jobs)
        elif a.command == "baselines":
            baselines.run(a.dir, names=a.only)
        elif a.command == "audit":
            result = audit.run(a.dir)
            print(_audit_line(result))
            return 0 if result["passed"] else 1
        elif a.command == "score":
            scores = _score_all(a.dir, a.predictions)
            folder = a.report or str(Path(a.dir) / "report-user")
            report.write(folder, build.load_built(a.dir), scores)
            print(f"report: {folder}/report.md")
        else:
            return _run(a)
    except (suite.SuiteError, PredictionError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


def _run(a) -> int:
    t0 = time.monotonic()
    content = build.build(suite.load(a.suite), a.out, a.rubsim, a.jobs)
    t1 = time.monotonic()
    done = baselines.run(a.out)
    t2 = time.monotonic()
    result = audit.run(a.out)
    print(_audit_line(result))
    files = {n: v for n, v in done.items() if v.endswith(".csv")}
    scores = _score_all(a.out, files.values())
    t3 = time.monotonic()
    timings = {"build": t1 - t0, **{f"build: {k}": v for k, v in content["build_seconds"].items()},
               "baselines": t2 - t1, "audit and scoring": t3 - t2}
    report.write(Path(a.out) / "report", content, scores, result,
                 {n: v for n, v in done.items() if n not in files}, timings)
    print(f"report: {a.out}/report/report.md ({time.monotonic() - t0:.0f} s)")
    return 0 if result["passed"] else 1
