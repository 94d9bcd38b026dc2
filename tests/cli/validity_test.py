#!/usr/bin/env python3
"""The physical-validity monitors through the installed stewart-run (run by ctest).

Usage: validity_test.py STEWART_RUN
Each monitor is provoked by a spec a user could write; the traces are checked
with numpy alone (joint heights, θy, σ_min/σ_max of B(q) recomputed from q
and the resolved platform keys: scripts/validity_margins.py). The random
configurations use the seed in $STEWART_VALIDITY_SEED (default 11), so other
configurations than the default ones can be checked by setting it.
Runs under Debian's /usr/bin/python3 (h5py, numpy).
"""
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts"))
import validity_margins  # noqa: E402  (the independent numpy geometry)

BINARY = None
OFF = ["--set", "monitor.angle_chart_margin=0", "--set", "monitor.min_joint_height=-.inf",
       "--set", "monitor.min_conditioning=0"]

# A tumbling platform: lighter (1.2 kg), a 1.1 m home, soft
# poles, no feedforward, 3.6 N sideways and down at an off-centre point for
# 1.5 s. Without the monitors it flips over, θx winds past 14 rad and it
# ends thousands of metres below its base, with status "ok".
TUMBLE = """name: tumble
duration: 4.0
platform: {mass: 1.2, home: [0, 0, 1.1, 0, 0, 0]}
controller: {poles: [-1.5, -2.5], feedforward: false}
force: {vector: [2.0, 0.0, -3.0], on: 0.5, off: 2.0, point: {path: fixed, position: [0.3, 0.3, 0]}}
"""


def run(args):
    return subprocess.run([BINARY] + args, capture_output=True, text=True, timeout=300)


