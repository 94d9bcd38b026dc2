#!/usr/bin/python3
"""Plots the scenarios beyond the paper: several ramped pushes and tracking a
reference (doc/model.md "Force profiles, initial state, reference
trajectories"), from the HDF5 traces.

Usage: scripts/plot_scenarios.py RESULTS_DIR [--out DIR]
Reads RESULTS_DIR/{pushes,tracking}.h5 (written by scripts/reproduce), writes
DIR/pushes.png and DIR/tracking.png (DIR defaults to RESULTS_DIR/figures),
prints one line per file, and writes a table of the tracking runs' errors
into doc/results.md between its `tracking` markers (scripts/doc_tables.py). Runs under Debian's /usr/bin/python3 (h5py,
matplotlib, numpy).
"""
import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import h5py  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_tables  # noqa: E402

DPI = 120
COLOURS = ["tab:blue", "tab:orange", "tab:green"]


def read(path, run, names):
    with h5py.File(path, "r") as f:
        g = f[run]
        return {n: g[n][()] for n in names}


def pushes_figure(results):
    r = read(os.path.join(results, "pushes.h5"), "ekf", ["t", "q", "x_hat", "f", "r"])
    t = r["t"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for i, name in enumerate(["f_x", "f_y", "f_z"]):
        axes[0].plot(t, r["f"][:, i], color=COLOURS[i], lw=1.5, label="$%s$" % name)
        axes[0].plot(t, r["x_hat"][:, 12 + i], color=COLOURS[i], ls="--", lw=1.2,
                     label=r"$\hat %s$" % name)
    axes[0].set_ylabel("force (N)")
    axes[0].set_ylim(-3, 7)
    for i, name in enumerate(["r_x", "r_y", "r_z"]):
        axes[1].plot(t, r["r"][:, i], color=COLOURS[i], lw=1.5, label="$%s$" % name)
        axes[1].plot(t, r["x_hat"][:, 15 + i], color=COLOURS[i], ls="--", lw=1.2,
                     label=r"$\hat %s$" % name)
    axes[1].set_ylabel("point (m)")
    axes[1].set_ylim(-0.3, 0.3)
    home_z = r["q"][0, 2]
    axes[2].plot(t, 1e3 * (r["q"][:, 2] - home_z), color="k", lw=1.3, label=r"$z - z_0$")
    for i, name in enumerate([r"\theta_x", r"\theta_y", r"\theta_z"]):
        axes[2].plot(t, 1e3 * r["q"][:, 3 + i], color=COLOURS[i], lw=1.1,
                     label="$%s$ (mrad)" % name)
    axes[2].set_ylabel("position (mm), angle (mrad)")
    axes[2].set_xlabel("t (s)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(ncol=3, fontsize=8, loc="upper right")
    fig.suptitle("Three ramped pushes (experiments/pushes.yaml): true and estimated force "
                 "and point, and the platform's motion", fontsize=10)
    fig.tight_layout()
    return fig


def tracking_figure(results):
    path = os.path.join(results, "tracking.h5")
    runs = ["without-reference-feedforward", "with-reference-feedforward"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    for col, run in enumerate(runs):
        r = read(path, run, ["t", "q", "q_ref"])
        t = r["t"]
        for row, (axis, scale, unit, name) in enumerate(
                [(2, 1e3, "mm", "z"), (3, 1e3, "mrad", r"\theta_x")]):
            ax = axes[row][col]
            offset = 1.0 if axis == 2 else 0.0  # z about the home height
            ax.plot(t, scale * (r["q_ref"][:, axis] - offset), color="k", ls="--", lw=1.2,
                    label="${%s}_{ref}$" % name)
            ax.plot(t, scale * (r["q"][:, axis] - offset), color=COLOURS[row], lw=1.3,
                    label="$%s$" % name)
            ax.plot(t, scale * (r["q_ref"][:, axis] - r["q"][:, axis]), color="tab:red",
                    lw=1.0, label="${%s}_{ref} - %s$" % (name, name))
            ax.set_ylabel("%s (%s)" % ("$z - z_0$" if axis == 2 else "$%s$" % name, unit))
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="upper right", ncol=3)
            if row == 0:
                ax.set_title(run.replace("-", " "), fontsize=10)
            if row == 1:
                ax.set_xlabel("t (s)")
    fig.suptitle("Tracking a 0.5 Hz sinusoid in z and θx with the paper's force step at "
                 "2–4 s (experiments/tracking.yaml)", fontsize=10)
    fig.tight_layout()
    return fig


def tracking_table(results):
    """run | RMS tracking errors over the run and outside 2-6 s (the force step and
    its transient), from the traces of tracking.h5."""
    lines = ["| run | RMS position error (mm) | RMS angle error (mrad) | "
             "the same outside 2–6 s (mm, mrad) |", "|---|---|---|---|"]
    with h5py.File(os.path.join(results, "tracking.h5")) as f:
        for run in f["/"]:  # spec order
            g = f[run]
            t, e = g["t"][()], g["q"][()] - g["q_ref"][()]
            calm = (t < 2.0) | (t > 6.0)
            rms = lambda x: np.sqrt(np.mean(np.sum(x ** 2, axis=1)))  # noqa: E731
            lines.append("| %s | %.1f | %.1f | %.1f, %.1f |" % (
                run, 1e3 * g["metrics/rms_tracking_position_error"][()],
                1e3 * g["metrics/rms_tracking_angle_error"][()],
                1e3 * rms(e[calm, :3]), 1e3 * rms(e[calm, 3:])))
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results")
    parser.add_argument("--out")
    args = parser.parse_args()
    out = args.out or os.path.join(args.results, "figures")
    os.makedirs(out, exist_ok=True)
    for name, make in [("pushes.png", pushes_figure), ("tracking.png", tracking_figure)]:
        fig = make(args.results)
        path = os.path.join(out, name)
        fig.savefig(path, dpi=DPI)
        plt.close(fig)
        print(path)
    doc_tables.write("doc/results.md", "tracking", tracking_table(args.results))


if __name__ == "__main__":
    main()
