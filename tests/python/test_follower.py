"""``pvc.Follower``: pvc-core's driver follower on a plan file, from Python.

- A plan written by ``Result.plan_bytes`` followed with the thesis's controller reproduces
  ``pvc.simulate``'s closed loop on the same problem bit for bit, period by period (the Rust
  test crates/pvc-cli/tests/plan_follower.rs shows that loop is the Rust follower's): fed the
  run's measurements, the follower gives the run's PVC output, reference and input.
- A speed override κ = 0.5 halves the progress speed in steady state (against the κ = 1 run
  at the same σ), pause brakes ``σ̇`` to 0, both with the model's input within its limits.
- Bad arguments raise ``PvcError`` subclasses naming the argument; bad measurements latch a
  fault stop instead (what a driver needs: a braking setpoint, not an exception).
"""
import math

import numpy as np
import pytest

import pvc
from test_cli_mcap import REPO

LINE = REPO / "examples" / "driver" / "line.toml"
LIMITS = pvc.JointModels.irb140()


@pytest.fixture(scope="module")
def line_plan():
    return pvc.solve(pvc.load_problem(LINE)).plan_bytes()


def _bits(x):
    return np.asarray(x, dtype=np.float64).view(np.uint64)


def _drive(follower, q0, periods, on_period=None):
    """A perfect robot (measures the last setpoint), from rest at ``q0``; ``on_period(k,
    follower)`` runs before period ``k``. Returns the setpoints."""
    q, qd = np.array(q0, dtype=float), np.zeros(len(q0))
    out = []
    for k in range(periods):
        if on_period:
            on_period(k, follower)
        sp = follower.step(q, qd)
        out.append(sp)
        q, qd = sp.q_ref, sp.qd_ref
        if sp.state == "finished":
            break
    return out


def _within_limits(setpoints):
    """The model's feed-forward input within the IRB140 limits (rounding allowed)."""
    u = np.array([sp.input for sp in setpoints])
    lo, hi = LIMITS.u_min, LIMITS.u_max
    assert np.all(u >= lo - 1e-9 * np.abs(lo)) and np.all(u <= hi + 1e-9 * np.abs(hi)), (u.min(0), u.max(0))


def test_a_python_plan_followed_reproduces_simulate_bit_for_bit():
    problem = pvc.load_problem(REPO / "examples" / "02_irb140.toml")
    result = pvc.solve(problem)
    run = pvc.simulate(result)  # the file's [simulate]: thesis models, PID, no noise
    assert run.reached_end
    assert np.array_equal(_bits(run.q), _bits(run.q_meas)), "no noise: the measurement is the state"
    # the file's [simulate.pvc] and [simulate.controller]
    kv = [0.5, 0.5, 0.5, 0.3, 0.3, 0.3]
    f = pvc.Follower(result.plan_bytes(), controller="pid", kp=20.0, ki=1.0, kv=kv, h=0.004, alpha=500.0, k=50.0)
    for i in range(len(run)):
        sp = f.step(run.q[i], run.qd[i])
        assert sp.issue is None, (i, sp.issue)
        got = [sp.sigma, sp.sigma_dot, sp.sigma_ddot, sp.pvc.gamma, sp.pvc.u, sp.pvc.lower, sp.pvc.upper]
        want = [run.sigma[i], run.sigma_dot[i], run.sigma_ddot[i], run.gamma[i], run.u[i], run.lower[i], run.upper[i]]
        assert np.array_equal(_bits(got), _bits(want)), f"period {i}: PVC output {got} != {want}"
        assert sp.reason == run.reason[i], i
        for name, mine, theirs in [("q_ref", sp.q_ref, run.q_ref[i]), ("qd_ref", sp.qd_ref, run.qd_ref[i]),
                                   ("input", sp.input, run.tau[i])]:
            assert np.array_equal(_bits(mine), _bits(theirs)), f"period {i}: {name}"
    assert f.state == "finished" and f.sigma == run.metrics["final_sigma"]


def test_the_follower_reaches_the_end_in_the_plans_time(line_plan, tmp_path):
    file = tmp_path / "line.plan"
    file.write_bytes(line_plan)
    plan = pvc.load_plan(file)
    f = pvc.Follower(plan)  # a loaded plan as well as its bytes
    q0 = _drive(pvc.Follower(line_plan), np.zeros(6), 1)[0].q_ref
    sps = _drive(f, q0, 2000)
    assert sps[-1].state == "finished" and f.sigma == f.s_range[1]  # progress is at the period's start
    # within two periods of the plan's traversal time (the start and the landing)
    assert abs(len(sps) * f.h - plan.traversal_time) <= 2 * f.h, (len(sps) * f.h, plan.traversal_time)
    _within_limits(sps)
    assert np.all(np.diff([sp.progress for sp in sps]) >= 0)


def test_override_one_half_halves_the_progress_speed_in_steady_state(line_plan):
    q0 = _drive(pvc.Follower(line_plan), np.zeros(6), 1)[0].q_ref
    full = _drive(pvc.Follower(line_plan), q0, 4000)
    half_f = pvc.Follower(line_plan)
    half_f.set_speed_override(0.5)
    half = _drive(half_f, q0, 8000)
    assert full[-1].state == half[-1].state == "finished"
    _within_limits(half)
    # steady state: the scale at 0.5 and σ in the middle of the path, where κ = 1 cruises
    s_full = np.array([sp.sigma for sp in full])
    sd_full = np.array([sp.sigma_dot for sp in full])
    steady = [sp for sp in half if sp.speed_scale == 0.5 and 0.3 <= sp.progress <= 0.7]
    assert len(steady) > 100
    ratio = np.array([sp.sigma_dot / np.interp(sp.sigma, s_full, sd_full) for sp in steady])
    assert np.all(np.abs(ratio - 0.5) < 1e-9), (ratio.min(), ratio.max())  # the κ = 1 run interpolated
    # and the profile's own speed: σ̇ = κ v1(σ), to rounding
    assert all(abs(sp.sigma_dot - 0.5 * sp.pvc.v1) <= 1e-12 * sp.pvc.v1 for sp in steady)
    assert len(half) > 1.6 * len(full)


