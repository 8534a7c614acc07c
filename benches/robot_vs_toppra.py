"""pvc against toppra on a URDF robot with torque limits by inverse dynamics, side by side.

Same URDF (the bundled IRB140, examples/robots/irb140.urdf), same path (the C2 not-a-knot
cubic spline through the same joint waypoints, uniform breakpoints on s in [0, 1]), same
grid (N + 1 uniform nodes), same limits (the URDF's <limit effort> and <limit velocity>),
rest to rest.

- pvc: the Rust example `robot_eval` (its "solve" request): torque rows by its own RNEA,
  reachability backend (or the SOCP with --backend socp), no refinement.
- toppra: TOPPRA with JointTorqueConstraint whose inverse dynamics is Pinocchio's RNEA on the
  same URDF (called from Python per grid point), "Interpolation" discretisation (both ends of
  every interval with its constant s_ddot, as pvc), JointVelocityConstraint, seidel solver.

Both T = sum 2 ds / (sd_k + sd_k+1). The known difference of the two discretisations: pvc
bounds the joint speeds over each whole interval (b is linear in s there), toppra at the
nodes only, so pvc is never faster and slower by a small fraction of T. Times: pvc's own
solve time (as reported by the solver, rows included) and toppra's wall time of
building TOPPRA (which evaluates the constraints) and
compute_parameterization, best of --repeat runs.

Run (release build first: cargo build --release -p pvc-opt --example robot_eval):
    python benches/robot_vs_toppra.py [--intervals 1000] [--backend reachability|socp]
Needs: pin, toppra, numpy (tests/python-requirements.txt).
"""
import argparse
import json
import subprocess
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
import toppra
from toppra import algorithm as ta_algo
from toppra import constraint as ta_constraint

REPO = Path(__file__).resolve().parents[1]
URDF = REPO / "examples" / "robots" / "irb140.urdf"
TOOL = "tool0"
# a large motion inside the IRB140's ranges (rad), 6 waypoints
WAYPOINTS = np.array(
    [
        [-1.0, -0.2, 0.1, 0.0, 0.5, 0.0],
        [-0.5, 0.3, -0.2, 0.5, -0.1, 0.5],
        [0.0, 0.6, -0.4, 0.8, -0.3, 1.0],
        [0.4, 0.8, -0.7, 1.2, 0.0, 1.4],
        [0.8, 0.9, -0.9, 1.5, 0.3, 1.8],
        [1.0, 0.9, -0.9, 1.5, 0.4, 2.0],
    ]
)


def traversal_time(s, sd):
    return float(np.sum(2.0 * np.diff(s) / (sd[:-1] + sd[1:])))


def run_pvc(exe, intervals, backend, repeat):
    request = json.dumps(
        {
            "urdf": str(URDF),
            "tool": TOOL,
            "states": [],
            "solve": {"waypoints": WAYPOINTS.tolist(), "intervals": intervals, "backend": backend},
        }
    )
    best = None
    for _ in range(repeat):
        done = subprocess.run([str(exe)], input=request, capture_output=True, text=True, check=True)
        out = json.loads(done.stdout)["solve"]
        if best is None or out["solve_seconds"] < best["solve_seconds"]:
            best = out
    return best


def run_toppra(intervals, repeat):
    toppra.setup_logging("WARNING")
    model = pin.buildModelFromUrdf(str(URDF))
    data = model.createData()
    tau_max = np.array(model.effortLimit)
    qd_max = np.array(model.velocityLimit)

    def inv_dyn(q, v, a):
        return pin.rnea(model, data, q, v, a)

    ss = np.linspace(0.0, 1.0, len(WAYPOINTS))
    path = toppra.SplineInterpolator(ss, WAYPOINTS, bc_type="not-a-knot")
    torque = ta_constraint.JointTorqueConstraint(
        inv_dyn,
        np.column_stack([-tau_max, tau_max]),
        np.zeros(model.nv),
        discretization_scheme=ta_constraint.DiscretizationType.Interpolation,
    )
    vel = ta_constraint.JointVelocityConstraint(np.column_stack([-qd_max, qd_max]))
    grid = np.linspace(0.0, 1.0, intervals + 1)
    best, sd = None, None
    for _ in range(repeat):
        t0 = time.perf_counter()  # the solver wrapper evaluates the constraints when built
        instance = ta_algo.TOPPRA([vel, torque], path, gridpoints=grid, solver_wrapper="seidel")
        _, sd, _ = instance.compute_parameterization(0.0, 0.0)
        elapsed = time.perf_counter() - t0
        best = elapsed if best is None else min(best, elapsed)
    return grid, sd, best


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--intervals", type=int, default=1000)
    parser.add_argument("--backend", default="reachability", choices=["reachability", "socp"])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--exe", default=str(REPO / "target" / "release" / "examples" / "robot_eval"))
    args = parser.parse_args()
    ours = run_pvc(Path(args.exe), args.intervals, args.backend, args.repeat)
    grid, sd, t_toppra_solve = run_toppra(args.intervals, args.repeat)
    if sd is None:
        raise SystemExit("toppra found no parameterization")
    t_pvc, t_toppra = ours["traversal_time"], traversal_time(grid, sd)
    print(f"IRB140 URDF, 6 waypoints, N = {args.intervals}, torque (RNEA) + joint speed limits, rest to rest")
    print(f"pvc ({args.backend}) T = {t_pvc:.6f} s   solve {ours['solve_seconds'] * 1e3:.2f} ms")
    print(f"toppra (Pinocchio RNEA) T = {t_toppra:.6f} s   solve {t_toppra_solve * 1e3:.2f} ms")
    print(f"relative difference (pvc - toppra) / toppra = {(t_pvc - t_toppra) / t_toppra:+.2e}")
    print(f"speed ratio toppra / pvc = {t_toppra_solve / ours['solve_seconds']:.1f}x")


if __name__ == "__main__":
    main()
