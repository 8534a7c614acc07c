#!/usr/bin/env python3
"""Cost of the Python bindings (issue 5 §5): the Python call against the Rust solve, and the
PVC step called from Python in a loop against the vectorised `pvc.simulate`.

1. `pvc.solve` on the fixtures of `benches/lib.rs` (the same 8 waypoints and limits as
   `cargo bench -p pvc-benches --bench solver`, grid refinement off so that each call is
   one solve on the given grid): wall time of the Python call against
   `Result.solve_time`, the wall time measured inside the Rust `pvc_opt::solve` in the same
   call. The difference is everything the binding adds: argument conversion, building the
   problem, releasing and retaking the GIL, copying the result into numpy arrays.
2. The closed loop on the IRB140 example (`examples/irb140_path.csv`, thesis models,
   alpha = 500, k = 50, h = 4 ms): `pvc.simulate` (the loop in Rust) against the same loop
   in Python around `pvc.Pvc.step` (tests/python/python_loop.py, the same run to round-off),
   and the bare cost of one `Pvc.step` call.

Usage (a release build of the package in the active venv):
    pip install ./crates/pvc-py        # or: maturin develop --release -m crates/pvc-py/Cargo.toml
    python benches/python_bindings.py [repeats]
Medians over `repeats` (default 15); units: ms unless stated.
"""
import pathlib
import statistics
import sys
import time

import numpy as np

import pvc

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
from python_loop import run_python_loop  # noqa: E402

WAYPOINTS = np.array([
    [0.00, -0.30, 0.20, 0.00, 0.50, 0.00],
    [0.45, -0.05, 0.05, 0.60, 0.80, 0.90],
    [0.90, 0.25, -0.35, 1.10, 0.35, 1.70],
    [1.20, 0.40, -0.70, 0.60, -0.30, 2.30],
    [0.70, 0.10, -0.40, -0.20, -0.70, 1.60],
    [0.10, -0.20, 0.10, -0.80, -0.20, 0.60],
    [-0.50, -0.40, 0.40, -0.30, 0.40, -0.40],
    [-0.90, -0.15, 0.10, 0.40, 0.90, -1.20],
])
QD_MAX = np.array([3.49, 3.49, 4.53, 6.28, 6.28, 7.85])
QDD_MAX = np.array([24.0, 20.0, 28.0, 50.0, 50.0, 70.0])  # = benches/lib.rs QDD_MAX


def solve_overhead(name, path, constraints, repeats, **kwargs):
    walls, rusts = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = pvc.solve(path, *constraints, refinement=False, **kwargs)
        walls.append(time.perf_counter() - t0)
        rusts.append(r.solve_time)
    over = [w - s for w, s in zip(walls, rusts)]
    w, s, o = statistics.median(walls), statistics.median(rusts), statistics.median(over)
    print(f"| {name} | {1e3 * w:.1f} | {1e3 * s:.1f} | {1e3 * o:.3f} | {100 * o / s:.2f} % | {r.T:.6f} | {r.status} |")


def loop_comparison(repeats):
    samples = np.loadtxt(ROOT / "examples" / "irb140_path.csv", delimiter=",", skiprows=1)
    path, _ = pvc.Spline.fit_recording(samples, 1e-3)
    models = pvc.JointModels.irb140()
    result = pvc.solve(path, models, intervals=200)
    rust, rust_bare, py = [], [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        run = pvc.simulate(result, alpha=500.0, k=50.0)
        rust.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        pvc.simulate(result, alpha=500.0, k=50.0, record=False)
        rust_bare.append(time.perf_counter() - t0)
    for _ in range(max(3, repeats // 5)):
        t0 = time.perf_counter()
        sigma, _ = run_python_loop(result, path, models, alpha=500.0, k=50.0)
        py.append(time.perf_counter() - t0)
    assert len(sigma) == len(run) and np.allclose(sigma, run.sigma, rtol=0.0, atol=1e-12)  # the same run
    steps = len(run)
    r, rb, p = statistics.median(rust), statistics.median(rust_bare), statistics.median(py)
    print(f"run: {steps} periods of {run.T:.3f} s (T/T* = {run.time_ratio:.4f})\n")
    print("| closed loop, one run | wall (ms) | per period (µs) | vs simulate |")
    print("|---|---|---|---|")
    print(f"| `pvc.simulate` (records every period into numpy) | {1e3 * r:.2f} | {1e6 * r / steps:.2f} | 1 |")
    print(f"| `pvc.simulate(record=False)` (metrics only) | {1e3 * rb:.2f} | {1e6 * rb / steps:.2f} | {rb / r:.2f} |")
    print(f"| Python loop around `Pvc.step` (numpy controller + plant) | {1e3 * p:.1f} | {1e6 * p / steps:.1f} | {p / r:.0f}× |")
    # the bare step: contiguous float64 arrays, the profile followed freely
    ctl = pvc.Pvc(result, alpha=500.0, k=50.0)
    b1, b2 = np.zeros(6), np.zeros(6)
    lo, hi = np.full(6, -np.inf), np.full(6, np.inf)
    n = 20000
    times = []
    for _ in range(5):
        ctl.reset()
        t0 = time.perf_counter()
        for _ in range(n):
            ctl.step(b1, b2, lo, hi)
        times.append((time.perf_counter() - t0) / n)
    print(f"\n`Pvc.step` alone, called from Python with float64 arrays: {1e6 * statistics.median(times):.2f} µs per call")


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 15
    spline = pvc.Spline.through_waypoints(WAYPOINTS)
    limits = (pvc.VelocityLimits(QD_MAX), pvc.AccelerationLimits(QDD_MAX))
    print("| problem | Python call (ms) | Rust solve (ms) | binding overhead (ms) | overhead / solve | T (s) | status |")
    print("|---|---|---|---|---|---|---|")
    solve_overhead("limits, SOCP, N = 1000", spline, limits, repeats, intervals=1000, backend="socp")
    solve_overhead("limits, reachability, N = 1000", spline, limits, repeats, intervals=1000, backend="reachability")
    solve_overhead("thesis models, SCP, N = 1000", spline, (pvc.JointModels.irb140(),), max(3, repeats // 3), intervals=1000)
    solve_overhead("limits, SOCP, N = 100", spline, limits, repeats, intervals=100, backend="socp")
    print()
    loop_comparison(repeats)


if __name__ == "__main__":
    main()
