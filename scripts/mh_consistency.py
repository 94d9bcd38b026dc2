#!/usr/bin/python3
"""Monte Carlo of the multiple-hypothesis EKF over the seeds of a sweep
(experiments/sweeps/mh-consistency.yaml, 50 seeds of the paper's step):
mean NEES of the 12 motion states before the onset (metric mean_nees) of
every seed against the 95 % chi-square band of one draw of its dimension,
detection delays (median, largest) and false alarms, as a Markdown table.
With a second file (experiments/sweeps/mh-quiet.yaml: 60 s without force)
also the false alarms there.

Usage: mh_consistency.py SWEEP.h5 [QUIET.h5]
"""
import sys

import h5py
import numpy as np

# 2.5 % and 97.5 % quantiles of chi-square with 12 degrees of freedom.
BAND_12 = (4.4038, 23.3367)


def summary(path):
    with h5py.File(path, "r") as f:
        return f["summary"][()]


def main(sweep, quiet=None):
    s = summary(sweep)
    nees = s["mean_nees"]
    delay = 1e3 * s["detection_delay"]
    print("| seeds | mean NEES (motion, before onset): mean [min, max] | inside the 95%% band "
          "%s | detection delay median / largest (ms) | false alarms |" % (BAND_12,))
    print("|---|---|---|---|---|")
    inside = np.mean((nees > BAND_12[0]) & (nees < BAND_12[1]))
    print("| %d | %.2f [%.2f, %.2f] | %.0f %% | %.0f / %.0f | %d |" % (
        len(s), nees.mean(), nees.min(), nees.max(), 100 * inside, np.median(delay),
        delay.max(), np.nansum(s["false_alarms"])))
    if quiet:
        q = summary(quiet)
        kinds = [k.decode() if isinstance(k, bytes) else k for k in q["estimator.kind"]]
        mh = np.array([k == "mh-ekf" for k in kinds])
        print()
        print("60 s without force, %d seeds of mh-ekf: %d false alarms in total, "
              "mean NEES %.2f [%.2f, %.2f] (ekf: %.2f)" % (
                  mh.sum(), np.nansum(q["false_alarms"][mh]), q["mean_nees"][mh].mean(),
                  q["mean_nees"][mh].min(), q["mean_nees"][mh].max(),
                  q["mean_nees"][~mh].mean()))


if __name__ == "__main__":
    main(*sys.argv[1:3])
