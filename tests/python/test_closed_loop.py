"""stewart.ClosedLoop: the built-in controller, the built-in laws
re-implemented in Python (pole placement; an LQR designed with SciPy), and
the errors a Python controller can make."""
import h5py
import numpy as np
import pytest
import scipy.linalg

import stewart
from conftest import EXPERIMENTS, run_cli


def load_step(short_step, **extra):
    return stewart.load(EXPERIMENTS / "step.yaml", set={**short_step, **extra})


def test_builtin_controller_is_stewart_run(short_step):
    exp = load_step(short_step)
    loop = stewart.ClosedLoop(exp, "with-feedforward")
    first = loop.step()
    assert first["t"] == 0.0 and first["u"].shape == (6,) and first["x_hat"].shape == (18,)
    res = loop.run()
    ref = stewart.run(exp, "with-feedforward")
    assert sorted(res.datasets) == sorted(ref.datasets)
    for name in ref.datasets:
        assert np.array_equal(res.datasets[name], ref.datasets[name], equal_nan=True), name
    assert res.metrics.keys() == ref.metrics.keys()
    assert loop.done and res.status == "ok"


# 1e-7 (m, rad, N): the same law evaluated by NumPy in another order differs
# from the built-in one by rounding (~1e-16 relative of u ~ 100 N); the
# closed loop carries that through the filter and the plant over the run,
# so the bound sits a few orders above rounding. nis is not compared: it
# amplifies last-bit differences of the innovation.
def assert_close_in_q_x_hat_u(res, ref, tol=1e-7):
    assert res.status == "ok" and ref.status == "ok"
    assert len(res.t) == len(ref.t)
    for name in ("q", "x_hat", "u"):
        err = np.max(np.abs(res.datasets[name] - ref.datasets[name]))
        assert err <= tol, f"{name}: max |difference| {err:.3g} > {tol}"


def test_pole_placement_reimplemented_in_python(short_step):
    exp = load_step(short_step)
    holder = {}

    def law(t, x_hat, chi_ref):
        loop = holder["loop"]
        return loop.u0 + loop.K @ (x_hat[:12] - chi_ref) + loop.feedforward(x_hat)

    loop = stewart.ClosedLoop(exp, "with-feedforward", controller=law)
    holder["loop"] = loop
    assert loop.u0.shape == (6,) and loop.K.shape == (6, 12) and loop.K_integral is None
    assert loop.input_matrix(loop.chi_ref[:6]).shape == (6, 6)
    # B(q0) u0 holds the platform's weight: [0, 0, m g, 0, 0, 0].
    wrench = loop.input_matrix(loop.chi_ref[:6]) @ loop.u0
    assert abs(wrench[0]) < 1e-9 and wrench[2] > 0
    assert np.all(loop.reference_feedforward(0.2) == 0)
    res = loop.run()
    assert_close_in_q_x_hat_u(res, stewart.run(exp, "with-feedforward"))
    assert np.all(res.u_ff == 0)


def test_integral_gain_is_exposed(short_step):
    exp = load_step(short_step, **{"controller.integral": True})
    loop = stewart.ClosedLoop(exp, "with-feedforward")
    assert loop.K_integral.shape == (6, 6)


def analysis_matrices(path, run):
    with h5py.File(path, "r") as f:
        return f[f"{run}/analysis/A"][()], f[f"{run}/analysis/D"][()]


def test_lqr_designed_with_scipy_gives_the_builtin_lqr(tmp_path, short_step):
    overrides = {**short_step, "controller.kind": "lqr", "controller.feedforward": False}
    spec = EXPERIMENTS / "step.yaml"
    sets = [a for k, v in overrides.items() for a in ("--set", f"{k}={str(v).lower()}")]
    run_cli("analyze", spec, *sets, "-o", tmp_path / "analysis.h5", "--quiet")
    A, D = analysis_matrices(tmp_path / "analysis.h5", "without-feedforward")
    exp = stewart.load(spec, set=overrides)
    lqr = exp.spec("without-feedforward")["controller"]["lqr"]
    Q, R = np.diag(lqr["state_weights"]), np.diag(lqr["input_weights"])
    P = scipy.linalg.solve_continuous_are(A, D, Q, R)
    K = -np.linalg.solve(R, D.T @ P)
    loop = stewart.ClosedLoop(exp, "without-feedforward",
                              controller=lambda t, x, chi_ref: u0 + K @ (x[:12] - chi_ref))
    u0 = loop.u0
    assert np.max(np.abs(K - loop.K)) <= 1e-6 * np.max(np.abs(K))
    assert_close_in_q_x_hat_u(loop.run(), stewart.run(exp, "without-feedforward"))


def test_a_failed_run_is_a_result_not_an_exception():
    exp = stewart.load(EXPERIMENTS / "step.yaml",
                       set={"duration": 0.3, "monitor.nis_limit": 0.01, "monitor.nis_window": 0.01})
    loop = stewart.ClosedLoop(exp, "with-feedforward")
    samples = []
    while (s := loop.step()) is not None:
        samples.append(s)
    assert loop.done and loop.status == "failed" and "nis_limit" in loop.message
    res = loop.run()
    ref = stewart.run(exp, "with-feedforward")
    assert res.status == ref.status and res.message == ref.message
    assert np.array_equal(res.x_hat, ref.x_hat) and len(res.t) == len(samples)
    with pytest.raises(RuntimeError, match="the run is over"):
        loop.step()


def test_controller_exception_propagates_and_the_loop_refuses(short_step):
    class Boom(Exception):
        pass

    calls = []

    def law(t, x_hat, chi_ref):
        calls.append(t)
        if len(calls) == 3:
            raise Boom("no force today")
        return np.zeros(6)

    loop = stewart.ClosedLoop(load_step(short_step), "with-feedforward", controller=law)
    loop.step()
    with pytest.raises(Boom, match="^no force today$"):
        loop.run()
    with pytest.raises(RuntimeError, match="exception at t = 0.002 s.*no force today.*cannot step"):
        loop.step()
    with pytest.raises(RuntimeError, match="cannot step"):
        loop.run()
    assert loop.done


@pytest.mark.parametrize("value,shape", [(np.zeros(5), r"\(5,\)"),
                                         (np.zeros((6, 1)), r"\(6, 1\)"),
                                         (3.0, r"\(\)")])
def test_controller_wrong_shape_is_a_value_error(short_step, value, shape):
    loop = stewart.ClosedLoop(load_step(short_step), "with-feedforward",
                              controller=lambda t, x, c: value)
    with pytest.raises(ValueError, match=f"shape {shape} at t = 0 s"):
        loop.step()


def test_controller_non_finite_is_a_value_error(short_step):
    def law(t, x_hat, chi_ref):
        u = np.full(6, 100.0)
        if t > 0.0045:
            u[2] = np.nan
        return u

    loop = stewart.ClosedLoop(load_step(short_step), "with-feedforward", controller=law)
    with pytest.raises(ValueError, match=r"non-finite leg forces at t = 0.005 s"):
        loop.run()
    with pytest.raises(RuntimeError, match="cannot step"):
        loop.step()


def test_controller_must_be_callable(short_step):
    with pytest.raises(TypeError, match="callable"):
        stewart.ClosedLoop(load_step(short_step), "with-feedforward", controller=42)