def test_pause_brakes_to_rest_within_the_limits_and_resume_reaches_the_end(line_plan):
    q0 = _drive(pvc.Follower(line_plan), np.zeros(6), 1)[0].q_ref
    events = {}

    def operator(k, f):
        if k == 150:
            f.pause()
        if f.state == "paused" and "paused" not in events:
            events["paused"] = k
        if k == events.get("paused", -100) + 50:
            f.resume()

    f = pvc.Follower(line_plan)
    sps = _drive(f, q0, 6000, operator)
    assert sps[-1].state == "finished"
    _within_limits(sps)
    k_paused = events["paused"]
    braking = [sp.sigma_dot for sp in sps[150:k_paused]]
    assert sps[149].sigma_dot > 0.1 and np.all(np.diff(braking) <= 0), "σ̇ falls monotonically while pausing"
    assert (k_paused - 150) * f.h < 1.0, "brakes within a second"
    held = sps[k_paused : k_paused + 50]
    assert all(sp.sigma_dot == 0.0 and sp.reason == "paused" for sp in held)
    assert len({sp.sigma for sp in held}) == 1, "holds its place on the path"


def test_a_bad_measurement_latches_a_fault_stop_not_an_exception(line_plan):
    q0 = _drive(pvc.Follower(line_plan), np.zeros(6), 1)[0].q_ref
    f = pvc.Follower(line_plan)
    sps = _drive(f, q0, 200)
    q, qd = sps[-1].q_ref.copy(), sps[-1].qd_ref
    q[1] = math.nan
    sp = f.step(q, qd)
    assert sp.issue == "measurement of q2 is not finite" and sp.reason == "fault_stop" and f.faulted
    stale = f.step(sps[-1].q_ref, qd, age=1.0)
    assert stale.issue.startswith("measurement is stale")
    for _ in range(1000):
        sp = f.step(q, qd)
        if sp.state == "fault_stopped":
            break
    assert sp.state == "fault_stopped" and f.sigma_dot == 0.0
    f.resume()
    assert not f.faulted


def test_bad_arguments_raise_pvc_errors_naming_them(line_plan):
    f = pvc.Follower(line_plan)
    z = np.zeros(6)
    cases = [
        (lambda: f.step(np.zeros(5), z), pvc.InputError, "q: expected 6 values"),
        (lambda: f.step(z, [[0.0] * 6]), pvc.InputError, "qd: expected a 1-D array"),
        (lambda: f.step(z, ["a"] * 6), pvc.InputError, "qd: expected real numbers"),
        (lambda: f.set_speed_override(math.nan), pvc.InputError, "kappa"),
        (lambda: f.set_speed_override(1.5), pvc.InputError, "must be in [0, 1], got 1.5"),
        (lambda: f.set_speed_override(-0.1), pvc.InputError, "must be in [0, 1]"),
        (lambda: f.start_at(math.inf, 0.0), pvc.InputError, "sigma: non-finite"),
        (lambda: f.start_at(0.0, -1.0), pvc.InputError, "sigma_dot: must be >= 0"),
        (lambda: pvc.Follower(line_plan[:-8]), pvc.InputError, "plan: plan truncated"),
        (lambda: pvc.Follower(b"hello"), pvc.InputError, "plan: plan truncated"),
        (lambda: pvc.Follower("line.plan"), pvc.InputError, "plan: expected the bytes of a plan file"),
        (lambda: pvc.Follower(line_plan, controller="mpc"), pvc.InputError, 'controller: expected "feedforward"'),
        (lambda: pvc.Follower(line_plan, kp=3.0), pvc.InputError, 'kp: PID gains need controller="pid"'),
        (lambda: pvc.Follower(line_plan, controller="pid", kp=[1.0, 2.0]), pvc.ControllerError, "kp"),
        (lambda: pvc.Follower(line_plan, controller="pid", ki=-1.0), pvc.ControllerError, "in [0, 1e9]"),
        (lambda: pvc.Follower(line_plan, max_position_step=0.0), pvc.ControllerError, "max_position_step"),
        (lambda: pvc.Follower(line_plan, max_measurement_age=math.nan), pvc.ControllerError, "max_measurement_age"),
        (lambda: pvc.Follower(line_plan, h=-1.0), pvc.ControllerError, "h"),
        (lambda: pvc.Follower(line_plan, bogus=1), pvc.InputError, 'unknown setting "bogus"'),
    ]
    for call, kind, text in cases:
        with pytest.raises(kind) as e:
            call()
        assert text in str(e.value), (text, str(e.value))
        assert isinstance(e.value, pvc.PvcError)
    # the refused calls left the follower at rest at the start, as built
    assert (f.sigma, f.sigma_dot, f.state, f.speed_override) == (f.s_range[0], 0.0, "running", 1.0)


def test_defaults_are_the_rust_defaults(line_plan):
    f = pvc.Follower(line_plan)
    assert f.checks == {"max_measurement_age": 0.012, "max_position_step": 0.1, "max_tracking_error": 0.1}
    assert f.h == pvc.defaults()["simulate.pvc.h"] and f.dof == 6
    plan_file_follower = pvc.Follower(pvc.solve(pvc.load_problem(LINE)))  # from a Result
    assert len(plan_file_follower) == len(f)
