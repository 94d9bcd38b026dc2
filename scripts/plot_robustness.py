#!/usr/bin/python3
"""The robustness sweeps in one figure: feedforward peak and steady error
against each parameter (mass error, encoder resolution, delay, actuator lag).

Usage: scripts/plot_robustness.py DIR -o OUT.png
DIR holds mass-error.h5, encoder-resolution.h5, sensor-delay.h5 and
actuator-lag.h5 (scripts/sweeps). A sweep of several runs (the filter told
and not told about its sensors) draws one line per run. Failed runs are
drawn as red crosses at the top of each panel. The same numbers, one table
per sweep (a row per swept value, a column pair per run), are printed and
written into doc/results.md between its `robustness` markers
(scripts/doc_tables.py).
"""
import argparse
import os
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_tables  # noqa: E402

SWEEPS = [  # file, key, x label, x transform, log x
    ("mass-error", "design.mass", "design mass error (%)", lambda m: (m / 1.5 - 1) * 100, False),
    ("encoder-resolution", "sensors.leg_length_resolution", "encoder resolution (m)",
     lambda x: x, True),
    ("sensor-delay", "sensors.delay", "measurement delay (ms = samples)", lambda x: x, True),
    ("actuator-lag", "actuator.time_constant", "actuator time constant (s)", lambda x: x, True),
]
METRICS = [("peak_z", "peak |z − z₀| (m)"), ("steady_angle_error", "steady angle error (rad)")]
VALUE_FORMAT = {"mass-error": "{:.0f}", "encoder-resolution": "{:g}", "sensor-delay": "{:.0f}",
                "actuator-lag": "{:g}"}


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def sweep_table(f, s, name, label, x, runs, names):
    """One Markdown table of a sweep: swept value | peak z and steady angle of each run,
    or the quantity that stopped a failed point."""
    header = [label] + ["%s, %s" % (short, run) if len(names) > 1 else short
                        for run in names for short in ("peak z (m)", "steady angle (rad)")]
    rows = {}
    for k, run in enumerate(runs):
        value = VALUE_FORMAT[name].format(x[k])
        cells = rows.setdefault(value, {})
        if s["status_ok"][k] == 1:
            cells[run] = ["%.3g" % s["peak_z"][k], "%.3g" % s["steady_angle_error"][k]]
        else:
            cells[run] = ["failed (%s)" % text(f[text(s["run"][k])].attrs["status_quantity"]), "–"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for value, cells in rows.items():
        lines.append("| " + " | ".join([value] + [c for run in names
                                                 for c in cells.get(run, ["", ""])]) + " |")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("-o", "--out", required=True)
    a = ap.parse_args()
    fig, axes = plt.subplots(len(METRICS), len(SWEEPS), figsize=(13, 5.5), squeeze=False)
    tables = []
    for j, (name, key, label, transform, logx) in enumerate(SWEEPS):
        with h5py.File(os.path.join(a.dir, name + ".h5")) as f:
            s = f["summary"][()]
            x = transform(np.array([float(v) for v in s[key]]))
            column = "base_run" if "base_run" in s.dtype.names else "run"  # the point's run
            runs = [text(r) for r in s[column]]
            names = list(dict.fromkeys(runs))
            tables.append("`experiments/sweeps/%s.yaml`:\n\n" % name +
                          sweep_table(f, s, name, label, x, runs, names))
        if logx:
            x = np.where(x > 0, x, np.nan)  # 0 (ideal) cannot sit on a log axis
        ok = s["status_ok"] == 1
        for i, (metric, ylabel) in enumerate(METRICS):
            ax = axes[i, j]
            for name in names:
                mine = np.array([r == name for r in runs]) & ok
                ax.plot(x[mine], s[metric][mine], "o-",
                        label=("filter " + name.replace("-", " ")) if len(names) > 1 else None)
            if (~ok).any():
                top = np.nanmax(s[metric][ok]) if ok.any() else 1.0
                ax.plot(x[~ok], np.full((~ok).sum(), top), "rx", ms=9, label="run failed")
            if len(names) > 1 or (~ok).any():
                ax.legend(fontsize=8)
            ax.set_yscale("log")
            if logx:
                ax.set_xscale("log")
            ax.grid(alpha=0.4)
            if j == 0:
                ax.set_ylabel(ylabel)
            if i == len(METRICS) - 1:
                ax.set_xlabel(label)
    fig.suptitle("Step with feedforward under model error, real encoders and actuators")
    fig.tight_layout()
    fig.savefig(a.out, dpi=100)
    table = "\n".join(tables)
    print(table, end="")
    doc_tables.write("doc/results.md", "robustness", table)
    print(a.out)


if __name__ == "__main__":
    main()
