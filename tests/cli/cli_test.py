#!/usr/bin/env python3
"""End-to-end tests of the installed stewart-run binary (run by ctest).

Usage: cli_test.py STEWART_RUN EXPERIMENTS_DIR
Runs under Debian's /usr/bin/python3 (h5py, numpy).
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import h5py
import numpy as np

BINARY = None
EXPERIMENTS = None

DATASETS = {  # name -> columns (None: a vector of N)
    "t": None, "q": 6, "qdot": 6, "x_hat": 18, "P_diag": 18, "y": 9,
    "u": 6, "u_ff": 6, "f": 3, "r": 3, "nis": None, "q_ref": 6, "nees": None,
}
METRICS = ["peak_z", "peak_theta_y", "peak_angle", "rms_position_error", "rms_angle_error",
           "force_settle_time", "rms_force_error", "rms_angular_velocity_error", "mean_nees",
           "steady_angle_error", "saturated_samples"]
COUNTERS = ["steps", "rhs_evals", "linear_solver_setups", "error_test_fails",
            "nonlinear_iterations", "nonlinear_conv_fails", "jacobian_evals", "reinits"]


def run(args, **kw):
    return subprocess.run([BINARY] + args, capture_output=True, text=True, timeout=300, **kw)


class Folder:
    def __init__(self, test):
        self._dir = tempfile.TemporaryDirectory()
        test.addCleanup(self._dir.cleanup)
        self.path = self._dir.name

    def write(self, name, text):
        p = os.path.join(self.path, name)
        with open(p, "w") as f:
            f.write(text)
        return p

    def files(self):
        return sorted(os.listdir(self.path))


SHORT = "name: short\nduration: 0.3\nforce: {on: 0.1, off: 0.2}\n"


class BadInput(unittest.TestCase):
    """Each bad input: exit code 2, one line naming the file, line and key, no output left."""

    # (spec text, key expected in the message, 1-based line expected, extra args)
    CATALOGUE = [
        # malformed YAML: the unclosed flow sequence, named where it opened (line 2)
        ("name: x\nduration: [1, 2\n", "duration", 2, []),
        ("name: x\nforce: {vector: [1, 2, 3}\n", "force", 2, []),          # open flow
        ("name: x\nplatform:\n\tmass: 2\n", "tab character", 3, []),       # tab indent
        ("name: x\nplatfrom: {mass: 1}\n", "platfrom", 2, []),              # unknown key
        ("name: x\nplatform:\n  mas: 2\n", "platform.mas", 3, []),          # unknown nested key
        ("name: x\nseed: 1\nseed: 2\n", "seed", 3, []),                     # duplicate key
        ("name: x\nduration: long\n", "duration", 2, []),                   # wrong type
        ("name: x\nplatform:\n  home: [0, 0, 1]\n", "platform.home", 3, []),  # wrong length
        ("name: x\nplatform:\n  inertia: [0.28, 0.28]\n", "platform.inertia", 3, []),
        ("name: x\nplatform:\n  mass: 0\n", "platform.mass", 3, []),         # non-positive mass
        ("name: x\nplatform:\n  mass: -1.5\n", "platform.mass", 3, []),
        ("name: x\nsample_period: 0\n", "sample_period", 2, []),
        ("name: x\nduration: -8\n", "duration", 2, []),
        ("name: x\nplatform:\n  inertia: [0.28, -0.28, 0.56]\n", "platform.inertia", 3, []),
        ("name: x\nsensors:\n  point_std: -0.001\n", "sensors.point_std", 3, []),
        ("name: x\nsensors:\n  leg_length_std: -1\n", "sensors.leg_length_std", 3, []),
        ("name: x\nforce:\n  on: 4.0\n  off: 2.0\n", "force.off", 4, []),   # on >= off
        ("name: x\ncontroller:\n  poles: [-2, 3]\n", "controller.poles", 3, []),  # RHP pole
        ("name: x\ncontroller:\n  poles: [-2, -3, -4]\n", "controller.poles", 3, []),
        ("name: x\nplatform:\n  home: [0, 0, 0, 0, 0, 0]\n", "platform.home", 3, []),  # degenerate legs
        # joint angles in radians: B(q0) nearly singular
        ("name: x\nplatform:\n  platform_angles_deg: [-0.87, 0.87, 1.22, 2.97, 3.32, 5.06]\n",
         "platform.platform_angles_deg", 3, []),
        ("name: x\nplant:\n  method: euler\n", "plant.method", 3, []),
        ("name: x\nforce:\n  point: {path: square}\n", "force.point.path", 3, []),
        ("name: x\nestimator:\n  process_std: {force: -1}\n", "estimator.process_std.force", 3, []),
        ("name: x\noutput: {every: 0}\n", "output.every", 2, []),
        ("name: x\nseed: 1.5\n", "seed", 2, []),
        ("name: x\nruns:\n  - {name: a}\n", "runs.b", 0, ["--set", "runs.b.seed=2"]),  # unknown run
        ("name: x\n", "sensors.point_sd", 0, ["--set", "sensors.point_sd=0.1"]),       # unknown --set key
        ("name: x\n", "duration", 0, ["--set", "duration=[1"]),                         # bad --set value
        # Design model, sensors, actuator lag, LQR.
        ("name: x\ndesign:\n  mas: 1.6\n", "design.mas", 3, []),            # unknown design key
        ("name: x\ndesign:\n  mass: -1\n", "design.mass", 3, []),
        ("name: x\ndesign:\n  inertia: [1, 2]\n", "design.inertia", 3, []),  # wrong length
        ("name: x\nsensors:\n  leg_length_resolution: -1e-6\n",
         "sensors.leg_length_resolution", 3, []),
        ("name: x\nsensors:\n  delay: 1.5\n", "sensors.delay", 3, []),      # non-integer delay
        ("name: x\nsensors:\n  delay: -1\n", "sensors.delay", 3, []),
        ("name: x\nactuator:\n  time_constant: -0.01\n", "actuator.time_constant", 3, []),
        ("name: x\ncontroller:\n  kind: pid\n", "controller.kind", 3, []),  # unknown kind
        ("name: x\ncontroller:\n  kind: lqr\n  lqr:\n    input_weights: [1, 1, 1]\n",
         "controller.lqr.input_weights", 5, []),                                # wrong length
        ("name: x\ncontroller:\n  kind: lqr\n  lqr:\n"
         "    state_weights: [1, 1, 1, 1, 1, 1, 1, -1, 1, 1, 1, 1]\n",
         "controller.lqr.state_weights[7]", 5, []),                             # negative weight
        ("name: x\ncontroller:\n  kind: lqr\n  lqr:\n    input_weights: [1, 1, 0, 1, 1, 1]\n",
         "controller.lqr.input_weights[2]", 5, []),                             # zero input weight
        # Force profiles, initial state, reference (doc/model.md, "Force profiles, ...").
        ("name: x\nforce:\n  events:\n    - {vector: [0, 0, 1], on: 1, off: 3}\n"
         "    - {vector: [0, 0, 1], on: 2, off: 4}\n", "force.events.1.on", 5, []),  # overlap
        ("name: x\nforce:\n  ramp: -1\n", "force.ramp", 3, []),
        ("name: x\nforce:\n  profile: missing.csv\n", "force.profile", 3, []),   # unreadable
        ("name: x\ninitial:\n  pose: [0, 0, 1]\n", "initial.pose", 3, []),
        ("name: x\nreference:\n  path: circle\n", "reference.path", 3, []),
        ("name: x\nreference:\n  phase: [0, 0, 1, 0, 0, 0]\n", "reference.phase", 3, []),
        ("name: x\nestimator:\n  kind: kalman\n", "estimator.kind", 3, []),            # unknown kind
        ("name: x\nsensors:\n  point_axes: [w]\n", "sensors.point_axes[0]", 3, []),    # unknown axis
        ("name: x\nsensors:\n  point_axes: [x, y, x]\n", "sensors.point_axes[2]", 3, []),  # repeated
        ("name: x\nestimator:\n  mh: {release_rate: -1}\n", "estimator.mh.release_rate", 3, []),
        # What the filter believes (doc/model.md "The filter's beliefs about its sensors").
        ("name: x\nestimator:\n  sensors: {leg_length_resolution: -1e-4}\n",
         "estimator.sensors.leg_length_resolution", 3, []),
        ("name: x\nestimator:\n  sensors: {delay: 2.5}\n", "estimator.sensors.delay", 3, []),
        ("name: x\nduration: 0.01\nestimator:\n  sensors:\n    delay: 10\n",
         "estimator.sensors.delay", 5, []),                                    # longer than the run
        ("name: x\nestimator:\n  actuator: {time_constant: -0.005}\n",
         "estimator.actuator.time_constant", 3, []),
        ("name: x\nestimator:\n  sensors: {point_std: .inf}\n", "estimator.sensors.point_std", 3, []),
        ("name: x\nmonitor:\n  nis_limit: -1\n", "monitor.nis_limit", 3, []),
        ("name: x\nmonitor:\n  divergence_force: 0\n", "monitor.divergence_force", 3, []),
        ("name: x\nestimator:\n  bias: {process_std: 1.0e-5}\n", "estimator.bias.process_std", 3,
         []),                                                                  # ekf: no bias
        # Poses a run would stop at (sim/pose_preflight.h), with unit hints.
        ("name: x\nplatform: {platform_radius: 0.01}\n", "platform.platform_radius", 2, []),
        ("name: x\ninitial: {pose: [0, 0, 1, 0, 90, 0]}\n", "looks like degrees", 2, []),
        ("name: x\ndesign: {home: [0, 0, 1000, 0, 0, 0]}\n", "design.home", 2, []),
        ("name: x\nplatform: {base_radius: 600, platform_radius: 400}\n",
         "platform.base_radius = 600 m looks like millimetres", 2, []),
        ("name: x\nreference:\n  path: sinusoid\n  amplitude: [0, 0, 0, 0, 1.5, 0]\n",
         "reference.amplitude", 4, []),
        ("name: x\nsensors:\n  delay: 0.005\n", "(unit: samples)", 3, []),
        # Integral action (doc/model.md "Integral action").
        ("name: x\ncontroller:\n  integral: true\n  integral_pole: 0.5\n",
         "controller.integral_pole", 4, []),                                   # positive
        ("name: x\ncontroller:\n  integral: true\n  integral_pole: 0\n",
         "controller.integral_pole", 4, []),                                   # zero
        ("name: x\ncontroller:\n  integral: true\n  poles: [-2, -3]\n  integral_pole: -3\n",
         "controller.integral_pole", 5, []),                                   # repeated
        ("name: x\ncontroller:\n  integral: maybe\n", "controller.integral", 3, []),
        ("name: x\ncontroller:\n  kind: lqr\n  integral: true\n  lqr:\n"
         "    integral_weights: [1, 1, 1, 0, 1, 1]\n",
         "controller.lqr.integral_weights[3]", 6, []),                        # zero weight
        ("name: x\ncontroller:\n  lqr:\n    integral_weights: [1, 1]\n",
         "controller.lqr.integral_weights", 4, []),                           # wrong length
    ]

    def test_catalogue(self):
        for i, (text, key, line, extra) in enumerate(self.CATALOGUE):
            with self.subTest(i=i, key=key):
                d = Folder(self)
                spec = d.write("bad.yaml", text)
                out = os.path.join(d.path, "out.h5")
                p = run([spec, "-o", out] + extra)
                self.assertEqual(p.returncode, 2, p.stderr)
                lines = p.stderr.strip().splitlines()
                self.assertEqual(len(lines), 1, p.stderr)
                self.assertEqual(p.stdout, "")
                if key is not None:
                    self.assertIn(key, lines[0])
                if line > 0:
                    self.assertIn("bad.yaml:%d:" % line, lines[0])
                else:
                    self.assertIn("--set", lines[0])
                self.assertEqual(d.files(), ["bad.yaml"])  # no output, no temporary left

    def test_unknown_key_suggests_the_nearest(self):
        d = Folder(self)
        p = run([d.write("bad.yaml", "name: x\nsensors: {point_sdt: 0.1}\n"), "-o",
                 os.path.join(d.path, "o.h5")])
        self.assertEqual(p.returncode, 2)
        self.assertIn("point_std", p.stderr)

    def test_missing_file_and_bad_option(self):
        p = run(["/nonexistent/spec.yaml"])
        self.assertEqual(p.returncode, 2)
        self.assertIn("/nonexistent/spec.yaml", p.stderr)
        p = run(["--no-such-option"])
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1)


class Outputs(unittest.TestCase):
    def test_existing_output_is_kept_without_force(self):
        d = Folder(self)
        spec = d.write("s.yaml", SHORT)
        out = d.write("out.h5", "precious")
        p = run([spec, "-o", out, "--quiet"])
        self.assertEqual(p.returncode, 2)
        self.assertIn("out.h5", p.stderr)
        self.assertEqual(open(out).read(), "precious")
        p = run([spec, "-o", out, "--quiet", "--force"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(h5py.is_hdf5(out))
        self.assertEqual(d.files(), ["out.h5", "s.yaml"])

    def test_output_path_problems_are_bad_input_before_simulating(self):
        d = Folder(self)
        spec = d.write("s.yaml", SHORT)
        for out, needle in [(d.path, "folder"),                                # a folder
                            (os.path.join(d.path, "no", "such", "o.h5"), "no")]:  # missing folder
            with self.subTest(out=out):
                t0 = time.time()
                p = run([spec, "-o", out, "--quiet"])
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
                self.assertIn(out, p.stderr)
                self.assertLess(time.time() - t0, 5.0)
        self.assertEqual(d.files(), ["s.yaml"])

    def test_full_disk_is_an_output_error_and_leaves_nothing(self):
        # A file-size limit of 256 KiB stands in for a full disk: the first
        # write past it fails with EFBIG (SIGXFSZ is ignored by the binary).
        import resource
        d = Folder(self)
        spec = d.write("s.yaml", "name: big\nduration: 5\n")
        limit = 256 * 1024
        p = subprocess.run([BINARY, spec, "-o", os.path.join(d.path, "o.h5"), "--quiet"],
                           capture_output=True, text=True, timeout=300,
                           preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE,
                                                                 (limit, limit)))
        self.assertEqual(p.returncode, 2, p.stderr)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertIn("o.h5", lines[0])
        self.assertEqual(d.files(), ["s.yaml"])

    def test_interrupt_removes_the_temporary_and_keeps_the_old_file(self):
        d = Folder(self)
        spec = d.write("long.yaml", "name: long\nduration: 600\n")
        out = d.write("out.h5", "old")
        proc = subprocess.Popen([BINARY, spec, "-o", out, "--force", "--quiet"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.5)
        self.assertIsNone(proc.poll())
        t0 = time.time()
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=10)
        self.assertLess(time.time() - t0, 1.0)  # ends within a second
        self.assertEqual(proc.returncode, 130)
        self.assertEqual(d.files(), ["long.yaml", "out.h5"])
        self.assertEqual(open(out).read(), "old")

    def test_sigterm_exit_code(self):
        d = Folder(self)
        spec = d.write("long.yaml", "name: long\nduration: 600\n")
        proc = subprocess.Popen([BINARY, spec, "-o", os.path.join(d.path, "o.h5"), "--quiet"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.0)
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=10)
        self.assertEqual(proc.returncode, 143)
        self.assertEqual(d.files(), ["long.yaml"])


class Traces(unittest.TestCase):
    def test_set_changes_exactly_the_named_value(self):
        d = Folder(self)
        spec = d.write("s.yaml", SHORT)
        a, b = os.path.join(d.path, "a.h5"), os.path.join(d.path, "b.h5")
        self.assertEqual(run([spec, "-o", a, "-q"]).returncode, 0)
        p = run([spec, "-o", b, "-q", "--set", "sensors.point_std=0.002"])
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(a) as fa, h5py.File(b) as fb:
            sa = fa["short"].attrs["spec"].splitlines()
            sb = fb["short"].attrs["spec"].splitlines()
        self.assertEqual(len(sa), len(sb))
        diff = [(x, y) for x, y in zip(sa, sb) if x != y]
        self.assertEqual(len(diff), 1, diff)
        self.assertIn("point_std", diff[0][1])
        self.assertIn("0.002", diff[0][1])

    def test_same_seed_gives_identical_datasets(self):
        d = Folder(self)
        spec = d.write("s.yaml", SHORT)
        a, b = os.path.join(d.path, "a.h5"), os.path.join(d.path, "b.h5")
        self.assertEqual(run([spec, "-o", a, "-q"]).returncode, 0)
        self.assertEqual(run([spec, "-o", b, "-q"]).returncode, 0)
        with h5py.File(a) as fa, h5py.File(b) as fb:
            for name in DATASETS:
                self.assertTrue(np.array_equal(fa["short"][name][()], fb["short"][name][()]), name)

    def test_h5py_reads_the_numbers_the_metrics_were_computed_from(self):
        d = Folder(self)
        out = os.path.join(d.path, "step.h5")
        p = run([os.path.join(EXPERIMENTS, "step.yaml"), "-o", out, "-q",
                 "--set", "duration=4.5"])
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(out) as f:
            g = f["with-feedforward"]
            q = g["q"][()]
            home = np.array([0, 0, 1.0, 0, 0, 0])
            dq = q - home
            # Recomputed from the trace in Python: same samples, same sums
            # (order of summation differs: 1e-12 relative).
            self.assertAlmostEqual(g["metrics/peak_z"][()], np.abs(dq[:, 2]).max(), places=14)
            i = np.argmax(np.abs(dq[:, 4]))
            self.assertAlmostEqual(g["metrics/peak_theta_y"][()], dq[i, 4], places=14)
            rms = np.sqrt(np.mean(np.sum(dq[:, :3] ** 2, axis=1)))
            self.assertLess(abs(g["metrics/rms_position_error"][()] - rms), 1e-12 * rms)
            self.assertEqual(g["t"].shape, (4501,))
            self.assertAlmostEqual(g["t"][2000], 2.0, places=12)
            f_true = g["f"][()]
            self.assertTrue(np.all(f_true[:2000] == 0))
            self.assertTrue(np.all(f_true[2000:4000] == [1, -0.5, 7]))

    def test_bias_hat_only_with_a_bias(self):
        # The bias the feedforward cancels: written for runs that estimate one.
        d = Folder(self)
        out = os.path.join(d.path, "b.h5")
        spec = d.write("b.yaml", "name: b\nduration: 2.0\nforce: {on: 5.0, off: 6.0}\ndesign: {mass: 1.545}\n"
                       "estimator: {kind: mh-ekf}\nruns:\n  - {name: plain}\n"
                       "  - {name: biased, estimator: {bias: {process_std: 1.0e-5}}}\n")
        p = run([spec, "-o", out, "-q"])
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(out) as f:
            self.assertNotIn("bias_hat", f["plain"])
            b = f["biased"]["bias_hat"]
            self.assertEqual(b.shape, (2001, 3))
            self.assertEqual(b.attrs["units"], "N")
            # (m_design − m_true) g = 0.045 · 9.81 N up, within 2 % at the end
            self.assertAlmostEqual(b[-1, 2], 0.045 * 9.81, delta=0.02 * 0.045 * 9.81)

    def test_mode_probability_and_unmeasured_axes(self):
        d = Folder(self)
        out = os.path.join(d.path, "mh.h5")
        p = run([os.path.join(EXPERIMENTS, "mh-step.yaml"), "-o", out, "-q",
                 "--set", "duration=0.3", "--set", "output.every=10"])
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(out) as f:
            for axes, nan_columns in (("xyz", []), ("x", [7, 8]), ("none", [6, 7, 8])):
                for kind in ("ekf", "mh-ekf"):
                    g = f["%s-%s" % (kind, axes)]
                    y = g["y"][()]
                    self.assertEqual(y.shape, (31, 9))
                    for c in range(9):  # NaN exactly on the unmeasured point axes
                        self.assertEqual(bool(np.isnan(y[:, c]).all()), c in nan_columns, (kind, axes, c))
                        self.assertFalse(np.isnan(y[:, c]).any() and c not in nan_columns)
                    if kind == "ekf":
                        self.assertNotIn("mode_probability", g)
                        continue
                    mp = g["mode_probability"][()]
                    self.assertEqual(mp.shape, (31, 2))
                    self.assertEqual(g["mode_probability"].attrs["columns"], "no_force, force")
                    self.assertTrue(np.allclose(mp.sum(axis=1), 1.0, atol=1e-12))
                    for m in ["detection_delay", "false_alarms", "steady_force_error"]:
                        self.assertIn(m, g["metrics"])

    def test_every_experiment_holds_the_layout(self):
        for name in ["step", "circle", "circle-noisy", "mh-step", "fewer-sensors"]:
            with self.subTest(name=name):
                d = Folder(self)
                out = os.path.join(d.path, name + ".h5")
                p = run([os.path.join(EXPERIMENTS, name + ".yaml"), "-o", out, "-q",
                         "--set", "duration=1.2", "--set", "output.every=10"])
                self.assertEqual(p.returncode, 0, p.stderr)
                with h5py.File(out) as f:
                    groups = [k for k in f.keys() if k != "summary"]
                    self.assertGreaterEqual(len(groups), 1)
                    for gname in groups:
                        g = f[gname]
                        for ds, cols in DATASETS.items():
                            shape = (121,) if cols is None else (121, cols)
                            self.assertEqual(g[ds].shape, shape, (gname, ds))
                            self.assertTrue(g[ds].attrs["units"], (gname, ds))
                            self.assertIsNotNone(g[ds].compression, (gname, ds))
                        for m in METRICS:
                            self.assertIn(m, g["metrics"])
                            self.assertTrue(g["metrics"][m].attrs["units"])
                        for c in ["steps", "rhs_evals", "reinits"]:
                            self.assertGreater(g["metrics"][c][()], 0)
                        self.assertIn("spec", g.attrs)
                        self.assertIn("seed", g.attrs)
                        self.assertIn("version", g.attrs)


def analyze_ok(test, text):
    """`stewart-run analyze` of the spec `text` with -o; checks exit 0, returns (process, h5 path)."""
    d = Folder(test)
    out = os.path.join(d.path, "a.h5")
    p = run(["analyze", d.write("spec.yaml", text), "-o", out])
    test.assertEqual(p.returncode, 0, p.stderr)
    return p, out


class Cli(unittest.TestCase):
    def test_key_table_is_the_codes(self):
        doc = open(os.path.join(os.path.dirname(EXPERIMENTS), "doc", "spec.md")).read()
        table = doc.split("<!-- keys:begin -->\n")[1].split("<!-- keys:end -->")[0]
        p = run(["keys"])
        self.assertEqual(p.returncode, 0)
        self.assertEqual(table, p.stdout)  # regenerate with: stewart-run keys

    def test_version_and_help(self):
        p = run(["--version"])
        self.assertEqual(p.returncode, 0)
        self.assertRegex(p.stdout, r"stewart-run \d+\.\d+\.\d+ \(git [0-9a-f]+")
        p = run(["--help"])
        self.assertEqual(p.returncode, 0)
        for opt in ["--output", "--set", "--force", "--quiet", "--version"]:
            self.assertIn(opt, p.stdout)

    def test_analyze_prints_table1(self):
        d = Folder(self)
        out = os.path.join(d.path, "a.h5")
        p = run(["analyze", os.path.join(EXPERIMENTS, "observability.yaml"), "-o", out])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("rank 12 of 12, indices 2 2 2 2 2 2", p.stdout)
        self.assertIn("| H | 9 | 9 | 6 | 6 | 7 | 7 |", p.stdout)
        self.assertIn("| HA² | 3 | 3 | 3 | 5 | 3 | 5 |", p.stdout)
        with h5py.File(out) as f:
            ranks = f["observability/analysis/observability_rank_added"][()]
            self.assertEqual(ranks.sum(axis=0).tolist(), [18, 18, 15, 17, 16, 18])

    def test_analyze_stores_the_linear_model_that_scipy_confirms(self):
        import scipy.linalg
        p, out = analyze_ok(self, "name: lqr\ncontroller:\n  kind: lqr\n"
                            "  lqr: {state_weights: [50, 60, 70, 80, 90, 100, 1, 2, 3, 4, 5, 6],"
                            " input_weights: [1, 2, 3, 1, 2, 3]}\ndesign: {mass: 1.7}\n")
        self.assertIn("the design model (design.*)", p.stdout)
        with h5py.File(out) as f:
            g = f["lqr/analysis"]
            A, D, K, P = (g[k][()] for k in ("A", "D", "K", "P"))
            for k in ("A", "D", "K", "P"):
                self.assertTrue(g[k].attrs["units"])
            null_f = g["unobservable_directions/unobserved_f"][()]
        self.assertEqual((A.shape, D.shape, K.shape, P.shape), ((12, 12), (12, 6), (6, 12), (12, 12)))
        # Built on the design mass: each leg pushes along its unit vector, so
        # every column of D's tdot rows has norm 1/m_design (1.7 kg, not 1.5).
        np.testing.assert_allclose(np.linalg.norm(D[6:9], axis=0), 1 / 1.7, rtol=1e-12)
        Q = np.diag([50, 60, 70, 80, 90, 100, 1, 2, 3, 4, 5, 6.0])
        R = np.diag([1, 2, 3, 1, 2, 3.0])
        P_scipy = scipy.linalg.solve_continuous_are(A, D, Q, R)
        # Two solvers (Newton–Kleinman here, Schur in SciPy) agree to rounding
        # of a 12-state problem (~1e-12 relative); 1e-8 leaves margin.
        self.assertLess(np.abs(P - P_scipy).max(), 1e-8 * np.abs(P_scipy).max())
        K_scipy = -np.linalg.solve(R, D.T @ P_scipy)
        self.assertLess(np.abs(K - K_scipy).max(), 1e-8 * np.abs(K_scipy).max())
        self.assertLess(np.linalg.eigvals(A + D @ K).real.max(), 0)
        # Without the point sensor and with f != 0, only r along f is unobservable.
        f = np.array([1, -0.5, 7.0])
        self.assertEqual(null_f.shape, (18, 1))
        self.assertAlmostEqual(abs(null_f[15:18, 0] @ f) / np.linalg.norm(f), 1.0, places=9)

    def test_analyze_with_integral_action_stores_the_18_state_loop(self):
        import scipy.linalg
        p, out = analyze_ok(self, "name: i\ndesign: {mass: 1.7}\ncontroller: {integral: true}\n"
                            "runs:\n  - {name: pp}\n"
                            "  - {name: lqi, controller: {kind: lqr, lqr: {integral_weights: "
                            "[500, 600, 700, 800, 900, 1000]}}}\n"
                            "  - {name: plain, controller: {integral: false}}\n")
        self.assertIn("K_integral (6x6", p.stdout)
        self.assertIn("the 18-state loop with the integrator states", p.stdout)
        self.assertIn("the 12-state loop A + DK (1/s, 12)", p.stdout)
        with h5py.File(out) as f:
            for run_name in ("pp", "lqi", "plain"):
                g = f[run_name + "/analysis"]
                for k in ("K", "closed_loop_A", "closed_loop_eigenvalues") + (
                        () if run_name == "plain" else ("K_integral",)):
                    self.assertTrue(g[k].attrs["units"], k)
                    self.assertEqual(len(g[k].attrs["columns"].split(", ")), g[k].shape[1], k)
            pp, lqi, plain = (f[n + "/analysis"] for n in ("pp", "lqi", "plain"))
            self.assertNotIn("K_integral", plain)
            self.assertEqual(plain["closed_loop_eigenvalues"].shape, (12, 2))
            self.assertEqual(plain["closed_loop_A"].shape, (12, 12))
            A, D = pp["A"][()], pp["D"][()]
            # The augmented plant built here from A and D: xi' = q_ref - q.
            A_aug = np.zeros((18, 18)); A_aug[:12, :12] = A; A_aug[12:, :6] = -np.eye(6)
            D_aug = np.zeros((18, 6)); D_aug[:12] = D
            for g in (pp, lqi):
                K, Ki = g["K"][()], g["K_integral"][()]
                self.assertEqual((K.shape, Ki.shape), ((6, 12), (6, 6)))
                self.assertEqual(g["closed_loop_eigenvalues"].shape, (18, 2))
                A_cl = A_aug + D_aug @ np.hstack([K, Ki])
                np.testing.assert_allclose(g["closed_loop_A"][()], A_cl, rtol=0, atol=1e-12)
                eig = np.sort_complex(np.linalg.eigvals(A_cl))
                stored = g["closed_loop_eigenvalues"][()]
                np.testing.assert_allclose(np.sort_complex(stored[:, 0] + 1j * stored[:, 1]), eig,
                                           atol=1e-8)
            # Pole placement: (-2, -3) and the default integral pole -2.5, six times each.
            eig = np.linalg.eigvals(A_aug + D_aug @ np.hstack([pp["K"][()], pp["K_integral"][()]]))
            for pole in (-2.0, -3.0, -2.5):
                self.assertEqual(int(np.sum(np.abs(eig - pole) < 1e-8)), 6, pole)
            # LQI: SciPy's Schur solve of the augmented CARE agrees with Newton-Kleinman
            # to rounding of an 18-state problem (~1e-12 relative); 1e-8 leaves margin.
            Q = np.diag([100.0] * 6 + [10.0] * 6 + [500, 600, 700, 800, 900, 1000.0])
            R = np.eye(6)
            P_scipy = scipy.linalg.solve_continuous_are(A_aug, D_aug, Q, R)
            P = lqi["P"][()]
            self.assertEqual(P.shape, (18, 18))
            self.assertLess(np.abs(P - P_scipy).max(), 1e-8 * np.abs(P_scipy).max())
            K_scipy = -np.linalg.solve(R, D_aug.T @ P_scipy)
            K_lqi = np.hstack([lqi["K"][()], lqi["K_integral"][()]])
            self.assertLess(np.abs(K_lqi - K_scipy).max(), 1e-8 * np.abs(K_scipy).max())


SWEEP = ("name: sw\nduration: 0.3\nforce: {on: 0.1, off: 0.2}\n"
         "sweep:\n  sensors.point_std: [0.001, 0.01]\n  seed: {count: 2}\n")
SHARD_MARKS = {"shard_index", "shard_count", "shard_total_points", "shard_all_points"}


def objects(f):
    """Every group and dataset of an open h5py file by path, the root included."""
    items = {"/": f}
    f.visititems(lambda name, obj: items.__setitem__("/" + name, obj))
    return items


class Sweeps(unittest.TestCase):
    def assertSameFiles(self, path_a, path_b, ignore_root=()):
        """Same objects, every dataset bit for bit, same attributes (but `ignore_root`)."""
        with h5py.File(path_a) as a, h5py.File(path_b) as b:
            oa, ob = objects(a), objects(b)
            self.assertEqual(sorted(oa), sorted(ob))
            for path, x in oa.items():
                y = ob[path]
                skip = set(ignore_root) if path == "/" else set()
                self.assertEqual(set(x.attrs) - skip, set(y.attrs) - skip, path)
                for k in set(x.attrs) - skip:
                    self.assertEqual(np.asarray(x.attrs[k]).tobytes(), np.asarray(y.attrs[k]).tobytes(),
                                     (path, k))
                if isinstance(x, h5py.Dataset):
                    self.assertEqual((x.dtype, x.shape), (y.dtype, y.shape), path)
                    self.assertEqual(x[()].tobytes(), y[()].tobytes(), path)

    def sweep(self, d, name, *args):
        out = os.path.join(d.path, name)
        p = run([os.path.join(d.path, "sw.yaml"), "-o", out, "-q"] + list(args))
        self.assertEqual(p.returncode, 0, p.stderr)
        return out

    def test_jobs_do_not_change_the_file_and_summary_is_a_table(self):
        d = Folder(self)
        d.write("sw.yaml", SWEEP)
        one = self.sweep(d, "j1.h5", "--jobs", "1")
        two = self.sweep(d, "j2.h5", "--jobs", "2")
        self.assertSameFiles(one, two)
        with h5py.File(two) as f:
            s = f["summary"][()]
            self.assertEqual(s.dtype.names[:6], ("run", "base_run", "sensors.point_std", "seed",
                                                 "sweep_index", "status_ok"))
            for m in METRICS:
                self.assertIn(m, s.dtype.names)
            self.assertEqual([r.decode() for r in s["run"]], ["sw/0", "sw/1", "sw/2", "sw/3"])
            # Numeric swept values are numbers, integers int64.
            self.assertEqual(s["sensors.point_std"].tolist(), [0.001, 0.001, 0.01, 0.01])
            self.assertEqual(s.dtype["sensors.point_std"], np.float64)
            self.assertEqual(s["seed"].tolist(), [1, 2, 1, 2])
            for col in ["seed", "sweep_index", "status_ok", "saturated_samples"] + COUNTERS:
                self.assertEqual(s.dtype[col], np.int64, col)
            self.assertEqual(s["sweep_index"].tolist(), [0, 1, 2, 3])
            self.assertEqual(s["status_ok"].tolist(), [1] * 4)
            for i in range(4):
                g = f["sw/%d" % i]
                self.assertEqual(s["peak_z"][i], g["metrics/peak_z"][()])
                for c in COUNTERS:  # every metric, the integrator counters too
                    self.assertEqual(s[c][i], g["metrics"][c][()], c)
                self.assertEqual(g.attrs["seed"], i % 2 + 1)
                self.assertEqual(g["t"].shape, (301,))

    def test_shards_merge_into_the_unsharded_file(self):
        d = Folder(self)
        d.write("sw.yaml", SWEEP)
        full = self.sweep(d, "full.h5", "--jobs", "2")
        s0 = self.sweep(d, "s0.h5", "--shard", "0/2", "--jobs", "1")
        s1 = self.sweep(d, "s1.h5", "--shard", "1/2")
        with h5py.File(s1) as f:
            self.assertEqual(sorted(f["sw"]), ["1", "3"])
            self.assertEqual((f.attrs["shard_index"], f.attrs["shard_count"],
                              f.attrs["shard_total_points"]), (1, 2, 4))
            self.assertEqual(f["summary"]["sweep_index"].tolist(), [1.0, 3.0])
        merged = os.path.join(d.path, "merged.h5")
        p = run(["merge", merged, s1, s0])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("4 points", p.stdout)
        self.assertSameFiles(merged, full)
        with h5py.File(merged) as f:
            self.assertEqual(set(f.attrs) & SHARD_MARKS, set())
        p = run(["merge", merged, s0, s1])  # exists: refused without --force
        self.assertEqual(p.returncode, 2)
        self.assertEqual(run(["merge", merged, s0, s1, "--force"]).returncode, 0)
        self.assertSameFiles(merged, full)

    def test_merge_and_resume_refuse_files_without_todays_metrics(self):
        # A shard or a kept point of an older stewart-run lacks a metric of
        # today's layout: one line naming it, exit 2, nothing written.
        d = Folder(self)
        d.write("sw.yaml", SWEEP)
        s0 = self.sweep(d, "s0.h5", "--shard", "0/2")
        s1 = self.sweep(d, "s1.h5", "--shard", "1/2")
        with h5py.File(s0, "a") as f:
            del f["sw/0/metrics/mode_switches"]
        merged = os.path.join(d.path, "merged.h5")
        p = run(["merge", merged, s0, s1])
        self.assertEqual(p.returncode, 2, p.stderr)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertIn("older stewart-run", lines[0])
        self.assertIn("'mode_switches'", lines[0])
        self.assertFalse(os.path.exists(merged))
        # The same file as the kept point 0 of a resume folder (a point's file
        # is named by its position and holds its group and the spec's hash).
        out = os.path.join(d.path, "r.h5")
        folder = os.path.join(d.path, ".r.h5.resume")
        os.mkdir(folder)
        shutil.copy(s0, os.path.join(folder, "0.h5"))
        p = run([os.path.join(d.path, "sw.yaml"), "-o", out, "--resume", "-q"])
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("cannot resume", p.stderr)
        self.assertIn("'mode_switches'", p.stderr)
        self.assertFalse(os.path.exists(out))

    def test_merge_refuses_shards_run_from_different_profile_files(self):
        # The spec hash covers the CSV's content (doc/model.md, "Force profiles, ...").
        d = Folder(self)
        d.write("sw.yaml", "name: sw\nduration: 0.3\nforce: {profile: push.csv}\n"
                "sweep:\n  seed: {count: 2}\n")
        d.write("push.csv", "t,fx,fy,fz,rx,ry,rz\n0.1,0,0,1,0.1,0,0\n0.2,0,0,2,0.1,0,0\n")
        s0 = self.sweep(d, "s0.h5", "--shard", "0/2")
        d.write("push.csv", "t,fx,fy,fz,rx,ry,rz\n0.1,0,0,1,0.1,0,0\n0.2,0,0,3,0.1,0,0\n")
        s1 = self.sweep(d, "s1.h5", "--shard", "1/2")
        p = run(["merge", os.path.join(d.path, "m.h5"), s0, s1])
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("spec_hash", p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)

    def test_merge_names_missing_and_duplicate_points(self):
        d = Folder(self)
        d.write("sw.yaml", SWEEP)
        s0 = self.sweep(d, "s0.h5", "--shard", "0/2")
        out = os.path.join(d.path, "m.h5")
        for shards, needles in [([s0], ["sw/1", "sw/3"]), ([s0, s0], ["sw/0", "sw/2"])]:
            p = run(["merge", out] + shards)
            self.assertEqual(p.returncode, 2)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            for n in needles:
                self.assertIn(n, p.stderr)
            self.assertFalse(os.path.exists(out))
        other = self.sweep(d, "o1.h5", "--shard", "1/2", "--set", "sensors.leg_length_std=2e-5")
        p = run(["merge", out, s0, other])
        self.assertEqual(p.returncode, 2)
        self.assertIn("spec_hash", p.stderr)

    def test_bad_shard_and_jobs_are_bad_input(self):
        d = Folder(self)
        spec = d.write("sw.yaml", SWEEP)
        for args in [["--shard", "2/2"], ["--shard", "1"], ["--shard", "-1/2"], ["--shard", "a/b"],
                     ["--jobs", "0"], ["--jobs", "x"]]:
            with self.subTest(args=args):
                p = run([spec, "-o", os.path.join(d.path, "o.h5")] + args)
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
                self.assertEqual(d.files(), ["sw.yaml"])

    def test_failed_point_is_marked_and_the_file_kept(self):
        d = Folder(self)
        spec = d.write("sw.yaml", SWEEP.replace("sensors.point_std: [0.001, 0.01]",
                                                "plant.max_steps: [100000, 1]") +
                       "metrics: {steady_from: 0.2}\n")  # no warning line on stderr
        out = os.path.join(d.path, "f.h5")
        p = run([spec, "-o", out, "--jobs", "2"])
        self.assertEqual(p.returncode, 3, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 2, p.stderr)  # one per failed point
        self.assertIn("wrote %s (2 of 4 runs failed)" % out, p.stdout)
        with h5py.File(out) as f:
            self.assertEqual(f["summary"]["status_ok"].tolist(), [1.0, 1.0, 0.0, 0.0])
            self.assertEqual([f["sw/%d" % i].attrs["status"] for i in range(4)],
                             ["ok", "ok", "failed", "failed"])
            self.assertEqual(f["sw/0"]["t"].shape, (301,))
        # Without a sweep too: the failed run's trace is kept up to the failure,
        # marked, and the message names the run, the time and the quantity.
        spec = d.write("nf.yaml", "name: nf\nduration: 0.3\nruns:\n  - {name: a}\n"
                                  "  - {name: b, plant: {max_steps: 1}}\n")
        out = os.path.join(d.path, "nf.h5")
        p = run([spec, "-o", out, "--jobs", "2", "-q"])
        self.assertEqual(p.returncode, 3)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        for needle in ["'b'", "failed at t = ", "plant", "CV_TOO_MUCH_WORK"]:
            self.assertIn(needle, lines[0])
        with h5py.File(out) as f:
            self.assertEqual(f["b"].attrs["status"], "failed")
            self.assertIn("CV_TOO_MUCH_WORK", f["b"].attrs["message"])
            self.assertEqual(f["a"].attrs["status"], "ok")
        self.assertEqual(sorted(os.listdir(d.path)), ["f.h5", "nf.h5", "nf.yaml", "sw.yaml"])


def b_conditioning(base_deg, plat_deg, rb=0.6, rp=0.4, home=(0.0, 0.0, 1.0)):
    """sigma_min/sigma_max of B(q0) = [s_i; p_i x s_i] (doc/model.md, "Kinematics"), in numpy."""
    t = np.array(home)
    cols = []
    for a, b in zip(base_deg, plat_deg):
        base = rb * np.array([np.cos(np.radians(a)), np.sin(np.radians(a)), 0.0])
        p = rp * np.array([np.cos(np.radians(b)), np.sin(np.radians(b)), 0.0])
        s = t + p - base
        s /= np.linalg.norm(s)
        cols.append(np.r_[s, np.cross(p, s)])
    sv = np.linalg.svd(np.array(cols).T, compute_uv=False)
    return sv[-1] / sv[0]


FAILING = "name: nf\nduration: 0.3\nruns:\n  - {name: a}\n  - {name: b, plant: {max_steps: 1}}\n"


class Reporting(unittest.TestCase):
    """What the command line reports: failing points and their count, refused outputs and options."""

    def test_failing_runs_close_with_the_count(self):
        d = Folder(self)
        for text, closing in [(FAILING, "(1 of 2 runs failed)"),
                              ("name: one\nduration: 0.3\nplant: {max_steps: 1}\n", "(1 of 1 run failed)")]:
            with self.subTest(closing=closing):
                out = os.path.join(d.path, "o.h5")
                p = run([d.write("f.yaml", text), "-o", out, "--force"])
                self.assertEqual(p.returncode, 3, p.stderr)
                self.assertEqual(p.stdout.splitlines()[-1], "wrote %s %s" % (out, closing))
                self.assertTrue(h5py.is_hdf5(out))

    def test_existing_output_names_force(self):
        d = Folder(self)
        out = d.write("o.h5", "x")
        p = run([d.write("s.yaml", SHORT), "-o", out])
        self.assertEqual(p.returncode, 2)
        self.assertIn("--force", p.stderr)

    def test_jobs_zero_says_positive_integer(self):
        d = Folder(self)
        p = run([d.write("s.yaml", SHORT), "-o", os.path.join(d.path, "o.h5"), "-j", "0"])
        self.assertEqual(p.returncode, 2)
        self.assertEqual(p.stderr, "stewart-run: --jobs must be a positive integer, got '0'\n")

    def test_dash_output_is_refused(self):
        d = Folder(self)
        spec = d.write("s.yaml", SHORT)
        p = run([spec, "-o", "-"], cwd=d.path)
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("standard output", p.stderr)
        self.assertEqual(d.files(), ["s.yaml"])

    def test_set_overridden_by_every_run_warns_once(self):
        d = Folder(self)
        step = os.path.join(EXPERIMENTS, "step.yaml")
        args = ["-o", os.path.join(d.path, "o.h5"), "--set", "duration=4.5"]
        p = run([step] + args + ["--set", "controller.feedforward=false"])
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = [l for l in p.stderr.splitlines() if "controller.feedforward" in l]
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertIn("every run sets", lines[0])
        p = run([step] + args + ["--set", "sensors.point_std=0.002", "--force"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stderr, "")  # a --set that matters: no warning

    def test_last_sample_does_not_pass_the_duration(self):
        d = Folder(self)
        out = os.path.join(d.path, "o.h5")
        spec = d.write("s.yaml", "name: s\nduration: 0.3\nsample_period: 0.007\n"
                                 "metrics: {steady_from: 0.1}\n")
        p = run([spec, "-o", out, "-q"])
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(out) as f:
            t = f["s/t"][()]
        n = int(0.3 / 0.007)  # 42 whole periods fit: t_42 = 0.294
        self.assertEqual(t.shape, (n + 1,))
        self.assertLessEqual(t[-1], 0.3)
        self.assertAlmostEqual(t[-1], n * 0.007, places=12)

    def test_steady_from_past_duration_warns_once(self):
        d = Folder(self)
        p = run([d.write("f.yaml", FAILING.replace("plant: {max_steps: 1}", "seed: 3")),
                 "-o", os.path.join(d.path, "o.h5")])
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stderr.splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertIn("metrics.steady_from", lines[0])
        self.assertIn("2 of 2 runs", lines[0])
        p = run([d.write("g.yaml", SHORT + "metrics: {steady_from: 0.2}\n"),
                 "-o", os.path.join(d.path, "g.h5")])
        self.assertEqual(p.stderr, "")

    def test_mistyped_commands_suggest(self):
        for args, command in [(["key"], "keys"), (["merg", "a", "b"], "merge"), (["shwo", "x"], "show")]:
            with self.subTest(args=args):
                p = run(args)
                self.assertEqual(p.returncode, 2)
                self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
                self.assertIn("did you mean '%s'?" % command, p.stderr)
        d = Folder(self)
        p = run([d.write("s.yaml", SHORT), "a", "b"])  # extra arguments, in their order
        self.assertEqual(p.returncode, 2)
        self.assertEqual(p.stderr, "stewart-run: unexpected arguments: a b (see --help)\n")

    def test_one_point_is_singular_and_help_lists_force(self):
        d = Folder(self)
        spec = d.write("one.yaml", "name: one\nduration: 0.1\n")
        shard = os.path.join(d.path, "s.h5")
        self.assertEqual(run([spec, "-o", shard, "-q", "--shard", "0/1"]).returncode, 0)
        merged = os.path.join(d.path, "m.h5")
        p = run(["merge", merged, shard])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout, "wrote %s (1 point from 1 shard)\n" % merged)
        help_lines = run(["--help"]).stdout.splitlines()
        analyze = [l for l in help_lines if "stewart-run analyze" in l]
        self.assertEqual(len(analyze), 1)
        self.assertIn("--force", analyze[0])

    def test_joint_angles_in_radians_are_rejected_with_a_units_hint(self):
        d = Folder(self)
        base = [-10, 10, 110, 130, 230, 250]
        plat = [-50, 50, 70, 170, 190, 290]
        radians = [round(float(np.radians(a)), 2) for a in base]  # 0.17 for 10 degrees...
        ratio = b_conditioning(radians, plat)
        self.assertLess(ratio, 1e-3)                    # what the check must catch
        self.assertGreater(b_conditioning(base, plat), 0.1)  # the reference passes by far
        spec = d.write("rad.yaml", "name: r\nduration: 0.3\nplatform:\n  base_angles_deg: %s\n"
                       % radians)
        p = run([spec, "-o", os.path.join(d.path, "o.h5")])
        self.assertEqual(p.returncode, 2)
        lines = p.stderr.splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertIn("rad.yaml:4:", lines[0])
        self.assertIn("platform.base_angles_deg", lines[0])
        self.assertIn("degrees", lines[0])
        printed = float(lines[0].split("sigma_min/sigma_max = ")[1].split()[0])
        self.assertLess(abs(printed - ratio), 1e-2 * ratio)  # 3 significant digits printed
        self.assertEqual(d.files(), ["rad.yaml"])
        p = run(["analyze", spec])
        self.assertEqual(p.returncode, 2)


class Analysable(unittest.TestCase):
    """Output that is easy to analyse: groups, datasets and columns in order."""

    def test_groups_and_datasets_in_spec_order_with_columns(self):
        d = Folder(self)
        out = os.path.join(d.path, "o.h5")
        spec = d.write("sw.yaml", "name: sw\nduration: 0.05\nsweep: {seed: {count: 11}}\n")
        self.assertEqual(run([spec, "-o", out, "-q", "-j", "2"]).returncode, 0)
        with h5py.File(out) as f:
            self.assertEqual(list(f["sw"]), [str(i) for i in range(11)])
            self.assertEqual(list(f["sw/0"])[:len(DATASETS)], list(DATASETS))
            for name, cols in DATASETS.items():
                ds = f["sw/0"][name]
                if cols is not None:
                    names = ds.attrs["columns"].split(", ")
                    self.assertEqual(len(names), ds.shape[1], name)
            self.assertEqual(f["sw/0/q"].attrs["columns"], "x, y, z, θx, θy, θz")
        out = os.path.join(d.path, "step.h5")
        self.assertEqual(run([os.path.join(EXPERIMENTS, "step.yaml"), "-o", out, "-q",
                              "--set", "duration=0.05"]).returncode, 0)
        with h5py.File(out) as f:
            # Spec order. (h5py 3.7's list(f) reads the order flag of the file, not of
            # its root group, so the root's runs are listed in order through f["/"].)
            self.assertEqual(list(f["/"]), ["without-feedforward", "with-feedforward"])

    def test_analyze_stores_scalars_as_scalars(self):
        d = Folder(self)
        out = os.path.join(d.path, "a.h5")
        p = run(["analyze", os.path.join(EXPERIMENTS, "observability.yaml"), "-o", out])
        self.assertEqual(p.returncode, 0, p.stderr)
        with h5py.File(out) as f:
            rank = f["observability/analysis/controllability_rank"]
            self.assertEqual(rank.shape, ())
            self.assertEqual(rank.dtype, np.int64)
            self.assertEqual(rank[()], 12)
            for counts in ["controllability_indices", "observability_rank_added"]:
                self.assertEqual(f["observability/analysis"][counts].dtype, np.int64, counts)
            ranks = f["observability/analysis/observability_ranks"]  # the spec's point axes
            self.assertGreaterEqual(len(ranks), 1)
            for name in ranks:
                self.assertEqual(ranks[name].dtype, np.int64, name)
                self.assertEqual(ranks[name][0, 3], 18)  # every axis measured: full rank
            k = f["observability/analysis/K"]
            self.assertEqual(len(k.attrs["columns"].split(", ")), k.shape[1])
            units = k.attrs["units"].split(", ")  # one per column, as `columns`
            self.assertEqual(units, ["N/m"] * 3 + ["N/rad"] * 3 + ["N s/m"] * 3 + ["N s/rad"] * 3)

    def test_sweep_run_lines_show_the_swept_values(self):
        d = Folder(self)
        p = run([d.write("sw.yaml", SWEEP), "-o", os.path.join(d.path, "o.h5"), "-j", "1"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("sw/3 (sensors.point_std=0.01 seed=2): ok", p.stdout)

    def test_export_writes_one_csv_per_run_and_a_summary(self):
        d = Folder(self)
        out = os.path.join(d.path, "o.h5")
        self.assertEqual(run([d.write("sw.yaml", SWEEP), "-o", out, "-q"]).returncode, 0)
        csv_dir = os.path.join(d.path, "csv")
        p = run(["export", out, "--csv", csv_dir])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(sorted(os.listdir(csv_dir)),
                         ["summary.csv", "sw_0.csv", "sw_1.csv", "sw_2.csv", "sw_3.csv"])
        import csv
        with h5py.File(out) as f:
            with open(os.path.join(csv_dir, "sw_2.csv")) as c:
                rows = list(csv.reader(c))
            header = rows[0]
            g = f["sw/2"]
            width = sum(1 if cols is None else cols for cols in DATASETS.values())
            self.assertEqual(len(header), width)
            self.assertEqual(header[0], "t [s]")
            self.assertIn("q.theta_y [rad]", header)  # ASCII, as MATLAB and spreadsheets read it
            self.assertIn("qdot.omega_x [rad/s]", header)
            self.assertIn("P_diag.xdot [(m/s)^2]", header)
            self.assertEqual(f["sw/2/q"].attrs["columns"], "x, y, z, θx, θy, θz")  # HDF5 unchanged
            self.assertEqual(len(rows) - 1, g["t"].shape[0])
            col = header.index("q.z [m]")
            self.assertEqual([float(r[col]) for r in rows[1:]], g["q"][:, 2].tolist())  # bit for bit
            with open(os.path.join(csv_dir, "summary.csv")) as c:
                summary = list(csv.reader(c))
            self.assertEqual(summary[0][:4],
                             ["run [-]", "base_run [-]", "sensors.point_std [m]", "seed [1]"])
            self.assertEqual([r[0] for r in summary[1:]], ["sw/0", "sw/1", "sw/2", "sw/3"])
            self.assertEqual(float(summary[3][summary[0].index("peak_z [m]")]),
                             f["sw/2/metrics/peak_z"][()])
            # /summary's units: one per column, the metrics' as in their datasets.
            table = f["summary"]
            units = dict(zip(table.dtype.names, table.attrs["units"].split(", ")))
            self.assertEqual(len(units), len(table.dtype.names))
            self.assertEqual(len(table.attrs["units"].split(", ")), len(table.dtype.names))
            for m in METRICS:
                self.assertEqual(units[m], f["sw/2/metrics"][m].attrs["units"], m)
            self.assertEqual(units["sensors.point_std"], "m")
            self.assertEqual(units["steps"], "1")
            for cell in header + summary[0]:
                self.assertTrue(cell.isascii(), cell)
                self.assertRegex(cell, r"^\S+ \[[^\]]+\]$")  # every column with its unit
        before = open(os.path.join(csv_dir, "summary.csv")).read()
        p = run(["export", out, "--csv", csv_dir])  # the CSVs exist: refused, nothing written
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertIn("--force", p.stderr)
        self.assertEqual(p.stdout, "")
        self.assertEqual(run(["export", out, "--csv", csv_dir, "--force"]).returncode, 0)
        self.assertEqual(open(os.path.join(csv_dir, "summary.csv")).read(), before)
        p = run(["export", out, "--run", "nope", "--csv", csv_dir])
        self.assertEqual(p.returncode, 2)
        self.assertIn("sw/0", p.stderr)
        one = os.path.join(d.path, "one")
        self.assertEqual(run(["export", out, "--run", "sw/1", "--csv", one]).returncode, 0)
        self.assertEqual(sorted(os.listdir(one)), ["summary.csv", "sw_1.csv"])

    def test_export_summary_of_runs_is_in_spec_order_with_units(self):
        d = Folder(self)
        out = os.path.join(d.path, "o.h5")
        spec = d.write("r.yaml", SHORT + "runs:\n  - {name: zeta}\n  - {name: alpha}\n"
                                         "  - {name: mid, seed: 3}\n")
        self.assertEqual(run([spec, "-o", out, "-q"]).returncode, 0)
        csv_dir = os.path.join(d.path, "csv")
        self.assertEqual(run(["export", out, "--csv", csv_dir]).returncode, 0)
        import csv
        with open(os.path.join(csv_dir, "summary.csv")) as c:
            rows = list(csv.reader(c))
        self.assertEqual([r[0] for r in rows[1:]], ["zeta", "alpha", "mid"])
        self.assertEqual(rows[0][:3], ["run [-]", "status [-]", "peak_z [m]"])
        self.assertIn("steps [1]", rows[0])


class DryRunAndShards(unittest.TestCase):
    """A dry run (--show) and balanced shards."""

    def test_show_prints_the_plan_and_runs_nothing(self):
        d = Folder(self)
        spec = d.write("sw.yaml", SWEEP)
        p = run(["show", spec, "--set", "duration=0.2"], cwd=d.path)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("output: results/sw.h5", p.stdout)
        self.assertIn("| 3 | sw/3 | 2 | 201 | sensors.point_std=0.01 seed=2 |", p.stdout)
        self.assertIn("duration: 0.2", p.stdout)  # the resolved spec, --set applied
        self.assertEqual(d.files(), ["sw.yaml"])

    def test_shards_take_points_round_robin_over_the_whole_experiment(self):
        d = Folder(self)
        spec = d.write("st.yaml", "name: st\nduration: 0.05\nruns:\n  - {name: a}\n  - {name: b}\n"
                                  "sweep: {seed: {count: 2}}\n")
        shards = []
        for i in range(4):
            out = os.path.join(d.path, "s%d.h5" % i)
            p = run([spec, "-o", out, "--shard", "%d/4" % i, "-j", "1"])
            self.assertEqual(p.returncode, 0, p.stderr)
            with h5py.File(out) as f:
                self.assertEqual(len(f["summary"]), 1)  # 4 points over 4 shards: one each
            shards.append(out)
        p = run([spec, "-o", os.path.join(d.path, "e.h5"), "--shard", "4/5"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("empty shard 4/5", p.stdout)
        full = os.path.join(d.path, "full.h5")
        self.assertEqual(run([spec, "-o", full, "-q"]).returncode, 0)
        merged = os.path.join(d.path, "m.h5")
        self.assertEqual(run(["merge", merged] + shards).returncode, 0)
        Sweeps.assertSameFiles(self, merged, full)

    def test_resume_after_sigint_gives_the_uninterrupted_file(self):
        # Six points of 6 s (about 0.3 s each): interrupted early, midway and late.
        text = ("name: rs\nduration: 6.0\nmetrics: {steady_from: 0.5}\nforce: {on: 0.2, off: 0.6}\n"
                "sweep: {sensors.point_std: [0.001, 0.01, 0.02], seed: {count: 2}}\n")
        d = Folder(self)
        spec = d.write("rs.yaml", text)
        full = os.path.join(d.path, "full.h5")
        t0 = time.time()
        self.assertEqual(run([spec, "-o", full, "-q", "-j", "1"]).returncode, 0)
        wall = time.time() - t0
        # Early, midway and late, relative to the uninterrupted run's wall time
        # (so the points hold on a fast and on a loaded machine alike; the
        # latest at half of it, since a loaded machine's timings vary by tens
        # of per cent from one run to the next).
        for delay in [0.1 * wall, 0.3 * wall, 0.5 * wall]:
            with self.subTest(delay=delay):
                out = os.path.join(d.path, "r%.3f.h5" % delay)
                side = os.path.join(d.path, "." + os.path.basename(out) + ".resume")
                proc = subprocess.Popen([BINARY, spec, "-o", out, "--resume", "-j", "1", "-q"],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                time.sleep(delay)
                proc.send_signal(signal.SIGINT)
                proc.wait(timeout=30)
                self.assertEqual(proc.returncode, 130)
                self.assertFalse(os.path.exists(out))
                # The finished points, no temporaries (no folder yet when the signal
                # came before the spec was read, on a loaded machine).
                kept = sorted(os.listdir(side)) if os.path.exists(side) else []
                self.assertTrue(all(k.endswith(".h5") and not k.startswith(".") for k in kept), kept)
                self.assertLess(len(kept), 6)
                p = run([spec, "-o", out, "--resume", "-j", "2"])
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertEqual(p.stdout.count("kept from the interrupted run"), len(kept))
                self.assertEqual(p.stdout.count("): ok"), 6 - len(kept))  # only the rest ran
                self.assertFalse(os.path.exists(side))
                Sweeps.assertSameFiles(self, out, full)

    def test_spec_without_name_is_named_after_its_file_and_results_is_created(self):
        d = Folder(self)
        d.write("my-test.yaml", "duration: 0.05\n")
        p = run(["my-test.yaml", "-q"], cwd=d.path)
        self.assertEqual(p.returncode, 0, p.stderr)
        out = os.path.join(d.path, "results", "my-test.h5")
        with h5py.File(out) as f:
            self.assertEqual(list(f), ["my-test"])
            self.assertEqual(f.attrs["spec_name"], "my-test")


class SmallThings(unittest.TestCase):
    """show --diff, analyze --quiet, a stale resume folder, the summary line by scenario."""

    def test_show_diff_prints_only_the_keys_that_differ(self):
        d = Folder(self)
        spec = d.write("s.yaml", "name: s\nduration: 0.2\nplatform: {mass: 2.0}\n"
                                 "runs:\n  - {name: a}\n  - {name: b, design: {mass: 1.5}}\n")
        p = run(["show", spec, "--diff", "--set", "seed=4"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotIn("sample_period:", p.stdout)  # no resolved YAML
        a = p.stdout.split("# keys of run 'a'")[1].split("# keys of run 'b'")[0]
        b = p.stdout.split("# keys of run 'b'")[1]
        self.assertEqual(a.strip().splitlines()[1:], ["seed: 4", "duration: 0.2", "platform.mass: 2.0"])
        self.assertIn("design.mass: 1.5", b)  # against the run's platform.mass, not the default
        full = run(["show", spec])
        self.assertIn("sample_period: 0.001", full.stdout)  # without --diff: the resolved YAML
        self.assertLess(len(p.stdout.splitlines()), len(full.stdout.splitlines()) / 5)

    def test_analyze_quiet_prints_nothing_and_still_writes(self):
        d = Folder(self)
        out = os.path.join(d.path, "a.h5")
        p = run(["analyze", os.path.join(EXPERIMENTS, "step.yaml"), "--quiet", "-o", out,
                 "--set", "metrics.steady_from=9"])  # a warning, silenced
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual((p.stdout, p.stderr), ("", ""))
        with h5py.File(out) as f:
            self.assertIn("K", f["with-feedforward/analysis"])
        loud = run(["analyze", os.path.join(EXPERIMENTS, "step.yaml")])
        self.assertIn("Table 1", loud.stdout)

    def test_a_stale_resume_folder_is_warned_of(self):
        d = Folder(self)
        spec = d.write("s.yaml", SHORT + "metrics: {steady_from: 0.2}\n")
        out = os.path.join(d.path, "o.h5")
        os.mkdir(os.path.join(d.path, ".o.h5.resume"))
        p = run([spec, "-o", out])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("warning: '%s' holds the points of an interrupted run" %
                      os.path.join(d.path, ".o.h5.resume"), p.stderr)
        self.assertEqual(run([spec, "-o", out, "--force", "-q"]).stderr, "")  # --quiet: silent
        os.rmdir(os.path.join(d.path, ".o.h5.resume"))
        self.assertEqual(run([spec, "-o", out, "--force"]).stderr, "")  # no folder: no warning

    def test_summary_line_leads_with_the_scenario_metrics(self):
        d = Folder(self)
        spec = d.write("s.yaml", SHORT + "runs:\n  - {name: track, reference: {path: sinusoid, "
                                         "amplitude: [0, 0, 0.01, 0, 0, 0]}}\n"
                                         "  - {name: hold}\n"
                                         "  - {name: mh, estimator: {kind: mh-ekf}}\n")
        p = run([spec, "-o", os.path.join(d.path, "o.h5"), "-j", "1"])
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = {line.split(":")[0]: line for line in p.stdout.splitlines() if ": ok" in line}
        self.assertIn("tracking_position", lines["track"])
        self.assertNotIn("steady_angle", lines["track"])
        self.assertIn("steady_angle", lines["hold"])
        self.assertNotIn("tracking", lines["hold"])
        self.assertRegex(lines["mh"], r"  (mode_switches|false_alarms) \d+  \(")
        self.assertNotRegex(lines["hold"], r"mode_switches|false_alarms")


if __name__ == "__main__":
    BINARY, EXPERIMENTS = os.path.abspath(sys.argv[1]), sys.argv[2]
    unittest.main(argv=[sys.argv[0], "-v"])
