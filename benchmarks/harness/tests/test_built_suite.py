"""On a suite built and run by tests/benchmark_suite.rs (its folder in
$RUBSIM_BENCH_DIR; skipped without it): a predictions file written with
numpy alone scores exactly as the harness's own baseline, the audit
catches a planted shortcut, and the report holds every task."""

import csv
import json
import os
import tempfile
import unittest
from pathlib import Path

import numpy as np

from rubsim_bench import audit, cli

DIR = os.environ.get("RUBSIM_BENCH_DIR")


@unittest.skipUnless(DIR, "needs RUBSIM_BENCH_DIR: a suite folder after `rubsim-bench run`")
class BuiltSuite(unittest.TestCase):
    def setUp(self):
        self.dir = Path(DIR)
        self.suite = json.loads((self.dir / "suite.json").read_text())
        with open(self.dir / "tasks.csv", newline="") as f:
            self.tasks = list(csv.DictReader(f))

    def test_numpy_rms_predictions_score_as_the_rms_baseline(self):
        # The RMS rule again, from the CSV with numpy only: mean over
        # channels of the `rms` column; the cut with the best training
        # balanced accuracy (midpoints of distinct scores, lowest on ties).
        t = np.genfromtxt(self.dir / "features.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
        files = np.unique(t["file_name"])
        rms = {f[:-5]: float(np.mean(t["rms"][t["file_name"] == f])) for f in files}
        lines = ["id,task,score,label"]
        for task, info in self.suite["tasks"].items():
            if info["kind"] != "binary":
                continue
            rows = [r for r in self.tasks if r["task"] == task]
            train = np.array([rms[r["id"]] for r in rows if r["role"] == "train"])
            y = np.array([int(r["target"]) for r in rows if r["role"] == "train"])
            s = np.unique(train)
            cuts = np.concatenate([[s[0] - 1.0], 0.5 * (s[1:] + s[:-1])])
            ba = [0.5 * (np.mean(train[y == 1] > c) + np.mean(train[y == 0] <= c)) for c in cuts]
            cut = cuts[int(np.argmax(ba))]
            lines += [f"{r['id']},{task},{rms[r['id']]!r},{int(rms[r['id']] > cut)}"
                      for r in rows if r["role"] == "test"]
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "numpy_rms.csv"
            path.write_text("\n".join(lines) + "\n")
            self.assertEqual(cli.main(["score", str(self.dir), str(path), "--report", f"{tmp}/report"]), 0)
            mine = json.loads((Path(tmp) / "report" / "scores.json").read_text())["predictions"]["numpy_rms"]
        theirs = json.loads((self.dir / "report" / "scores.json").read_text())["predictions"]["rms"]
        self.assertEqual(sorted(mine), sorted(theirs))
        for task in mine:
            self.assertEqual(mine[task], theirs[task], task)

    def test_audit_catches_a_planted_field_and_leaves_constants_at_one_half(self):
        manifest = [json.loads(l) for l in (self.dir / "data" / "manifest.jsonl").read_text().splitlines()]
        rub = np.array([r["class"].startswith("rub") for r in manifest], float)
        noise = np.random.default_rng(3).normal(scale=0.5, size=len(rub))
        result = audit.run(self.dir, extra={"planted.rub_plus_noise": [repr(float(v)) for v in rub + noise]})
        flagged = {f["field"] for f in result["flagged"]}
        self.assertIn("planted.rub_plus_noise", flagged)
        fields = {f["field"]: f["separation"] for f in result["fields"]}
        for name in ("file.bytes", "file.duration_s", "file.message_count", "manifest.parameter_keys",
                     "parameter.operating.speed_rpm", "parameter.operating.ratio"):
            self.assertIn(name, fields)
        # Same in every file by design (format, parameter keys, samples per
        # channel): exactly uninformative. The message span (file.duration_s)
        # varies with the last tach pulse, so it is only audited.
        counts = [f for f in fields if f.startswith("/accel/") and f.endswith(".count") and f.count("/") == 2]
        self.assertEqual(len(counts), 4)
        for name in ["rubsim.format.format_version", "manifest.parameter_keys", *counts]:
            self.assertEqual(fields[name], 0.5, name)
        self.assertGreater(result["field_count"], 50)

    def test_report_holds_every_task_and_its_figures(self):
        text = (self.dir / "report" / "report.md").read_text()
        scores = json.loads((self.dir / "report" / "scores.json").read_text())
        for task in self.suite["tasks"]:
            self.assertIn(f"| {task} |", text)
        for png in scores["figures"]:
            data = (self.dir / "report" / png).read_bytes()
            self.assertEqual(data[:8], b"\x89PNG\r\n\x1a\n", png)
            self.assertGreater(len(data), 10_000, png)


if __name__ == "__main__":
    unittest.main()
