#!/usr/bin/python3
"""Monte Carlo of the multiple-hypothesis EKF over the seeds of a sweep
(experiments/sweeps/mh-consistency.yaml, 50 seeds of the paper's step):
mean NEES of the 12 motion states before the onset (metric mean_nees) of
every seed against the 95 % chi-square band of one draw of its dimension,
detection delays (median, largest) and false alarms, as a Markdown table.
With a second file (experiments/sweeps/mh-quiet.yaml: 60 s without force)
also the false alarms there.

With the trace dataset `nees` (every seed's motion-state NEES at each
stored sample), also the average NEES over the seeds against time with the
95 % band of that average (chi-square(12 M) / M quantiles, M seeds), into
FIGURE (default results/figures/mh_nees_time.png).

With --doc, the table and the lines after it are also written into
doc/results.md, between its `mh-consistency` markers (scripts/doc_tables.py).

Usage: mh_consistency.py SWEEP.h5 [QUIET.h5] [--figure FIGURE] [--doc]
"""
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_tables  # noqa: E402

# 2.5 % and 97.5 % quantiles of chi-square with 12 degrees of freedom.
BAND_12 = (4.4038, 23.3367)


def summary(path):
    with h5py.File(path, "r") as f:
        return f["summary"][()]


def average_band(m, dof=12, level=0.95):
    """2.5 % and 97.5 % quantiles of the average of m chi-square(dof) draws,
    chi-square(dof m) / m, by the Wilson-Hilferty cube-root normal
    approximation (relative error below 1e-3 at dof m >= 100)."""
    k = dof * m
    z = 1.959963984540054  # the normal's 97.5 % quantile (level 0.95)
    out = []
    for sign in (-1, 1):
        q = k * (1 - 2 / (9 * k) + sign * z * np.sqrt(2 / (9 * k))) ** 3
        out.append(q / m)
    return tuple(out)


def plot_nees_time(sweep, figure):
    with h5py.File(sweep, "r") as f:
        runs = [g for name in f if name != "summary" for g in f[name].values()
                if isinstance(g, h5py.Group) and "nees" in g]
        if not runs:
            return ""
        t = runs[0]["t"][()]
        nees = np.array([g["nees"][()] for g in runs])
    m = len(runs)
    mean = np.nanmean(nees, axis=0)
    lo, hi = average_band(m)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t, mean, lw=0.8, label="average NEES of the 12 motion states, %d seeds" % m)
    ax.axhspan(lo, hi, color="0.85", label="95 %% band of the average [%.2f, %.2f]" % (lo, hi))
    ax.axhline(12, color="k", lw=0.5)
    ax.set_yscale("log")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("NEES")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(figure) or ".", exist_ok=True)
    fig.savefig(figure, dpi=120)
    inside = np.mean((mean >= lo) & (mean <= hi))
    return ("average NEES against time (%d seeds): %.0f %% of the samples inside the 95 %% "
            "band [%.2f, %.2f]; median %.2f, largest %.1f at t = %.3f s" % (
                m, 100 * inside, lo, hi, np.nanmedian(mean), np.nanmax(mean),
                t[np.nanargmax(mean)]))


def main(sweep, quiet=None, figure="results/figures/mh_nees_time.png", doc=False):
    s = summary(sweep)
    nees = s["mean_nees"]
    delay = 1e3 * s["detection_delay"]
    inside = np.mean((nees > BAND_12[0]) & (nees < BAND_12[1]))
    lines = ["| seeds | mean NEES (motion, before onset): mean [min, max] | inside the 95%% band "
             "%s | detection delay median / largest (ms) | false alarms |" % (BAND_12,),
             "|---|---|---|---|---|",
             "| %d | %.2f [%.2f, %.2f] | %.0f %% | %.0f / %.0f | %d |" % (
                 len(s), nees.mean(), nees.min(), nees.max(), 100 * inside, np.median(delay),
                 delay.max(), np.nansum(s["false_alarms"]))]
    over_time = plot_nees_time(sweep, figure)
    if over_time:
        lines += ["", over_time + "."]
    if quiet:
        q = summary(quiet)
        kinds = [k.decode() if isinstance(k, bytes) else k for k in q["estimator.kind"]]
        mh = np.array([k == "mh-ekf" for k in kinds])
        lines += ["", "60 s without force, %d seeds of mh-ekf: %d false alarms in total, "
                  "mean NEES %.2f [%.2f, %.2f] (ekf: %.2f)." % (
                      mh.sum(), np.nansum(q["false_alarms"][mh]), q["mean_nees"][mh].mean(),
                      q["mean_nees"][mh].min(), q["mean_nees"][mh].max(),
                      q["mean_nees"][~mh].mean())]
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if over_time:
        print("figure: %s" % figure)
    if doc:
        doc_tables.write("doc/results.md", "mh-consistency", text)


if __name__ == "__main__":
    args = sys.argv[1:]
    fig = "results/figures/mh_nees_time.png"
    if "--figure" in args:
        i = args.index("--figure")
        fig = args[i + 1]
        del args[i:i + 2]
    doc = "--doc" in args
    if doc:
        args.remove("--doc")
    main(*args[:2], figure=fig, doc=doc)
