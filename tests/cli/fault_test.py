#!/usr/bin/env python3
"""Faults of the machine through the installed stewart-run binary (run by ctest).

Usage: fault_test.py STEWART_RUN EXPERIMENTS_DIR

A full disk (a small tmpfs), a run killed by SIGKILL, an experiment too big
for its disk, --resume under a full disk, and the size bound against the
real files of the paper's runs and of a sweep. The tmpfs is mounted in a
mount namespace of this process's own: as root directly, otherwise inside a
user namespace (the script re-executes itself under `unshare -rm`); the
tests that need it are skipped, with a message, when neither works.
Runs under Debian's /usr/bin/python3 (h5py, numpy).
"""
import ctypes
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest

import h5py
import numpy as np

BINARY = None
EXPERIMENTS = None
CLONE_NEWNS = 0x00020000
MS_REC, MS_PRIVATE = 0x4000, 0x40000
LIBC = ctypes.CDLL(None, use_errno=True)
SMALL_DISKS = False  # set by enter_private_mounts()
WHY_NO_SMALL_DISKS = ""


def enter_private_mounts():
    """Makes this process's mounts private, so that its tmpfs mounts are its own."""
    global SMALL_DISKS, WHY_NO_SMALL_DISKS
    if LIBC.unshare(CLONE_NEWNS) != 0:
        WHY_NO_SMALL_DISKS = "unshare(CLONE_NEWNS): " + os.strerror(ctypes.get_errno())
        return
    if LIBC.mount(b"none", b"/", None, MS_REC | MS_PRIVATE, None) != 0:
        WHY_NO_SMALL_DISKS = "mount --make-rprivate /: " + os.strerror(ctypes.get_errno())
        return
    SMALL_DISKS = True


def run(args, **kw):
    return subprocess.run([BINARY] + args, capture_output=True, text=True, timeout=300, **kw)


class Folder:
    """A temporary folder; with `size`, a tmpfs of that size mounted there."""

    def __init__(self, test, size=None):
        self.path = tempfile.mkdtemp(prefix="stewart_fault.")
        test.addCleanup(shutil.rmtree, self.path, True)
        if size is not None:
            if not SMALL_DISKS:
                test.skipTest("no small tmpfs: " + WHY_NO_SMALL_DISKS)
            if LIBC.mount(b"tmpfs", self.path.encode(), b"tmpfs", 0,
                          ("size=" + size).encode()) != 0:
                test.skipTest("cannot mount a tmpfs: " + os.strerror(ctypes.get_errno()))
            test.addCleanup(LIBC.umount2, self.path.encode(), 0)

    def write(self, name, text):
        p = os.path.join(self.path, name)
        with open(p, "w") as f:
            f.write(text)
        return p

    def files(self, sub=""):
        return sorted(os.listdir(os.path.join(self.path, sub)))


def wait_for(predicate, timeout=20.0):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if predicate():
            return True
        time.sleep(0.005)
    return False


def temporaries(folder):
    return [n for n in os.listdir(folder) if n.startswith(".") and ".tmp." in n]


def fill(folder):
    """Writes a filler file until the disk is full."""
    fd = os.open(os.path.join(folder, "filler"), os.O_WRONLY | os.O_CREAT, 0o644)
    try:
        for block in (1 << 20, 1 << 12):
            try:
                while True:
                    os.write(fd, b"\0" * block)
            except OSError:
                pass
    finally:
        os.close(fd)


def host():
    """The host part of a temporary's name: the host and the PID namespace."""
    ns = re.search(r"\[(\d+)\]", os.readlink("/proc/self/ns/pid"))
    return re.sub(r"[^A-Za-z0-9._-]", "_", socket.gethostname()) + ("~" + ns.group(1) if ns else "")


def assert_same_files(test, path_a, path_b):
    """Same objects, every dataset bit for bit, every attribute."""
    def objects(f):
        items = {"/": f}
        f.visititems(lambda name, obj: items.__setitem__("/" + name, obj))
        return items
    with h5py.File(path_a) as a, h5py.File(path_b) as b:
        oa, ob = objects(a), objects(b)
        test.assertEqual(sorted(oa), sorted(ob))
        for path, x in oa.items():
            y = ob[path]
            test.assertEqual(set(x.attrs), set(y.attrs), path)
            for k in x.attrs:
                test.assertEqual(np.asarray(x.attrs[k]).tobytes(), np.asarray(y.attrs[k]).tobytes(),
                                 (path, k))
            if isinstance(x, h5py.Dataset):
                test.assertEqual((x.dtype, x.shape), (y.dtype, y.shape), path)
                test.assertEqual(x[()].tobytes(), y[()].tobytes(), path)


