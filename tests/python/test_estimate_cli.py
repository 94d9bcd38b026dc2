"""stewart-run estimate: the filter of a run replayed on a recording (an
HDF5 trace group, a CSV, the export's CSV) into a trace of the filter."""
import subprocess

import h5py
import numpy as np
import pytest

import stewart
from conftest import EXPERIMENTS, ROOT, cli_trace, run_cli

NAME = "with-feedforward"
FILTER_DATASETS = {"t", "x_hat", "P_diag", "y", "u", "nis"}


@pytest.fixture
def trace(tmp_path, short_step):
    return cli_trace(tmp_path, EXPERIMENTS / "step.yaml", short_step)


def datasets(path, group):
    with h5py.File(path, "r") as f:
        g = f[group]
        return {k: g[k][()] for k in g if isinstance(g[k], h5py.Dataset)}, dict(g.attrs)


def assert_replays(out, trace, group=NAME):
    got, attrs = datasets(out, group)
    want, _ = datasets(trace, group)
    assert FILTER_DATASETS <= set(got) and not {"q", "qdot", "f", "r", "nees"} & set(got)
    for name in got:
        assert np.array_equal(got[name], want[name], equal_nan=True), name
    assert attrs["status"] in ("ok", b"ok")


def test_replay_of_a_trace_is_exact(tmp_path, trace):
    out = tmp_path / "est.h5"
    proc = run_cli("estimate", EXPERIMENTS / "step.yaml", "--run", NAME, "--measurements", trace,
                   "-o", out)
    assert proc.stdout.startswith(f"wrote {out}")
    assert_replays(out, trace)


def test_export_then_estimate_round_trips(tmp_path, trace):
    run_cli("export", trace, "--run", NAME, "--csv", tmp_path / "csv")
    out = tmp_path / "est.h5"
    run_cli("estimate", EXPERIMENTS / "step.yaml", "--run", NAME, "--measurements",
            tmp_path / "csv" / f"{NAME}.csv", "-o", out, "--quiet")
    assert_replays(out, trace)
    # The filter trace exports, and plots, in turn.
    run_cli("export", out, "--csv", tmp_path / "csv2")
    plot = subprocess.run(["/usr/bin/python3", ROOT / "scripts" / "plot_run", out, "-o",
                           tmp_path / "est.png"], capture_output=True, text=True)
    assert plot.returncode == 0, plot.stderr
    assert (tmp_path / "est.png").stat().st_size > 0


def write_csv(path, t, y, u, header=None):
    header = header or ",".join(["t"] + [f"l{i}" for i in range(1, 7)] + ["rx", "ry", "rz"] +
                                [f"u{i}" for i in range(1, 7)])
    rows = np.column_stack([t, y, u])
    with open(path, "w") as f:
        f.write(header + "\n")
        for row in rows:
            f.write(",".join("" if np.isnan(v) else repr(float(v)) for v in row) + "\n")


def test_plain_csv_recording(tmp_path, short_step):
    exp = stewart.load(EXPERIMENTS / "mh-step.yaml", set=short_step)
    res = stewart.run(exp, "mh-ekf-x")  # y's ry, rz not measured: NaN, empty cells
    write_csv(tmp_path / "rec.csv", res.t, res.y, res.u)
    out = tmp_path / "est.h5"
    run_cli("estimate", EXPERIMENTS / "mh-step.yaml", "--run", "mh-ekf-x",
            "--set", f"duration={short_step['duration']}", "--measurements", tmp_path / "rec.csv",
            "-o", out, "--quiet")
    got, _ = datasets(out, "mh-ekf-x")
    assert np.array_equal(got["x_hat"], res.x_hat)
    assert np.array_equal(got["mode_probability"], res.mode_probability)


def refused(tmp_path, rec, *extra):
    proc = run_cli("estimate", EXPERIMENTS / "step.yaml", "--run", NAME, "--measurements", rec,
                   "-o", tmp_path / "refused.h5", *extra, check=False)
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert not (tmp_path / "refused.h5").exists()
    return proc.stderr


def test_refusals_name_the_column(tmp_path, short_step):
    exp = stewart.load(EXPERIMENTS / "step.yaml", set=short_step)
    res = stewart.run(exp, NAME)
    t = res.t.copy()
    t[4] = t[3]
    write_csv(tmp_path / "t.csv", t, res.y, res.u)
    assert "t: not increasing at row 5" in refused(tmp_path, tmp_path / "t.csv")
    write_csv(tmp_path / "grid.csv", res.t * 1.5, res.y, res.u)
    assert "t: 0.0015 s at row 2 is not on the spec's grid" in refused(tmp_path,
                                                                        tmp_path / "grid.csv")
    u = res.u.copy()
    u[2, 1] = np.nan
    write_csv(tmp_path / "u.csv", res.t, res.y, u)
    assert "u2: non-finite value at t = 0.002 s" in refused(tmp_path, tmp_path / "u.csv")
    header = ",".join(["t"] + [f"l{i}" for i in range(1, 7)] + ["rx", "ry", "rzz"] +
                      [f"u{i}" for i in range(1, 7)])
    write_csv(tmp_path / "col.csv", res.t, res.y, res.u, header)
    assert "no column 'rz'" in refused(tmp_path, tmp_path / "col.csv")
    lines = (tmp_path / "t.csv").read_text().splitlines()
    cells = lines[1].split(",")
    cells[1] = "abc"
    lines[1] = ",".join(cells)
    (tmp_path / "cell.csv").write_text("\n".join(lines) + "\n")
    assert "line 2, column 'l1': 'abc' is not a number" in refused(tmp_path, tmp_path / "cell.csv")


def test_every_nth_sample_and_missing_truth_are_refused(tmp_path, short_step):
    every = cli_trace(tmp_path, EXPERIMENTS / "step.yaml", {**short_step, "output.every": 2},
                      "every")
    assert "output.every = 2" in refused(tmp_path, every)
    truth = {**short_step, "initial.filter_from_truth": True}
    trace = cli_trace(tmp_path, EXPERIMENTS / "step.yaml", truth, "truth")
    res = stewart.run(stewart.load(EXPERIMENTS / "step.yaml", set=truth), NAME)
    write_csv(tmp_path / "rec.csv", res.t, res.y, res.u)
    assert "filter_from_truth" in refused(tmp_path, tmp_path / "rec.csv",
                                          "--set", "initial.filter_from_truth=true")
    out = tmp_path / "est.h5"  # the trace has q and qdot: the filter starts from them
    run_cli("estimate", EXPERIMENTS / "step.yaml", "--run", NAME, "--measurements", trace,
            "--set", "initial.filter_from_truth=true", "-o", out, "--quiet")
    assert_replays(out, trace)
