#!/usr/bin/python3
"""Times stewart-run on each experiment: samples per second, file size, peak
memory; and checks that the peak memory of a 600 s simulated run is within
10% of a 60 s one (samples are streamed, so memory must not grow).

Usage: scripts/bench_cli.py [--binary build/app/stewart-run] [--skip-long]
Prints a Markdown table. A benchmark, not a test: figures are only
comparable within one run on one machine.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def timed_run(binary, args):
    """Runs binary with args; returns (wall s, user+sys CPU s, peak RSS MiB)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen([binary] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    err = proc.stderr.read().decode()
    proc.stderr.close()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit("bench_cli: %s failed: %s" % (" ".join(args), err.strip()))
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0


def samples_in(path):
    with h5py.File(path) as f:
        n = 0
        def visit(name, obj):
            nonlocal n
            if isinstance(obj, h5py.Dataset) and name.endswith("/t"):
                n += obj.shape[0]
        f.visititems(visit)
        return n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "app", "stewart-run"))
    ap.add_argument("--skip-long", action="store_true", help="skip the 60 s / 600 s memory check")
    a = ap.parse_args()
    out_dir = tempfile.mkdtemp(prefix="stewart-bench-")
    print("| experiment | samples | wall s | CPU s | samples/s (CPU) | file MiB | peak RSS MiB |")
    print("|---|---|---|---|---|---|---|")
    for name in ["step", "circle", "circle-noisy"]:
        out = os.path.join(out_dir, name + ".h5")
        wall, cpu, rss = timed_run(a.binary, [os.path.join(ROOT, "experiments", name + ".yaml"),
                                              "-o", out, "--force", "--quiet"])
        n = samples_in(out)
        print("| %s | %d | %.2f | %.2f | %.0f | %.2f | %.1f |" %
              (name, n, wall, cpu, n / cpu, os.path.getsize(out) / 2**20, rss))
    if not a.skip_long:
        rss = {}
        for duration in [60, 600]:
            out = os.path.join(out_dir, "long%d.h5" % duration)
            wall, cpu, rss[duration] = timed_run(
                a.binary, [os.path.join(ROOT, "experiments", "step.yaml"), "-o", out, "--force",
                           "--quiet", "--set", "duration=%d" % duration])
            print("| step, %d s simulated | %d | %.1f | %.1f | %.0f | %.1f | %.1f |" %
                  (duration, samples_in(out), wall, cpu, samples_in(out) / cpu,
                   os.path.getsize(out) / 2**20, rss[duration]))
        ratio = rss[600] / rss[60]
        print("\npeak memory 600 s / 60 s: %.3f (%s: must be within 10%%)" %
              (ratio, "ok" if abs(ratio - 1) <= 0.10 else "FAIL"))
        if abs(ratio - 1) > 0.10:
            sys.exit(1)


if __name__ == "__main__":
    main()
