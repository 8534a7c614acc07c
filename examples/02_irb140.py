"""Example 02: `examples/02_irb140.toml` solved and simulated from Python — the same problem
file as `pvc-cli simulate examples/02_irb140.toml` and `cargo run -p pvc-spec --example 02_irb140`, the
same numbers (bit for bit: tests/python/test_problem_files.py).

    python examples/02_irb140.py [OUT_DIR]     # OUT_DIR: also write the run's MCAP log there
"""
import pathlib
import sys

import pvc

problem = pvc.load_problem(pathlib.Path(__file__).with_name("02_irb140.toml"))
result = pvc.solve(problem)
print(f"{problem.name}: T = {result.T:.6f} s ({result.intervals} intervals)")
run = pvc.simulate(result)
print(f"simulated: T = {run.T:.4f} s, T/T* = {run.time_ratio:.4f}")
if len(sys.argv) > 1:
    print("log:", run.write_mcap(pathlib.Path(sys.argv[1]) / "02_irb140.mcap"))
