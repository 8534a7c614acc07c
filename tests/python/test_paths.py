"""Paths from Python: values against closed forms and scipy, dtypes, shapes, errors."""
import numpy as np
import pytest
from scipy.interpolate import CubicSpline as ScipySpline

import pvc


def test_line_evaluates_to_the_straight_line_and_its_derivatives():
    line = pvc.Line([0.0, 0.0], [4.0, 1.0])  # thesis eq. 2.10
    s = np.array([0.0, 0.25, 1.0])
    q, dq, ddq = line.evaluate(s)
    np.testing.assert_array_equal(q, np.outer(s, [4.0, 1.0]))
    np.testing.assert_array_equal(dq, np.tile([4.0, 1.0], (3, 1)))
    np.testing.assert_array_equal(ddq, np.zeros((3, 2)))
    assert line.dof == 2 and line.s_range == (0.0, 1.0)
    assert isinstance(line, pvc.Path)


def test_scalar_s_gives_one_row_per_joint_and_outside_s_is_clamped():
    line = pvc.Line([0.0, 1.0, 2.0], [1.0, 1.0, 0.0])
    q, dq, ddq = line.evaluate(0.5)
    assert q.shape == dq.shape == ddq.shape == (3,)
    np.testing.assert_allclose(q, [0.5, 1.0, 1.0])
    q, _, _ = line.evaluate([-1.0, 2.0])
    np.testing.assert_allclose(q, [[0.0, 1.0, 2.0], [1.0, 1.0, 0.0]])


def test_spline_matches_scipy_not_a_knot_on_the_same_breaks():
    rng = np.random.default_rng(3)
    w = np.cumsum(rng.normal(size=(7, 3)), axis=0)
    sp = pvc.Spline.through_waypoints(w)
    ref = ScipySpline(sp.breaks, w, bc_type="not-a-knot")
    s = np.linspace(0, 1, 301)
    q, dq, ddq = sp.evaluate(s)
    np.testing.assert_allclose(q, ref(s), atol=1e-12)
    np.testing.assert_allclose(dq, ref(s, 1), atol=1e-10)
    np.testing.assert_allclose(ddq, ref(s, 2), atol=1e-8)
    # chord length: breaks proportional to the cumulative joint-space distance
    chord = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(w, axis=0), axis=1))])
    np.testing.assert_allclose(sp.breaks, chord / chord[-1], atol=1e-15)


def test_spline_options_natural_clamped_uniform():
    w = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 1.0], [4.0, 0.5]])
    nat = pvc.Spline.through_waypoints(w, boundary="natural", parametrisation="uniform")
    np.testing.assert_allclose(nat.breaks, [0, 1 / 3, 2 / 3, 1])
    _, _, ddq = nat.evaluate([0.0, 1.0])
    np.testing.assert_allclose(ddq, 0.0, atol=1e-12)
    cl = pvc.Spline.through_waypoints(w, boundary="clamped", start_slope=[1.0, -1.0])
    _, dq, _ = cl.evaluate([0.0, 1.0])
    np.testing.assert_allclose(dq, [[1.0, -1.0], [0.0, 0.0]], atol=1e-12)


def test_coefficients_round_trip():
    w = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 1.0]])
    sp = pvc.Spline.through_waypoints(w)
    again = pvc.Spline.from_coefficients(sp.breaks, sp.coefficients)
    s = np.linspace(0, 1, 50)
    np.testing.assert_array_equal(again.evaluate(s)[0], sp.evaluate(s)[0])
    assert sp.coefficients.shape == (2, 2, 4)


def test_fit_recording_stays_within_tolerance_of_every_sample():
    rng = np.random.default_rng(11)
    t = np.linspace(0, 1, 2000)
    clean = np.column_stack([np.sin(3 * t), np.cos(2 * t), t**2])
    samples = clean + rng.normal(scale=1e-4, size=clean.shape)
    sp, report = pvc.Spline.fit_recording(samples, 1e-3)
    assert report.tolerance_met and report.samples == 2000
    q, _, _ = sp.evaluate(report.sample_s)
    assert np.max(np.abs(q - samples)) == pytest.approx(report.max_deviation, rel=1e-9)
    assert report.max_deviation <= 1e-3
    assert report.knots == len(sp.breaks)


@pytest.mark.parametrize("dtype", [np.int64, np.int32, np.uint8, np.float32])
def test_real_dtypes_are_converted(dtype):
    w = np.array([[0, 0], [1, 2], [3, 1]], dtype=dtype)
    sp = pvc.Spline.through_waypoints(w)
    ref = pvc.Spline.through_waypoints(w.astype(np.float64))
    np.testing.assert_array_equal(sp.coefficients, ref.coefficients)


