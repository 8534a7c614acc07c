"""solve() from Python: the generic coefficient form against the built-in models, smoothing,
the IRB140 example, GIL release, and every bad input raising a PvcError with a message."""
import pathlib
import re
import threading

import numpy as np
import pytest

import pvc

QD_MAX = np.array([1.0, 1.2, 1.5])
QDD_MAX = np.array([4.0, 5.0, 6.0])


@pytest.fixture(scope="module")
def spline():
    w = np.array([[0.0, 0.0, 0.0], [0.5, 0.3, -0.2], [0.9, 0.2, 0.4], [1.2, -0.3, 0.6]])
    return pvc.Spline.through_waypoints(w)


def rigid_coefficients(path, s, M, D):
    """m, c, d, g of M q'' + D q' = tau along the path, computed in numpy (eq. 2.14-2.15)."""
    _, dq, ddq = path.evaluate(s)
    return dq @ M.T, ddq @ M.T, dq @ D.T, np.zeros_like(dq)


def test_generic_coefficient_form_reproduces_linear_dynamics(spline):
    M = np.array([[1.0, 0.2, 0.0], [0.2, 1.5, 0.1], [0.0, 0.1, 0.8]])
    D = np.diag([0.5, 0.3, 0.4])
    n_int = 300
    s = np.linspace(0.0, 1.0, n_int + 1)
    m, c, d, g = rigid_coefficients(spline, s, M, D)
    generic = pvc.GridConstraint(s, m, c, d, g, lo=-2.0, hi=2.0)
    builtin = pvc.LinearDynamics(M, D, -2.0, 2.0)
    ours = pvc.solve(spline, generic, refinement=False)  # solved on the coefficient grid
    ref = pvc.solve(spline, builtin, grid=s, refinement=False)
    assert ours.intervals == n_int == generic.intervals
    np.testing.assert_allclose(ours.s, s, atol=1e-15)
    # rows are identical at every collocation point, so the two problems are the same
    assert ours.T == pytest.approx(ref.T, rel=1e-6)
    np.testing.assert_allclose(ours.v1, ref.v1, atol=1e-5)
    np.testing.assert_allclose(ours.tau, ref.tau, atol=1e-5)
    assert ours.tau_joints == [0, 1, 2]


def test_generic_form_accepts_per_point_bounds_and_other_kinds(spline):
    s = np.linspace(0.0, 1.0, 101)
    _, dq, _ = spline.evaluate(s)
    zeros = np.zeros_like(dq)
    # joint velocity limits written as rows on b: (f')^2 b <= qd_max^2
    vel = pvc.GridConstraint(s, zeros, dq**2, zeros, zeros, lo=-np.inf, hi=np.tile(QD_MAX**2, (101, 1)), kind="velocity")
    a = pvc.solve(spline, vel, pvc.AccelerationLimits(QDD_MAX))
    b = pvc.solve(spline, pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX), intervals=100)
    assert a.T == pytest.approx(b.T, rel=2e-3)  # b-caps are interpolated between nodes
    assert a.tau.shape == (101, 0)


def test_a_single_row_on_no_joint_or_on_one_joint_is_a_grid_constraint(spline):
    # one b <= bmax(s) row on the 3-joint path: bmax = min_i qd_max_i^2 / f_i'^2, the velocity
    # limits as one row; on the same grid the problem is the velocity limits' to the b-cap
    s = np.linspace(0.0, 1.0, 101)
    _, dq, _ = spline.evaluate(s)
    bmax = np.min(QD_MAX**2 / np.maximum(dq**2, 1e-300), axis=1)
    one, zero = np.ones_like(s), np.zeros_like(s)
    cap = pvc.GridConstraint(s, zero, one, zero, zero, -np.inf, bmax)
    acc = pvc.AccelerationLimits(QDD_MAX)
    a = pvc.solve(spline, cap, acc, refinement=False)
    b = pvc.solve(spline, pvc.VelocityLimits(QD_MAX), acc, grid=s, refinement=False)
    assert a.T == pytest.approx(b.T, rel=2e-3)  # b-caps are interpolated between nodes
    assert ("user", 0) in a.binding
    # the same row placed on joint 2 (0-based 1): labelled with it, same problem
    on_q2 = pvc.GridConstraint(s, zero[:, None], one[:, None], zero[:, None], zero[:, None], -np.inf, bmax[:, None], kind="velocity", joints=[1])
    c = pvc.solve(spline, on_q2, acc, refinement=False)
    assert c.T == a.T
    assert ("velocity", 1) in c.binding
    with pytest.raises(pvc.ModelError, match="2 joints given for 1 rows"):
        pvc.GridConstraint(s, zero, one, zero, zero, -np.inf, bmax, joints=[None, 0])
    with pytest.raises(pvc.SolveError, match="on joint q5, but the path has 3 joints"):
        pvc.solve(spline, pvc.GridConstraint(s, zero, one, zero, zero, -np.inf, bmax, joints=[4]), acc)


