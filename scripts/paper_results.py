"""Shared by the reproduction scripts and the regression test: the paper's
scenarios, its reported figures with the bands we hold them to, Table 1, and
how to run the scenarios through stewart-run and read their metrics back.

Import with scripts/ on sys.path; runs under Debian's /usr/bin/python3.
"""
import os
import subprocess

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_scenario_list(path=os.path.join(ROOT, "experiments", "paper-scenarios.txt")):
    """The paper's scenarios, experiments/<name>.yaml each, from their one list."""
    with open(path) as f:
        names = [line.split("#", 1)[0].strip() for line in f]
    return [n for n in names if n]


# spec names (experiments/<name>.yaml), in the list's order
SCENARIOS = read_scenario_list()
METRICS = ["peak_z", "peak_theta_y", "peak_angle", "rms_position_error", "rms_angle_error",
           "force_settle_time", "rms_force_error", "rms_angular_velocity_error", "mean_nees",
           "steady_angle_error"]

# The paper's reported figures (Apgar et al., sections 6.2-6.4), each with the
# band we hold the reproduction to and the reason for its width:
# (quantity, paper's figure, (scenario, run, metric) or "improvement", low, high, reason)
PAPER_FIGURES = [
    ("step, no feedforward: peak z (m)", "≈ 0.75", ("step", "without-feedforward", "peak_z"),
     0.55, 0.80, "a linear-regime figure (0.739 m); the full force is nonlinear, see doc/results.md"),
    ("step, no feedforward: peak θy (rad)", "≈ −0.4",
     ("step", "without-feedforward", "peak_theta_y"),
     -0.50, -0.35, "a linear-regime figure (−0.396 rad); nonlinear at full force"),
    ("step, feedforward: peak z (m)", "≈ 0.1", ("step", "with-feedforward", "peak_z"),
     0.085, 0.115, "±15%: the settling time and the peak are tied by the force tuning"),
    ("step, feedforward: peak θy (rad)", "≈ −0.045", ("step", "with-feedforward", "peak_theta_y"),
     -0.052, -0.038, "±15%, as above"),
    ("improvement from feedforward (peak z)", "≈ 8×", "improvement", 6.0, 10.0,
     "at least 6×; the paper reads ≈ 8× off its plots"),
    ("force estimate settled after onset (s)", "≈ 0.15",
     ("step", "with-feedforward", "force_settle_time"),
     0.10, 0.30, "settled: within 10% and staying so for 0.2 s; the paper says 'close'"),
    ("circle: angular following error (rad)", "≈ 0.005", ("circle", "circle", "steady_angle_error"),
     0.0, 0.005, "RMS over 4–10 s; the paper: 'varies around 0.005'"),
    ("noisy circle: angular following error (rad)", "slightly worse",
     ("circle-noisy", "circle-noisy", "steady_angle_error"),
     0.0, 0.02, "the paper gives no number; an order of magnitude above the clean circle"),
]

# Table 1: rank added by H, HA, HA² for each case (columns of
# /observability/analysis/observability_rank_added).
TABLE1_CASES = ["observed, f = 0", "observed, f ≠ 0", "unobserved, f = 0", "unobserved, f ≠ 0",
                "only r_x, f = 0", "only r_x, f ≠ 0"]
TABLE1_PAPER = [[9, 6, 3], [9, 6, 3], [6, 6, 3], [6, 6, 5], [7, 6, 3], [7, 6, 5]]


def run_scenarios(binary, out_dir, extra_args=(), quiet=True):
    """Runs every scenario and the observability analysis into out_dir."""
    os.makedirs(out_dir, exist_ok=True)
    q = ["--quiet"] if quiet else []
    for name in SCENARIOS:
        subprocess.run([binary, os.path.join(ROOT, "experiments", name + ".yaml"), "-o",
                        os.path.join(out_dir, name + ".h5"), "--force", *q, *extra_args],
                       check=True)
    subprocess.run([binary, "analyze", os.path.join(ROOT, "experiments", "observability.yaml"),
                    "-o", os.path.join(out_dir, "observability.h5"), "--force", *extra_args],
                   check=True, stdout=subprocess.DEVNULL)


def read_metrics(out_dir):
    """{scenario: {run: {metric: value}}} from the traces in out_dir."""
    result = {}
    for name in SCENARIOS:
        with h5py.File(os.path.join(out_dir, name + ".h5")) as f:
            runs = [r for r in f if isinstance(f[r], h5py.Group) and "metrics" in f[r]]
            result[name] = {run: {m: float(f[run]["metrics"][m][()]) for m in METRICS}
                            for run in runs}
    return result


def read_table1(out_dir):
    """Rank added by H, HA, HA² per case, as lists (TABLE1_CASES order)."""
    with h5py.File(os.path.join(out_dir, "observability.h5")) as f:
        ranks = f["observability/analysis/observability_rank_added"][()]
    return [[int(ranks[k, c]) for k in range(3)] for c in range(len(TABLE1_CASES))]


def paper_rows(metrics, table1):
    """(quantity, paper, this run, band, ok) for every reported figure and Table 1."""
    rows = []
    for quantity, paper, getter, lo, hi, _reason in PAPER_FIGURES:
        if getter == "improvement":
            value = (metrics["step"]["without-feedforward"]["peak_z"] /
                     metrics["step"]["with-feedforward"]["peak_z"])
        else:
            scenario, run, metric = getter
            value = metrics[scenario][run][metric]
        rows.append((quantity, paper, "%.4g" % value, "%g … %g" % (lo, hi), lo <= value <= hi))
    for name, paper, got in zip(TABLE1_CASES, TABLE1_PAPER, table1):
        rows.append(("Table 1, %s: rank added by H, HA, HA²" % name,
                     "%d, %d, %d (%d)" % (*paper, sum(paper)),
                     "%d, %d, %d (%d)" % (*got, sum(got)), "exact", got == paper))
    return rows
