#!/usr/bin/python3
"""Compares a reproduction's traces with the paper's reported figures.

Usage: scripts/compare_paper.py RESULTS_DIR
Reads RESULTS_DIR/{step,circle,circle-noisy,observability}.h5 (written by
scripts/reproduce) and prints: quantity | paper | this run | band | within band?
The bands and their reasons are in PAPER_FIGURES below; the paper's numbers
are read off its text (Apgar et al., sections 5.3, 6.2–6.4).
"""
import os
import sys

import h5py

# (quantity, paper's figure as text, getter, low, high, reason for the band)
PAPER_FIGURES = [
    ("step, no feedforward: peak z (m)", "≈ 0.75", ("step", "without-feedforward", "peak_z"),
     0.55, 0.80, "nonlinear at full force; the linear regime gives 0.739 (see README)"),
    ("step, no feedforward: peak θy (rad)", "≈ −0.4", ("step", "without-feedforward", "peak_theta_y"),
     -0.50, -0.35, "nonlinear at full force; the linear regime gives −0.396"),
    ("step, feedforward: peak z (m)", "≈ 0.1", ("step", "with-feedforward", "peak_z"),
     0.085, 0.115, "±15%: settling time and peak are tied (MODEL notes)"),
    ("step, feedforward: peak θy (rad)", "≈ −0.045", ("step", "with-feedforward", "peak_theta_y"),
     -0.052, -0.038, "±15%, as above"),
    ("improvement from feedforward (peak z)", "≈ 8×", "improvement", 6.0, 10.0,
     "at least 6× (issue), paper reads ≈ 8×"),
    ("force estimate settled after onset (s)", "≈ 0.15", ("step", "with-feedforward", "force_settle_time"),
     0.10, 0.30, "settling defined as within 10% for 0.2 s"),
    ("circle: angular following error (rad)", "≈ 0.005", ("circle", "circle", "steady_angle_error"),
     0.0, 0.005, "RMS over 4–10 s; the paper: varies around 0.005"),
    ("noisy circle: angular following error (rad)", "slightly worse", ("circle-noisy", "circle-noisy", "steady_angle_error"),
     0.0, 0.02, "the paper gives no number; bound 0.02"),
]
TABLE1_CASES = ["observed, f = 0", "observed, f ≠ 0", "unobserved, f = 0", "unobserved, f ≠ 0",
                "only r_x, f = 0", "only r_x, f ≠ 0"]
TABLE1_PAPER = [[9, 6, 3], [9, 6, 3], [6, 6, 3], [6, 6, 5], [7, 6, 3], [7, 6, 5]]


def metric(results, scenario, run, name):
    with h5py.File(os.path.join(results, scenario + ".h5")) as f:
        return float(f[run]["metrics"][name][()])


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    results = sys.argv[1]
    rows, failures = [], 0
    for quantity, paper, getter, lo, hi, reason in PAPER_FIGURES:
        if getter == "improvement":
            value = (metric(results, "step", "without-feedforward", "peak_z") /
                     metric(results, "step", "with-feedforward", "peak_z"))
        else:
            value = metric(results, *getter)
        ok = lo <= value <= hi
        failures += not ok
        rows.append((quantity, paper, "%.4g" % value, "%g … %g" % (lo, hi), "yes" if ok else "NO"))
    with h5py.File(os.path.join(results, "observability.h5")) as f:
        ranks = f["observability/analysis/observability_rank_added"][()]
    for c, name in enumerate(TABLE1_CASES):
        got = [int(ranks[k, c]) for k in range(3)]
        paper = TABLE1_PAPER[c]
        ok = got == paper
        failures += not ok
        rows.append(("Table 1, %s: rank added by H, HA, HA²" % name,
                     "%d, %d, %d (%d)" % (*paper, sum(paper)),
                     "%d, %d, %d (%d)" % (*got, sum(got)), "exact", "yes" if ok else "NO"))
    widths = [max(len(r[i]) for r in rows + [("quantity", "paper", "this run", "band", "within band?")])
              for i in range(5)]
    def line(r):
        return "| " + " | ".join(s.ljust(w) for s, w in zip(r, widths)) + " |"
    print(line(("quantity", "paper", "this run", "band", "within band?")))
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print(line(r))
    if failures:
        print("\n%d row(s) outside their band" % failures)
        sys.exit(1)


if __name__ == "__main__":
    main()