def test_every_result_estimates_its_discretisation_error(spline):
    limits = (pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX))
    coarse = pvc.solve(spline, *limits, intervals=100, refinement=False)
    fine = pvc.solve(spline, *limits, intervals=4000, refinement=False, error_estimate=False)
    assert fine.t_error_estimate is None
    shown = re.search(r"t_error_estimate=([-+0-9.e]+) s", repr(coarse))
    assert shown and float(shown.group(1)) == pytest.approx(coarse.t_error_estimate, rel=1e-2)
    # first order: the estimate of the N = 100 error is within a factor 2 of T_100 - T_4000
    error = coarse.time_optimal - fine.time_optimal
    assert 0.5 < coarse.t_error_estimate / error < 2.0


def test_smoothing_keeps_time_within_epsilon_and_is_smoother(spline):
    limits = (pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX))
    opt = pvc.solve(spline, *limits, intervals=200, backend="socp")
    smooth = pvc.solve(spline, limits, intervals=200, smoothing=pvc.Smoothing(0.02))
    assert smooth.time_optimal == pytest.approx(opt.T, rel=1e-6)
    assert opt.T < smooth.T <= 1.02 * opt.T * (1 + 1e-6)
    assert smooth.roughness()[0] < opt.roughness()[0]
    assert smooth.smoothing_iterations >= 1
    assert pvc.solve(spline, *limits, intervals=50, smoothing=True).smoothing_iterations >= 1
    assert pvc.solve(spline, *limits, intervals=50, smoothing=0.05).T <= 1.05 * pvc.solve(spline, *limits, intervals=50).T * (1 + 1e-6)


def test_irb140_example_solves_with_the_thesis_models():
    import pathlib
    csv = pathlib.Path(__file__).resolve().parents[2] / "examples" / "irb140_path.csv"
    samples = np.loadtxt(csv, delimiter=",", skiprows=1)
    path, report = pvc.Spline.fit_recording(samples, 1e-3)
    models = pvc.JointModels.irb140()
    np.testing.assert_allclose(models.u_max, 0.05 * np.array([3.49, 3.49, 4.53, 6.28, 6.28, 7.85]))
    r = pvc.solve(path, models, intervals=200)
    assert r.backend == "scp" and r.scp_converged
    assert r.collocation_violation <= 1e-6
    # the first grid holds every knot of the fit and at least the 200 intervals asked for, split
    # where the limits need it (issue 15); refinement then meets the target (measured: one
    # round for this unsmoothed solve, none for examples/02_irb140.toml with its smoothing)
    rf = r.refinement
    assert rf["outcome"] == "target_met" and r.dense_violation <= rf["target"] == 1e-3
    assert set(path.breaks) <= set(r.s)
    assert rf["history"][0][0] >= 200 and rf["history"][-1] == (r.intervals, r.dense_violation, r.T)
    assert len(rf["history"]) == rf["rounds"] + 1
    assert np.all(np.diff(r.s) > 0) and r.s[0] == 0.0 and r.s[-1] == 1.0
    coarse = pvc.solve(path, models, intervals=200, refinement=False)
    assert coarse.refinement is None and coarse.intervals == 200
    assert coarse.dense_violation > 1e-3  # what refinement fixed
    assert np.all(np.abs(r.tau_normalized) <= 1 + 1e-6)
    assert r.T > 0 and r.solve_time > 0 and r.iterations > 0


