"""The thesis's 2-axis example (eq. 2.8–2.11) against an independent scipy reference.

M = diag(1, 1.5), D = diag(0.5, 0.3), |tau_i| <= 1, f(s) = [4, 1] s, rest to rest. The
reference (phase_plane.py) integrates the two bang-bang phase-plane curves with solve_ivp
and finds where they meet; no optimiser is involved.
"""
import numpy as np
import pytest

import pvc
from phase_plane import bang_bang_time

MASS, DAMPING, DIRECTION = [1.0, 1.5], [0.5, 0.3], [4.0, 1.0]


@pytest.fixture(scope="module")
def reference():
    return bang_bang_time(MASS, DAMPING, DIRECTION, 1.0)


@pytest.fixture(scope="module")
def problem():
    return pvc.Line([0.0, 0.0], DIRECTION), pvc.LinearDynamics(M=np.diag(MASS), D=np.diag(DAMPING), tau_min=-1.0, tau_max=1.0)


@pytest.fixture(scope="module")
def result(problem):
    return pvc.solve(*problem, intervals=1000)


def test_traversal_time_matches_the_phase_plane_reference(result, reference):
    t_ref, _ = reference
    assert result.status in ("solved", "almost_solved")
    # viscous friction (d != 0): the reachability sweep proves its answer optimal (issue 10)
    assert result.backend == "reachability"
    assert result.scp_converged
    # the discrete profile is a real motion within the limits (dense check), so it can't
    # beat the continuous optimum; its discretisation error is O(1/N)
    assert result.T >= t_ref * (1 - 1e-9)
    assert (result.T - t_ref) / t_ref < 3e-3


def test_error_shrinks_as_the_grid_is_refined(problem, result, reference):
    t_ref, _ = reference
    coarse = pvc.solve(*problem, intervals=200)
    err_coarse, err_fine = coarse.T - t_ref, result.T - t_ref
    assert 0 < err_fine < err_coarse / 3


def test_tau1_is_on_its_bound_along_the_whole_path_and_tau2_inside(result, reference):
    _, s_switch = reference
    tau1, tau2 = result.tau_normalized[:, 0], result.tau_normalized[:, 1]
    s = result.s
    away = (np.abs(s - s_switch) > 3e-3) & (s > 3e-3) & (s < 1 - 3e-3)
    assert np.all(np.abs(tau1[away]) > 0.99)  # thesis Fig. 2.3: bang-bang on joint 1
    assert np.all(tau1[s < s_switch - 3e-3] > 0) and np.all(tau1[s > s_switch + 3e-3] < 0)
    assert np.max(np.abs(tau2)) < 0.9
    assert result.tau_joints == [0, 1]
    assert result.dense_violation <= 1e-3


def test_inputs_reconstructed_from_the_profile_match_the_result(result):
    # tau = M f' s_ddot + D f' s_dot at the nodes, with s_ddot = v2 (eq. 2.20)
    expected = np.outer(result.v2, np.multiply(MASS, DIRECTION)) + np.outer(result.v1, np.multiply(DAMPING, DIRECTION))
    np.testing.assert_allclose(result.tau, expected, atol=1e-9)
    np.testing.assert_allclose(result.v1, np.sqrt(result.b), atol=1e-15)
    np.testing.assert_allclose(result.a, np.diff(result.b) / (2 * np.diff(result.s)), rtol=1e-9, atol=1e-12)


def test_trajectory_follows_the_line_and_keeps_the_limits(result):
    tr = result.trajectory(0.005)
    assert tr.t[0] == 0.0 and tr.t[-1] == pytest.approx(result.T, rel=1e-12) and tr.T == result.T
    np.testing.assert_allclose(tr.q, np.outer(tr.s, DIRECTION), atol=1e-12)
    np.testing.assert_allclose(tr.qd, np.outer(tr.s_dot, DIRECTION), atol=1e-12)
    np.testing.assert_allclose(tr.q[-1], DIRECTION, atol=1e-9)
    assert np.all(np.abs(tr.tau) <= 1 + 1e-3)
    assert np.all(np.diff(tr.t) <= 0.005 + 1e-12)
    assert len(tr) == len(tr.t)
