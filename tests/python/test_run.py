"""stewart.load, load_dict, run and run_all: the CLI's experiments and
numbers, bit for bit."""
import h5py
import numpy as np
import pytest

import stewart
from conftest import EXPERIMENTS, assert_same_as_group, cli_trace, run_cli


def test_load_names_and_spec(short_step):
    exp = stewart.load(EXPERIMENTS / "step.yaml", set=short_step)
    assert exp.names == ["without-feedforward", "with-feedforward"]
    spec = exp.spec("with-feedforward")
    assert spec["duration"] == 0.5
    assert spec["force"]["on"] == 0.1
    assert spec["controller"]["feedforward"] is True
    assert exp.spec("without-feedforward")["controller"]["feedforward"] is False
    with pytest.raises(KeyError, match="with-feedforward"):
        exp.spec("nonesuch")


def test_load_dict_and_sweep_names():
    exp = stewart.load_dict({"name": "x", "duration": 0.05,
                             "sweep": {"seed": {"count": 3}}})
    assert exp.names == ["x/0", "x/1", "x/2"]
    assert exp.spec("x/2")["seed"] == exp.spec("x/0")["seed"] + 2


def test_spec_error_is_a_value_error_with_the_cli_message(tmp_path):
    spec = tmp_path / "bad.yaml"
    spec.write_text("name: bad\nduration: 1.0\nsensors:\n  point_stdd: 0.1\n")
    with pytest.raises(stewart.SpecError) as caught:
        stewart.load(spec)
    assert isinstance(caught.value, ValueError)
    cli = run_cli(spec, "-o", tmp_path / "bad.h5", check=False)
    assert cli.returncode == 2
    assert cli.stderr.strip() == "stewart-run: " + str(caught.value)
    assert "bad.yaml:4" in str(caught.value) and "point_stdd" in str(caught.value)


def test_set_override_error_names_the_key():
    with pytest.raises(stewart.SpecError, match="duration"):
        stewart.load(EXPERIMENTS / "step.yaml", set={"duration": -1.0})
    with pytest.raises(ValueError):
        stewart.load_dict({"name": "x", "duration": "long"})


@pytest.mark.parametrize("spec,name,extra", [
    ("step.yaml", "with-feedforward", {}),
    ("mh-step.yaml", "mh-ekf-xyz", {}),
    ("step.yaml", "without-feedforward", {"output.every": 7}),
])
def test_run_equals_the_cli_trace_bit_for_bit(tmp_path, short_step, spec, name, extra):
    overrides = {**short_step, **extra}
    trace = cli_trace(tmp_path, EXPERIMENTS / spec, overrides)
    exp = stewart.load(EXPERIMENTS / spec, set=overrides)
    result = stewart.run(exp, name)
    assert result.status == "ok" and result.message == ""
    with h5py.File(trace, "r") as f:
        assert_same_as_group(result, f[name])
    if spec == "mh-step.yaml":
        assert result.mode_probability.shape == (len(result.t), 2)
    assert result.q.shape == (len(result.t), 6) and result.nis.shape == (len(result.t),)


def test_failed_run_keeps_the_cli_status_and_message(tmp_path):
    overrides = {"duration": 0.3, "monitor.nis_limit": 0.01, "monitor.nis_window": 0.01}
    spec = EXPERIMENTS / "step.yaml"
    out = tmp_path / "failed.h5"
    proc = run_cli(spec, *[a for k, v in overrides.items() for a in ("--set", f"{k}={v}")],
                   "-o", out, "--quiet", check=False)
    assert proc.returncode == 3
    result = stewart.run(stewart.load(spec, set=overrides), "with-feedforward")
    assert result.status == "failed" and result.status_quantity == "filter"
    assert "monitor.nis_limit" in result.message
    with h5py.File(out, "r") as f:
        assert_same_as_group(result, f["with-feedforward"])


def test_run_all_on_two_threads_equals_the_cli(tmp_path):
    overrides = {"duration": 0.2, "sweep": {"seed": {"count": 4}}}
    trace = cli_trace(tmp_path, EXPERIMENTS / "step.yaml", overrides)
    exp = stewart.load(EXPERIMENTS / "step.yaml", set=overrides)
    results = stewart.run_all(exp, jobs=2)
    assert list(results) == exp.names and len(results) == 8
    with h5py.File(trace, "r") as f:
        for name, result in results.items():
            assert_same_as_group(result, f[name])


def test_arrays_freed_are_reused_without_touching_live_ones():
    # The module keeps the columns of freed arrays for the next runs: the
    # arrays still alive (and views of them) must never be written again.
    exp = stewart.load(EXPERIMENTS / "step.yaml",
                       set={"duration": 0.1, "sweep": {"seed": {"count": 3}}})
    kept = stewart.run_all(exp, jobs=2)
    copies = {name: {k: v.copy() for k, v in r.datasets.items()} for name, r in kept.items()}
    view = kept[exp.names[0]].x_hat[1:, 3]
    view_copy = view.copy()
    for _ in range(3):
        again = stewart.run_all(exp, jobs=2)  # reuses the columns of the last loop's
        for name, result in again.items():
            for key, value in result.datasets.items():
                np.testing.assert_array_equal(value, copies[name][key])
        del again, result, value
    for name, result in kept.items():
        for key, value in result.datasets.items():
            np.testing.assert_array_equal(value, copies[name][key])
    np.testing.assert_array_equal(view, view_copy)


def test_unknown_run_is_a_key_error(short_step):
    exp = stewart.load(EXPERIMENTS / "step.yaml", set=short_step)
    with pytest.raises(KeyError, match="without-feedforward"):
        stewart.run(exp, "nonesuch")