def test_a_sweep_proven_within_scp_tolerance_is_kept_and_its_gap_reported():
    # the thesis's IRB140 joint models (velocity-linear rows) at N = 1000: the sweep proves
    # its answer within 4.8e-6 of T, under the default scp_tolerance of 1e-5
    problem = pvc.load_problem(str(pathlib.Path(__file__).parents[1] / "data" / "waypoints_joint_models.toml"))
    r = pvc.solve(problem, intervals=1000, refinement=False, error_estimate=False)
    assert (r.backend, r.status) == ("reachability", "solved")
    o = r.optimality
    assert not o["certified"] and 0.0 < o["gap_bound"] <= 1e-5 * r.T
    assert abs(o["time_lower_bound"] + o["gap_bound"] - r.T) <= 1e-9 * r.T
    shown = re.search(r"gap_bound=([-+0-9.e]+) s", repr(r))
    assert shown and float(shown.group(1)) == pytest.approx(o["gap_bound"], rel=1e-2)
    assert "t_error_estimate" not in repr(r)
    # asked for more than the sweep proves, SCP answers; its T lies within the proven gap
    strict = pvc.solve(problem, intervals=1000, refinement=False, error_estimate=False, scp_tolerance=1e-7)
    assert strict.backend == "scp" and strict.optimality["gap_bound"] is None
    assert o["time_lower_bound"] * (1 - 1e-12) <= strict.T <= r.T * (1 + 1e-7)


def test_an_explicit_grid_is_used_as_given(spline):
    grid = np.concatenate([np.linspace(0.0, 0.5, 40, endpoint=False), np.linspace(0.5, 1.0, 161)])
    limits = (pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX))
    r = pvc.solve(spline, *limits, grid=grid, refinement=False)
    np.testing.assert_array_equal(r.s, grid)
    assert r.intervals == 200
    uniform = pvc.solve(spline, *limits, intervals=200, refinement=False)
    assert r.T == pytest.approx(uniform.T, rel=1e-2)


def test_solve_releases_the_gil_while_it_runs(spline):
    started, progressed = threading.Event(), []
    limits = (pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX))

    def work():
        started.set()
        pvc.solve(spline, *limits, intervals=20000, backend="socp", refinement=False)

    thread = threading.Thread(target=work)
    thread.start()
    started.wait()
    while thread.is_alive():  # runs only if the solver thread does not hold the GIL
        progressed.append(1)
        thread.join(0.001)
    assert len(progressed) > 1


BAD_SOLVES = [
    (lambda sp: pvc.solve(sp), pvc.InputError, "at least one constraint"),
    (lambda sp: pvc.solve("path", pvc.VelocityLimits(QD_MAX)), pvc.InputError, "expected a pvc.Path"),
    (lambda sp: pvc.solve(sp, "limits"), pvc.InputError, "expected pvc.Constraint"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits([1.0, 1.0])), pvc.ModelError, "2 joints but the path has 3"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), intervals=0), pvc.InputError, "`intervals`: is 0; must be at least 1"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), intervals=-5), pvc.InputError, "intervals"),
    (lambda sp: pvc.solve(sp, pvc.AccelerationLimits(QDD_MAX), s_dot_start=-1.0), pvc.InputError, "`s_dot_start`: is -1"),
    (lambda sp: pvc.solve(sp, pvc.AccelerationLimits(QDD_MAX), s_dot_end=float("nan")), pvc.InputError, "`s_dot_end`: is NaN"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX), s_dot_start=100.0), pvc.InfeasibleError, "start"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), backend="ipopt"), pvc.InputError, "backend"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), smoothing="yes"), pvc.InputError, "smoothing"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX), smoothing=-0.1), pvc.InputError, "`smoothing.epsilon`: is -0.1; must be in (0, 1]"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), scp_tolerance=0.0), pvc.InputError, "`scp_tolerance`: is 0; must be in (0, 1)"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), dense_factor=0), pvc.InputError, "dense_factor"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), grid=[0, 1], intervals=5), pvc.InputError, "either intervals or grid"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), grid=[0.5]), pvc.InputError, "grid: need at least 2 points"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), grid=[0, np.nan, 1]), pvc.InputError, "grid: non-finite"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), grid=[0, 0.7, 0.3, 1]), pvc.SolveError, "grid"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), refinement="fine"), pvc.InputError, "refinement"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), refinement={"rounds": 3}), pvc.InputError, "unknown key"),
    (lambda sp: pvc.solve(sp, pvc.VelocityLimits(QD_MAX), refinement={"target": -1.0}), pvc.InputError, "`refinement.target`: is -1; must be > 0"),
    (lambda sp: pvc.solve(sp, pvc.GridConstraint([0, 1], *([[[0.0] * 3] * 2] * 4), -1, 1), intervals=10), pvc.SolveError, "nothing limits the speed"),
    (lambda sp: pvc.solve(sp, pvc.GridConstraint([0, 1], [[0.0] * 3] * 2, [[0.0] * 3] * 2, [[0.0] * 3] * 2, [[5.0] * 3] * 2, -1, 1)), pvc.InfeasibleError, "infeasible at s = 0"),
]


