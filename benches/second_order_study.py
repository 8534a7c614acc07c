#!/usr/bin/env python3
"""What a piecewise-linear s̈ would buy (issue 10): a study of the discretisation, not a solver.

pvc's discretisation (crates/pvc-opt/src/rows.rs) keeps `s̈ = a_k` constant on each interval
and holds every row at both of its end nodes. That holds the limits between the nodes, but
makes `T` first order in the grid size: on an arc where a limit binds, the limit on `s̈`
varies along the interval, and a constant `a_k` must stay below its smallest value.

The scheme studied here lets `s̈` vary linearly on each interval, `a(t) = aL_k + δ_k t`
(`t ∈ [0, 1]` across the interval, a jump allowed at the nodes), so `b = ṡ²` is quadratic:
`b(t) = b_k + Δs_k (2 aL_k t + δ_k t²)`, and `b_{k+1} = b_k + Δs_k (aL_k + aR_k)` — the
trapezoidal rule, second order. `δ_k` is one more unknown per interval. Every row is imposed
at `t = 0, 1/2, 1` of each interval, tightened by a bound on its deviation between those
samples: the row `f'(s) a + f''(s) b` has second derivative `4 Δs f'' δ + O(Δs²)` in `t`, so
between samples `h = 1/2` apart it deviates from its chord by at most
`h²/8 · 4 Δs max|f''| |δ|` (the `O(Δs²)` rest is not bounded here). The velocity rows are held
at 11 samples of the quadratic `b`. The objective is the time of the quadratic `b`, two
half-interval terms `Δs/(√b_k + √b_m) + Δs/(√b_m + √b_{k+1})` (`b_m` = `b` at mid-interval);
the `T` reported is the exact integral `∫ ds/√b` of the profile, and the dense violation is
that of the profile's own `a(t)`, `b(t)` at 40 points per interval. The last column follows
the same node values `b_k` as pvc-core follows a plan today (`b` linear, `s̈` constant on each
interval; `compare_peers.dense_worst`).

Both schemes solve the same fixture on pvc's own grid (`solve_problem --export`: the 6-axis
spline through 8 waypoints, joint velocity and acceleration limits, rest to rest). pvc's
column is its answer as shipped (`--backend auto`), judged by `compare_peers.dense_worst`.

Usage (from the workspace root, venv from benches/peers-requirements.txt):

    cargo build --release -p pvc-benches --example solve_problem
    /work/tgt/solverbench-venv/bin/python benches/second_order_study.py --intervals 100 1000

Figures and what they mean for pvc: benches/README.md, "A second-order discretisation".
Units: s, rad, rad/s, rad/s²; `s ∈ [0, 1]`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile

import numpy as np
from scipy.integrate import quad

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_peers import Problem, default_binary, dense_worst, run_ours  # noqa: E402

# The continuous optimum of the fixture, s: first-order extrapolation of pvc's T from
# N = 40 000 and 100 000 (benches/README.md, "Side by side with peers").
T_INF = 1.325484
MID_SAMPLES = (0.0, 0.5, 1.0)
VELOCITY_SAMPLES = 11
CHECK_POINTS = 40


VARIANTS = {
    "margin": (MID_SAMPLES, True),  # the scheme of the module docs
    "midpoint": (MID_SAMPLES, False),  # rows at 0, ½, 1 without the curvature margin
    "ends": ((0.0, 1.0), False),  # rows at the nodes only: nothing holds them in between
    # the scheme with the nodes' time formula as objective: what pvc-opt's second order solves
    "nodes": (MID_SAMPLES, True, "nodes"),
}


def solve_linear_accel(prob: Problem, samples=MID_SAMPLES, margin=True, objective="half"):
    """The piecewise-linear-s̈ scheme on `prob.grid` with the rows at `samples` (fractions of
    each interval), tightened by the curvature margin if `margin`, minimising the time of the
    quadratic `b` by half intervals (`objective="half"`) or the nodes' formula (`"nodes"`,
    `Σ 2Δs/(√b_k + √b_{k+1})`): `(b, aL, δ)` or raises."""
    import cvxpy as cp

    s = prob.grid
    n, ds = len(s) - 1, np.diff(s)
    b, dl, w = cp.Variable(n + 1), cp.Variable(n), cp.Variable(n)
    a_left = cp.multiply(b[1:] - b[:-1], 1.0 / (2.0 * ds)) - dl / 2.0
    b_at = lambda t: b[:-1] + cp.multiply(ds, 2.0 * t * a_left + t * t * dl)  # noqa: E731
    cons = [b >= 0.0, b[0] == 0.0, b[n] == 0.0, w >= dl, w >= -dl]
    h = max(np.diff(samples))
    curv = np.max([np.abs(prob.eval(s[:-1] + t * ds)[2]) for t in np.linspace(0, 1, 11)], axis=0)
    for t in samples:
        _, dq, ddq = prob.eval(s[:-1] + t * ds)
        a_t, b_t = a_left + t * dl, b_at(t)
        for j in range(prob.dof):
            acc = cp.multiply(dq[:, j], a_t) + cp.multiply(ddq[:, j], b_t)
            tight = cp.multiply(h * h / 8.0 * 4.0 * ds * curv[:, j], w) if margin else 0.0
            cons += [acc + tight <= prob.qdd_max[j], acc - tight >= prob.qdd_min[j]]
    for t in np.linspace(0.0, 1.0, VELOCITY_SAMPLES):
        _, dq, _ = prob.eval(s[:-1] + t * ds)
        bmax = np.min(prob.qd_max[None, :] ** 2 / np.maximum(dq**2, 1e-300), axis=1)
        cons.append(b_at(t) <= bmax)
    b_mid = b_at(0.5)
    half = lambda x, y: cp.multiply(ds / 2.0, 2.0 * cp.inv_pos(cp.sqrt(x) + cp.sqrt(y)))  # noqa: E731
    if objective == "nodes":
        time = cp.sum(cp.multiply(2.0 * ds, cp.inv_pos(cp.sqrt(b[:-1]) + cp.sqrt(b[1:]))))
    else:
        time = cp.sum(half(b[:-1], b_mid) + half(b_mid, b[1:]))
    problem = cp.Problem(cp.Minimize(time), cons)
    problem.solve(solver=cp.CLARABEL)
    if b.value is None:
        raise RuntimeError(f"cvxpy: {problem.status}")
    bv = np.maximum(np.asarray(b.value), 0.0)
    dv = np.asarray(dl.value)
    return bv, (bv[1:] - bv[:-1]) / (2.0 * ds) - dv / 2.0, dv


def judge_linear_accel(prob: Problem, b, a_left, dl):
    """Exact `T` of the quadratic-`b` profile and its own dense violation (with where)."""
    s = prob.grid
    ds = np.diff(s)
    t_total = 0.0
    for k in range(len(ds)):
        bq = lambda t, k=k: max(b[k] + ds[k] * (2.0 * a_left[k] * t + dl[k] * t * t), 1e-300)  # noqa: E731
        t_total += ds[k] * quad(lambda t: 1.0 / math.sqrt(bq(t)), 0.0, 1.0, limit=100)[0]
    t = np.linspace(0.0, 1.0, CHECK_POINTS + 1)
    ss = (s[:-1, None] + t[None, :] * ds[:, None]).ravel()
    aa = (a_left[:, None] + t[None, :] * dl[:, None]).ravel()
    bb = np.maximum(b[:-1, None] + ds[:, None] * (2.0 * a_left[:, None] * t + dl[:, None] * t * t), 0.0).ravel()
    _, dq, ddq = prob.eval(ss)
    vel = (dq**2 * bb[:, None] - prob.qd_max**2) / prob.qd_max**2
    acc = dq * aa[:, None] + ddq * bb[:, None]
    acc = np.maximum((acc - prob.qdd_max) / np.abs(prob.qdd_max), (prob.qdd_min - acc) / np.abs(prob.qdd_min))
    worst = max(float(vel.max()), float(acc.max()), 0.0)
    return t_total, worst


def stage_polytope(prob: Problem, k: int):
    """Interval `k` of the scheme as `A z ≤ h` in `z = (b_k, b_{k+1}, δ_k, w_k)`, `w_k ≥ |δ_k|`:
    the same rows, samples and margin as `solve_linear_accel`."""
    s = prob.grid
    ds = s[k + 1] - s[k]
    # aL = (y − x)/(2Δs) − δ/2, a(t) = aL + δ t, b(t) = (1 − t) x + t y + Δs (t² − t) δ
    a_coef = lambda t: np.array([-0.5 / ds, 0.5 / ds, t - 0.5, 0.0])  # noqa: E731
    b_coef = lambda t: np.array([1.0 - t, t, ds * (t * t - t), 0.0])  # noqa: E731
    h2 = max(np.diff(MID_SAMPLES))
    curv = np.max(np.abs(prob.eval(s[k] + np.linspace(0, 1, 11) * ds)[2]), axis=0)
    rows, rhs = [], []
    for t in MID_SAMPLES:
        _, dq, ddq = (v[0] for v in prob.eval(np.array([s[k] + t * ds])))
        for j in range(prob.dof):
            row, margin = dq[j] * a_coef(t) + ddq[j] * b_coef(t), np.array([0, 0, 0, h2 * h2 / 2.0 * ds * curv[j]])
            rows += [row + margin, -row + margin]
            rhs += [prob.qdd_max[j], -prob.qdd_min[j]]
    for t in np.linspace(0.0, 1.0, VELOCITY_SAMPLES):
        dq = prob.eval(np.array([s[k] + t * ds]))[1][0]
        rows.append(b_coef(t))
        rhs.append(np.min(prob.qd_max**2 / np.maximum(dq**2, 1e-300)))
    rows += [np.array([0.0, 0.0, 1.0, -1.0]), np.array([0.0, 0.0, -1.0, -1.0])]
    rhs += [0.0, 0.0]
    return np.array(rows), np.array(rhs)


def reachability_sweep(prob: Problem):
    """The reachability sweep of `crates/pvc-opt/src/reach` on the scheme's 4-variable stages
    (HiGHS LPs): controllable sets backwards, the greedy largest `b_{k+1}` forwards, and the
    envelope `u` that bounds every feasible profile. Returns `(b, δ, u, nodes below u)`."""
    from scipy.optimize import linprog

    n = len(prob.grid) - 1
    stages = [stage_polytope(prob, k) for k in range(n)]
    free, nonneg = (None, None), (0.0, None)

    def extreme(k, c, x_range, y_range):
        r = linprog(c, A_ub=stages[k][0], b_ub=stages[k][1], bounds=[x_range, y_range, free, nonneg], method="highs")
        if r.status != 0:
            raise RuntimeError(f"stage {k}: {r.message}")
        return r.x

    ctrl = [(0.0, 0.0)] * (n + 1)
    for k in range(n - 1, -1, -1):
        x_range = (0.0, None) if k > 0 else (0.0, 0.0)
        ctrl[k] = (extreme(k, [1, 0, 0, 0], x_range, ctrl[k + 1])[0], extreme(k, [-1, 0, 0, 0], x_range, ctrl[k + 1])[0])
    b, u, dl = np.zeros(n + 1), np.zeros(n + 1), np.zeros(n)
    for k in range(n):
        z = extreme(k, [0, -1, 0, 0], (b[k], b[k]), ctrl[k + 1])
        b[k + 1], dl[k] = z[1], z[2]
        u[k + 1] = extreme(k, [0, -1, 0, 0], (ctrl[k][0], min(ctrl[k][1], u[k])), ctrl[k + 1])[1]
    below = int(np.sum(u > b * (1.0 + 1e-9) + 1e-12))
    return b, dl, u, below


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--intervals", type=int, nargs="+", default=[100, 1000])
    ap.add_argument("--binary", default=default_binary())
    ap.add_argument("--variants", nargs="+", choices=sorted(VARIANTS), default=["margin"])
    ap.add_argument("--uniform", action="store_true", help="a uniform grid instead of pvc's (knots not nodes)")
    ap.add_argument("--sweep", action="store_true", help="also solve the scheme by a reachability sweep")
    ap.add_argument("--ours", action="store_true",
                    help="also pvc-opt's second order (solve_problem --discretisation second_order) against 'nodes'")
    args = ap.parse_args()
    if not os.path.exists(args.binary):
        print(f"{args.binary} not found: cargo build --release -p pvc-benches --example solve_problem", file=sys.stderr)
        return 2
    print("| N | scheme | T (s) | above T∞ | dense violation | max |δ| (1/s²) | followed with b linear |")
    print("|---|---|---|---|---|---|---|")
    for n in args.intervals:
        with tempfile.TemporaryDirectory() as tmp:
            export = os.path.join(tmp, "problem.json")
            ours = run_ours(args.binary, "limits", n, 1, export, backend="auto")
            with open(export) as f:
                prob = Problem.from_json(json.load(f))
        if args.uniform:
            prob.grid = np.linspace(0.0, 1.0, n + 1)
        else:
            b_pvc = np.asarray(prob.ours["b"], dtype=float)
            t_pvc = float(ours["traversal_time_s"])
            dense_pvc, _ = dense_worst(prob, b_pvc)
            print(f"| {n} | pvc (constant s̈, rows at both ends) | {t_pvc:.7f} | {(t_pvc - T_INF) / T_INF:+.2e} "
                  f"| {dense_pvc:.1e} | 0 | {dense_pvc:.1e} |")
        for name in args.variants:
            b, a_left, dl = solve_linear_accel(prob, *VARIANTS[name])
            t_lin, dense_lin = judge_linear_accel(prob, b, a_left, dl)
            # the same node values followed as pvc-core follows a plan: b linear, s̈ constant
            as_linear, _ = dense_worst(prob, b)
            grid = "uniform" if args.uniform else "pvc's grid"
            print(f"| {n} | linear s̈, {name} ({grid}) | {t_lin:.7f} | {(t_lin - T_INF) / T_INF:+.2e} "
                  f"| {dense_lin:.1e} | {np.max(np.abs(dl)):.1f} | {as_linear:.1e} |", flush=True)
        if args.sweep:
            report_sweep(prob, n)
        if args.ours and not args.uniform:
            report_ours(prob, n, args.binary)
    return 0


def report_ours(prob: Problem, n: int, binary: str):
    """pvc-opt's second order on the same grid, judged as the study's profiles are, against
    this script's convex model of the same scheme (variant `nodes`, cvxpy + Clarabel)."""
    with tempfile.TemporaryDirectory() as tmp:
        export = os.path.join(tmp, "problem.json")
        ours = run_ours(binary, "limits", n, 1, export, backend="auto", discretisation="second_order")
        with open(export) as f:
            doc = json.load(f)
    if not np.array_equal(np.asarray(doc["grid"]), prob.grid):
        raise RuntimeError("pvc's second order solved on another grid")
    ds = np.diff(prob.grid)
    b, dl = np.asarray(doc["result"]["b"]), np.asarray(doc["result"]["delta"])
    t_ours, dense = judge_linear_accel(prob, b, (b[1:] - b[:-1]) / (2.0 * ds) - dl / 2.0, dl)
    b_cvx, _, _ = solve_linear_accel(prob, *VARIANTS["nodes"])
    t_of = lambda v: float(np.sum(2.0 * ds / (np.sqrt(v[:-1]) + np.sqrt(v[1:]))))  # noqa: E731
    print(f"| {n} | pvc-opt second order ({ours['backend']}) | {t_ours:.7f} | {(t_ours - T_INF) / T_INF:+.2e} "
          f"| {dense:.1e} | {np.max(np.abs(dl)):.1f} | — |")
    print(f"  pvc-opt vs the convex model 'nodes': objective {(t_of(b) - t_of(b_cvx)) / t_of(b_cvx):+.1e}, "
          f"max |Δb| {np.max(np.abs(b - b_cvx)) / np.max(b_cvx):.1e} of max b", flush=True)


def report_sweep(prob: Problem, n: int):
    """The sweep's answer against the convex model's (variant `margin`), and its gap bound."""
    t_socp, _ = judge_linear_accel(prob, *solve_linear_accel(prob))
    b, dl, u, below = reachability_sweep(prob)
    ds = np.diff(prob.grid)
    t_sweep, dense = judge_linear_accel(prob, b, (b[1:] - b[:-1]) / (2.0 * ds) - dl / 2.0, dl)
    # T decreases in every b_k: T(u) ≤ T(b*) ≤ T(b), in the nodes' formula (the sweep's
    # objective, a second-order approximation of the quadratic b's exact time)
    t_of = lambda v: float(np.sum(2.0 * ds / (np.sqrt(v[:-1]) + np.sqrt(v[1:]))))  # noqa: E731
    gap = (t_of(b) - t_of(u)) / t_of(b)
    print(f"  sweep, N = {n}: T = {t_sweep:.9f} s ({(t_sweep - t_socp) / t_socp:+.1e} against the convex model), "
          f"dense {dense:.1e}, {below} nodes below the envelope, proven gap {gap:.1e} of T", flush=True)


if __name__ == "__main__":
    sys.exit(main())
