#!/usr/bin/python3
"""Times the Python module against the CLI (issue targets in doc/python.md
and doc/benchmarks.md "The Python module"):

1. stewart.run_all(exp, jobs=1) against `stewart-run SPEC -j1` on the same
   spec (CPU time; the CLI's includes writing its HDF5 file);
2. the cost a sample of a Python controller adds over the built-in one: a
   trivial controller (returns u0, the hover forces, on a run without a
   push, so that the plant barely moves either way) and the built-in law
   re-implemented in Python (the same motion as the built-in controller);
3. run_all(jobs=2) against jobs=1 on a sweep (wall time);
4. the fixed cost of a point: the CPU time of a 1 ms (2-sample) run and of a
   0.1 s (101-sample) run in Python, and the CLI's 1 ms run.

Usage: PYTHONPATH=build/python scripts/bench_python.py [--binary build/app/stewart-run]
                                                      [--repeat 5]
Prints Markdown. A benchmark, not a test: figures are only comparable within
one run on one machine (take the best of --repeat, on an idle machine).
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import stewart

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STEP = os.path.join(ROOT, "experiments", "step.yaml")


def cli_cpu(binary, args):
    """CPU seconds (user + sys) of one stewart-run process."""
    proc = subprocess.Popen([binary] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    err = proc.stderr.read().decode()
    proc.stderr.close()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit("bench_python: stewart-run %s failed: %s" % (" ".join(args), err.strip()))
    return usage.ru_utime + usage.ru_stime


def best(repeat, f, clock=time.process_time):
    """The least time of `repeat` calls of f: CPU time (this thread's and
    the module's own threads'), or wall time with clock=time.perf_counter."""
    times = []
    for _ in range(repeat):
        t0 = clock()
        f()
        times.append(clock() - t0)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "app", "stewart-run"))
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    r = args.repeat
    tmp = tempfile.mkdtemp(prefix="bench-python-")
    out = os.path.join(tmp, "cli.h5")

    # 1. The same spec, both ways.
    exp = stewart.load(STEP)
    py = best(r, lambda: stewart.run_all(exp, jobs=1))
    cli = min(cli_cpu(args.binary, [STEP, "-o", out, "--force", "--quiet", "-j1"])
              for _ in range(r))
    samples = sum(len(res.t) for res in stewart.run_all(exp, jobs=1).values())
    print("| measurement | figure |")
    print("|---|---|")
    print(f"| experiments/step.yaml ({samples} samples), CPU: stewart.run_all(jobs=1) | "
          f"{py * 1e3:.1f} ms |")
    print(f"| the same, `stewart-run -j1` (HDF5 file written) | {cli * 1e3:.1f} ms |")
    print(f"| ratio Python / CLI | {py / cli:.3f} |")

    # 2. A Python controller's cost a sample.
    quiet = stewart.load(STEP, set={"duration": 2.0, "force.on": 100.0, "force.off": 101.0})
    name = "with-feedforward"
    n = len(stewart.run(quiet, name).t)

    def builtin():
        stewart.ClosedLoop(quiet, name).run()

    def trivial():
        loop = stewart.ClosedLoop(quiet, name, controller=lambda t, x, c: u0)
        loop.run()

    u0 = stewart.ClosedLoop(quiet, name).u0

    def law_run(e):
        holder = {}

        def law(t, x_hat, chi_ref):
            lp = holder["loop"]
            return lp.u0 + lp.K @ (x_hat[:12] - chi_ref) + lp.feedforward(x_hat)

        loop = stewart.ClosedLoop(e, name, controller=law)
        holder["loop"] = loop
        loop.run()

    t_builtin = best(r, builtin)
    t_trivial = best(r, trivial)
    t_law = best(r, lambda: law_run(quiet))
    print(f"| 2 s without a push ({n} samples), CPU: built-in controller | "
          f"{t_builtin * 1e3:.1f} ms |")
    print(f"| the same, a trivial Python controller (returns u0): added a sample | "
          f"{(t_trivial - t_builtin) / n * 1e6:.2f} µs |")
    print(f"| the same, the pole placement in Python (u0 + K δχ + feedforward): added a sample | "
          f"{(t_law - t_builtin) / n * 1e6:.2f} µs |")

    # 3. Threads.
    sweep = stewart.load(STEP, set={"duration": 1.0, "sweep": {"seed": {"count": 8}}})
    w1 = best(r, lambda: stewart.run_all(sweep, jobs=1), time.perf_counter)
    w2 = best(r, lambda: stewart.run_all(sweep, jobs=2), time.perf_counter)
    print(f"| 16 points of 1 s, wall: run_all(jobs=1) / run_all(jobs=2) | "
          f"{w1 * 1e3:.0f} ms / {w2 * 1e3:.0f} ms = {w1 / w2:.2f}× (cores: {os.cpu_count()}) |")

    # 4. The fixed cost of a point.
    one = stewart.load(STEP, set={"duration": 0.001})  # t_0 and t_1
    tenth = stewart.load(STEP, set={"duration": 0.1})
    k = 200
    t_one = best(r, lambda: [stewart.run(one, name) for _ in range(k)]) / k
    t_tenth = best(r, lambda: [stewart.run(tenth, name) for _ in range(k)]) / k
    t_cli_one = min(cli_cpu(args.binary, [STEP, "--set", "duration=0.001", "-o", out, "--force",
                                          "--quiet", "-j1"]) for _ in range(r))
    print(f"| a 1 ms run (2 samples) in Python: the fixed cost of a point, CPU | {t_one * 1e3:.3f} ms |")
    print(f"| a 0.1 s point (101 samples) in Python, CPU | {t_tenth * 1e3:.3f} ms |")
    print(f"| a 1 ms `stewart-run` (two runs of 2 samples, HDF5 file), CPU | {t_cli_one * 1e3:.1f} ms |")
    np.testing.assert_equal(len(stewart.run(one, name).t), 2)


if __name__ == "__main__":
    main()
