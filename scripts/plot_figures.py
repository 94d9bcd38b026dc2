#!/usr/bin/python3
"""Plots the paper's Figures 6-15 and writes its Table 1, from the HDF5 traces.

Usage: scripts/plot_figures.py RESULTS_DIR [--out DIR]
Reads RESULTS_DIR/{step,circle,circle-noisy,observability}.h5 (written by
scripts/reproduce), writes DIR/figNN_*.png (DIR defaults to
RESULTS_DIR/figures) and RESULTS_DIR/table1.md, and prints one line per file.
Runs under Debian's /usr/bin/python3 (h5py, matplotlib, numpy).
"""
import argparse
import math
import os
import re
import sys
import textwrap

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import h5py  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_results  # noqa: E402

DPI = 120
MAX_POINTS = 2500          # line plots are decimated to about this many samples
COLOURS = ["tab:blue", "tab:orange", "tab:green"]
TRUE = dict(ls="-", lw=1.5, zorder=3)
EST = dict(ls="--", lw=1.5, zorder=4)
LINE = dict(ls="-", lw=1.1, zorder=3)
MEAS = dict(ls="none", marker=".", ms=1.5, alpha=0.3, zorder=1, color="0.55")
TRUE_TOP = dict(TRUE, lw=1.2, zorder=5, color="k")   # truth over a noisy estimate
DATASETS = ["t", "q", "qdot", "x_hat", "y", "f", "r"]

# Component names (mathtext) of the 3-vectors plotted.
ANGLE = [r"\theta_x", r"\theta_y", r"\theta_z"]
VEL = [r"\dot x", r"\dot y", r"\dot z"]
OMEGA = [r"\omega_x", r"\omega_y", r"\omega_z"]
FORCE = ["f_x", "f_y", "f_z"]
POINT = ["r_x", "r_y", "r_z"]


def spec_text(spec, block, key):
    """The value text of `key:` anywhere inside the top-level `block:` of a
    resolved YAML spec, or None (plain text: PyYAML would read the keys on/off
    as booleans, and the spec's layout is fixed by the writer)."""
    m = re.search(r"^%s:[^\n]*\n((?:[ \t]+[^\n]*\n?)*)" % re.escape(block), spec, re.M)
    v = m and re.search(r"^[ \t]+%s:[ \t]*([^#\n]*?)[ \t]*$" % re.escape(key), m.group(1), re.M)
    return v.group(1) if v and v.group(1).lower() not in ("", "null", "~") else None


def spec_value(spec, block, key):
    """A scalar of the spec as float (.inf included), or None."""
    text = spec_text(spec, block, key)
    return None if text is None else float(text.lower().replace(".inf", "inf"))


def spec_vector(spec, block, key):
    """A flow list of the spec, as the text "(a, b, c)" with %g numbers."""
    text = spec_text(spec, block, key) or "[]"
    return "(%s)" % ", ".join("%g" % float(v) for v in text.strip("[]").split(","))


class Run:
    """One run group of a trace: its datasets, home pose, force interval."""

    def __init__(self, results, scenario, group):
        with h5py.File(os.path.join(results, scenario + ".h5"), "r") as f:
            g = f[group]
            for name in DATASETS:
                setattr(self, name, g[name][()])
            spec = g.attrs["spec"]
        spec = spec.decode() if isinstance(spec, bytes) else str(spec)
        home = spec_text(spec, "platform", "home").strip("[]").split(",")
        self.home = np.array([float(v) for v in home])
        self.steady_from = spec_value(spec, "metrics", "steady_from")
        on, off = spec_value(spec, "force", "on"), spec_value(spec, "force", "off")
        end = float(self.t[-1])
        self.force_on = None if on is None or on >= end else (
            on, end if off is None or math.isinf(off) else min(off, end))
        self.step = max(1, len(self.t) // MAX_POINTS)
        self.scenario = self.describe(spec)

    def describe(self, spec):
        """One line naming the force, its interval and its point."""
        if self.force_on is None:
            return "no external force"
        lo, hi = self.force_on
        when = "from %g s on" % lo if hi >= self.t[-1] else "%g–%g s" % (lo, hi)
        if spec_text(spec, "force", "path") == "circle":
            where = "its point on a %g m circle (%g s per turn)" % (
                spec_value(spec, "force", "radius"), spec_value(spec, "force", "period"))
        else:
            where = "at %s m" % spec_vector(spec, "force", "position")
        noise = spec_value(spec, "sensors", "point_std")
        return "force %s N %s, %s; point measured with σ = %g mm" % (
            spec_vector(spec, "force", "vector"), when, where, 1000 * noise)

    def est(self, first):
        """Three columns of the estimate x_hat from `first`."""
        return self.x_hat[:, first:first + 3]


def hat(names):
    """Estimate labels of component names."""
    return [r"\hat{%s}" % n for n in names]


def curve(values, names, style, colours=COLOURS):
    """Component curves: (N×k values, legend labels, line style, colours);
    a colour in the style overrides the component colours."""
    return values, ["$%s$" % n for n in names], style, colours


def pair(true, est, names):
    """True (solid) and estimated (dashed) curves of the same components."""
    return [curve(true, names, TRUE), curve(est, hat(names), EST)]


def error(est, true, names):
    """Estimation error, estimate minus truth, one curve per component."""
    return [curve(est - true, [r"\hat{%s}-%s" % (n, n) for n in names], LINE)]


def draw(ax, run, curves, ylabel, t_from=None):
    """Draws component curves (same colour per component) against time on a
    force-shaded, labelled axis; from t_from on when given."""
    i0 = 0 if t_from is None else int(np.searchsorted(run.t, t_from))
    for values, labels, style, colours in curves:
        step = 1 if style is MEAS else run.step
        t, v = run.t[i0::step], values[i0::step]
        for k, label in enumerate(labels):
            ax.plot(t, v[:, k], label=label, **dict(dict(color=colours[k]), **style))
    time_axis(ax, run, ylabel, run.t[i0])


def time_axis(ax, run, ylabel, t_start):
    """Time axis with the force-on interval shaded, labels and grid."""
    if run.force_on:
        lo, hi = run.force_on
        ax.axvspan(max(lo, t_start), hi, color="gold", alpha=0.18, lw=0, zorder=0,
                   label="force on (%g–%s s)" % (lo, "end" if hi >= run.t[-1] else "%g" % hi))
    ax.set_xlim(t_start, run.t[-1])
    ax.set_ylabel(ylabel)
    ax.grid(True, lw=0.4, alpha=0.6)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False,
              markerscale=6)


