"""Shared fixtures of the Python module's tests (run by ctest with
PYTHONPATH=build/python and STEWART_RUN=the CLI built beside it)."""
import os
import pathlib
import subprocess

import h5py
import numpy as np
import pytest

import stewart

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXPERIMENTS = ROOT / "experiments"


def cli_path():
    path = os.environ.get("STEWART_RUN", str(ROOT / "build" / "app" / "stewart-run"))
    if not pathlib.Path(path).exists():
        pytest.skip(f"no stewart-run at {path} (set STEWART_RUN)")
    return path


def run_cli(*args, check=True):
    """Runs stewart-run with `args`; returns the CompletedProcess."""
    proc = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"stewart-run {' '.join(map(str, args))}: exit {proc.returncode}\n"
                             f"{proc.stderr}")
    return proc


def set_args(overrides):
    args = []
    for key, value in overrides.items():
        args += ["--set", f"{key}={value}"]
    return args


def yaml_value(value):
    return stewart._yaml_value(value)


def cli_trace(tmp_path, spec, overrides, tag="cli"):
    """Runs `spec` with `overrides` ({key: value}) through the CLI into a
    file in tmp_path; returns its path."""
    out = tmp_path / f"{tag}.h5"
    run_cli(spec, *set_args({k: yaml_value(v) for k, v in overrides.items()}), "-o", out,
            "--quiet")
    return out


def assert_same_as_group(result, group):
    """Every dataset, metric and status attribute of the trace group `group`
    (h5py) equals `result`'s bit for bit, NaN at the same places."""
    datasets = sorted(k for k in group.keys() if isinstance(group[k], h5py.Dataset))
    assert sorted(result.datasets) == datasets
    for name in datasets:
        stored = group[name][()]
        got = result.datasets[name]
        assert got.shape == stored.shape, name
        assert got.dtype == np.float64, name
        # Bit for bit: the same bytes (NaN payloads too), not only equal values.
        assert np.array_equal(got, stored, equal_nan=True), name
        assert got.tobytes() == stored.tobytes(), name
    metrics = group["metrics"]
    assert sorted(result.metrics) == sorted(metrics.keys())
    for name in metrics:
        stored = metrics[name][()]
        assert np.array_equal(result.metrics[name], stored, equal_nan=True), name
    assert result.status == text(group.attrs["status"])
    assert result.message == text(group.attrs["message"])
    assert result.status_quantity == text(group.attrs["status_quantity"])
    assert result.status_time == group.attrs["status_time"]


def text(attribute):
    return attribute.decode() if isinstance(attribute, bytes) else str(attribute)


@pytest.fixture
def short_step():
    """The paper's step, shortened: a push from 0.1 s to 0.3 s, 0.5 s long."""
    return {"duration": 0.5, "force.on": 0.1, "force.off": 0.3}
