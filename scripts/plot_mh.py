#!/usr/bin/python3
"""Figures and tables of the multiple-hypothesis EKF (doc/model.md "Multiple
hypotheses"), from the traces of experiments/mh-step.yaml and
experiments/fewer-sensors.yaml.

Usage: plot_mh.py RESULTS_DIR   (reads mh-step.h5, fewer-sensors.h5; writes
figures/mh_positions.png, figures/mh_force_and_mode.png,
figures/mh_fewer_sensors.png, prints Markdown tables of the headline
numbers and writes them into doc/results.md and README.md between their `mh`
markers, scripts/doc_tables.py)
"""
import os
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_tables  # noqa: E402

# run of experiments/mh-step.yaml (and fewer-sensors.yaml) -> its row's label
LABELS = {
    "ekf-xyz": "ekf, point [x, y, z] (the paper)",
    "mh-ekf-xyz": "mh-ekf, point [x, y, z]",
    "ekf-x": "ekf, point [x]",
    "mh-ekf-x": "mh-ekf, point [x]",
    "ekf-none": "ekf, no point sensor",
    "mh-ekf-none": "mh-ekf, no point sensor",
}


def load(path, run):
    with h5py.File(path, "r") as f:
        g = f[run]
        d = {k: g[k][()] for k in ("t", "q", "x_hat", "f") if k in g}
        d["mode"] = g["mode_probability"][()] if "mode_probability" in g else None
        d["metrics"] = {k: g["metrics"][k][()] for k in g["metrics"]}
    return d


def onset_release_peaks(d, t_switch):
    z = np.abs(d["q"][:, 2] - d["q"][0, 2])
    before = d["t"] < t_switch
    return z[before].max(), z[~before].max()


def main(out):
    step = os.path.join(out, "mh-step.h5")
    fewer = os.path.join(out, "fewer-sensors.h5")
    figs = os.path.join(out, "figures")
    os.makedirs(figs, exist_ok=True)
    runs = {r: load(step, r) for r in
            ("ekf-xyz", "mh-ekf-xyz", "ekf-x", "mh-ekf-x", "ekf-none", "mh-ekf-none")}

    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for name, style in (("ekf-xyz", "C0-"), ("mh-ekf-xyz", "C3-")):
        d = runs[name]
        axes[0].plot(d["t"], d["q"][:, 2] - d["q"][0, 2], style, label=name)
        axes[1].plot(d["t"], np.degrees(d["q"][:, 4]), style, label=name)
    axes[0].set_ylabel("z − z₀ (m)")
    axes[1].set_ylabel("θy (deg)")
    axes[1].set_xlabel("t (s)")
    axes[0].legend()
    axes[0].set_title("Paper's step with feedforward: ekf vs mh-ekf")
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "mh_positions.png"), dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    d, e = runs["mh-ekf-xyz"], runs["ekf-xyz"]
    for i, c in enumerate("xyz"):
        axes[0].plot(d["t"], d["f"][:, i], "k:", lw=1)
        axes[0].plot(e["t"], e["x_hat"][:, 12 + i], "C%d--" % i, lw=1, label="ekf f̂%s" % c)
        axes[0].plot(d["t"], d["x_hat"][:, 12 + i], "C%d-" % i, label="mh-ekf f̂%s" % c)
    axes[0].set_ylabel("force (N)")
    axes[0].legend(ncol=2, fontsize=8)
    axes[1].plot(d["t"], d["mode"][:, 1], "C3-", label="P(force)")
    axes[1].set_ylabel("probability")
    axes[1].set_xlabel("t (s)")
    axes[1].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "mh_force_and_mode.png"), dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for name, style in (("ekf-x", "C0-"), ("mh-ekf-x", "C3-"), ("mh-ekf-xyz", "C2:")):
        c = load(fewer, name)
        th = np.degrees(np.abs(c["q"][:, 3:6] - c["q"][0, 3:6]).max(axis=1))
        axes[0].plot(c["t"], th, style, label=name)
        axes[1].plot(c["t"], np.linalg.norm(c["x_hat"][:, 12:15] - c["f"], axis=1), style,
                     label=name)
    axes[0].set_ylabel("largest |θ − θ₀| (deg)")
    axes[1].set_ylabel("|f̂ − f| (N)")
    axes[1].set_yscale("log")
    axes[1].set_xlabel("t (s)")
    axes[0].legend()
    axes[0].set_title("Circle with the point measured on x only")
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "mh_fewer_sensors.png"), dpi=120)
    plt.close(fig)

    lines = ["| run | peak z onset (m) | peak z release (m) | peak angle (rad) | "
             "steady force error (N) | detection delay (ms) | false alarms |",
             "|---|---|---|---|---|---|---|"]
    for name, d in runs.items():
        m = d["metrics"]
        on, off = onset_release_peaks(d, 3.0)
        fa = "–" if np.isnan(m["false_alarms"]) else "%d" % m["false_alarms"]
        lines.append("| %s | %.4f | %.4f | %.4f | %.5f | %.0f | %s |" % (
            LABELS[name], on, off, m["peak_angle"], m["steady_force_error"],
            1e3 * m["detection_delay"], fa))
    step_table = "\n".join(lines) + "\n"
    circle = {name: load(fewer, name)["metrics"]["steady_angle_error"]
              for name in ("ekf-xyz", "mh-ekf-xyz", "ekf-x", "mh-ekf-x")}
    lines = ["| circle (steady angle error, rad) | point [x, y, z] | point [x] |",
             "|---|---|---|"]
    for kind in ("ekf", "mh-ekf"):
        lines.append("| %s | %.6f | %.6f |" % (kind, circle[kind + "-xyz"], circle[kind + "-x"]))
    circle_table = "\n".join(lines) + "\n"
    print(step_table + "\n" + circle_table, end="")
    doc_tables.write("doc/results.md", "mh", step_table + "\n" + circle_table)
    doc_tables.write("README.md", "mh", step_table)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results")
