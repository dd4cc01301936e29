"""Split rules on synthetic manifests: whole builds, the promised order,
determinism, and the skip/error of a parameter that is not there."""

import unittest

from rubsim_bench import splits
from rubsim_bench.suite import SplitRule, SuiteError

from .fake import manifest_rows


def by_build(assigned, rows):
    out = {}
    for r in rows:
        rid = r["path"][:-5]
        if rid in assigned:
            out.setdefault(r["build"], set()).add(assigned[rid])
    return out


class Splits(unittest.TestCase):
    rows = manifest_rows(builds=200)

    def test_build_hash_keeps_builds_whole_and_near_the_fraction(self):
        rule = SplitRule("iid", "build_hash", 0.6)
        a = splits.assign(rule, self.rows, 20190101)
        self.assertEqual(a, splits.assign(rule, self.rows, 20190101))
        per = by_build(a, self.rows)
        self.assertEqual(len(per), 200)
        self.assertTrue(all(len(v) == 1 for v in per.values()))
        tested = sum(v == {"test"} for v in per.values())
        # Binomial(200, 0.6): sd 6.9 builds; 4 sd either side.
        self.assertLess(abs(tested - 120), 28)
        self.assertNotEqual(a, splits.assign(rule, self.rows, 1), "another seed, another split")

    def test_parameter_rank_puts_every_test_value_above_every_train_value(self):
        rule = SplitRule("speed", "parameter_rank", 0.5, 0.4, "operating.build_speed_rpm")
        a = splits.assign(rule, self.rows, 1)
        speed = {r["path"][:-5]: r["parameters"]["operating.build_speed_rpm"] for r in self.rows}
        train = [speed[i] for i, s in a.items() if s == "train"]
        test = [speed[i] for i, s in a.items() if s == "test"]
        self.assertGreater(min(test), max(train))
        self.assertEqual((len(train), len(test)), (160, 200), "40 % and 50 % of 200 builds, 2 recordings each")

    def test_parameter_glob_ranks_by_the_mean_normalised_rank(self):
        rule = SplitRule("snr", "parameter_rank", 0.5, 0.5, "sensor.*.noise_density_ug_per_rthz")
        a = splits.assign(rule, self.rows, 1)
        noise = {r["path"][:-5]: sum(v for k, v in r["parameters"].items() if k.startswith("sensor.")) for r in self.rows}
        mean = lambda role: sum(noise[i] for i, s in a.items() if s == role) / sum(1 for s in a.values() if s == role)
        self.assertGreater(mean("test"), mean("train") + 50)
        self.assertTrue(all(len(v) == 1 for v in by_build(a, self.rows).values()))

    def test_missing_parameter_skips_or_fails(self):
        skip = SplitRule("engine", "parameter_rank", 0.5, 0.5, "structure.*", if_missing="skip")
        with self.assertRaisesRegex(splits.SplitSkipped, "structure"):
            splits.assign(skip, self.rows, 1)
        with self.assertRaisesRegex(SuiteError, "no manifest parameter matches 'structure.\\*'"):
            splits.assign(SplitRule("engine", "parameter_rank", 0.5, 0.5, "structure.*"), self.rows, 1)

    def test_label_rule_trains_on_severe_and_tests_on_incipient_builds(self):
        rule = SplitRule("sev", "label", 0.5, label="severity_grade", train_values=("3", "4"), test_values=("1", "2"))
        a = splits.assign(rule, self.rows, 1)
        grade = {r["path"][:-5]: r["severity_grade"] for r in self.rows}
        self.assertEqual({grade[i] for i, s in a.items() if s == "train"} - {0}, {3, 4})
        self.assertEqual({grade[i] for i, s in a.items() if s == "test"} - {0}, {1, 2})
        self.assertTrue(all(len(v) == 1 for v in by_build(a, self.rows).values()))


if __name__ == "__main__":
    unittest.main()