@pytest.mark.parametrize("call, error, words", BAD_SOLVES)
def test_bad_solve_input_raises_a_pvc_error_with_a_message(spline, call, error, words):
    with pytest.raises(error) as info:
        call(spline)
    assert words in str(info.value), str(info.value)


BAD_MODELS = [
    (lambda: pvc.JointModels([1.0, 0.0], 0.02, -1, 1), pvc.ModelError, "q2"),
    (lambda: pvc.JointModels([1.0, 1.0], [0.02, -0.01], -1, 1), pvc.ModelError, "q2"),
    (lambda: pvc.JointModels([1.0, 1.0], 0.02, [1, -1], [-1, 1]), pvc.ModelError, "lower bound 1 is not below upper bound -1"),
    (lambda: pvc.JointModels([1.0, 1.0], 0.02, -1, [1, 1, 1]), pvc.InputError, "u_max: expected 2 values"),
    (lambda: pvc.JointModels([1.0, np.nan], 0.02, -1, 1), pvc.ModelError, "not finite"),
    (lambda: pvc.LinearDynamics(np.eye(2), np.eye(3), -1, 1), pvc.ModelError, "D"),
    (lambda: pvc.LinearDynamics(np.ones((2, 3)), np.eye(2), -1, 1), pvc.ModelError, "M"),
    (lambda: pvc.LinearDynamics([1.0, 1.0], [0.0, 0.0], 1, -1), pvc.ModelError, "not below"),
    (lambda: pvc.LinearDynamics([[1.0, np.inf], [0, 1]], np.zeros((2, 2)), -1, 1), pvc.ModelError, "not finite"),
    (lambda: pvc.VelocityLimits([1.0, 0.0]), pvc.ModelError, "must be positive"),
    (lambda: pvc.VelocityLimits([1.0, -2.0]), pvc.ModelError, "q2"),
    (lambda: pvc.VelocityLimits([[1.0]]), pvc.InputError, "1-D"),
    (lambda: pvc.AccelerationLimits([1.0, 2.0], [-1.0, 3.0]), pvc.ModelError, "q2"),
    (lambda: pvc.GridConstraint([0, 1], [[1.0]], [[0.0]], [[0.0]], [[0.0]], -1, 1), pvc.InputError, "m: expected shape (2, n)"),
    (lambda: pvc.GridConstraint([0, 1], [[1.0]] * 2, [[0.0]] * 3, [[0.0]] * 2, [[0.0]] * 2, -1, 1), pvc.InputError, "c: expected shape (2, 1)"),
    (lambda: pvc.GridConstraint([0, 0], [[1.0]] * 2, [[0.0]] * 2, [[0.0]] * 2, [[0.0]] * 2, -1, 1), pvc.ModelError, "not strictly increasing"),
    (lambda: pvc.GridConstraint([0, 1], [[1.0]] * 2, [[np.nan]] * 2, [[0.0]] * 2, [[0.0]] * 2, -1, 1), pvc.ModelError, "c of q1 is NaN at s = 0"),
    (lambda: pvc.GridConstraint([0, 1], [[1.0]] * 2, [[0.0]] * 2, [[0.0]] * 2, [[0.0]] * 2, 1, 1), pvc.ModelError, "not below"),
    (lambda: pvc.GridConstraint([0, 1], [[1.0]] * 2, [[0.0]] * 2, [[0.0]] * 2, [[0.0]] * 2, -1, 1, kind="torque"), pvc.InputError, "kind"),
    (lambda: pvc.GridConstraint([0], [[1.0]], [[0.0]], [[0.0]], [[0.0]], -1, 1), pvc.InputError, "at least 2 grid points"),
    (lambda: pvc.Smoothing(0.02, max_iterations=0), pvc.InputError, "max_iterations"),
]


@pytest.mark.parametrize("make, error, words", BAD_MODELS)
def test_bad_model_input_raises_where_the_model_is_built(make, error, words):
    with pytest.raises(error) as info:
        make()
    assert words in str(info.value), str(info.value)


