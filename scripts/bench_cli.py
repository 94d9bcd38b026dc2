#!/usr/bin/python3
"""Times stewart-run on each experiment: samples per second, file size, peak
memory; the fixed cost of a run (a sweep point's, and a whole 1 ms process');
the CPU time of one whole 8 s step run with its full trace; the throughput
of a sweep on --jobs 1 against --jobs 2; and checks that the peak memory of
a 600 s simulated run is within 10% of a 60 s one, in small pages (samples
are streamed, so memory must not grow).

Usage: scripts/bench_cli.py [--binary build/app/stewart-run] [--skip-long]
                            [--repeat 5] [--fixed-cost-only]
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

from long_run import without_huge_pages

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cvode_line(binary):
    """The CVODE binary runs with, from its --version: "CVODE: SUNDIALS ... built at -O2 ..."."""
    out = subprocess.run([binary, "--version"], capture_output=True, text=True, check=True).stdout
    return next((line for line in out.splitlines() if line.startswith("CVODE:")),
                "CVODE: unknown (%s --version does not say)" % binary)


def timed_run(binary, args, small_pages=False):
    """Runs binary with args (without huge pages when small_pages); returns
    (wall s, user+sys CPU s, peak RSS MiB)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen([binary] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            preexec_fn=without_huge_pages if small_pages else None)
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


def fixed_cost(a, out_dir):
    """The fixed CPU cost of a run: a sweep of 101 points of 1 ms (2 samples
    each, a file of 101 groups) against the same sweep of 1 point, -j1, the
    difference over 100 points (each point: its spec resolved, the design,
    the filter's set-up, the run's datasets, metrics and attributes
    written); and whole processes of 1 ms (the process' start, the spec,
    the HDF5 file) against --version. The minimum CPU (user + sys) of
    --repeat runs of each, interleaved."""
    def sweep(points):
        spec = os.path.join(out_dir, "fixed-%d.yaml" % points)
        with open(spec, "w") as f:
            f.write("name: fixed\nduration: 0.001\nsweep: {seed: {count: %d}}\n" % points)
        return [spec, "-o", os.path.join(out_dir, "fixed-%d.h5" % points), "--force", "--quiet",
                "-j1"]
    step = os.path.join(ROOT, "experiments", "step.yaml")
    cases = {
        "one": sweep(1),
        "many": sweep(101),
        "step": [step, "--set", "duration=0.001", "-o", os.path.join(out_dir, "step-1ms.h5"),
                 "--force", "--quiet"],
        "version": ["--version"],
    }
    cpu = {name: [] for name in cases}
    for _ in range(a.repeat):
        for name, args in cases.items():
            cpu[name].append(timed_run(a.binary, args)[1])
    best = {name: min(times) for name, times in cpu.items()}
    print("\nthe fixed cost of a run, CPU (min of %d, load average %s):" %
          (a.repeat, " ".join(open("/proc/loadavg").read().split()[:3])))
    print("| measurement | CPU |")
    print("|---|---|")
    print("| a sweep point of 1 ms (2 samples), -j1: (101 points − 1 point) / 100 | %.3f ms |" %
          ((best["many"] - best["one"]) / 100 * 1e3))
    print("| a whole stewart-run of one run of 1 ms (the 1-point sweep) | %.1f ms |" %
          (best["one"] * 1e3))
    print("| a whole stewart-run of experiments/step.yaml at 1 ms (two runs) | %.1f ms |" %
          (best["step"] * 1e3))
    print("| stewart-run --version | %.1f ms |" % (best["version"] * 1e3))


def single_run(a, out_dir):
    """One 8 s step run with feedforward, every sample in the trace: the
    process's whole CPU time (start-up, controller design, simulation,
    trace), the minimum of --repeat runs."""
    spec = os.path.join(out_dir, "one-step.yaml")
    with open(spec, "w") as f:
        f.write("name: one-step\nduration: 8.0\n"
                "force: {vector: [1, -0.5, 7], on: 2.0, off: 4.0,"
                " point: {path: fixed, position: [0.1, 0, 0]}}\n"
                "controller: {feedforward: true}\noutput: {every: 1}\n")
    out = os.path.join(out_dir, "one-step.h5")
    cpu = min(timed_run(a.binary, [spec, "-o", out, "--force", "--quiet"])[1]
              for _ in range(a.repeat))
    print("\none 8 s step run with its full trace (%d samples): %.3f s CPU for the whole process"
          " (min of %d), real-time factor %.1f" % (samples_in(out), cpu, a.repeat, 8.0 / cpu))


