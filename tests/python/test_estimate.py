"""stewart.estimate: the run's filter alone, replayed on a trace's own y and
u, gives back its x_hat exactly; the recordings it refuses."""
import numpy as np
import pytest

import stewart
from conftest import EXPERIMENTS


def replay_of(exp, name, res, **extra):
    return stewart.estimate(exp, name, t=res.t, y=res.y, u=res.u, **extra)


@pytest.mark.parametrize("spec,name", [("step.yaml", "with-feedforward"),
                                       ("mh-step.yaml", "mh-ekf-xyz"),
                                       ("mh-step.yaml", "ekf-none")])
def test_replay_of_a_trace_is_exact(short_step, spec, name):
    exp = stewart.load(EXPERIMENTS / spec, set=short_step)
    res = stewart.run(exp, name)
    rep = replay_of(exp, name, res)
    assert rep.status == "ok"
    for dataset in rep.datasets:
        assert np.array_equal(rep.datasets[dataset], res.datasets[dataset], equal_nan=True), dataset
    expected = {"t", "x_hat", "P_diag", "y", "u", "nis"}
    if "mh-ekf" in name:
        expected.add("mode_probability")
    assert set(rep.datasets) == expected
    assert not hasattr(rep, "q")


def test_replay_with_bias_and_latency_is_exact(short_step):
    exp = stewart.load(EXPERIMENTS / "mh-step.yaml",
                       set={**short_step, "runs.mh-ekf-xyz.estimator.bias.process_std": 0.01,
                            "sensors.delay": 2, "actuator.time_constant": 0.003})
    res = stewart.run(exp, "mh-ekf-xyz")
    rep = replay_of(exp, "mh-ekf-xyz", res)
    assert np.array_equal(rep.x_hat, res.x_hat)
    assert np.array_equal(rep.bias_hat, res.bias_hat)


def test_filter_from_truth_needs_the_true_initial_state(short_step):
    exp = stewart.load(EXPERIMENTS / "step.yaml",
                       set={**short_step, "initial.filter_from_truth": True,
                            "initial.pose": [0.01, 0, 1.0, 0, 0, 0]})
    res = stewart.run(exp, "with-feedforward")
    with pytest.raises(ValueError, match="filter_from_truth"):
        replay_of(exp, "with-feedforward", res)
    rep = replay_of(exp, "with-feedforward", res, q=res.q, qdot=res.qdot)
    assert np.array_equal(rep.x_hat, res.x_hat)


@pytest.fixture
def recorded(short_step):
    exp = stewart.load(EXPERIMENTS / "step.yaml", set=short_step)
    return exp, stewart.run(exp, "with-feedforward")


def test_wrong_shapes_are_refused(recorded):
    exp, res = recorded
    with pytest.raises(ValueError, match=r"^y: 501×8 values, expected 501×9"):
        stewart.estimate(exp, "with-feedforward", t=res.t, y=res.y[:, :8], u=res.u)
    with pytest.raises(ValueError, match=r"^u: 500×6 values, expected 501×6"):
        stewart.estimate(exp, "with-feedforward", t=res.t, y=res.y, u=res.u[:-1])
    with pytest.raises(ValueError, match=r"^t: an array of shape \(501, 1\), expected \(N,\)"):
        stewart.estimate(exp, "with-feedforward", t=res.t[:, None], y=res.y, u=res.u)
    with pytest.raises(ValueError, match=r"^y: an array of shape \(9,\), expected \(N, 9\)"):
        stewart.estimate(exp, "with-feedforward", t=res.t[:1], y=res.y[0], u=res.u[:1])


def test_bad_times_are_refused(recorded):
    exp, res = recorded
    t = res.t.copy()
    t[10] = t[9]
    with pytest.raises(ValueError, match=r"^t: not increasing at row 11 \(0.009 s after 0.009 s\)"):
        stewart.estimate(exp, "with-feedforward", t=t, y=res.y, u=res.u)
    with pytest.raises(ValueError, match=r"^t: 0.00102 s at row 2 is not on the spec's grid"):
        stewart.estimate(exp, "with-feedforward", t=res.t * 1.02, y=res.y, u=res.u)
    # Within 1e-9 relative of the grid: accepted, and the same estimate.
    rep = stewart.estimate(exp, "with-feedforward", t=res.t * (1 + 1e-12), y=res.y, u=res.u)
    assert np.array_equal(rep.x_hat, res.x_hat)


def test_a_recording_kept_every_nth_sample_is_refused(recorded):
    exp, res = recorded
    with pytest.raises(ValueError, match=r"output.every > 1"):
        stewart.estimate(exp, "with-feedforward", t=res.t[::5], y=res.y[::5], u=res.u[::5])


def test_non_finite_forces_are_refused(recorded):
    exp, res = recorded
    u = res.u.copy()
    u[3, 4] = np.inf
    with pytest.raises(ValueError, match=r"^u column 5 \(u5\): non-finite value at t = 0.003 s"):
        stewart.estimate(exp, "with-feedforward", t=res.t, y=res.y, u=u)
    y = res.y.copy()
    y[2, 0] = -np.inf
    with pytest.raises(ValueError, match=r"^y column 1 \(l1\): infinite value at t = 0.002 s"):
        stewart.estimate(exp, "with-feedforward", t=res.t, y=y, u=res.u)
