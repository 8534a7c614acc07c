"""Example 03: `examples/03_six_axis_waypoints.toml` solved from Python — the same problem file as
`pvc-cli solve examples/03_six_axis_waypoints.toml` and `cargo run -p pvc-spec --example 03_six_axis_waypoints`, the same numbers
(bit for bit: tests/python/test_problem_files.py).

    python examples/03_six_axis_waypoints.py
"""
import pathlib

import pvc

problem = pvc.load_problem(pathlib.Path(__file__).with_name("03_six_axis_waypoints.toml"))
result = pvc.solve(problem)
print(f"{problem.name}: T = {result.T:.6f} s ({result.intervals} intervals)")
print(f"dense check: max violation {result.dense_violation:.2e} of the bound")
