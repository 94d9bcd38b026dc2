#!/usr/bin/python3
"""The multiple-hypothesis EKF's targets (issue 13, doc/model.md "Multiple
hypotheses") on force steps that are not the paper's: different force
vectors (about 2 N to 10 N), points, onset and release times, point-sensor
noise and seeds. Per scenario ekf and mh-ekf with the point measured on every
axis, and mh-ekf with only r_x measured; then the circle (steady angle error)
and 60 s without force over 20 seeds (false alarms).

Usage: mh_scenarios.py [STEWART_RUN] [--quick] [--doc]
  --quick: the force steps only (no circle, no 60 s runs).
  --doc: also write what it prints into doc/results.md, between its
         `mh-scenarios` markers (scripts/doc_tables.py).
Prints a Markdown table and exits 1 if a target is missed.
"""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_tables  # noqa: E402

# name, force (N), point (m), on (s), off (s), duration (s), point_std (m), seed
SCENARIOS = [
    ("paper", [1, -0.5, 7], [0.1, 0, 0], 2.0, 4.0, 8.0, 1e-3, 0),
    ("tilted", [-3, 2, 4], [-0.2, 0.15, 0], 1.3, 3.1, 6.0, 1e-3, 1),
    ("small", [1.5, -1, 0.8], [0.05, -0.1, 0], 0.7, 2.2, 5.0, 3e-3, 7),
    ("large", [4, -3, 8.5], [-0.1, -0.2, 0], 2.5, 5.5, 8.0, 1e-3, 3),
    ("down", [-6, -5, -5], [0.2, 0.2, 0], 1.0, 4.0, 6.0, 5e-4, 11),
    ("short", [2, 6, 3], [0, -0.25, 0], 3.05, 3.6, 5.0, 2e-3, 5),
]

RUNS = """runs:
  - {name: ekf, estimator: {kind: ekf}}
  - {name: mh, estimator: {kind: mh-ekf}}
  - {name: mh-x, estimator: {kind: mh-ekf}, sensors: {point_axes: [x]}}
"""


def run(exe, text, out):
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(text)
        spec = f.name
    try:
        subprocess.run([exe, spec, "-o", out, "--force", "-q", "-j", "2"], check=True)
    finally:
        os.unlink(spec)


def metrics(path):
    with h5py.File(path, "r") as f:
        if "summary" in f:
            return f["summary"][()]
        return {run: {k: float(f[run]["metrics"][k][()]) for k in f[run]["metrics"]} for run in f}


def step_spec(name, force, point, on, off, duration, point_std, seed):
    return ("name: %s\nduration: %g\nseed: %d\nsensors: {point_std: %g}\n"
            "force:\n  vector: %s\n  on: %g\n  off: %g\n"
            "  point: {path: fixed, position: %s}\n%s") % (
                name, duration, seed, point_std, force, on, off, point, RUNS)


def main(argv):
    exe = next((a for a in argv if not a.startswith("--")), "build/app/stewart-run")
    quick = "--quick" in argv
    ok = True
    tmp = tempfile.mkdtemp()
    lines = []

    def say(line):
        print(line)
        lines.append(line)
    say("| scenario | \\|f\\| (N) | peak z ekf / mh (m) | peak angle ekf / mh (rad) | "
          "steady force error ekf / mh (N) | delay mh (ms) | false alarms | peak z, r_x only (m) | ok |")
    say("|---|---|---|---|---|---|---|---|---|")
    for sc in SCENARIOS:
        out = os.path.join(tmp, sc[0] + ".h5")
        run(exe, step_spec(*sc), out)
        m = metrics(out)
        e, h, x = m["ekf"], m["mh"], m["mh-x"]
        checks = [h["peak_z"] <= 0.02, h["peak_angle"] <= 0.25 * e["peak_angle"],
                  h["steady_force_error"] <= 1.1 * e["steady_force_error"],
                  h["detection_delay"] <= 0.030, h["false_alarms"] == 0,
                  x["false_alarms"] == 0, x["peak_z"] <= 0.03]
        ok = ok and all(checks)
        say("| %s | %.1f | %.4f / %.4f | %.4f / %.4f | %.4f / %.4f | %.0f | %d | %.4f | %s |" % (
            sc[0], np.linalg.norm(sc[1]), e["peak_z"], h["peak_z"], e["peak_angle"],
            h["peak_angle"], e["steady_force_error"], h["steady_force_error"],
            1e3 * h["detection_delay"], h["false_alarms"] + x["false_alarms"], x["peak_z"],
            "yes" if all(checks) else "NO"))
    if not quick:
        out = os.path.join(tmp, "circle.h5")
        run(exe, open(os.path.join(os.path.dirname(__file__), "..", "experiments",
                                   "fewer-sensors.yaml")).read(), out)
        m = metrics(out)
        ratio = m["mh-ekf-xyz"]["steady_angle_error"] / m["ekf-xyz"]["steady_angle_error"]
        ok = ok and ratio <= 1.2
        say("\ncircle: steady angle error mh-ekf / ekf = %.3f (target <= 1.2)" % ratio)
        out = os.path.join(tmp, "quiet.h5")
        run(exe, "name: quiet\nduration: 60.0\nestimator: {kind: mh-ekf}\n"
                 "force: {vector: [0, 0, 0], on: 0.0, off: null}\noutput: {every: 100}\n"
                 "sweep:\n  seed: {count: 20}\n", out)
        s = metrics(out)
        fa = int(np.nansum(s["false_alarms"]))
        ok = ok and fa == 0
        say("60 s without force, 20 seeds: %d false alarms (target 0)" % fa)
    if "--doc" in argv:
        doc_tables.write("doc/results.md", "mh-scenarios", "\n".join(lines) + "\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
