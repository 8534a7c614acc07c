"""A joint velocity + acceleration problem solved by pvc and by toppra on the same path and grid.

toppra (Pham & Pham 2018, PyPI) is an independent implementation of the same discretised
problem: controllable sets swept backward, a greedy forward pass. Both impose the acceleration
rows at both ends of every interval with the interval's constant s_ddot (toppra's
"Interpolation" scheme, its default), so on the same grid the two minimum times agree closely.
They differ in the velocity limits: toppra imposes them at the nodes only, pvc also holds them
at 11 samples per interval (b is linear in s there: chord caps on the nodes, below the node
limits). pvc's admissible set is therefore a subset of toppra's: pvc is never faster, the price
of keeping |qd| <= qd_max between the nodes, where toppra's profile exceeds it (by ~4e-5 here;
with the former cap, the smallest limit over each whole interval, pvc was ~1.5e-4 of T slower).
"""
import numpy as np
import pytest

import pvc

toppra = pytest.importorskip("toppra")
from toppra import algorithm as ta_algo  # noqa: E402
from toppra import constraint as ta_constraint  # noqa: E402

N = 1000
QD_MAX = np.array([2.0, 2.0, 2.5, 3.5, 3.5, 4.5])  # rad/s
QDD_MAX = np.array([8.0, 8.0, 10.0, 15.0, 15.0, 20.0])  # rad/s^2


@pytest.fixture(scope="module")
def waypoints():
    rng = np.random.default_rng(7)
    return np.cumsum(rng.uniform(-0.6, 0.6, size=(8, 6)), axis=0)


@pytest.fixture(scope="module")
def spline(waypoints):
    return pvc.Spline.through_waypoints(waypoints)


@pytest.fixture(scope="module")
def ours(spline):
    # toppra's uniform grid (pvc.solve's own grid follows the path's knots and limits)
    grid = np.linspace(0.0, 1.0, N + 1)
    return pvc.solve(spline, pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX), grid=grid, refinement=False)


@pytest.fixture(scope="module")
def theirs(spline, waypoints):
    toppra.setup_logging("WARNING")
    path = toppra.SplineInterpolator(spline.breaks, waypoints, bc_type="not-a-knot")
    vel = ta_constraint.JointVelocityConstraint(np.column_stack([-QD_MAX, QD_MAX]))
    acc = ta_constraint.JointAccelerationConstraint(np.column_stack([-QDD_MAX, QDD_MAX]))
    grid = np.linspace(0.0, 1.0, N + 1)
    instance = ta_algo.TOPPRA([vel, acc], path, gridpoints=grid, solver_wrapper="seidel")
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)
    return path, grid, sd


def traversal_time(s, sd):
    return float(np.sum(2.0 * np.diff(s) / (sd[:-1] + sd[1:])))


def test_both_solve_the_same_path(spline, theirs):
    path, _, _ = theirs
    s = np.linspace(0.0, 1.0, 777)
    q, dq, ddq = spline.evaluate(s)
    np.testing.assert_allclose(q, path(s), atol=1e-10)
    np.testing.assert_allclose(dq, path(s, 1), atol=1e-9)
    np.testing.assert_allclose(ddq, path(s, 2), atol=1e-7)


def test_traversal_time_agrees_with_toppra(ours, theirs):
    _, grid, sd = theirs
    np.testing.assert_allclose(ours.s, grid, atol=1e-15)
    t_toppra = traversal_time(grid, sd)
    assert ours.status == "solved"
    assert ours.T == pytest.approx(traversal_time(ours.s, ours.v1), rel=1e-12)
    assert abs(ours.T - t_toppra) / t_toppra < 2e-3, (ours.T, t_toppra)


def dense_velocity_ratio(spline, s, b, dense=10):
    """max |qd_i| / qd_max_i over `dense` sub-intervals of every interval, b linear in s."""
    worst = 0.0
    for k in range(len(s) - 1):
        si = np.linspace(s[k], s[k + 1], dense + 1)
        bi = b[k] + (b[k + 1] - b[k]) * (si - s[k]) / (s[k + 1] - s[k])
        _, dq, _ = spline.evaluate(si)
        worst = max(worst, float(np.max(np.abs(dq) * np.sqrt(np.maximum(bi, 0.0))[:, None] / QD_MAX)))
    return worst


def test_toppra_is_no_slower_because_it_checks_velocity_only_at_nodes(ours, theirs, spline):
    _, grid, sd = theirs
    assert traversal_time(grid, sd) <= ours.T * (1 + 1e-6)
    ours_ratio = dense_velocity_ratio(spline, ours.s, ours.v1**2)
    toppra_ratio = dense_velocity_ratio(spline, grid, sd**2)
    assert ours_ratio <= 1 + 1e-6 < toppra_ratio


def test_limits_hold_at_every_point(ours, spline):
    s, b, a = ours.s, ours.v1**2, ours.a
    dense = 10
    for k in range(len(a)):
        si = np.linspace(s[k], s[k + 1], dense + 1)
        bi = b[k] + 2.0 * a[k] * (si - s[k])  # b linear in s on the interval
        _, dq, ddq = spline.evaluate(si)
        qd = dq * np.sqrt(np.maximum(bi, 0.0))[:, None]
        qdd = dq * a[k] + ddq * bi[:, None]
        assert np.all(np.abs(qd) <= QD_MAX * (1 + 1e-6)), k
        # at the nodes (collocation) to solver accuracy, between them within 0.1 %
        assert np.all(np.abs(qdd[[0, -1]]) <= QDD_MAX * (1 + 1e-6)), k
        assert np.all(np.abs(qdd) <= QDD_MAX * (1 + 1e-3)), k
    assert ours.dense_violation <= 1e-3
