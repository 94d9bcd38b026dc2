#!/usr/bin/python3
"""Plots metrics of a sweep against its swept key, from the file's /summary.

Usage: scripts/plot_sweep.py SWEEP.h5 KEY METRIC [METRIC ...] -o OUT.png [--logx]
KEY is the swept dotted key (a /summary column); a list value (e.g. a pole
pair) is plotted by its first element. One panel per metric, labelled with
its unit from the `units` attribute of /summary. Failed points (status_ok
0, e.g. a run that diverged on purpose at a sweep's far end) are drawn as
red crosses at the top of each panel, as in scripts/plot_robustness.py.
"""
import argparse

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def summary_units(dataset):
    """Column name -> unit, from the `units` attribute of /summary (one per column)."""
    units = dataset.attrs.get("units")
    if units is None:
        raise SystemExit("plot_sweep.py: /summary has no units attribute (written by an older "
                         "stewart-run?)")
    units = units.decode() if isinstance(units, bytes) else units
    return dict(zip(dataset.dtype.names, units.split(", ")))


def first_number(value):
    """A /summary cell as a number: numeric columns as they are, a list's text by its first entry."""
    if not isinstance(value, (bytes, str)):
        return float(value)
    text = value.decode() if isinstance(value, bytes) else value
    return float(text.strip().strip("[]").split(",")[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("key")
    ap.add_argument("metrics", nargs="+")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--logx", action="store_true")
    a = ap.parse_args()
    with h5py.File(a.file) as f:
        summary = f["summary"][()]
        units = summary_units(f["summary"])
        name = f.attrs.get("spec_name", a.file)
    x = np.array([first_number(v) for v in summary[a.key]])
    ok = summary["status_ok"] == 1
    fig, axes = plt.subplots(len(a.metrics), 1, figsize=(6.5, 2.3 * len(a.metrics)), sharex=True,
                             squeeze=False)
    # A sweep of several runs (e.g. the filter told and not told about its
    # sensors) draws one line per run, as scripts/plot_robustness.py does.
    column = "base_run" if "base_run" in summary.dtype.names else None
    runs = ([r.decode() if isinstance(r, bytes) else str(r) for r in summary[column]]
            if column else [""] * len(x))
    names = list(dict.fromkeys(runs))
    for ax, metric in zip(axes[:, 0], a.metrics):
        y = summary[metric]
        for run in names:
            mine = np.array([r == run for r in runs]) & ok
            ax.plot(x[mine], y[mine], "o-", label=run if len(names) > 1 else None)
        if (~ok).any():  # a failed point is a result: a red cross at the panel's top
            drawn = ok & np.isfinite(y)
            top = y[drawn].max() if drawn.any() else 1.0
            ax.plot(x[~ok], np.full((~ok).sum(), top), "rx", ms=9, label="run failed")
        if len(names) > 1 or (~ok).any():
            ax.legend(fontsize=8)
        ax.set_ylabel("%s (%s)" % (metric, units[metric]))
        ax.grid(alpha=0.4)
        if a.logx:
            ax.set_xscale("log")
    axes[-1, 0].set_xlabel("%s (%s)" % (a.key + (", first pole" if "poles" in a.key else ""),
                                        units.get(a.key, "")))
    fig.suptitle("sweep %s: %d points%s" % (name if isinstance(name, str) else name.decode(),
                                           len(x), "" if ok.all() else
                                           " (%d failed, marked ×)" % (~ok).sum()))
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(a.out)


if __name__ == "__main__":
    main()
