#!/usr/bin/python3
"""Tests tools/plot_tune.py on a synthetic `usvtune tune --out` file.

    plot_tune_test.py [PLOT_SCRIPT]
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "tools", "plot_tune.py")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable


def results(history_by_variant):
    return {"variants": [{"observer": name, "evaluations": 50, "history": h}
                         for name, h in history_by_variant.items()]}


class PlotTune(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.dir.name, "tuned.json")
        self.out = os.path.join(self.dir.name, "fig")

    def tearDown(self):
        self.dir.cleanup()

    def run_script(self, doc):
        with open(self.path, "w") as f:
            f.write(doc if isinstance(doc, str) else json.dumps(doc))
        return subprocess.run([PYTHON, SCRIPT, "--quiet", self.path, self.out],
                              capture_output=True, text=True)

    def test_draws_one_png(self):
        r = self.run_script(results({"LESO": [[1, 300.0], [12, 270.5], [40, 251.9]],
                                     "HESO": [[1, 74.9], [19, 41.8]]}))
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.out, "convergence.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertEqual(os.listdir(self.out), ["convergence.png"])  # no temporary left

    def test_bad_input_exits_2_naming_the_path(self):
        cases = [("{", "tuned.json"),
                 ({"variants": []}, "variants"),
                 (results({"LESO": []}), "variants[0].history"),
                 (results({"LESO": [[1, "x"]]}), "variants[0].history[0]"),
                 (results({"LESO": [[1, 0.0]]}), "cost > 0")]
        for doc, expect in cases:
            r = self.run_script(doc)
            self.assertEqual(r.returncode, 2, (doc, r.stderr))
            self.assertIn(expect, r.stderr)
            self.assertFalse(os.path.exists(os.path.join(self.out, "convergence.png")))


if __name__ == "__main__":
    if len(sys.argv) > 1:
        SCRIPT = sys.argv.pop(1)
    unittest.main()
