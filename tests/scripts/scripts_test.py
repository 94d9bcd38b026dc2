#!/usr/bin/python3
"""Tests of scripts/animate and scripts/plot_run on traces of the installed binary.

Usage: scripts_test.py STEWART_RUN SOURCE_DIR
The animation: its frame count for --fps and --speed, and that the platform it
draws is where the trace's q puts it (joint heights from the rotation's last
row in closed form, not the script's rotation). The plot: one run of every
experiment of experiments/ and one point of every sweep renders, a failed run
carries its failure time, bad input is exit 2 with nothing written.
Runs under Debian's /usr/bin/python3 (h5py, matplotlib, numpy, Pillow).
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
        cls.animate = load_script("animate")
        cls.plot_run = load_script("plot_run")

    @classmethod
    def tearDownClass(cls):
        cls._dir.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    # -- animate ---------------------------------------------------------

    def test_frame_count_follows_fps_and_speed(self):
        # 3 s at 10 frames a second, real time: frames at 0, 0.1, …, 3.0 s; at 5
        # frames a second and three times real time: 0, 0.6, …, 3.0 s.
        for fps, speed, frames in [(10, 1, 31), (5, 3, 6)]:
            with self.subTest(fps=fps, speed=speed):
                out = self.path("a-%g-%g.gif" % (fps, speed))
                p = run([os.path.join(SOURCE, "scripts", "animate"), self.step, "--fps", str(fps),
                         "--speed", str(speed), "-o", out, "--dpi", "20"])
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertIn("(%d frames)" % frames, p.stdout)
                with Image.open(out) as im:
                    self.assertEqual(im.n_frames, frames)
                    # The frame duration of real time at this fps (GIFs keep 10 ms steps).
                    self.assertAlmostEqual(im.info["duration"], 1000 / fps, delta=10)

    def test_frames_show_the_sample_of_their_time(self):
        t = np.arange(0, 3.0005, 0.001)
        k = self.animate.frame_samples(t, 10, 1)
        self.assertEqual(len(k), 31)
        np.testing.assert_allclose(t[k], np.arange(31) * 0.1, atol=1e-9)
        kept = t[::7]  # output.every 7: the last kept sample at or before the frame's time
        k = self.animate.frame_samples(kept, 10, 1)
        self.assertEqual(len(k), 30)  # the last kept sample is at 2.996 s
        times = np.arange(30) * 0.1
        self.assertTrue(np.all(kept[k] <= times + 1e-9))
        self.assertTrue(np.all(kept[k] > times - 0.007))

    def test_drawn_platform_height_follows_q(self):
        r = self.animate.Run(self.step, None)
        scene = self.animate.Scene(r, "force", dpi=20)
        _, p_pp = r.geometry()
        q = r["q"]
        heights = []
        for k in self.animate.frame_samples(r.t, 10, 1):
            scene.draw(k)
            x, y, z = scene.platform.get_data_3d()
            self.assertEqual(len(z), 7)  # six joints, closed
            tx, ty = q[k, 3], q[k, 4]
            last_row = np.array([-np.sin(ty), np.cos(ty) * np.sin(tx), np.cos(ty) * np.cos(tx)])
            np.testing.assert_allclose(z[:6], q[k, 2] + p_pp @ last_row, atol=1e-12)
            np.testing.assert_allclose(np.mean(x[:6]), q[k, 0], atol=1e-12)  # joints symmetric
            for leg, joint_z in zip(scene.legs, z[:6]):
                self.assertAlmostEqual(leg.get_data_3d()[2][1], joint_z, places=12)
            heights.append(np.mean(z[:6]))
        self.assertGreater(max(heights) - min(heights), 0.3)  # it really moved

    def test_animate_bad_input_is_exit_2_and_writes_nothing(self):
        script = os.path.join(SOURCE, "scripts", "animate")
        cases = [
            ([self.step, "-o", self.path("x.avi")], "must end in .gif or .mp4"),
            ([self.step, "-o", self.path("x.gif"), "--fps", "0"], "--fps"),
            ([self.step, "-o", self.path("x.gif"), "--run", "nope"], "no run 'nope'"),
        ]
        for args, message in cases:
            with self.subTest(args=args):
                p = run([script] + args)
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
                self.assertIn(message, p.stderr)
                self.assertFalse(os.path.exists(self.path("x.gif")))
                self.assertFalse(os.path.exists(self.path("x.avi")))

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
