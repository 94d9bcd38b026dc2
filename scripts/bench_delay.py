#!/usr/bin/python3
"""The cost of a believed measurement delay (doc/model.md "The filter's
beliefs about its sensors"): the CPU time of whole stewart-run processes on
the paper's 8 s step with feedforward, interleaved, as ratios to the ekf's
run without delay measured in the same script run.

  ekf                the reference: the paper's EKF, no delay
  mh-ekf             the two-hypothesis filter, no delay
  mh-ekf delay 5     a 5-sample delay, believed (re-predicted to t_k)
  mh-ekf delay 200   the sensor-delay sweep's largest
  ekf delay 5        the EKF with the same delay

Target: mh-ekf delay 5 <= 2.5 x ekf. Usage: bench_delay.py [STEWART_RUN] [--reps N]
"""
import os
import resource
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_cli import cvode_line  # noqa: E402

VARIANTS = [
    ("ekf", []),
    ("mh-ekf", ["--set", "estimator.kind=mh-ekf"]),
    ("mh-ekf delay 5", ["--set", "estimator.kind=mh-ekf", "--set", "sensors.delay=5"]),
    ("mh-ekf delay 200", ["--set", "estimator.kind=mh-ekf", "--set", "sensors.delay=200"]),
    ("ekf delay 5", ["--set", "sensors.delay=5"]),
]


def cpu_seconds(command):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main(argv):
    exe = next((a for a in argv if not a.startswith("--") and not a.isdigit()),
               "build/app/stewart-run")
    reps = int(argv[argv.index("--reps") + 1]) if "--reps" in argv else 7
    spec = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "experiments",
                        "step.yaml")
    out = os.path.join(tempfile.mkdtemp(), "bench.h5")
    base = [exe, spec, "-o", out, "--force", "--quiet", "--jobs", "1",
            "--set", "runs.without-feedforward.duration=0.001"]
    print(cvode_line(exe) + "\n")
    times = {name: [] for name, _ in VARIANTS}
    for _ in range(reps):  # interleaved: a slow minute of the host hits every variant
        for name, extra in VARIANTS:
            times[name].append(cpu_seconds(base + extra))
    ekf = statistics.median(times["ekf"])
    print("| variant | CPU s (median of %d) | / ekf |" % reps)
    print("|---|---|---|")
    for name, _ in VARIANTS:
        t = statistics.median(times[name])
        print("| %s | %.3f | %.2f× |" % (name, t, t / ekf))
    ratio = statistics.median(times["mh-ekf delay 5"]) / ekf
    print("\nmh-ekf with a believed 5-sample delay / ekf without: %.2f× (target <= 2.5)" % ratio)
    return 0 if ratio <= 2.5 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
