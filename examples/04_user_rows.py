"""Example 04: `examples/04_user_rows.toml` solved from Python — the same problem file as
`pvc-cli solve examples/04_user_rows.toml` and `cargo run -p pvc-spec --example 04_user_rows`, the same numbers
(bit for bit: tests/python/test_problem_files.py).

    python examples/04_user_rows.py
"""
import pathlib

import pvc

problem = pvc.load_problem(pathlib.Path(__file__).with_name("04_user_rows.toml"))
result = pvc.solve(problem)
print(f"{problem.name}: T = {result.T:.6f} s ({result.intervals} intervals)")
print(f"dense check: max violation {result.dense_violation:.2e} of the bound")
