#!/usr/bin/env python3
"""Side by side: pvc against toppra, copp-py and a hand-written cvxpy + Clarabel model.

Every tool sees the identical problem: the Rust example `solve_problem` exports the fixture's
spline coefficients, limits and grid to JSON (`--export`), and this script rebuilds the path
from those coefficients (scipy `PPoly`, the same piecewise cubic), evaluates `f, f', f''` on
the same grid and hands the same limits to every peer. Each tool's profile `b_k = ṡ²` is then
judged by the same two numbers:

* `T = Σ 2Δs_k / (√b_k + √b_{k+1})` (the time of the discretised profile, s);
* the dense violation: `b` linear in `s` on each interval, `a_k = (b_{k+1} − b_k)/(2Δs_k)`,
  every row re-evaluated at 10 points per interval from the path, as a fraction of its bound
  (velocity rows in `b` units, `f'² b ≤ q̇max²`, as in `crates/pvc-opt/src/rows.rs`).

Times are wall-clock seconds of one solve call as a user would make it (model building
included), the minimum over `--repeat` runs; for pvc, the solution's `solve_time` (rows,
SOCP, checks). Figures and the command that reproduced them: benches/README.md.

Usage (from the workspace root, venv from benches/peers-requirements.txt):

    cargo build --release -p pvc-benches --example solve_problem
    /work/tgt/solverbench-venv/bin/python benches/compare_peers.py --intervals 100 1000 10000
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PPoly

DENSE_FACTOR = 10


# ---------------------------------------------------------------------------------------
# The problem, as exported by the Rust example
# ---------------------------------------------------------------------------------------


@dataclass
class Problem:
    """The fixture: a piecewise cubic path, velocity and acceleration limits, a grid."""

    dof: int
    breaks: np.ndarray
    coeffs: np.ndarray  # (segments, dof, 4): c0 + c1 t + c2 t² + c3 t³, t = s - breaks[i]
    qd_max: np.ndarray
    qdd_min: np.ndarray
    qdd_max: np.ndarray
    grid: np.ndarray
    ours: dict = field(default_factory=dict)

    @staticmethod
    def from_json(doc: dict) -> "Problem":
        dof = doc["dof"]
        path = doc["path"]
        breaks = np.asarray(path["breaks"], dtype=float)
        coeffs = np.asarray(path["coeffs"], dtype=float).reshape(len(breaks) - 1, dof, 4)
        lim = doc["limits"]
        return Problem(
            dof=dof,
            breaks=breaks,
            coeffs=coeffs,
            qd_max=np.asarray(lim["qd_max"], dtype=float),
            qdd_min=np.asarray(lim["qdd_min"], dtype=float),
            qdd_max=np.asarray(lim["qdd_max"], dtype=float),
            grid=np.asarray(doc["grid"], dtype=float),
            ours=doc.get("result", {}),
        )

    def ppoly(self) -> PPoly:
        """scipy's PPoly wants the highest power first: c[3-p, segment, joint]."""
        c = np.transpose(self.coeffs[:, :, ::-1], (2, 0, 1))
        return PPoly(c, self.breaks)

    def eval(self, s: np.ndarray):
        """`f, f', f''` at `s`, each (len(s), dof)."""
        pp = self.ppoly()
        s = np.clip(s, self.breaks[0], self.breaks[-1])
        return pp(s), pp.derivative(1)(s), pp.derivative(2)(s)


def traversal_time(s: np.ndarray, b: np.ndarray) -> float:
    sd = np.sqrt(np.maximum(b, 0.0))
    den = sd[:-1] + sd[1:]
    if np.any(den <= 0.0):
        return math.inf
    return float(np.sum(2.0 * np.diff(s) / den))


def dense_violation(prob: Problem, b: np.ndarray) -> float:
    """Largest relative violation of the velocity and acceleration rows on a grid
    DENSE_FACTOR× denser than the solve grid (both ends of each interval included)."""
    return dense_worst(prob, b)[0]


