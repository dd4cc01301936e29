"""Metrics against scikit-learn's, and the build bootstrap's weights."""

import unittest

import numpy as np
from sklearn.metrics import balanced_accuracy_score, f1_score, roc_auc_score

from rubsim_bench import metrics


class Metrics(unittest.TestCase):
    def setUp(self):
        rng = np.random.default_rng(7)
        self.y = rng.integers(0, 2, 300)
        # Rounded scores: many ties, which the Mann-Whitney AUC counts 1/2.
        self.s = np.round(self.y * 0.8 + rng.normal(size=300), 1)

    def test_auc_equals_sklearn_with_ties(self):
        self.assertAlmostEqual(metrics.auc(self.s, self.y), roc_auc_score(self.y, self.s), places=12)

    def test_weighted_auc_equals_repeated_rows(self):
        w = np.arange(300) % 3
        rep = np.repeat(np.arange(300), w)
        self.assertAlmostEqual(metrics.auc(self.s, self.y, w), roc_auc_score(self.y[rep], self.s[rep]), places=12)

    def test_auc_without_both_classes_is_nan(self):
        self.assertTrue(np.isnan(metrics.auc([0.1, 0.2], [1, 1])))

    def test_balanced_accuracy_and_macro_f1_equal_sklearn(self):
        rng = np.random.default_rng(8)
        truth = rng.choice(["a", "b", "c"], 200)
        pred = np.where(rng.random(200) < 0.6, truth, rng.choice(["a", "b", "c"], 200))
        self.assertAlmostEqual(metrics.balanced_accuracy(truth, pred, ["a", "b", "c"]),
                               balanced_accuracy_score(truth, pred), places=12)
        self.assertAlmostEqual(metrics.macro_f1(truth, pred, ["a", "b", "c"]),
                               f1_score(truth, pred, average="macro"), places=12)

    def test_resample_weights_draw_whole_builds_deterministically(self):
        builds = np.repeat(np.arange(50), 2)
        w = metrics.resample_weights(builds, 200, 13, "detection/iid")
        self.assertTrue(np.array_equal(w, metrics.resample_weights(builds, 200, 13, "detection/iid")))
        self.assertFalse(np.array_equal(w, metrics.resample_weights(builds, 200, 13, "fault_type/iid")))
        self.assertTrue(np.all(w[:, 0::2] == w[:, 1::2]), "both recordings of a build get its count")
        self.assertTrue(np.all(w.sum(axis=1) == 100), "50 builds drawn, 2 recordings each")

    def test_interval_holds_the_value_and_narrows_with_n(self):
        rng = np.random.default_rng(9)
        widths = []
        for n in (100, 1600):
            y = rng.integers(0, 2, n)
            s = y + rng.normal(size=n)
            w = metrics.resample_weights(np.arange(n), 400, 1, "t")
            ci = metrics.with_interval(lambda wt: metrics.auc(s, y, wt), w)
            self.assertLess(ci["low"], ci["value"])
            self.assertLess(ci["value"], ci["high"])
            widths.append(ci["high"] - ci["low"])
        # The interval shrinks as 1/sqrt(n): 16x the data, about 1/4 the width.
        self.assertLess(widths[1], 0.4 * widths[0])
        self.assertGreater(widths[1], 0.15 * widths[0])


if __name__ == "__main__":
    unittest.main()