def test_model_arguments_accept_scalars_lists_ints_and_non_contiguous_arrays(spline):
    qd = np.array([[1.0, 9.0], [1.2, 9.0], [1.5, 9.0]])[:, 0]  # non-contiguous view
    assert not qd.flags.c_contiguous
    a = pvc.solve(spline, pvc.VelocityLimits(qd), pvc.AccelerationLimits([4, 5, 6]), intervals=100)
    b = pvc.solve(spline, pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX), intervals=100)
    assert a.T == b.T
    m = pvc.JointModels(np.array([1, 1, 1]), 0.02, -0.5, np.float32(0.5))
    np.testing.assert_array_equal(m.u_min, [-0.5] * 3)
    np.testing.assert_array_equal(m.T, [0.02] * 3)


def test_the_second_order_discretisation_from_a_keyword_and_from_a_file(spline, tmp_path):
    limits = (pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX))
    first = pvc.solve(spline, *limits, intervals=200, refinement=False)
    second = pvc.solve(spline, *limits, intervals=200, refinement=False, discretisation="second_order")
    assert (first.discretisation, second.discretisation) == ("first_order", "second_order")
    assert np.all(first.delta == 0) and first.delta.shape == (200,) and np.any(np.abs(second.delta) > 1e-3)
    # faster, with an error estimate an order of magnitude smaller, the limits still held
    assert second.T < first.T and 0 < second.t_error_estimate < 0.1 * first.t_error_estimate
    assert second.dense_violation < 1e-3
    # v2 at an interior node: the mean of the two intervals' s_ddot at that node, a ∓ delta/2
    k = 100
    v2 = 0.5 * (second.a[k - 1] + 0.5 * second.delta[k - 1] + second.a[k] - 0.5 * second.delta[k])
    assert second.v2[k] == pytest.approx(v2, rel=1e-12, abs=1e-12)
    traj = second.trajectory(0.002)
    assert traj.t[-1] == pytest.approx(second.T, rel=1e-12)
    # the same problem as a file (its waypoints are the fixture's spline knots) gives the same T
    q = np.asarray(spline.evaluate(np.asarray(spline.breaks))[0])
    rows = ",\n".join("[" + ", ".join(repr(float(x)) for x in row) + "]" for row in q)
    (tmp_path / "p.toml").write_text(
        f'[path]\nkind = "waypoints"\npoints = [\n{rows}\n]\n\n'
        f'[[constraint]]\nkind = "velocity_limits"\nmax = {list(map(float, QD_MAX))}\n\n'
        f'[[constraint]]\nkind = "acceleration_limits"\nmax = {list(map(float, QDD_MAX))}\n\n'
        '[grid]\nintervals = 200\nrefinement = false\ndiscretisation = "second_order"\n'
    )
    from_file = pvc.solve(pvc.load_problem(str(tmp_path / "p.toml")))
    assert from_file.discretisation == "second_order"
    assert from_file.T == pytest.approx(second.T, rel=1e-9)


def test_the_second_order_on_the_damped_thesis_example_is_within_2e_5_s_of_its_exact_time(tmp_path):
    # M q'' + D q' = tau (velocity-linear rows), exact T = 4.340154008 s (tests/reference):
    # by SCP on a grid graded in time near rest
    line = pvc.Line([0.0, 0.0], [4.0, 1.0])
    model = pvc.LinearDynamics([1.0, 1.5], [0.5, 0.3], -1.0, 1.0)
    exact = 4.340154008
    first = pvc.solve(line, model, intervals=1000)
    second = pvc.solve(line, model, intervals=1000, discretisation="second_order")
    assert second.discretisation == "second_order" and second.backend == "scp"
    assert 0 < second.T - exact < 2e-5 < first.T - exact
    assert second.dense_violation < 1e-4 and 0.5 < second.t_error_estimate / (second.T - exact) < 2
    # the bundled example with its commented option on: within 2e-4 s at its 200 intervals
    text = (pathlib.Path(__file__).parents[2] / "examples" / "01_thesis_2axis.toml").read_text()
    (tmp_path / "p.toml").write_text(text.replace('# discretisation = "second_order"', 'discretisation = "second_order"'))
    from_file = pvc.solve(pvc.load_problem(str(tmp_path / "p.toml")))
    assert from_file.discretisation == "second_order" and 0 < from_file.T - exact < 2e-4
