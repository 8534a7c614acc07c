"""pvc.simulate from Python: the closed loop equals the same loop written in Python around
Pvc.step; metrics agree with the per-period arrays; the thesis's qualitative results."""
import pathlib

import numpy as np
import pytest

import pvc
from python_loop import run_python_loop

H = 0.004


@pytest.fixture(scope="module")
def irb140():
    csv = pathlib.Path(__file__).resolve().parents[2] / "examples" / "irb140_path.csv"
    samples = np.loadtxt(csv, delimiter=",", skiprows=1)
    path, _ = pvc.Spline.fit_recording(samples, 1e-3)
    models = pvc.JointModels.irb140()
    return path, models, pvc.solve(path, models, intervals=200)


@pytest.fixture(scope="module")
def run(irb140):
    _, _, result = irb140
    return pvc.simulate(result, alpha=500.0, k=50.0)


@pytest.mark.parametrize("gain_factors", [None, [0.8, 1, 1, 1, 1, 1]])
def test_simulate_equals_the_loop_written_in_python(irb140, gain_factors):
    path, models, result = irb140
    sigma, q = run_python_loop(result, path, models, h=H, alpha=500.0, k=50.0, gain_factors=gain_factors)
    run = pvc.simulate(result, alpha=500.0, k=50.0, gain_factors=gain_factors)
    assert len(run) == len(sigma)
    np.testing.assert_allclose(run.sigma, sigma, atol=1e-12)
    np.testing.assert_allclose(run.q, q, atol=1e-12)


def test_metrics_agree_with_the_recorded_arrays(run):
    m = run.metrics
    assert run.outcome == m["outcome"] == "reached_end" and run.reached_end
    assert m["steps"] == len(run) == len(run.t)
    assert run.T == pytest.approx(len(run) * H, abs=1e-9)
    assert run.time_ratio == pytest.approx(run.T / m["T_star"], rel=1e-12)
    err = np.abs(run.q_ref - run.q)
    assert m["max_joint_error"] == pytest.approx(err.max(), rel=1e-12)
    assert m["max_joint_error_joint"] == int(np.unravel_index(err.argmax(), err.shape)[1])
    assert m["max_tcp_error_mm"] == pytest.approx(np.linalg.norm(run.tcp_error_mm, axis=1).max(), rel=1e-12)
    assert m["limits_active_share"] == pytest.approx(run.limits_active.mean(), rel=1e-12)
    counts = m["reason_counts"]
    assert sum(counts.values()) == len(run) and set(counts) == set(pvc.REASONS)
    for name, c in counts.items():
        assert c == np.count_nonzero(run.reason == name)
    assert m["final_gamma"] == pytest.approx(run.gamma[-1], abs=1e-3)


def test_arrays_have_documented_shapes_and_invariants(run):
    n = len(run)
    for name in ("q", "qd", "q_ref", "qd_ref", "q_meas", "beta1", "beta2", "tau"):
        assert getattr(run, name).shape == (n, 6), name
    assert run.tcp_error_mm.shape == (n, 3)
    assert np.all(np.diff(run.sigma) >= 0) and np.all(run.sigma_dot >= 0)
    assert np.all((run.gamma >= 0) & (run.gamma <= 1))
    np.testing.assert_allclose(np.diff(run.t), H, atol=1e-12)
    with pytest.raises(AttributeError):
        run.no_such_array


def test_model_error_slows_down_but_stays_on_the_path(irb140, run):
    # thesis Simulation 4: joint-1 gain x 0.8; the PVC slows down along the path
    _, _, result = irb140
    slow = pvc.simulate(result, alpha=500.0, k=50.0, gain_factors=[0.8, 1, 1, 1, 1, 1])
    assert slow.reached_end
    assert slow.time_ratio > run.time_ratio
    assert slow.metrics["max_tcp_error_mm"] < 5.0  # mm-level tracking (thesis: <= 1.4 mm)


def test_record_false_gives_the_same_metrics_without_arrays(irb140, run):
    _, _, result = irb140
    bare = pvc.simulate(result, alpha=500.0, k=50.0, record=False)
    assert bare.metrics == run.metrics and len(bare) == 0
    with pytest.raises(pvc.InputError, match="record=False"):
        bare.write_mcap("unused.mcap")


def test_noise_is_seeded(irb140):
    _, _, result = irb140
    a = pvc.simulate(result, alpha=500.0, noise_std=(1e-5, 1e-4), seed=3, t_max=1.0)
    b = pvc.simulate(result, alpha=500.0, noise_std=(1e-5, 1e-4), seed=3, t_max=1.0)
    c = pvc.simulate(result, alpha=500.0, noise_std=(1e-5, 1e-4), seed=4, t_max=1.0)
    np.testing.assert_array_equal(a.q_meas, b.q_meas)
    assert not np.array_equal(a.q_meas, c.q_meas)
    assert a.outcome == "time_limit"


@pytest.mark.parametrize(
    "kwargs, error, words",
    [
        (dict(gain_factors=[1.0] * 5), pvc.InputError, "gain_factors: expected 6 values"),
        (dict(gain_factors=[0.0] + [1.0] * 5), pvc.ControllerError, "`simulate.plant.gain_factor`: q1: factor must be > 0"),
        (dict(kp=[1.0, 2.0]), pvc.InputError, "kp: expected 6 values"),
        (dict(kv=np.nan), pvc.ControllerError, "`simulate.controller.kv`: q1 is NaN"),
        (dict(noise_std=(-1.0, 0.0)), pvc.ControllerError, "noise"),
        (dict(kinematics="ur5"), pvc.ControllerError, "`ur5` is not one of `irb140`, `none`"),
        (dict(t_max=0.0), pvc.ControllerError, "t_max"),
        (dict(alpha=-5.0), pvc.ControllerError, "alpha"),
        (dict(models=pvc.JointModels([1.0, 1.0], 0.02, -1, 1)), pvc.InputError, "2 joints, the path has 6"),
    ],
)
def test_bad_simulate_input_raises_with_a_message(irb140, kwargs, error, words):
    _, _, result = irb140
    with pytest.raises(error) as info:
        pvc.simulate(result, **kwargs)
    assert words in str(info.value), str(info.value)


def test_simulate_needs_joint_models():
    line = pvc.Line([0.0, 0.0], [4.0, 1.0])
    r = pvc.solve(line, pvc.LinearDynamics([1.0, 1.5], [0.5, 0.3], -1.0, 1.0), intervals=50)
    with pytest.raises(pvc.InputError, match="not solved with pvc.JointModels"):
        pvc.simulate(r)
    run = pvc.simulate(r, models=pvc.JointModels([1.0, 1.0], [0.02, 0.02], -1.0, 1.0), alpha=50.0)
    assert run.tcp_error_mm is None and run.metrics["max_tcp_error_mm"] is None
    with pytest.raises(pvc.ControllerError, match="needs 6 joints"):
        pvc.simulate(r, models=pvc.JointModels([1.0, 1.0], 0.02, -1.0, 1.0), kinematics="irb140")
