"""Example 01: `examples/01_thesis_2axis.toml` solved and simulated from Python — the same problem
file as `pvc-cli simulate examples/01_thesis_2axis.toml` and `cargo run -p pvc-spec --example 01_thesis_2axis`, the
same numbers (bit for bit: tests/python/test_problem_files.py).

    python examples/01_thesis_2axis.py [OUT_DIR]     # OUT_DIR: also write the run's MCAP log there
"""
import pathlib
import sys

import pvc

problem = pvc.load_problem(pathlib.Path(__file__).with_name("01_thesis_2axis.toml"))
result = pvc.solve(problem)
print(f"{problem.name}: T = {result.T:.6f} s ({result.intervals} intervals)")
run = pvc.simulate(result)
print(f"simulated: T = {run.T:.4f} s, T/T* = {run.time_ratio:.4f}")
if len(sys.argv) > 1:
    print("log:", run.write_mcap(pathlib.Path(sys.argv[1]) / "01_thesis_2axis.mcap"))
