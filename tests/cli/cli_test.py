#!/usr/bin/env python3
"""End-to-end tests of the installed stewart-run binary (run by ctest).

Usage: cli_test.py STEWART_RUN EXPERIMENTS_DIR
Runs under Debian's /usr/bin/python3 (h5py, numpy).
"""
import os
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
    "u": 6, "u_ff": 6, "f": 3, "r": 3,
}
METRICS = ["peak_z", "peak_theta_y", "peak_angle", "rms_position_error", "rms_angle_error",
           "force_settle_time", "rms_force_error", "rms_angular_velocity_error", "mean_nees",
           "steady_angle_error"]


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
        # malformed YAML: the unclosed flow sequence is noticed at the end (line 3)
        ("name: x\nduration: [1, 2\n", None, 3, []),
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
        ("name: x\nplant:\n  method: euler\n", "plant.method", 3, []),
        ("name: x\nforce:\n  point: {path: square}\n", "force.point.path", 3, []),
        ("name: x\nestimator:\n  process_std: {force: -1}\n", "estimator.process_std.force", 3, []),
        ("name: x\noutput: {every: 0}\n", "output.every", 2, []),
        ("name: x\nseed: 1.5\n", "seed", 2, []),
        ("name: x\nruns:\n  - {name: a}\n", "runs.b", 0, ["--set", "runs.b.seed=2"]),  # unknown run
        ("name: x\n", "sensors.point_sd", 0, ["--set", "sensors.point_sd=0.1"]),       # unknown --set key
        ("name: x\n", "duration", 0, ["--set", "duration=[1"]),                         # bad --set value
        ("name: x\nestimator:\n  kind: kalman\n", "estimator.kind", 3, []),            # unknown kind
        ("name: x\nsensors:\n  point_axes: [w]\n", "sensors.point_axes[0]", 3, []),    # unknown axis
        ("name: x\nsensors:\n  point_axes: [x, y, x]\n", "sensors.point_axes[2]", 3, []),  # repeated
        ("name: x\nestimator:\n  mh: {release_rate: -1}\n", "estimator.mh.release_rate", 3, []),
    ]

    def test_catalogue(self):
        self.assertGreaterEqual(len(self.CATALOGUE), 20)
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


class Cli(unittest.TestCase):
    def test_readme_key_table_is_the_codes(self):
        readme = open(os.path.join(os.path.dirname(EXPERIMENTS), "README.md")).read()
        table = readme.split("<!-- keys:begin -->\n")[1].split("<!-- keys:end -->")[0]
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
            self.assertEqual([v.decode() for v in s["sensors.point_std"]],
                             ["0.001", "0.001", "0.01", "0.01"])
            self.assertEqual([v.decode() for v in s["seed"]], ["1", "2", "1", "2"])
            self.assertEqual(s["sweep_index"].tolist(), [0.0, 1.0, 2.0, 3.0])
            self.assertEqual(s["status_ok"].tolist(), [1.0] * 4)
            for i in range(4):
                g = f["sw/%d" % i]
                self.assertEqual(s["peak_z"][i], g["metrics/peak_z"][()])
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
                                                "plant.max_steps: [100000, 1]"))
        out = os.path.join(d.path, "f.h5")
        p = run([spec, "-o", out, "--jobs", "2"])
        self.assertEqual(p.returncode, 3, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 2, p.stderr)  # one per failed point
        self.assertIn("2 of 4 points failed", p.stdout)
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

if __name__ == "__main__":
    BINARY, EXPERIMENTS = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0], "-v"])