def test_lists_and_non_contiguous_arrays_are_read_in_logical_order():
    base = np.arange(24, dtype=float).reshape(4, 6) ** 1.5
    strided = base[:, ::2]  # non-contiguous (4, 3)
    fortran = np.asfortranarray(base[:, :3])
    assert not strided.flags.c_contiguous and not fortran.flags.c_contiguous
    for w in (strided, fortran, strided.tolist()):
        sp = pvc.Spline.through_waypoints(w)
        q, _, _ = sp.evaluate(sp.breaks)
        np.testing.assert_allclose(q, np.asarray(w), atol=1e-12)
    s = np.linspace(0, 1, 20)[::3]
    np.testing.assert_array_equal(pvc.Line([0], [1]).evaluate(s)[0][:, 0], s)


@pytest.mark.parametrize(
    "make, error, words",
    [
        (lambda: pvc.Spline.through_waypoints([[0.0, 1.0]]), pvc.PathError, "too few rows"),
        (lambda: pvc.Spline.through_waypoints([[0, 0], [np.nan, 1]]), pvc.PathError, "non-finite value in row 1"),
        (lambda: pvc.Spline.through_waypoints([[0, 0], [np.inf, 1]]), pvc.PathError, "joint 0"),
        (lambda: pvc.Spline.through_waypoints([[0, 0], [1, 1], [1, 1]]), pvc.PathError, "repeats waypoint 1"),
        (lambda: pvc.Spline.through_waypoints([0.0, 1.0, 2.0]), pvc.InputError, "expected a 2-D array, got shape (3,)"),
        (lambda: pvc.Spline.through_waypoints(np.zeros((2, 2, 2))), pvc.InputError, "got shape (2, 2, 2)"),
        (lambda: pvc.Spline.through_waypoints([[0, 1j], [1, 2]]), pvc.InputError, "complex"),
        (lambda: pvc.Spline.through_waypoints([[True, False], [False, True]]), pvc.InputError, "dtype bool"),
        (lambda: pvc.Spline.through_waypoints([["a", "b"], ["c", "d"]]), pvc.InputError, "waypoints"),
        (lambda: pvc.Spline.through_waypoints([[0, 0], [1]]), pvc.InputError, "waypoints"),
        (lambda: pvc.Spline.through_waypoints([[0], [1]], boundary="periodic"), pvc.InputError, "boundary"),
        (lambda: pvc.Spline.through_waypoints([[0], [1]], parametrisation="arc"), pvc.InputError, "parametrisation"),
        (lambda: pvc.Spline.through_waypoints([[0], [1]], start_slope=[0.0]), pvc.InputError, "clamped"),
        (lambda: pvc.Spline.through_waypoints([[0, 0], [1, 1]], boundary="clamped", end_slope=[1.0]), pvc.InputError, "end_slope"),
        (lambda: pvc.Spline.fit_recording(np.zeros((100, 2)), 1e-3), pvc.PathError, "does not move"),
        (lambda: pvc.Spline.fit_recording(np.random.rand(100, 2), -1.0), pvc.PathError, "tolerance"),
        (lambda: pvc.Spline.fit_recording(np.random.rand(100, 2), float("nan")), pvc.PathError, "tolerance"),
        (lambda: pvc.Spline.from_coefficients([0, 1], np.zeros((2, 1, 4))), pvc.InputError, "expected shape (1, n, 4)"),
        (lambda: pvc.Spline.from_coefficients([0, 0], np.zeros((1, 1, 4))), pvc.PathError, "layout"),
        (lambda: pvc.Line([0.0, 0.0], [0.0, 0.0]), pvc.PathError, "zero-length"),
        (lambda: pvc.Line([0.0, 0.0], [1.0]), pvc.PathError, "expected 2, got 1"),
        (lambda: pvc.Line([], []), pvc.PathError, "at least one joint"),
        (lambda: pvc.Line(0.0, 1.0), pvc.InputError, "1-D"),
        (lambda: pvc.Line([0.0], [1.0]).evaluate([[0.5]]), pvc.InputError, "s: expected a 1-D array"),
    ],
)
def test_bad_path_input_raises_a_pvc_error_with_a_message(make, error, words):
    with pytest.raises(error) as info:
        make()
    assert isinstance(info.value, ValueError)
    assert words in str(info.value)