def dense_worst(prob: Problem, b: np.ndarray) -> tuple[float, str]:
    """`dense_violation` and where it is: "velocity"/"acceleration", joint (1-based), `s`."""
    s = prob.grid
    b = np.maximum(np.asarray(b, dtype=float), 0.0)
    a = np.diff(b) / (2.0 * np.diff(s))
    frac = np.linspace(0.0, 1.0, DENSE_FACTOR + 1)
    ss = (s[:-1, None] + frac[None, :] * np.diff(s)[:, None]).ravel()
    bb = (b[:-1, None] + frac[None, :] * np.diff(b)[:, None]).ravel()
    aa = np.repeat(a, DENSE_FACTOR + 1)
    _, dq, ddq = prob.eval(ss)
    vel = (dq**2 * bb[:, None] - prob.qd_max[None, :] ** 2) / prob.qd_max[None, :] ** 2
    acc = dq * aa[:, None] + ddq * bb[:, None]
    acc_hi = (acc - prob.qdd_max[None, :]) / np.abs(prob.qdd_max[None, :])
    acc_lo = (prob.qdd_min[None, :] - acc) / np.abs(prob.qdd_min[None, :])
    acc_worst = np.maximum(acc_hi, acc_lo)
    worst, where = 0.0, "-"
    for kind, v in (("velocity", vel), ("acceleration", acc_worst)):
        i, j = np.unravel_index(np.argmax(v), v.shape)
        if v[i, j] > worst:
            worst, where = float(v[i, j]), f"{kind} q{j + 1} at s={ss[i]:.4f}"
    return worst, where


@dataclass
class Result:
    tool: str
    intervals: int
    time_s: float
    T: float
    status: str
    dense: float
    note: str = ""
    cpu_s: float = math.nan
    worst: str = ""
    b: np.ndarray | None = None  # the tool's b_k = ṡ², when it produced one


def best_of(repeat: int, fn):
    """Runs `fn` `repeat` times; returns (min wall time, last result). The min CPU time of
    this thread goes to LAST_CPU[0] (steadier than wall time on a busy machine;
    every peer here solves in the calling thread)."""
    best, best_cpu, out = math.inf, math.inf, None
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.thread_time()
        out = fn()
        best = min(best, time.perf_counter() - t0)
        best_cpu = min(best_cpu, time.thread_time() - c0)
    LAST_CPU[0] = best_cpu
    return best, out


LAST_CPU = [math.nan]


# ---------------------------------------------------------------------------------------
# Ours: the Rust example
# ---------------------------------------------------------------------------------------


def run_ours(binary: str, fixture: str, n: int, repeat: int, export: str, backend: str = "socp",
             discretisation: str = "first_order") -> dict:
    cmd = [binary, "--fixture", fixture, "--intervals", str(n), "--repeat", str(repeat), "--export", export,
           "--backend", backend, "--discretisation", discretisation]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if not out.stdout.strip():
        raise RuntimeError(f"{' '.join(cmd)} failed: {out.stderr.strip()}")
    return json.loads(out.stdout)  # {"status": "error", ...} when the solve failed


# ---------------------------------------------------------------------------------------
# toppra (seidel)
# ---------------------------------------------------------------------------------------


def run_toppra(prob: Problem, repeat: int) -> Result:
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint
    from toppra.interpolator import AbstractGeometricPath

    ta.setup_logging("WARNING")
    pp = prob.ppoly()
    derivs = [pp, pp.derivative(1), pp.derivative(2)]

    class CoeffPath(AbstractGeometricPath):
        """The exported piecewise cubic, for toppra."""

        def __call__(self, path_positions, order=0):
            return derivs[order](np.clip(path_positions, prob.breaks[0], prob.breaks[-1]))

        @property
        def dof(self):
            return prob.dof

        @property
        def path_interval(self):
            return np.array([prob.breaks[0], prob.breaks[-1]])

        @property
        def waypoints(self):
            return None

    path = CoeffPath()
    vlim = np.stack([-prob.qd_max, prob.qd_max], axis=1)
    alim = np.stack([prob.qdd_min, prob.qdd_max], axis=1)

    def solve():
        pc_vel = constraint.JointVelocityConstraint(vlim)
        pc_acc = constraint.JointAccelerationConstraint(alim)  # Interpolation: both ends
        inst = algo.TOPPRA([pc_vel, pc_acc], path, gridpoints=prob.grid, solver_wrapper="seidel")
        return inst.compute_parameterization(0.0, 0.0)

    t, (_sdd, sd, _v) = best_of(repeat, solve)
    if sd is None or np.any(np.isnan(sd)):
        return Result("toppra (seidel)", len(prob.grid) - 1, t, math.nan, "failed", math.nan)
    b = np.asarray(sd) ** 2
    return Result("toppra (seidel)", len(prob.grid) - 1, t, traversal_time(prob.grid, b), "ok", dense_violation(prob, b), b=b)


# ---------------------------------------------------------------------------------------
# copp-py: its Clarabel SOCP (COPP2, time objective) and its reachability (TOPP2-RA)
# ---------------------------------------------------------------------------------------


