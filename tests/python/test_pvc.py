"""pvc.Pvc from Python: it follows the optimiser's time law, saturates, resets
deterministically, survives hostile inputs, and rejects bad settings with a message."""
import numpy as np
import pytest

import pvc

H = 0.004
INF2 = np.full(2, np.inf)
ZERO2 = np.zeros(2)


@pytest.fixture(scope="module")
def result():
    line = pvc.Line([0.0, 0.0], [4.0, 1.0])
    return pvc.solve(line, pvc.LinearDynamics([1.0, 1.5], [0.5, 0.3], -1.0, 1.0), intervals=200)


def run_free(p, steps=10_000):
    """Steps with beta = 0 (no joint bounds sigma_ddot) until the PVC stops."""
    outs = []
    for _ in range(steps):
        outs.append(p.step(ZERO2, ZERO2, -INF2, INF2))
        if p.finished:
            break
    return outs


def test_unconstrained_pvc_follows_the_optimisers_time_law(result):
    p = pvc.Pvc(result, h=H)
    outs = run_free(p)
    sigma = np.array([o.sigma for o in outs])
    law = result.trajectory(H)  # s(t) of the profile, sampled every h
    m = min(len(sigma), len(law.s))
    # exact integration of the profile's constant s_ddot per interval: the only error is
    # where a period straddles a grid point (O(h^2 * jump in s_ddot))
    assert np.max(np.abs(sigma[:m] - law.s[:m])) < 1e-5
    assert abs(len(outs) * H - result.T) <= H
    assert p.finished and p.sigma == 1.0 and p.sigma_dot == 0.0
    assert {o.reason for o in outs} <= {"nominal", "stopping"}
    assert all(o.v1 >= 0 and 0 <= o.gamma <= 1 for o in outs)


def test_reset_reruns_bit_identically(result):
    p = pvc.Pvc(result, h=H, alpha=500.0, k=50.0)
    first = [o.to_dict() for o in run_free(p)]
    p.reset()
    assert (p.sigma, p.sigma_dot, p.gamma, p.finished) == (0.0, 0.0, 1.0, False)
    assert [o.to_dict() for o in run_free(p)] == first


def test_joint_bounds_saturate_sigma_ddot(result):
    p = pvc.Pvc(result, h=H)
    p.set_state(0.3, 0.2, 1.0)
    # one joint with tau = 1 * sigma_ddot + 0, |tau| <= 0.05: sigma_ddot in [-0.05, 0.05]
    o = p.step(np.array([1.0, 0.0]), ZERO2, np.array([-0.05, -1.0]), np.array([0.05, 1.0]))
    assert (o.lower, o.upper) == pytest.approx((-0.05, 0.05))
    assert -0.05 - 1e-15 <= o.sigma_ddot <= 0.05 + 1e-15
    assert o.reason in ("saturated_high", "saturated_low", "scaling") and o.limits_active
    assert o.limiting_joint == 0


def test_hostile_inputs_give_finite_outputs_and_a_reason(result):
    p = pvc.Pvc(result, h=H)
    for b1, b2 in [(np.nan, 0.0), (np.inf, 1.0), (0.0, -np.inf), (1e308, 1e308)]:
        o = p.step(np.array([b1, 0.0]), np.array([b2, 0.0]), -np.ones(2), np.ones(2))
        values = [o.sigma, o.sigma_dot, o.sigma_ddot, o.gamma, o.u, o.lower, o.upper, o.v1, o.v2]
        assert np.all(np.isfinite(values)), o
    assert p.step(np.array([np.nan, 0.0]), ZERO2, -np.ones(2), np.ones(2)).reason == "invalid_input"


def test_switch_off_holds_the_state(result):
    p = pvc.Pvc(result, h=H)
    for _ in range(50):
        p.step(ZERO2, ZERO2, -INF2, INF2)
    state = (p.sigma, p.sigma_dot)
    p.enabled = False
    o = p.step(ZERO2, ZERO2, -INF2, INF2)
    assert o.reason == "off" and p.sigma == state[0] and not p.enabled


def test_from_profile_and_inputs_of_every_form(result):
    p = pvc.Pvc.from_profile(result.s, result.v1, result.v2, h=H)
    q = pvc.Pvc(result, h=H)
    for beta in ([0.0, 0.0], (0, 0), np.zeros(4)[::2], np.zeros(2, dtype=np.int32)):
        a = p.step(beta, beta, [-1.0, -1.0], [1.0, 1.0])
        b = q.step(ZERO2, ZERO2, -np.ones(2), np.ones(2))
        assert a.to_dict() == b.to_dict()


def test_thesis_preset_uses_forward_euler(result):
    # forward Euler: sigma advances with the old sigma_dot, so the first step leaves sigma = 0
    p = pvc.Pvc(result, preset="thesis", alpha=500.0)
    p.step(ZERO2, ZERO2, -INF2, INF2)
    assert p.sigma == 0.0 and p.sigma_dot > 0.0


@pytest.mark.parametrize(
    "kwargs, error, words",
    [
        (dict(h=0.0), pvc.ControllerError, "`h`"),
        (dict(h=float("nan")), pvc.ControllerError, "`h`"),
        (dict(alpha=-1.0), pvc.ControllerError, "alpha"),
        (dict(k=float("inf")), pvc.ControllerError, "`k`"),
        (dict(sfeps=-1e-3), pvc.ControllerError, "sfeps"),
        (dict(stall_steps=0), pvc.InputError, "stall_steps"),
        (dict(beta_filter_time_constant=0.0), pvc.ControllerError, "beta_filter_time_constant"),
        (dict(bounds_policy="ignore"), pvc.ControllerError, "bounds_policy"),
        (dict(integrator="rk4"), pvc.ControllerError, "integrator"),
        (dict(interpolation="cubic"), pvc.ControllerError, "interpolation"),
        (dict(preset="fast"), pvc.ControllerError, "preset"),
        (dict(gain=3.0), pvc.InputError, "unknown setting \"gain\""),
        (dict(h="fast"), pvc.InputError, "h: expected a number"),
    ],
)
def test_bad_settings_raise_with_a_message(result, kwargs, error, words):
    with pytest.raises(error) as info:
        pvc.Pvc(result, **kwargs)
    assert words in str(info.value), str(info.value)


def test_bad_step_arguments_and_profiles_raise(result):
    p = pvc.Pvc(result)
    with pytest.raises(pvc.InputError, match="beta1: expected 2 values"):
        p.step(np.zeros(3), ZERO2, -np.ones(2), np.ones(2))
    with pytest.raises(pvc.InputError, match="tau_max: expected a 1-D array"):
        p.step(ZERO2, ZERO2, -np.ones(2), 1.0)
    with pytest.raises(pvc.InputError, match="complex"):
        p.step(ZERO2 + 0j, ZERO2, -np.ones(2), np.ones(2))
    with pytest.raises(pvc.InputError, match="negative v1 at index 1"):
        pvc.Pvc.from_profile([0.0, 1.0], [0.0, -1.0], [0.0, 0.0])
    with pytest.raises(pvc.InputError, match="not strictly increasing at index 1"):
        pvc.Pvc.from_profile([0.0, 0.0], [0.0, 1.0], [0.0, 0.0])
    with pytest.raises(pvc.InputError, match="differ in length"):
        pvc.Pvc.from_profile([0.0, 1.0], [0.0, 1.0, 2.0], [0.0, 0.0])
