#!/usr/bin/python3
"""Long-run check: a simulated hour (3.6 million samples at 1 ms) of the
step scenario with feedforward, output.every as a user would set it, while
the resident memory is sampled from /proc every second (the run in small
pages: without_huge_pages). Memory must stay flat: after the first 10% of
the run, the peak may not exceed the level at 10% by more than 10%
(samples stream to disk; nothing grows with time).

Usage: scripts/long_run.py [--binary build/app/stewart-run] [--duration 3600] [--every 100]
Prints the memory profile and exits 1 when it is not flat. The ctest
LongRun.SimulatedHourMemoryIsFlat runs it (about a minute; not in the
sanitizer build).
"""
import argparse
import ctypes
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


PR_SET_THP_DISABLE = 41


def without_huge_pages():
    """In the child before its exec: no transparent huge pages for it (the
    flag is inherited across exec). stewart-run backs the start of its heap
    with huge pages (app/process_memory.cc), which round the resident memory
    up to 2 MiB steps: the first touch of a page of a new huge page, at
    whatever point of the run it comes, would read as 2 MiB of growth. In
    small pages the resident memory is what the program uses."""
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_THP_DISABLE, 1, 0, 0, 0)


def rss_mib(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "app", "stewart-run"))
    ap.add_argument("--duration", type=float, default=3600.0)
    ap.add_argument("--every", type=int, default=100)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "long.h5")
        spec = os.path.join(d, "long.yaml")
        with open(spec, "w") as f:
            f.write("name: long\nduration: %g\nforce: {on: 2.0, off: 4.0}\n"
                    "output: {every: %d}\n" % (a.duration, a.every))
        t0 = time.time()
        proc = subprocess.Popen([a.binary, spec, "-o", out, "--quiet"],
                                preexec_fn=without_huge_pages)
        profile = []
        while proc.poll() is None:
            try:
                profile.append((time.time() - t0, rss_mib(proc.pid)))
            except OSError:
                break
            time.sleep(1.0)
        if proc.returncode != 0:
            sys.exit("long_run: stewart-run exited with %d" % proc.returncode)
        wall = time.time() - t0
        size = os.path.getsize(out) / 2**20
    if len(profile) < 10:
        sys.exit("long_run: the run was too short to profile (%d samples)" % len(profile))
    n = len(profile)
    base = profile[n // 10][1]
    peak = max(r for _, r in profile[n // 10:])
    for frac in (0.1, 0.25, 0.5, 0.75, 1.0):
        t, r = profile[min(n - 1, int(frac * n))]
        print("t = %6.1f s wall (%3.0f%%): RSS %.1f MiB" % (t, 100 * frac, r))
    print("simulated %g s in %.1f s wall (real-time factor %.1f), file %.1f MiB" %
          (a.duration, wall, a.duration / wall, size))
    flat = peak <= 1.10 * base
    print("memory after 10%%: %.1f MiB, peak after: %.1f MiB (%s)" %
          (base, peak, "flat" if flat else "GROWS"))
    sys.exit(0 if flat else 1)


if __name__ == "__main__":
    main()