def figure(title, panels, zoom_run=None):
    """A figure of stacked panels [(run, curves, ylabel)], sharing the time axis,
    under a title (number, content, scenario); with zoom_run, a second column
    repeats each panel from its steady_from on."""
    ncols = 2 if zoom_run is not None and zoom_run.steady_from is not None else 1
    fig, axes = plt.subplots(len(panels), ncols, squeeze=False, sharex="col", layout="constrained",
                             figsize=(7 + 4.5 * (ncols - 1), 2.6 * len(panels) + 1))
    for row, (run, curves, ylabel) in enumerate(panels):
        draw(axes[row, 0], run, curves, ylabel)
        if ncols == 2:
            draw(axes[row, 1], run, curves, ylabel, t_from=run.steady_from)
            axes[row, 0].get_legend().remove()
    if ncols == 2:
        axes[0, 0].set_title("whole run", fontsize=10)
        axes[0, 1].set_title("from t = %g s (steady state)" % zoom_run.steady_from, fontsize=10)
    for ax in axes[-1]:
        ax.set_xlabel("time t (s)")
    number, content, scenario = title
    fig.suptitle("Figure %d — %s\n%s" % (number, content, textwrap.fill(
        scenario, int(12 * fig.get_figwidth()))), fontsize=11)
    return fig


def pose_panels(run):
    """Translations from home (m) and orientation angles (rad)."""
    d = run.q - run.home
    return [(run, [curve(d[:, :3], ["x", "y", "z - z_0"], LINE)], "translation from home (m)"),
            (run, [curve(d[:, 3:], ANGLE, LINE)], "angle (rad)")]


def velocity_error_panels(run):
    """ω̂ − ω (rad/s) and ṫ̂ − ṫ (m/s)."""
    return [(run, error(run.est(9), run.qdot[:, 3:], OMEGA), "angular velocity error (rad/s)"),
            (run, error(run.est(6), run.qdot[:, :3], VEL), "velocity error (m/s)")]


def clip_to(ax, reference, margin=0.15):
    """Limits the y axis to the range of `reference` (0.05-99.95 percentile,
    plus a margin); returns the limits."""
    lo, hi = np.percentile(reference, [0.05, 99.95])
    pad = margin * (hi - lo)
    ax.set_ylim(lo - pad, hi + pad)
    return lo - pad, hi + pad


def note_clipped(ax, run, values, names, limits):
    """Writes into the axis the extreme of each component cut off by limits."""
    lo, hi = limits
    notes = []
    for k, name in enumerate(names):
        v = values[:, k]
        i = int(np.argmax(np.maximum(v - hi, lo - v)))
        if v[i] > hi or v[i] < lo:
            notes.append("$%s$ = %.2f m at t = %.3f s" % (name, v[i], run.t[i]))
    if notes:
        ax.text(0.99, 0.03, "off scale: " + "; ".join(notes), transform=ax.transAxes,
                ha="right", va="bottom", fontsize=8,
                bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.9))