class FullDisk(unittest.TestCase):
    def test_one_line_with_the_systems_reason_and_nothing_left(self):
        # The disk has room for the run's bound when it starts; another job
        # fills it then. Two runs on two threads: no thread may print HDF5's
        # error stack.
        d = Folder(self, "32m")
        out = os.path.join(d.path, "out.h5")
        proc = subprocess.Popen([BINARY, os.path.join(EXPERIMENTS, "step.yaml"), "-o", out,
                                 "--set", "duration=20", "-j", "2", "-q"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        self.assertTrue(wait_for(lambda: temporaries(d.path)))
        fill(d.path)
        err = proc.communicate(timeout=60)[1]
        self.assertEqual(proc.returncode, 2, err)
        lines = err.strip().splitlines()
        self.assertEqual(len(lines), 1, err[:3000])
        self.assertIn(out, lines[0])
        self.assertIn("No space left on device", lines[0])
        self.assertEqual(d.files(), ["filler"])


class KilledRuns(unittest.TestCase):
    LONG = "name: long\nduration: 600\n"
    SHORT = "name: short\nduration: 0.2\nmetrics: {steady_from: 0.1}\n"

    def start_and_kill(self, d, out, extra=(), ready=None):
        """Starts a long run into `out`, SIGKILLs it once `ready()` holds; returns its PID."""
        spec = d.write("long.yaml", self.LONG)
        proc = subprocess.Popen([BINARY, spec, "-o", out, "-q"] + list(extra),
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        folder = os.path.dirname(out)
        ready = ready or (lambda: temporaries(folder))
        self.assertTrue(wait_for(ready), "the run never wrote a temporary")
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
        return proc.pid

    def test_the_next_run_removes_a_killed_runs_temporary_and_says_so(self):
        d = Folder(self)
        out = os.path.join(d.path, "out.h5")
        pid = self.start_and_kill(d, out)
        left = temporaries(d.path)
        self.assertEqual(len(left), 1, left)
        self.assertTrue(left[0].startswith(".out.h5.tmp.%s.%d." % (host(), pid)), left[0])
        # Beside it: an old-form name, another host's, another output's.
        d.write(".out.h5.tmp.%d.0" % pid, "old form")
        d.write(".out.h5.tmp.other-node.%d.1.0" % pid, "another host's")
        d.write(".other.h5.tmp.%s.%d.1.0" % (host(), pid), "another output's")
        p = run([d.write("short.yaml", self.SHORT), "-o", out])
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertIn("removed 1 temporary", lines[0])
        self.assertIn(os.path.join(d.path, left[0]), lines[0])
        self.assertIn("older stewart-run", lines[0])
        self.assertIn(".out.h5.tmp.%d.0" % pid, lines[0])
        self.assertEqual(d.files(), sorted([".other.h5.tmp.%s.%d.1.0" % (host(), pid),
                                            ".out.h5.tmp.%d.0" % pid,
                                            ".out.h5.tmp.other-node.%d.1.0" % pid,
                                            "long.yaml", "out.h5", "short.yaml"]))
        p = run([os.path.join(d.path, "short.yaml"), "-o", out, "--force", "-q"])
        self.assertEqual((p.returncode, p.stderr), (0, ""))  # --quiet: nothing to say

    def test_a_live_runs_temporary_is_never_touched(self):
        d = Folder(self)
        out = os.path.join(d.path, "out.h5")
        spec = d.write("long.yaml", self.LONG)
        live = subprocess.Popen([BINARY, spec, "-o", out, "-q"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.addCleanup(live.kill)
        self.assertTrue(wait_for(lambda: temporaries(d.path)))
        mine = temporaries(d.path)
        p = run([d.write("short.yaml", self.SHORT), "-o", out])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotIn("removed", p.stderr)
        self.assertTrue(set(mine) <= set(temporaries(d.path)))
        live.send_signal(signal.SIGINT)
        self.assertEqual(live.wait(timeout=10), 130)
        self.assertEqual(temporaries(d.path), [])

    def test_the_next_resume_run_removes_a_killed_points_partial_file(self):
        # Two short points, then a longer one, killed while it runs.
        d = Folder(self)
        spec = d.write("rs.yaml", "name: rs\nmetrics: {steady_from: 0.5}\n"
                                  "sweep: {duration: [1.0, 1.5, 60]}\n")
        out = os.path.join(d.path, "rs.h5")
        side = os.path.join(d.path, ".rs.h5.resume")
        command = [spec, "-o", out, "--resume", "-j", "1"]
        proc = subprocess.Popen([BINARY] + command + ["-q"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.assertTrue(wait_for(lambda: os.path.isdir(side) and "1.h5" in os.listdir(side)
                                 and temporaries(side)))
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
        partial = temporaries(side)
        self.assertEqual(len(partial), 1, partial)
        self.assertTrue(partial[0].startswith(".2.h5.tmp.%s.%d." % (host(), proc.pid)), partial)
        p = run(command)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("removed 1 temporary", p.stderr)
        self.assertIn(os.path.join(side, partial[0]), p.stderr)
        self.assertEqual(p.stdout.count("kept from the interrupted run"), 2)
        self.assertFalse(os.path.exists(side))
        with h5py.File(out) as f:
            self.assertEqual(f["rs/2/t"].shape, (60001,))


class Collision(unittest.TestCase):
    def test_two_runs_into_one_output_keep_both_results(self):
        # The longer run finishes second: OUT is the other's, its own results
        # are kept under a name no later run removes.
        d = Folder(self)
        out = os.path.join(d.path, "out.h5")
        slow = subprocess.Popen([BINARY, d.write("slow.yaml", "name: slow\nduration: 30\n"),
                                 "-o", out, "-q"], stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE, text=True)
        self.assertTrue(wait_for(lambda: temporaries(d.path)))
        p = run([d.write("fast.yaml", "name: fast\nduration: 0.2\nmetrics: {steady_from: 0.1}\n"),
                 "-o", out, "-q"])
        self.assertEqual(p.returncode, 0, p.stderr)
        err = slow.communicate(timeout=120)[1]
        self.assertEqual(slow.returncode, 2, err)
        lines = err.strip().splitlines()
        self.assertEqual(len(lines), 1, err)
        self.assertIn("appeared while the experiment ran", lines[0])
        kept = "out.kept.%s.%d." % (host(), slow.pid)
        names = d.files()
        self.assertEqual(len([n for n in names if n.startswith(kept) and n.endswith(".h5")]), 1, names)
        self.assertIn(kept, lines[0])
        self.assertEqual(temporaries(d.path), [])
        with h5py.File(out) as f:
            self.assertEqual(list(f["/"]), ["fast"])
        with h5py.File(os.path.join(d.path, [n for n in names if n.startswith(kept)][0])) as f:
            self.assertEqual(f["slow/t"].shape, (30001,))
        # The next run into OUT leaves the kept file alone.
        p = run([os.path.join(d.path, "fast.yaml"), "-o", out, "--force"])
        self.assertEqual((p.returncode, p.stderr), (0, ""))
        self.assertEqual(d.files(), names)


class TooBig(unittest.TestCase):
    def test_refused_before_simulating_naming_bound_free_space_and_output_every(self):
        d = Folder(self, "2m")
        out = os.path.join(d.path, "out.h5")
        for extra in [[], ["--resume"]]:
            with self.subTest(extra=extra):
                t0 = time.time()
                p = run([os.path.join(EXPERIMENTS, "step.yaml"), "-o", out,
                         "--set", "duration=80000"] + extra)
                self.assertLess(time.time() - t0, 5.0)
                self.assertEqual(p.returncode, 2, p.stderr)
                lines = p.stderr.strip().splitlines()
                self.assertEqual(len(lines), 1, p.stderr)
                self.assertRegex(lines[0], r"up to \d\d\d GB")  # 2 × 8·10^7 samples
                self.assertRegex(lines[0], r"the 2\.\d\d MB free")
                self.assertIn("output.every", lines[0])
                self.assertIn(out, lines[0])
                self.assertEqual(p.stdout, "")
                self.assertEqual(d.files(), [])

    def test_an_experiment_that_fits_runs(self):
        d = Folder(self, "24m")  # the step's bound is 12.1 MB; 24.2 MB with --resume
        out = os.path.join(d.path, "out.h5")
        p = run([os.path.join(EXPERIMENTS, "step.yaml"), "-o", out, "-q"])
        self.assertEqual(p.returncode, 0, p.stderr)
        p = run([os.path.join(EXPERIMENTS, "step.yaml"), "-o", out, "-q", "--force", "--resume"])
        self.assertEqual(p.returncode, 2, p.stderr)  # 24.2 MB do not fit beside the 7.3 MB file
        self.assertIn("the resume folder and the final file", p.stderr)


def show_sizes(spec, *extra):
    """The per-run sizes and the totals `show` prints, in bytes where it gives them."""
    p = run(["show", spec] + list(extra))
    assert p.returncode == 0, p.stderr
    total = re.search(r"^total: .* \((\d+) bytes\); with --resume .* \((\d+) bytes", p.stdout, re.M)
    rows = re.findall(r"^\| \d+ \| \S+ \| (\d+) \| ([\d.]+) (B|kB|MB|GB) \|$", p.stdout, re.M)
    scale = {"B": 1, "kB": 1e3, "MB": 1e6, "GB": 1e9}
    return int(total.group(1)), int(total.group(2)), [(int(k), float(v) * scale[u]) for k, v, u in rows]


class SizeBound(unittest.TestCase):
    """The bound `show` prints against the files runs write."""

    def check(self, spec, out, *extra):
        bound, resume_bound, rows = show_sizes(spec, *extra)
        self.assertTrue(rows)
        self.assertLessEqual(sum(size for _, size in rows), bound * 1.01)  # rounded to 3 digits
        self.assertGreater(resume_bound, bound)
        p = run([spec, "-o", out, "-q", "-j", "1"] + list(extra))
        self.assertEqual(p.returncode, 0, p.stderr)
        real = os.path.getsize(out)
        self.assertLessEqual(real, bound, spec)
        self.assertGreater(real, bound / 3, spec)

    def test_the_papers_runs_and_a_sweep_are_below_the_bound_and_above_a_third(self):
        d = Folder(self)
        for name in ["step", "circle", "circle-noisy", "sweeps/controller-poles"]:
            with self.subTest(name=name):
                self.check(os.path.join(EXPERIMENTS, name + ".yaml"),
                           os.path.join(d.path, os.path.basename(name) + ".h5"))

    def test_show_counts_the_kept_samples(self):
        _, _, rows = show_sizes(os.path.join(EXPERIMENTS, "step.yaml"), "--set", "output.every=10")
        self.assertEqual([k for k, _ in rows], [801, 801])


class ResumeUnderAFullDisk(unittest.TestCase):
    def test_kept_points_survive_and_the_same_command_finishes_the_file(self):
        text = "name: rf\nmetrics: {steady_from: 0.5}\nsweep: {seed: {count: 4}}\n"
        plain = Folder(self)
        spec = plain.write("rf.yaml", text)
        full = os.path.join(plain.path, "full.h5")
        self.assertEqual(run([spec, "-o", full, "-q", "-j", "1"]).returncode, 0)
        d = Folder(self, "64m")
        out = os.path.join(d.path, "rf.h5")
        side = os.path.join(d.path, ".rf.h5.resume")
        command = [spec, "-o", out, "--resume", "-j", "1"]
        proc = subprocess.Popen([BINARY] + command + ["-q"], stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE, text=True)
        # Another job fills the disk once the first point is kept.
        self.assertTrue(wait_for(lambda: os.path.isdir(side) and "0.h5" in os.listdir(side)))
        fill(d.path)
        err = proc.communicate(timeout=60)[1]
        self.assertEqual(proc.returncode, 2, err)
        self.assertEqual(len(err.strip().splitlines()), 1, err)
        self.assertIn("No space left on device", err)
        kept = d.files(".rf.h5.resume")
        self.assertGreaterEqual(len(kept), 1)
        self.assertTrue(all(re.fullmatch(r"\d\.h5", k) for k in kept), kept)  # no partial file
        self.assertFalse(os.path.exists(out))
        os.remove(os.path.join(d.path, "filler"))
        p = run(command)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.count("kept from the interrupted run"), len(kept))
        self.assertFalse(os.path.exists(side))
        assert_same_files(self, out, full)


if __name__ == "__main__":
    BINARY, EXPERIMENTS = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    if os.geteuid() != 0 and os.environ.get("STEWART_FAULT_TEST_USERNS") is None \
            and shutil.which("unshare"):
        # Root inside a user namespace of our own may mount a tmpfs.
        os.environ["STEWART_FAULT_TEST_USERNS"] = "1"
        probe = subprocess.run(["unshare", "-rm", "true"], capture_output=True)
        if probe.returncode == 0:
            os.execvp("unshare", ["unshare", "-rm", sys.executable] + sys.argv)
    enter_private_mounts()
    if not SMALL_DISKS:
        print("small-disk tests skipped: " + WHY_NO_SMALL_DISKS, file=sys.stderr)
    unittest.main(argv=[sys.argv[0], "-v"])
