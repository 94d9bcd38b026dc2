#!/usr/bin/python3
"""Integral action's target under a design-model error (doc/model.md
"Integral action"): the design 3 % heavier than the plant (design.mass 1.545
for 1.5 kg), 10 % more inertia, both joint radii 2 mm larger; a 12 s run of
the paper's step (force on 2 s to 4 s); ekf and mh-ekf, with and without
integral action (pole placement and LQI), the mh-ekf estimating the model
error's wrench as a bias force (estimator.bias). Steady errors over t >= 9 s
from the trace: position RMS |t - t_home| and angle RMS |theta|, targets
1e-3 m and 1e-3 rad with integral action.

Also prints, as a diagnosis, the mean filter bias q_hat - q over the same
window (integral action regulates q_hat, so the true pose ends up off by
minus that bias) and the same runs with the force applied at the origin.

Usage: integral_target.py [STEWART_RUN]
Prints a Markdown table and exits 1 if a target is missed.
"""
import os
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mh_scenarios import run  # noqa: E402  (a spec text through stewart-run, -j 2)

STEADY_FROM = 9.0  # s
TARGET_POSITION = 1e-3  # m
TARGET_ANGLE = 1e-3  # rad

SPEC = """name: integral-target
duration: 12
design: {mass: 1.545, inertia: [0.308, 0.308, 0.616], base_radius: 0.602, platform_radius: 0.402}
metrics: {steady_from: %g}
force: {point: {position: %s}}
runs:
  - {name: ekf, estimator: {kind: ekf}}
  - {name: ekf-integral, estimator: {kind: ekf}, controller: {integral: true}}
  - {name: ekf-lqi, estimator: {kind: ekf}, controller: {integral: true, kind: lqr}}
  - {name: mh-ekf, estimator: {kind: mh-ekf, bias: {process_std: 1.0e-5}}}
  - {name: mh-ekf-integral, estimator: {kind: mh-ekf, bias: {process_std: 1.0e-5}},
     controller: {integral: true}}
  - {name: mh-ekf-lqi, estimator: {kind: mh-ekf, bias: {process_std: 1.0e-5}},
     controller: {integral: true, kind: lqr}}
"""


def steady_errors(group, home):
    """RMS position and angle errors and the mean filter bias over t >= STEADY_FROM."""
    t = group["t"][()]
    q = group["q"][()]
    x_hat = group["x_hat"][()]
    late = t >= STEADY_FROM - 1e-9
    position = np.sqrt(np.mean(np.sum((q[late, :3] - home[:3]) ** 2, axis=1)))
    angle = np.sqrt(np.mean(np.sum((q[late, 3:6] - home[3:6]) ** 2, axis=1)))
    bias = np.mean(x_hat[late, :6] - q[late], axis=0)
    return position, angle, bias


def main(argv):
    exe = argv[0] if argv else "build/app/stewart-run"
    home = np.array([0, 0, 1.0, 0, 0, 0])  # the reference platform's home pose
    missed = []
    print("| force point | run | steady position error (mm) | steady angle error (mrad) "
          "| mean q̂ − q: z (mm), θy (mrad) | target |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as d:
        for point, is_target in (("[0.1, 0, 0]", True), ("[0, 0, 0]", False)):
            out = os.path.join(d, "t.h5")
            run(exe, SPEC % (STEADY_FROM, point), out)
            with h5py.File(out, "r") as f:
                for name in [k for k in f if k != "summary"]:
                    g = f[name]
                    if g.attrs["status"] != "ok":
                        missed.append("%s %s: %s" % (point, name, g.attrs["message"]))
                        continue
                    position, angle, bias = steady_errors(g, home)
                    integral = "integral" in name or "lqi" in name
                    met = position <= TARGET_POSITION and angle <= TARGET_ANGLE
                    verdict = ("met" if met else "missed") if integral and is_target else "—"
                    if integral and is_target and not met:
                        missed.append("%s: %.3g m, %.3g rad" % (name, position, angle))
                    print("| %s | %s | %.3f | %.3f | %.2f, %.2f | %s |" % (
                        point, name, 1e3 * position, 1e3 * angle, 1e3 * bias[2], 1e3 * bias[4],
                        verdict))
    for m in missed:
        print("missed: " + m, file=sys.stderr)
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