def noisy_point_figure(run, title):
    """Figure 13: force estimates, then per component the noisy point
    measurement under its estimate and truth."""
    panels = [(run, pair(run.f, run.est(12), FORCE), "force (N)")]
    for k in range(3):
        comp, colour = [POINT[k]], [COLOURS[k]]
        measured = r"%s\ \mathrm{measured}" % POINT[k]
        panels.append((run, [curve(run.y[:, 6 + k:7 + k], [measured], MEAS),
                             curve(run.est(15)[:, k:k + 1], hat(comp), EST, colour),
                             curve(run.r[:, k:k + 1], comp, TRUE_TOP)],
                       "point $%s$ (m)" % POINT[k]))
    fig = figure(title, panels)
    for k, ax in enumerate(fig.axes[1:4]):
        limits = clip_to(ax, np.concatenate([run.y[:, 6 + k], run.r[:, k]]))
        note_clipped(ax, run, run.est(15)[:, k:k + 1], hat([POINT[k]]), limits)
    return fig


def figures(results):
    """(file name, matplotlib figure) of Figures 6-15, one at a time."""
    nff = Run(results, "step", "without-feedforward")
    ff = Run(results, "step", "with-feedforward")
    circ = Run(results, "circle", "circle")
    noisy = Run(results, "circle-noisy", "circle-noisy")
    step_, circle_, noisy_ = ff.scenario, circ.scenario, noisy.scenario
    yield "fig06_positions_without_feedforward", figure(
        (6, "platform pose, without feedforward", nff.scenario), pose_panels(nff))
    yield "fig07_positions_with_feedforward", figure(
        (7, "platform pose, with feedforward", step_), pose_panels(ff))
    yield "fig08_forces_true_and_estimated", figure(
        (8, "true and estimated force, with feedforward", step_),
        [(ff, pair(ff.f, ff.est(12), FORCE), "force (N)")])
    yield "fig09_velocities_true_and_estimated", figure(
        (9, "true and estimated velocities, with feedforward", step_),
        [(ff, pair(ff.qdot[:, :3], ff.est(6), VEL), "velocity (m/s)"),
         (ff, pair(ff.qdot[:, 3:], ff.est(9), OMEGA), "angular velocity (rad/s)")])
    yield "fig10_varying_force_and_point", figure(
        (10, "varying point of application: true and estimated force and point", circle_),
        [(circ, pair(circ.f, circ.est(12), FORCE), "force (N)"),
         (circ, pair(circ.r, circ.est(15), POINT), "point of application (m)")])
    yield "fig11_position_following_error", figure(
        (11, "position and angle following error", circle_), pose_panels(circ), circ)
    yield "fig12_velocity_estimation_error", figure(
        (12, "velocity estimation error", circle_), velocity_error_panels(circ), circ)
    yield "fig13_noisy_point_and_estimates", noisy_point_figure(
        noisy, (13, "force estimate; noisy point measurement, its estimate and truth", noisy_))
    yield "fig14_position_following_error_noisy", figure(
        (14, "position and angle following error, noisy point", noisy_), pose_panels(noisy), noisy)
    yield "fig15_velocity_estimation_error_noisy", figure(
        (15, "velocity estimation error, noisy point", noisy_), velocity_error_panels(noisy), noisy)


def table1_markdown(results):
    """The paper's Table 1 (rank added by each block row) and its check."""
    got = paper_results.read_table1(results)
    paper = paper_results.TABLE1_PAPER
    rows = [(name, [case[k] for case in got]) for k, name in
            enumerate(["H(t)", "H(t)A(t)", "H(t)A(t)²"])]
    rows.append(("total", [sum(case) for case in got]))
    lines = ["# Table 1: rank added by each block row of the observability matrix", "",
             "| | %s |" % " | ".join(c.replace("r_x", "r<sub>x</sub>")
                                     for c in paper_results.TABLE1_CASES),
             "|---" * (len(got) + 1) + "|"]
    lines += ["| %s | %s |" % (name, " | ".join(str(v) for v in values)) for name, values in rows]
    match = got == paper
    lines += ["", "Columns: the force point r measured (observed), not measured (unobserved) or "
              "only its x component measured, with the force f zero or not. Each entry is the "
              "rank a block row adds to those above it (18 = fully observable)."]
    lines += ["", "Paper's values (H, HA, HA² per column): %s — this run %s." % (
        "; ".join("%d/%d/%d" % tuple(case) for case in paper),
        "matches them exactly" if match else "does NOT match them"), ""]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", metavar="RESULTS_DIR")
    parser.add_argument("--out", help="directory of the PNGs (default RESULTS_DIR/figures)")
    args = parser.parse_args()
    out = args.out or os.path.join(args.results, "figures")
    os.makedirs(out, exist_ok=True)
    for name, fig in figures(args.results):
        path = os.path.join(out, name + ".png")
        fig.savefig(path, dpi=DPI)
        plt.close(fig)
        print(path)
    path = os.path.join(args.results, "table1.md")
    with open(path, "w", encoding="utf-8") as f:
        f.write(table1_markdown(args.results))
    print(path)


if __name__ == "__main__":
    main()