def copp_robot(prob: Problem):
    import copp_py as copp

    n1 = len(prob.grid)
    q, dq, ddq = prob.eval(prob.grid)
    robot = copp.Robot(prob.dof, capacity=n1)
    robot.append_s(prob.grid)
    robot.set_q(np.ascontiguousarray(q), np.ascontiguousarray(dq), np.ascontiguousarray(ddq), 0)
    robot.add_velocity_limits(prob.qd_max, -prob.qd_max, start_idx_s=0, length=n1)
    robot.add_acceleration_limits(prob.qdd_max, prob.qdd_min, start_idx_s=0, length=n1)
    return robot


def run_copp_socp(prob: Problem, repeat: int) -> Result:
    import copp_py as copp

    n = len(prob.grid) - 1

    def solve():
        robot = copp_robot(prob)
        problem = copp.solver.copp2_socp.Problem(robot, [copp.objective.Time(1.0)], (0, n), (0.0, 0.0))
        return copp.solver.copp2_socp.solve_expert(problem, copp.solver.copp2_socp.Options())

    t, res = best_of(repeat, solve)
    status = str(res.solver_status).split(".")[-1]
    if res.a is None:
        return Result("copp-py copp2_socp (Clarabel)", n, t, math.nan, status, math.nan, f"{res.iterations} it")
    b = np.asarray(res.a)
    return Result(
        "copp-py copp2_socp (Clarabel)", n, t, traversal_time(prob.grid, b), status,
        dense_violation(prob, b), f"{res.iterations} it", b=b,
    )


def run_copp_ra(prob: Problem, repeat: int) -> Result:
    import copp_py as copp

    n = len(prob.grid) - 1

    def solve():
        robot = copp_robot(prob)
        problem = copp.solver.topp2_ra.Problem(robot.constraints, (0, n), (0.0, 0.0))
        return copp.solver.topp2_ra.solve(problem)

    try:
        t, a = best_of(repeat, solve)
    except Exception as exc:  # report, do not abort the comparison
        return Result("copp-py topp2_ra", n, math.nan, math.nan, f"error: {exc}", math.nan)
    b = np.asarray(a)
    return Result("copp-py topp2_ra", n, t, traversal_time(prob.grid, b), "ok", dense_violation(prob, b), b=b)


# ---------------------------------------------------------------------------------------
# A plain cvxpy + Clarabel Verscheure model (no elimination, no pruning, no scaling)
# ---------------------------------------------------------------------------------------


def run_cvxpy(prob: Problem, repeat: int, collocation: str = "ends") -> Result:
    """`collocation="ends"`: the rows of both end nodes of every interval with its `a` (pvc's
    discretisation); `"midpoint"`: the rows once per interval at its midpoint with `a_k` and
    `b = (b_k + b_{k+1})/2` (Verscheure et al. 2009), velocity rows at the nodes."""
    import cvxpy as cp

    s = prob.grid
    n = len(s) - 1
    ds = np.diff(s)
    _, dq, ddq = prob.eval(s)
    _, dq_mid, ddq_mid = prob.eval(0.5 * (s[:-1] + s[1:]))
    tool = "cvxpy + Clarabel (plain)" if collocation == "ends" else "cvxpy + Clarabel (midpoint rows)"

    def solve():
        b = cp.Variable(n + 1)
        a = cp.Variable(n)
        c = cp.Variable(n + 1)  # c_k ≤ √b_k
        e = cp.Variable(n)  # e_k ≥ 1 / (c_k + c_{k+1})
        cons = [
            b[0] == 0.0,
            b[n] == 0.0,
            b[1:] - b[:-1] == 2.0 * cp.multiply(ds, a),
            b >= 0.0,
            # ‖(2, c_k + c_{k+1} − e_k)‖ ≤ c_k + c_{k+1} + e_k  ⇔  e_k (c_k + c_{k+1}) ≥ 1
            cp.SOC(c[:-1] + c[1:] + e, cp.vstack([2.0 * np.ones(n), c[:-1] + c[1:] - e])),
            # ‖(2 c_k, b_k − 1)‖ ≤ b_k + 1  ⇔  c_k² ≤ b_k
            cp.SOC(b + 1.0, cp.vstack([2.0 * c, b - 1.0])),
        ]
        for j in range(prob.dof):
            cons.append(cp.multiply(dq[:, j] ** 2, b) <= prob.qd_max[j] ** 2)
            if collocation == "ends":
                # the rows of both end nodes of every interval, with that interval's a
                accs = [cp.multiply(dq[nodes, j], a) + cp.multiply(ddq[nodes, j], b[nodes])
                        for nodes in (slice(0, n), slice(1, n + 1))]
            else:
                b_mid = 0.5 * (b[:-1] + b[1:])
                accs = [cp.multiply(dq_mid[:, j], a) + cp.multiply(ddq_mid[:, j], b_mid)]
            for acc in accs:
                cons += [acc <= prob.qdd_max[j], acc >= prob.qdd_min[j]]
        problem = cp.Problem(cp.Minimize(2.0 * ds @ e), cons)
        problem.solve(solver=cp.CLARABEL)
        return problem, b

    t, (problem, b) = best_of(repeat, solve)
    status = problem.status
    if b.value is None:
        return Result(tool, n, t, math.nan, status, math.nan)
    bv = np.asarray(b.value)
    it = problem.solver_stats.num_iters
    return Result(
        tool, n, t, traversal_time(s, bv), status, dense_violation(prob, bv),
        f"{it} it, solver {problem.solver_stats.solve_time:.3f} s", b=bv,
    )


