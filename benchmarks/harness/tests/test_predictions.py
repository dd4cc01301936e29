"""Predictions files: every fault is one error naming its line (or id),
and the command writes no report; a good file is scored."""

import contextlib
import io
import tempfile
import unittest
from pathlib import Path

from rubsim_bench import cli

from .fake import built_suite


class Predictions(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name) / "suite"
        self.rows = built_suite(self.dir)
        tests = [r for r in self.rows if r["build"] % 2 == 0]
        self.good = ["id,task,score,label"] + [
            f"{r['path'][:-5]},detection/iid,{0.9 if r['class'] != 'healthy' else 0.2},{int(r['class'] != 'healthy')}"
            for r in tests]

    def tearDown(self):
        self.tmp.cleanup()

    def score(self, lines):
        path = Path(self.tmp.name) / "p.csv"
        path.write_text("\n".join(lines) + "\n")
        report = Path(self.tmp.name) / "report"
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = cli.main(["score", str(self.dir), str(path), "--report", str(report)])
        return code, err.getvalue().strip(), report

    def assert_fails(self, lines, *fragments):
        code, err, report = self.score(lines)
        self.assertEqual(code, 2, err)
        self.assertEqual(len(err.splitlines()), 1, err)
        for f in fragments:
            self.assertIn(f, err)
        self.assertFalse(report.exists(), "no partial report")

    def test_good_file_scores(self):
        code, err, report = self.score(self.good)
        self.assertEqual(code, 0, err)
        self.assertIn("| detection/iid | 40 (20) | p | 1.000 [1.000, 1.000]", (report / "report.md").read_text())

    def test_missing_id(self):
        self.assert_fails(self.good[:-1], "task detection/iid: no prediction for test id", "rec_0000")

    def test_duplicate_id(self):
        self.assert_fails(self.good + [self.good[3]], f"line {len(self.good) + 1}", "duplicate", "first at line 4")

    def test_nan_score(self):
        bad = self.good[:]
        bad[5] = bad[5].replace(",0.2,", ",nan,").replace(",0.9,", ",nan,")
        self.assert_fails(bad, "line 6", "'nan' is not a finite number")

    def test_unknown_task(self):
        bad = self.good + ["rec_000000,detection/speed,0.5,1"]
        self.assert_fails(bad, f"line {len(bad)}", "unknown task 'detection/speed'")

    def test_id_outside_the_test_set(self):
        bad = self.good + ["rec_000002,detection/iid,0.5,1"]
        self.assert_fails(bad, f"line {len(bad)}", "'rec_000002' is not a test recording")

    def test_bad_header_label_and_class(self):
        self.assert_fails(["id,task,score"] + self.good[1:], "line 1", "expected the columns")
        bad = self.good[:]
        bad[2] = bad[2][:-1] + "yes"
        self.assert_fails(bad, "line 3", "binary task's label is 0 or 1")
        fault = ["id,task,score,label", "rec_000000,fault_type/iid,,broken_blade"]
        self.assert_fails(fault, "line 2", "'broken_blade' is not a class of task fault_type/iid")


if __name__ == "__main__":
    unittest.main()
