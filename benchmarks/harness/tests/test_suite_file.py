"""Suite files: the commit that built a published manifest (`built_with`)
is read, checked and named when a build draws other data."""

import tempfile
import unittest
from pathlib import Path

from rubsim_bench import build, suite
from rubsim_bench.suite import SuiteError

REPO = Path(__file__).resolve().parents[3]
COMMIT = "ad40dfe0123456789abcdef0123456789abcdef0"


def suite_text(extra: str) -> str:
    return f"""
name = "t"
scenario = "{REPO / 'scenarios' / 'default.toml'}"
count = 10
{extra}
[[splits]]
name = "iid"
rule = "build_hash"
test_fraction = 0.5

[[tasks]]
name = "detection"
kind = "binary"
label = "class"
positive = ["rub_*"]
splits = ["iid"]
"""


class BuiltWith(unittest.TestCase):
    def load(self, extra: str):
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "s.toml"
            path.write_text(suite_text(extra))
            return suite.load(path)

    def test_published_suites_name_their_commit(self):
        for name in ("rubsim-rub-v1", "rubsim-rub-v2"):
            s = suite.load(REPO / "benchmarks" / f"{name}.toml")
            self.assertEqual(len(s.built_with), 40, name)
            self.assertEqual(len(s.manifest_sha256), 64, name)

    def test_read_beside_the_hash(self):
        s = self.load(f'manifest_sha256 = "{"0" * 64}"\nbuilt_with = "{COMMIT}"\n')
        self.assertEqual(s.built_with, COMMIT)
        self.assertEqual(self.load("").built_with, "")

    def test_bad_values_are_refused_with_the_field(self):
        for extra in (f'manifest_sha256 = "{"0" * 64}"\nbuilt_with = "main"\n',
                      f'manifest_sha256 = "{"0" * 64}"\nbuilt_with = "{COMMIT.upper()}"\n',
                      f'manifest_sha256 = "{"0" * 64}"\nbuilt_with = 12345678\n',
                      f'built_with = "{COMMIT}"\n'):
            with self.assertRaises(SuiteError) as e:
                self.load(extra)
            self.assertIn("built_with", str(e.exception), extra)

    def test_a_mismatch_names_the_commit_that_reproduces_the_published_data(self):
        s = self.load(f'manifest_sha256 = "{"0" * 64}"\nbuilt_with = "{COMMIT}"\n')
        text = build.mismatch_warning("1" * 64, s)
        self.assertIn("1" * 64, text)
        self.assertIn("0" * 64, text)
        self.assertIn(f"git worktree add ../rubsim-ad40dfe {COMMIT}", text)
        bare = self.load(f'manifest_sha256 = "{"0" * 64}"\n')
        self.assertNotIn("commit", build.mismatch_warning("1" * 64, bare))


if __name__ == "__main__":
    unittest.main()
