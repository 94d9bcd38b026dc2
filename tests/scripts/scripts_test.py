#!/usr/bin/python3
"""Tests of scripts/plot_run on traces of the installed binary.

Usage: scripts_test.py STEWART_RUN SOURCE_DIR
One run of every experiment of experiments/ and one point of every sweep
renders, a failed run carries its failure time, bad input is exit 2 with
nothing written. Runs under Debian's /usr/bin/python3 (h5py, matplotlib,
numpy, Pillow).
"""
import glob
import importlib.machinery
import importlib.util
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np
from PIL import Image

BINARY = None
SOURCE = None

# 3 s of the paper's step (force on at 1 s) without feedforward: the platform
# rises ~0.5 m and tilts, so a drawing that ignored q would be far off.
STEP = """name: step3
duration: 3.0
force: {on: 1.0, off: 2.5}
controller: {feedforward: false}
metrics: {steady_from: 2.0}
"""


def load_script(name):
    """scripts/NAME (no .py) as a module."""
    path = os.path.join(SOURCE, "scripts", name)
    loader = importlib.machinery.SourceFileLoader(name.replace("-", "_"), path)
    spec = importlib.util.spec_from_loader(loader.name, loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=300, **kw)


class ScriptsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._dir = tempfile.TemporaryDirectory()
        cls.dir = cls._dir.name
        spec = os.path.join(cls.dir, "step3.yaml")
        with open(spec, "w") as f:
            f.write(STEP)
        cls.step = os.path.join(cls.dir, "step3.h5")
        p = run([BINARY, spec, "-o", cls.step, "-q", "-j", "1"])
        assert p.returncode == 0, p.stderr
        sys.path.insert(0, os.path.join(SOURCE, "scripts"))
        cls.plot_run = load_script("plot_run")

    @classmethod
    def tearDownClass(cls):
        cls._dir.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    # -- plot_run --------------------------------------------------------

    def render(self, trace, run_name, out):
        r = self.plot_run.Run(trace, run_name)
        fig = self.plot_run.draw(r)
        self.plot_run.save_atomically(out, lambda path: fig.savefig(path, dpi=30))
        self.plot_run.plt.close(fig)
        with Image.open(out) as im:
            self.assertEqual(im.format, "PNG")
            self.assertGreater(im.size[0] * im.size[1], 10000)
        return r

    def test_one_run_of_every_experiment_renders(self):
        specs = sorted(glob.glob(os.path.join(SOURCE, "experiments", "*.yaml")))
        self.assertGreaterEqual(len(specs), 8)
        for spec in specs:
            name = os.path.splitext(os.path.basename(spec))[0]
            with self.subTest(experiment=name):
                trace = self.path(name + ".h5")
                p = run([BINARY, spec, "-o", trace, "-q", "-j", "1", "--set", "duration=2.5",
                         "--set", "metrics.steady_from=2"])
                self.assertEqual(p.returncode, 0, p.stderr)
                with h5py.File(trace) as f:
                    runs = [n for n in f["/"] if "t" in f[n]]
                # The last run: for mh-step an mh-ekf one, with its mode panel.
                self.render(trace, runs[-1], self.path(name + ".png"))

    def test_one_point_of_every_sweep_renders(self):
        specs = sorted(glob.glob(os.path.join(SOURCE, "experiments", "sweeps", "*.yaml")))
        self.assertGreaterEqual(len(specs), 5)
        for spec in specs:
            name = os.path.splitext(os.path.basename(spec))[0]
            with self.subTest(sweep=name):
                trace = self.path("sweep-" + name + ".h5")
                # Shard 0 of 100 000: only the first point runs.
                p = run([BINARY, spec, "-o", trace, "-q", "-j", "1", "--shard", "0/100000",
                         "--set", "duration=1", "--set", "metrics.steady_from=0.5"])
                self.assertIn(p.returncode, (0, 3), p.stderr)  # a point may fail: still drawn
                with h5py.File(trace) as f:
                    point = [n + "/0" for n in f["/"] if n != "summary" and "0" in f[n]][0]
                self.render(trace, point, self.path("sweep-" + name + ".png"))

    def test_a_failed_run_shows_its_failure_time(self):
        spec = self.path("fails.yaml")
        with open(spec, "w") as f:  # the legs may not grow by 0.2 m: stroke at ~1.1 s
            f.write(STEP + "actuator: {stroke_max: 1.25}\n")
        trace = self.path("fails.h5")
        p = run([BINARY, spec, "-o", trace, "-q", "-j", "1"])
        self.assertEqual(p.returncode, 3, p.stderr)
        r = self.render(trace, None, self.path("fails.png"))
        self.assertTrue(r.failed)
        self.assertGreater(r.status_time, 1.0)
        fig = self.plot_run.draw(r)
        for ax in fig.axes:
            marks = [line for line in ax.get_lines()
                     if list(line.get_xdata()) == [r.status_time, r.status_time]]
            self.assertEqual(len(marks), 1, ax.get_ylabel())
        self.assertIn("FAILED", fig._suptitle.get_text())

    def test_plot_run_through_the_command_line(self):
        script = os.path.join(SOURCE, "scripts", "plot_run")
        out = self.path("cli.png")
        p = run([script, self.step, "-o", out])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.getsize(out) > 0)
        for args, message in [([self.step, "-o", self.path("y.txt")], "must end in"),
                              ([self.step, "--run", "b", "-o", self.path("y.png")], "no run 'b'"),
                              ([self.step, "-o", self.path("no/y.png")], "does not exist"),
                              ([self.path("missing.h5"), "-o", self.path("y.png")], "no such file")]:
            with self.subTest(args=args):
                p = run([script] + args)
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertIn(message, p.stderr)
                self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertEqual(sorted(f for f in os.listdir(self.dir) if f.startswith(".")), [])


if __name__ == "__main__":
    BINARY, SOURCE = sys.argv[1], sys.argv[2]
    unittest.main(argv=sys.argv[:1], verbosity=2)
