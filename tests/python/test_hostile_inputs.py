"""No input reaches Python as a PanicException (a BaseException, not an Exception): every
call below either succeeds or raises a pvc.PvcError (a ValueError) with a message, or a
TypeError for an argument of the wrong Python type."""
import itertools

import numpy as np
import pytest

import pvc

NASTY = [np.nan, np.inf, -np.inf, 0.0, -0.0, 1e308, -1e308, 5e-324]
ARRAYS = [
    np.array([]),
    np.zeros((0, 2)),
    np.zeros((2, 0)),
    np.array(np.nan),
    np.full((3, 2), np.nan),
    np.full((3, 2), np.inf),
    np.array([[1e308, -1e308], [1e308, 1e308]]),
    np.arange(6.0).reshape(3, 2)[::-1],
    np.array([[0, 1], [2, 3]], dtype=np.int8),
    np.array([["x", "y"]]),
    np.array([None, 1.0], dtype=object),
    [[0.0, 1.0], [1.0]],
    "not an array",
]


def survives(call):
    try:
        call()
    except (pvc.PvcError, TypeError) as e:
        assert str(e), "an error without a message"
    except BaseException as e:  # PanicException and anything else fails the test
        pytest.fail(f"{type(e).__name__}: {e}")


@pytest.fixture(scope="module")
def result():
    return pvc.solve(pvc.Line([0.0, 0.0], [4.0, 1.0]), pvc.LinearDynamics([1.0, 1.5], [0.5, 0.3], -1.0, 1.0), intervals=50)


@pytest.mark.parametrize("a", ARRAYS)
def test_array_arguments_never_panic(a, result):
    survives(lambda: pvc.Spline.through_waypoints(a))
    survives(lambda: pvc.Spline.fit_recording(a, 1e-3))
    survives(lambda: pvc.Spline.from_coefficients(a, a))
    survives(lambda: pvc.Line(a, a))
    survives(lambda: pvc.Line([0.0, 0.0], [1.0, 1.0]).evaluate(a))
    survives(lambda: pvc.JointModels(a, a, a, a))
    survives(lambda: pvc.LinearDynamics(a, a, a, a))
    survives(lambda: pvc.VelocityLimits(a))
    survives(lambda: pvc.AccelerationLimits(a, a))
    survives(lambda: pvc.GridConstraint(a, a, a, a, a, a, a))
    survives(lambda: pvc.Pvc.from_profile(a, a, a))
    p = pvc.Pvc(result)
    survives(lambda: p.step(a, a, a, a))
    survives(lambda: pvc.simulate(result, models=pvc.JointModels([1.0, 1.0], 0.02, -1, 1), gain_factors=a, t_max=0.1))


@pytest.mark.parametrize("x", NASTY)
def test_scalar_arguments_never_panic(x, result):
    line = pvc.Line([0.0, 0.0], [4.0, 1.0])
    model = pvc.LinearDynamics([1.0, 1.5], [0.5, 0.3], -1.0, 1.0)
    survives(lambda: line.evaluate(x))
    survives(lambda: pvc.Spline.fit_recording(np.random.default_rng(0).random((50, 2)), x))
    survives(lambda: pvc.solve(line, model, intervals=20, s_dot_start=x))
    survives(lambda: pvc.solve(line, model, intervals=20, scp_tolerance=x, solver_tolerance=x))
    survives(lambda: pvc.solve(line, model, intervals=20, smoothing=x))
    survives(lambda: pvc.solve(line, model, intervals=20, feasibility_tolerance=x))
    survives(lambda: pvc.LinearDynamics([1.0, x], [x, 0.3], -1.0, x))
    survives(lambda: pvc.JointModels([1.0, x], [x, 0.02], x, 1.0))
    survives(lambda: pvc.VelocityLimits([1.0, x]))
    survives(lambda: result.trajectory(x))
    survives(lambda: pvc.Pvc(result, h=x))
    survives(lambda: pvc.Pvc(result, alpha=x, k=x, sfeps=x, accel_limit=x, stall_speed=x))
    survives(lambda: pvc.simulate(result, models=pvc.JointModels([1.0, 1.0], 0.02, -1, 1), t_max=x))
    survives(lambda: pvc.simulate(result, models=pvc.JointModels([1.0, 1.0], 0.02, -1, 1), noise_std=(x, x), t_max=0.5))
    p = pvc.Pvc(result)
    for b1, b2, lo, hi in itertools.product([x, 1.0], [x, 0.0], [x, -1.0], [x, 1.0]):
        survives(lambda: p.step([b1, b1], [b2, b2], [lo, lo], [hi, hi]))
        assert np.isfinite([p.sigma, p.sigma_dot, p.gamma]).all()


@pytest.mark.parametrize("n", [-(2**63), -1, 0, 1, 2**31, 2**63 - 1])
def test_integer_arguments_never_panic(n, result):
    line = pvc.Line([0.0, 0.0], [4.0, 1.0])
    model = pvc.LinearDynamics([1.0, 1.5], [0.5, 0.3], -1.0, 1.0)
    if n >= 2**31:
        with pytest.raises(pvc.InputError, match=r"`intervals`: is \d+; the limit is 20000"):
            pvc.solve(line, model, intervals=n)
    survives(lambda: pvc.solve(line, model, intervals=n if n < 2**31 else 20))
    if n < 2**31:  # a valid but huge dense check would really run
        survives(lambda: pvc.solve(line, model, intervals=20, dense_factor=n))
    else:
        with pytest.raises(pvc.InputError, match=r"`dense_factor`: is \d+; the limit is 10000"):
            pvc.solve(line, model, intervals=20, dense_factor=n)
    survives(lambda: pvc.solve(line, model, intervals=20, scp_max_iterations=n if n < 10**6 else 3))
    survives(lambda: pvc.Spline.fit_recording(np.random.default_rng(0).random((50, 2)), 0.5, max_knots=n, initial_segments=n))
    survives(lambda: pvc.Smoothing(0.02, max_iterations=n))
    survives(lambda: pvc.Pvc(result, stall_steps=n))


def test_a_rust_panic_reaches_python_as_internal_error():
    with pytest.raises(pvc.InternalError) as info:
        pvc._pvc._panic_for_tests()
    assert isinstance(info.value, pvc.PvcError) and isinstance(info.value, ValueError)
    assert "deliberate test panic" in str(info.value) and "please report" in str(info.value)
