"""Example 05: `examples/05_weld_urdf.toml` solved from Python — the same problem file as
`pvc-cli solve examples/05_weld_urdf.toml` and `cargo run -p pvc-spec --example 05_weld_urdf`, the same numbers
(bit for bit: tests/python/test_problem_files.py).

    python examples/05_weld_urdf.py
"""
import pathlib

import pvc

problem = pvc.load_problem(pathlib.Path(__file__).with_name("05_weld_urdf.toml"))
result = pvc.solve(problem)
print(f"{problem.name}: T = {result.T:.6f} s ({result.intervals} intervals)")
print(f"dense check: max violation {result.dense_violation:.2e} of the bound")