def sweep_scaling(a, out_dir):
    """A 16-point seed sweep of the 8 s step run, --jobs 1 against --jobs 2,
    the minimum wall time of --repeat runs each; and, as the yardstick of
    what the machine itself gives, the same 16 runs as separate processes,
    one after another against two streams at once (no shared state at all)."""
    body = ("duration: 8.0\n"
            "force: {vector: [1, -0.5, 7], on: 2.0, off: 4.0,"
            " point: {path: fixed, position: [0.1, 0, 0]}}\n")
    spec = os.path.join(out_dir, "sweep-step.yaml")
    with open(spec, "w") as f:
        f.write("name: sweep-step\n" + body + "sweep: {seed: {count: 16}}\n")
    single = os.path.join(out_dir, "single-step.yaml")
    with open(single, "w") as f:
        f.write("name: single-step\n" + body)

    def stream(tag, count):
        return ["for i in $(seq %d); do '%s' '%s' -o '%s/%s-'$i.h5 --force --quiet -j 1 || exit 1;"
                " done" % (count, a.binary, single, out_dir, tag)]

    def shell(script):
        t0 = time.perf_counter()
        subprocess.run(["bash", "-c", script], check=True)
        return time.perf_counter() - t0

    walls = {1: [], 2: []}
    cpus = {1: [], 2: []}
    serial, parallel = [], []
    for _ in range(a.repeat):
        for jobs in (1, 2):
            out = os.path.join(out_dir, "sweep-step-%d.h5" % jobs)
            wall, cpu, _ = timed_run(a.binary, [spec, "-o", out, "--force", "--quiet",
                                                "--jobs", str(jobs)])
            walls[jobs].append(wall)
            cpus[jobs].append(cpu)
        serial.append(shell(stream("s", 16)[0]))
        parallel.append(shell("(%s) & (%s) & wait" % (stream("p", 8)[0], stream("q", 8)[0])))
    w1, w2 = min(walls[1]), min(walls[2])
    s1, s2 = min(serial), min(parallel)
    print("\nsweep of 16 step runs: --jobs 1 %.2f s wall (%.2f s CPU), --jobs 2 %.2f s wall"
          " (%.2f s CPU): throughput ratio %.2f on %d cores (min of %d)" %
          (w1, min(cpus[1]), w2, min(cpus[2]), w1 / w2, os.cpu_count(), a.repeat))
    print("the machine's own ratio, 16 separate processes one after another (%.2f s) against"
          " two streams of 8 at once (%.2f s): %.2f; --jobs 2 reaches %.0f%% of it" %
          (s1, s2, s1 / s2, 100.0 * (w1 / w2) / (s1 / s2)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "app", "stewart-run"))
    ap.add_argument("--skip-long", action="store_true", help="skip the 60 s / 600 s memory check")
    ap.add_argument("--repeat", type=int, default=5,
                    help="repetitions of the single-run and sweep timings (the minimum is kept)")
    ap.add_argument("--fixed-cost-only", action="store_true",
                    help="only the fixed cost of a run (a sweep point's, a 1 ms process')")
    a = ap.parse_args()
    out_dir = tempfile.mkdtemp(prefix="stewart-bench-")
    if a.fixed_cost_only:
        fixed_cost(a, out_dir)
        return
    print(cvode_line(a.binary) + "\n")
    print("| experiment | samples | wall s | CPU s | samples/s (CPU) | file MiB | peak RSS MiB |")
    print("|---|---|---|---|---|---|---|")
    for name in ["step", "circle", "circle-noisy"]:
        out = os.path.join(out_dir, name + ".h5")
        wall, cpu, rss = timed_run(a.binary, [os.path.join(ROOT, "experiments", name + ".yaml"),
                                              "-o", out, "--force", "--quiet"])
        n = samples_in(out)
        print("| %s | %d | %.2f | %.2f | %.0f | %.2f | %.1f |" %
              (name, n, wall, cpu, n / cpu, os.path.getsize(out) / 2**20, rss))
    fixed_cost(a, out_dir)
    single_run(a, out_dir)
    sweep_scaling(a, out_dir)
    if not a.skip_long:
        rss = {}
        for duration in [60, 600]:
            out = os.path.join(out_dir, "long%d.h5" % duration)
            wall, cpu, rss[duration] = timed_run(
                a.binary, [os.path.join(ROOT, "experiments", "step.yaml"), "-o", out, "--force",
                           "--quiet", "--set", "duration=%d" % duration], small_pages=True)
            print("| step, %d s simulated | %d | %.1f | %.1f | %.0f | %.1f | %.1f |" %
                  (duration, samples_in(out), wall, cpu, samples_in(out) / cpu,
                   os.path.getsize(out) / 2**20, rss[duration]))
        ratio = rss[600] / rss[60]
        print("\npeak memory 600 s / 60 s, small pages: %.3f (%s: must be within 10%%)" %
              (ratio, "ok" if abs(ratio - 1) <= 0.10 else "FAIL"))
        if abs(ratio - 1) > 0.10:
            sys.exit(1)


if __name__ == "__main__":
    main()
