#!/usr/bin/python3
"""The realistic experiment (experiments/realistic.yaml): a figure and a table.

Usage: scripts/plot_realistic.py RESULTS_DIR
Reads RESULTS_DIR/realistic.h5 and writes RESULTS_DIR/figures/realistic.png
(height, tilt and force estimate of each run) and RESULTS_DIR/realistic.md
(its headline metrics), and writes that table into doc/results.md between its
`realistic` markers (scripts/doc_tables.py).
"""
import argparse
import math
import os
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_tables  # noqa: E402

COLUMNS = [  # metric, header, format
    ("peak_z_onset", "peak z onset (m)", "{:.4f}"),
    ("peak_z_release", "peak z release (m)", "{:.4f}"),
    ("steady_position_error", "steady position (m)", "{:.2e}"),
    ("steady_angle_error", "steady angle (rad)", "{:.2e}"),
    ("steady_force_error", "steady force error (N)", "{:.3f}"),
    ("mode_switches", "hypothesis changes", "{:.0f}"),
    ("nis_above_999", "NIS > χ² 99.9 %", "{:.1%}"),
]


def fmt(value, pattern):
    return "n/a" if value is None or (isinstance(value, float) and math.isnan(value)) \
        else pattern.format(value)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    a = ap.parse_args()
    path = os.path.join(a.results, "realistic.h5")
    figures = os.path.join(a.results, "figures")
    os.makedirs(figures, exist_ok=True)
    fig, axes = plt.subplots(3, 1, figsize=(10, 8.5), sharex=True)
    rows = []
    with h5py.File(path) as f:
        for name in f:
            g = f[name]
            if "t" not in g:
                continue
            t, q, x, force = g["t"][()], g["q"][()], g["x_hat"][()], g["f"][()]
            home = g["q_ref"][0]  # the pose the controller holds: the design's home
            axes[0].plot(t, q[:, 2] - home[2], lw=0.9, label=name)
            axes[1].plot(t, q[:, 4] - home[4], lw=0.9, label=name)
            axes[2].plot(t, x[:, 14], lw=0.9, label=name)
            m = g["metrics"]
            status = g.attrs["status"]
            status = status.decode() if isinstance(status, bytes) else status
            rows.append([name, status] + [fmt(float(m[k][()]), p) for k, _, p in COLUMNS])
        axes[2].plot(t, force[:, 2], "k--", lw=0.8, label="true f_z")
    axes[0].set_ylabel("z − z₀ (m)")
    axes[1].set_ylabel("θy (rad)")
    axes[2].set_ylabel("estimated f_z (N)")
    axes[2].set_xlabel("t (s)")
    for ax in axes:
        ax.grid(alpha=0.4)
    axes[0].legend(fontsize=8, ncol=2)
    fig.suptitle("The paper's step on a mismatched platform: 0.1 mm encoders, 2 ms delay, "
                 "5 ms actuator lag")
    fig.tight_layout()
    fig.savefig(os.path.join(figures, "realistic.png"), dpi=90)
    header = ["run", "status"] + [h for _, h, _ in COLUMNS]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    table = "\n".join(lines) + "\n"
    with open(os.path.join(a.results, "realistic.md"), "w") as out:
        out.write(table)
    doc_tables.write("doc/results.md", "realistic", table)
    print(table, end="")


if __name__ == "__main__":
    main()
