#!/usr/bin/env python3
"""Issue 10's "the user's call": `pvc.solve` with the defaults against copp-py's `topp2_ra` on
the same problem, both from Python, in one process.

The problem is the 6-axis fixture of `benches/lib.rs` (the waypoints, velocity and
acceleration limits of `benches/python_bindings.py`), rest to rest, N = 1000. pvc builds its
grid from the path (1000 intervals here, every knot a node); copp gets that same grid, the
path evaluated on it by `Spline.evaluate` and the same limits, and its time includes that
evaluation and building its `Robot`, as a user of copp must (as in `benches/compare_peers.py`).
The two calls alternate, so the machine's load falls on both alike. Prints the minimum and the
median wall time of each (ms), pvc's `Result.solve_time`, and both `T`.

Usage (a venv with a release build of the package and copp-py, e.g.
`pip install ./crates/pvc-py copp-py`):
    python benches/solve_vs_copp.py [repeats]
"""
import statistics
import sys
import time

import numpy as np

import pvc
from python_bindings import QD_MAX, QDD_MAX, WAYPOINTS


def copp_solve(spline, s):
    import copp_py as copp

    q, dq, ddq = (np.ascontiguousarray(x) for x in spline.evaluate(s))
    n1 = len(s)
    robot = copp.Robot(q.shape[1], capacity=n1)
    robot.append_s(s)
    robot.set_q(q, dq, ddq, 0)
    robot.add_velocity_limits(QD_MAX, -QD_MAX, start_idx_s=0, length=n1)
    robot.add_acceleration_limits(QDD_MAX, -QDD_MAX, start_idx_s=0, length=n1)
    problem = copp.solver.topp2_ra.Problem(robot.constraints, (0, n1 - 1), (0.0, 0.0))
    return np.asarray(copp.solver.topp2_ra.solve(problem))


def traversal_time(s, b):
    return float(np.sum(2.0 * np.diff(s) / (np.sqrt(np.maximum(b[:-1], 0)) + np.sqrt(np.maximum(b[1:], 0)))))


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    spline = pvc.Spline.through_waypoints(WAYPOINTS)
    limits = (pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX))
    s = np.asarray(pvc.solve(spline, *limits, intervals=1000).s)
    walls, rusts, copps = [], [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = pvc.solve(spline, *limits, intervals=1000)
        walls.append(time.perf_counter() - t0)
        rusts.append(r.solve_time)
        t0 = time.perf_counter()
        b = copp_solve(spline, s)
        copps.append(time.perf_counter() - t0)
    ms = lambda x: f"{1e3 * min(x):.2f} / {1e3 * statistics.median(x):.2f}"  # noqa: E731
    print(f"N = {len(s) - 1}, {repeats} calls each, min / median (ms)")
    print(f"pvc.solve (defaults)   {ms(walls)}   Result.solve_time {ms(rusts)}   T = {r.T:.10f}")
    print(f"copp topp2_ra          {ms(copps)}   T = {traversal_time(s, b):.10f}")
    print(f"pvc / copp (min)       {min(walls) / min(copps):.2f}")


if __name__ == "__main__":
    main()
