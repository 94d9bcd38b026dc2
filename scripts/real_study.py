#!/usr/bin/python3
"""The real-study targets (doc/model.md "The filter's beliefs about its
sensors", "Model error and abrupt changes"), on the force steps of
scripts/mh_scenarios.py (about 2 N to 10 N, other points, times and seeds):

  sensors     a 0.1 mm encoder (after the 10 µm noise) and 5 samples of delay,
              both believed: the mh-ekf's onset and release peaks <= 0.02 m,
              its steady force error <= 1.5 x the ekf's (same beliefs), its
              detection delay <= 30 ms for steps of 5 N and more (smaller
              ones are reported against the physical bound: the time for the
              legs to move one quantum, plus the delay);
  model error the design 3 % heavier, 10 % more inertia, both joint radii
              2 mm larger, the same sensors, a 5 ms actuator lag (believed),
              integral action, the mh-ekf estimating a bias force: its peaks
              <= 0.025 m and <= half the ekf's.

Without --quick also 60 s without force over 20 seeds with those sensors
(no false alarm), and 30 s without force under the model error (within
2 mm and 2 mrad of home after the first 3 s).

Usage: real_study.py [STEWART_RUN] [--quick]
Prints Markdown tables and exits 1 if a target is missed.
"""
import math
import os
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mh_scenarios import SCENARIOS, metrics, run  # noqa: E402

SENSORS = "sensors: {leg_length_resolution: 1.0e-4, delay: 5, point_std: %g}\n"
MODEL_ERROR = ("design: {mass: 1.545, inertia: [0.308, 0.308, 0.616], base_radius: 0.602, "
               "platform_radius: 0.402}\nactuator: {time_constant: 0.005}\n"
               "controller: {integral: true}\n")
BIAS = "bias: {process_std: 1.0e-5}"
RUNS = ("runs:\n  - {name: ekf, estimator: {kind: ekf}}\n"
        "  - {name: mh, estimator: {kind: mh-ekf%s}}\n")
QUANTUM, DELAY, DT = 1e-4, 5, 1e-3


def spec(name, force, point, on, off, duration, point_std, seed, model_error):
    return ("name: %s\nduration: %g\nseed: %d\n" % (name, duration, seed) + SENSORS % point_std +
            "force:\n  vector: %s\n  on: %g\n  off: %g\n  point: {path: fixed, position: %s}\n"
            % (force, on, off, point) + (MODEL_ERROR if model_error else "") +
            RUNS % ((", " + BIAS) if model_error else ""))


def quantum_time(force):
    """s: the time a push of |force| N takes to move the 1.5 kg platform by one
    quantum (1/2 a t^2 = q), plus the delay: no filter can see it sooner."""
    return math.sqrt(2 * QUANTUM / (np.linalg.norm(force) / 1.5)) + DELAY * DT


def steps(exe, tmp):
    ok = True
    print("| scenario | \\|f\\| (N) | sensors: peaks mh onset / release (m) | ekf (m) | steady force "
          "error mh / ekf (N) | detection mh (ms) [bound] | model error: peaks mh (m) | ekf (m) "
          "| ok |")
    print("|---|---|---|---|---|---|---|---|---|")
    for sc in SCENARIOS:
        out_s = os.path.join(tmp, sc[0] + "-sensors.h5")
        out_m = os.path.join(tmp, sc[0] + "-model.h5")
        run(exe, spec(*sc, model_error=False), out_s)
        run(exe, spec(*sc, model_error=True), out_m)
        s, m = metrics(out_s), metrics(out_m)
        big = np.linalg.norm(sc[1]) >= 5
        delay = s["mh"]["detection_delay"]
        bound = quantum_time(sc[1])
        peaks_s = max(s["mh"]["peak_z_onset"], s["mh"]["peak_z_release"])
        peaks_m = [m["mh"]["peak_z_onset"], m["mh"]["peak_z_release"]]
        peaks_e = [m["ekf"]["peak_z_onset"], m["ekf"]["peak_z_release"]]
        checks = [peaks_s <= 0.02,
                  s["mh"]["steady_force_error"] <= 1.5 * s["ekf"]["steady_force_error"],
                  delay <= 0.030 if big else True,
                  max(peaks_m) <= 0.025,
                  all(p <= 0.5 * e for p, e in zip(peaks_m, peaks_e))]
        ok = ok and all(checks)
        print("| %s | %.1f | %.4f / %.4f | %.4f / %.4f | %.4f / %.4f | %.0f [%.0f] | %.4f / %.4f "
              "| %.4f / %.4f | %s |" % (
                  sc[0], np.linalg.norm(sc[1]), s["mh"]["peak_z_onset"], s["mh"]["peak_z_release"],
                  s["ekf"]["peak_z_onset"], s["ekf"]["peak_z_release"],
                  s["mh"]["steady_force_error"], s["ekf"]["steady_force_error"], 1e3 * delay,
                  1e3 * bound, peaks_m[0], peaks_m[1], peaks_e[0], peaks_e[1],
                  "yes" if all(checks) else "NO"))
    return ok


def quiet(exe, tmp):
    out = os.path.join(tmp, "quiet.h5")
    run(exe, "name: quiet\nduration: 60.0\nestimator: {kind: mh-ekf}\n" + SENSORS % 1e-3 +
        "force: {vector: [0, 0, 0], on: 0.0, off: null}\noutput: {every: 100}\n"
        "sweep:\n  seed: {count: 20}\n", out)
    fa = metrics(out)["false_alarms"]
    print("\n60 s without force, 20 seeds, 0.1 mm encoder, 5 samples of delay: %d false alarms "
          "(per seed: %s; target 0)" % (int(np.nansum(fa)), " ".join("%d" % v for v in fa)))
    held = os.path.join(tmp, "held.h5")
    run(exe, "name: held\nduration: 30.0\n" + SENSORS % 1e-3 + MODEL_ERROR +
        "force: {vector: [0, 0, 0], on: 0.0, off: null}\n"
        "estimator: {kind: mh-ekf, %s}\n" % BIAS, held)
    with h5py.File(held) as f:
        g = f["held"]
        t, q, home = g["t"][()], g["q"][()], g["q_ref"][0]
        late = t >= 3.0
        position = np.linalg.norm(q[late, :3] - home[:3], axis=1).max()
        angle = np.abs(q[late, 3:] - home[3:]).max()
    print("30 s without force under the model error: after 3 s within %.2f mm and %.2f mrad of "
          "home (targets 2 mm, 2 mrad)" % (1e3 * position, 1e3 * angle))
    return int(np.nansum(fa)) == 0 and position <= 2e-3 and angle <= 2e-3


def main(argv):
    exe = next((a for a in argv if not a.startswith("--")), "build/app/stewart-run")
    tmp = tempfile.mkdtemp()
    ok = steps(exe, tmp)
    if "--quick" not in argv:
        ok = quiet(exe, tmp) and ok
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