class Monitors(unittest.TestCase):
    def setUp(self):
        self._dir = tempfile.TemporaryDirectory()
        self.addCleanup(self._dir.cleanup)

    def spec(self, text):
        path = os.path.join(self._dir.name, "s.yaml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def run_spec(self, text, extra=()):
        out = os.path.join(self._dir.name, "o%d.h5" % len(os.listdir(self._dir.name)))
        p = run([self.spec(text), "-o", out, "-q"] + list(extra))
        return p, out

    def check_failed(self, text, quantity):
        """Exit 3, the quantity named in the one stderr line, the trace kept
        and marked, and the run stopped with every point of the platform
        still above the base plane (the centre in particular)."""
        p, out = self.run_spec(text)
        self.assertEqual(p.returncode, 3, p.stderr)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertRegex(lines[0], r"run '\w+' failed at t = [0-9.]+ s: %s: " % quantity)
        with h5py.File(out) as f:
            (name,) = [k for k in f if isinstance(f[k], h5py.Group) and "q" in f[k]]
            g = f[name]
            self.assertEqual(g.attrs["status"], "failed")
            self.assertEqual(g.attrs["status_quantity"], quantity)
            q, t = g["q"][()], g["t"][()]
            self.assertGreater(len(t), 100)  # kept up to the failure
            self.assertLess(t[-1], g.attrs["status_time"])
            self.assertGreater(q[-1, 2], 0.0)  # the centre is above the base plane
            base, plat = validity_margins.platform_of(g.attrs["spec"])
            m = validity_margins.margins(q, g["x_hat"][()], base, plat)
            self.assertGreaterEqual(m["joint_height"], 0.0)  # and so is every joint
            return g.attrs["status_time"], m

    def test_angle_chart(self):
        # A larger sideways-and-down force pitches the soft platform about y.
        _, m = self.check_failed(TUMBLE.replace("position: [0.3, 0.3, 0]", "position: [0.4, 0, 0]"),
                                 "angle-chart")
        self.assertGreaterEqual(m["chart_true"], 0.2)  # the trace ends before the margin

    def test_below_base(self):
        # A platform wider than its base, low, pushed down at one side.
        _, m = self.check_failed(
            "name: wide\nduration: 3.0\n"
            "platform: {platform_radius: 0.8, home: [0, 0, 0.4, 0, 0, 0]}\n"
            "controller: {poles: [-1.5, -2.5], feedforward: false}\n"
            "force: {vector: [0, 0, -8], on: 0.5, off: 2.5,"
            " point: {path: fixed, position: [0, -0.7, 0]}}\n", "below-base")
        self.assertGreater(m["conditioning"], 0.01)  # not singular before it went below

    def test_singular(self):
        # A large force pushing sideways and down at the far edge, soft poles.
        _, m = self.check_failed(TUMBLE.replace("vector: [2.0, 0.0, -3.0]", "vector: [3, 0, -2]")
                                 .replace("position: [0.3, 0.3, 0]", "position: [-0.4, 0, 0]"),
                                 "singular")
        self.assertGreaterEqual(m["conditioning"], 0.01)

    def test_tumbling_platform_stops_before_its_centre_falls_through(self):
        # Without the monitors: "ok", exit 0, and the centre falls through.
        p, out = self.run_spec(TUMBLE, OFF)
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(out) as f:
            q, t = f["tumble/q"][()], f["tumble/t"][()]
            self.assertEqual(f["tumble"].attrs["status"], "ok")
        self.assertGreater(np.abs(q[:, 3]).max(), 14.0)  # θx winds past 14 rad
        self.assertLess(q[:, 2].min(), -100.0)           # far below the base
        t_through = t[np.argmax(q[:, 2] < 0)]
        # With them (the defaults): exit 3 well before that.
        time, _ = self.check_failed(TUMBLE, "singular")
        self.assertLess(time, t_through)

    def test_random_tumbles_in_a_sweep(self):
        """Random platforms and forces: whenever the unmonitored run falls
        through the base, the monitored point failed (summary status_ok = 0,
        exit 3) and its trace stays above the base; every monitored point
        that completed is valid sample by sample."""
        rng = np.random.default_rng(int(os.environ.get("STEWART_VALIDITY_SEED", "11")))
        vectors = []
        for _ in range(4):
            side = rng.uniform(0, 2 * np.pi)
            down, magnitude = rng.uniform(0.3, 1.0), rng.uniform(3.0, 5.0)
            v = np.array([np.cos(side), np.sin(side), -down])
            vectors.append((magnitude * v / np.linalg.norm(v)).round(3).tolist())
        points = []
        for _ in range(3):
            a, r = rng.uniform(0, 2 * np.pi), rng.uniform(0.15, 0.4)
            points.append([round(r * np.cos(a), 3), round(r * np.sin(a), 3), 0])
        mass, z = round(rng.uniform(1.0, 1.5), 3), round(rng.uniform(0.9, 1.2), 3)
        text = (TUMBLE.replace("mass: 1.2", "mass: %g" % mass)
                .replace("[0, 0, 1.1, 0, 0, 0]", "[0, 0, %g, 0, 0, 0]" % z)
                + "sweep:\n  force.vector: %s\n  force.point.position: %s\n" % (vectors, points))
        p_off, out_off = self.run_spec(text, OFF + ["--jobs", "2"])
        p_on, out_on = self.run_spec(text, ["--jobs", "2"])
        self.assertIn(p_off.returncode, (0, 3), p_off.stderr)
        fell = 0
        with h5py.File(out_off) as off, h5py.File(out_on) as on:
            status_ok = on["summary"]["status_ok"].tolist()
            for i in range(len(vectors) * len(points)):
                with self.subTest(point=i, spec=text):
                    g = on["tumble/%d" % i]
                    base, plat = validity_margins.platform_of(g.attrs["spec"])
                    q = g["q"][()]
                    m = validity_margins.margins(q, g["x_hat"][()], base, plat)
                    self.assertGreaterEqual(m["joint_height"], 0.0)
                    self.assertEqual(status_ok[i], 1.0 if g.attrs["status"] == "ok" else 0.0)
                    if off["tumble/%d" % i]["q"][:, 2].min() < 0:
                        fell += 1
                        self.assertEqual(g.attrs["status"], "failed")
                        self.assertIn(g.attrs["status_quantity"],
                                      ["angle-chart", "below-base", "singular"])
                    if g.attrs["status"] == "ok":
                        self.assertGreaterEqual(m["chart_true"], 0.2)
                        self.assertGreaterEqual(m["chart_estimate"], 0.2)
                        self.assertGreaterEqual(m["conditioning"], 0.01)
        self.assertEqual(p_on.returncode, 3 if 0.0 in status_ok else 0, p_on.stderr)
        self.assertGreater(fell, 0, "no configuration tumbled: the test checks nothing")


class Messages(unittest.TestCase):
    """Three messages a new user met: one line, exit 2, nothing written."""

    def test_tab_open_flow_and_folder(self):
        with tempfile.TemporaryDirectory() as d:
            cases = [
                ("name: x\nplatform:\n\tmass: 2\n",
                 "bad.yaml:3:1: tab character in indentation; YAML indents with spaces"),
                ("name: x\nforce: {vector: [1, 2, 3}\n",
                 "bad.yaml:2:8: force: the '{' opened at line 2 is never closed"),
            ]
            for text, expected in cases:
                with self.subTest(text=text):
                    spec = os.path.join(d, "bad.yaml")
                    with open(spec, "w") as f:
                        f.write(text)
                    p = run([spec, "-o", os.path.join(d, "o.h5")])
                    self.assertEqual(p.returncode, 2)
                    self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
                    self.assertIn(expected, p.stderr)
                    self.assertEqual(os.listdir(d), ["bad.yaml"])
                    os.remove(spec)
            p = run([d, "-o", os.path.join(d, "o.h5")])
            self.assertEqual(p.returncode, 2)
            self.assertEqual(p.stderr.strip(),
                             "stewart-run: %s: cannot read the spec: it is a directory" % d)


if __name__ == "__main__":
    BINARY = sys.argv[1]
    unittest.main(argv=[sys.argv[0], "-v"])