# ---------------------------------------------------------------------------------------


def default_binary() -> str:
    target = os.environ.get("CARGO_TARGET_DIR", "target")
    return os.path.join(target, "release", "examples", "solve_problem")


def fmt_row(r: Result, ref: Result) -> str:
    ratio = r.time_s / ref.time_s if ref.time_s > 0 and math.isfinite(r.time_s) else math.nan
    cpu_ratio = r.cpu_s / ref.cpu_s if ref.cpu_s > 0 and math.isfinite(r.cpu_s) else math.nan
    return (
        f"| {r.tool} | {r.intervals} | {r.time_s * 1e3:.1f} | {ratio:.2f} | {r.cpu_s * 1e3:.1f} | {cpu_ratio:.2f} "
        f"| {r.T:.6f} | {r.status} | {r.dense:.2e} | {r.worst} | {r.note} |"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default=default_binary(), help="the solve_problem example (release)")
    ap.add_argument("--fixture", default="limits")
    ap.add_argument("--backend", default="socp", choices=["socp", "auto", "reachability"],
                    help="pvc's backend (solve_problem --backend)")
    ap.add_argument("--intervals", type=int, nargs="+", default=[100, 1000])
    ap.add_argument("--repeat", type=int, default=3, help="runs per tool; the minimum time is kept")
    ap.add_argument("--skip", nargs="*", default=[], help="tools to skip: toppra copp copp-ra cvxpy cvxpy-mid")
    ap.add_argument("--slow-limit", type=float, default=20.0,
                    help="skip a peer at larger N once one of its runs took longer than this (s)")
    ap.add_argument("--json", help="also write the results here")
    args = ap.parse_args()

    runners = [
        ("toppra", run_toppra),
        ("copp", run_copp_socp),
        ("copp-ra", run_copp_ra),
        ("cvxpy", run_cvxpy),
        ("cvxpy-mid", lambda prob, repeat: run_cvxpy(prob, repeat, "midpoint")),
    ]
    too_slow: set[str] = set()
    results: list[Result] = []
    print("| tool | N | wall (ms) | × pvc | CPU (ms) | × pvc | T (s) | status | dense violation | worst at | note |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for n in args.intervals:
        with tempfile.TemporaryDirectory() as tmp:
            export = os.path.join(tmp, "problem.json")
            ours = run_ours(args.binary, args.fixture, n, args.repeat, export, args.backend)
            with open(export, encoding="utf-8") as fh:
                prob = Problem.from_json(json.load(fh))
        label = {"socp": "pvc (Clarabel SOCP)", "auto": "pvc (auto)", "reachability": "pvc (reachability)"}[args.backend]
        if ours["status"] == "error":
            mine = Result(label, n, ours["solve_time_s"], math.nan, "error", math.nan, ours["error"])
        else:
            mine = Result(
                label, n, ours["solve_time_s"], ours["traversal_time_s"], ours["status"],
                dense_violation(prob, np.asarray(prob.ours["b"])),
                f"{ours['clarabel_iterations']} it, own check {ours['dense_violation']:.2e}",
                cpu_s=ours.get("cpu_time_s") or math.nan,
            )
            mine.worst = dense_worst(prob, np.asarray(prob.ours["b"]))[1]
        results.append(mine)
        print(fmt_row(mine, mine), flush=True)
        for name, run in runners:
            if name in args.skip or name in too_slow:
                continue
            LAST_CPU[0] = math.nan
            r = run(prob, args.repeat if n <= 1000 else 1)
            r.cpu_s = LAST_CPU[0]
            if r.b is not None:
                r.dense, r.worst = dense_worst(prob, r.b)
            if math.isfinite(r.time_s) and r.time_s > args.slow_limit:
                too_slow.add(name)
            results.append(r)
            print(fmt_row(r, mine), flush=True)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump([{k: v for k, v in r.__dict__.items() if k != "b"} for r in results], fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
