#!/usr/bin/python3
"""Regression of the paper's reproduction (run by ctest).

Usage: regression_test.py STEWART_RUN [--set KEY=VALUE ...]
Reruns every scenario through the binary and checks
  - the metrics against results/reference/metrics.json, tightly: the same
    spec and seed give the same numbers up to floating-point reassociation
    (relative 1e-6; a real change of the model or its defaults moves them by
    far more, e.g. mass 1.5 -> 1.6 moves peak_z by 6%);
  - the paper's reported figures, in the bands of scripts/paper_results.py
    (each written there with the reason for its width);
  - Table 1 exactly.
Extra --set arguments are passed to every run (to show that a deliberate
change of a default is caught).
"""
import json
import math
import os
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import paper_results  # noqa: E402

BINARY = None
EXTRA = []
# Same seed, same code path: only the order of floating-point operations may
# differ between builds (compiler, vectorisation), which moves a metric by a
# few ulps per operation — far below 1e-6 relative.
REFERENCE_RTOL = 1e-6


class Regression(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._dir = tempfile.TemporaryDirectory()
        paper_results.run_scenarios(BINARY, cls._dir.name, EXTRA)
        cls.metrics = paper_results.read_metrics(cls._dir.name)
        cls.table1 = paper_results.read_table1(cls._dir.name)
        with open(os.path.join(ROOT, "results", "reference", "metrics.json")) as f:
            cls.reference = json.load(f)

    @classmethod
    def tearDownClass(cls):
        cls._dir.cleanup()

    def test_metrics_equal_the_reference(self):
        failures = []
        for scenario, runs in self.reference["metrics"].items():
            for run, metrics in runs.items():
                for name, expected in metrics.items():
                    actual = self.metrics[scenario][run][name]
                    same = (math.isnan(expected) and math.isnan(actual)) or \
                        abs(actual - expected) <= REFERENCE_RTOL * abs(expected)
                    if not same:
                        failures.append("%s/%s: %s: expected %.10g (reference), got %.10g "
                                        "(relative change %.2e > %g)" %
                                        (scenario, run, name, expected, actual,
                                         abs(actual - expected) / abs(expected) if expected else
                                         float("inf"), REFERENCE_RTOL))
        if failures:
            self.fail("%d metric(s) moved:\n%s\n(after an intentional change: "
                      "scripts/make_reference.py)" % (len(failures), "\n".join(failures)))

    def test_paper_figures_within_their_bands(self):
        rows = paper_results.paper_rows(self.metrics, self.table1)
        bad = ["%s: paper %s, this run %s, band %s" % r[:4] for r in rows if not r[4]]
        if bad:
            self.fail("outside their band:\n" + "\n".join(bad))

    def test_table1_exactly(self):
        self.assertEqual(self.table1, paper_results.TABLE1_PAPER)
        self.assertEqual(list(self.reference["table1_rank_added"].values()),
                         paper_results.TABLE1_PAPER)


if __name__ == "__main__":
    BINARY = sys.argv[1]
    EXTRA = sys.argv[2:]
    unittest.main(argv=[sys.argv[0], "-v"])
