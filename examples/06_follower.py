"""Example 06: `examples/06_follower.toml` solved, written as a plan file and followed from
Python with `pvc.Follower` — pvc-core's driver follower, one call per 4 ms control period —
as `cargo run -p pvc-spec --example 06_follower` does from Rust, to the same numbers.

The robot here is perfect (it measures the last setpoint); the operator halves the speed
override at 25 % of the path, pauses at 50 % and resumes 0.5 s after the robot came to rest.

    python examples/06_follower.py [OUT_DIR]     # OUT_DIR: also write the plan file there
"""
import pathlib
import sys

import numpy as np

import pvc

problem = pvc.load_problem(pathlib.Path(__file__).with_name("06_follower.toml"))
result = pvc.solve(problem)
print(f"{problem.name}: T = {result.T:.6f} s ({result.intervals} intervals)")
if len(sys.argv) > 1:
    result.write_plan(pathlib.Path(sys.argv[1]) / "06_follower.plan")

follower = pvc.Follower(result.plan_bytes())  # or pvc.Follower(pvc.load_plan(file))
u_max = pvc.JointModels.irb140().u_max
q, qd = problem.path.evaluate(0.0)[0], np.zeros(problem.dof)
periods, paused, usage, progress = 0, 0, 0.0, 0.0
while follower.state != "finished":
    if follower.speed_override == 1.0 and progress >= 0.25 and progress < 0.5:
        follower.set_speed_override(0.5)
    elif progress >= 0.5 and paused == 0 and follower.state == "running":
        follower.pause()
    if follower.state == "paused":
        paused += 1
        if paused == 125:  # 0.5 s at rest
            follower.resume()
    sp = follower.step(q, qd)
    q, qd = sp.q_ref, sp.qd_ref  # a perfect robot
    progress, periods = sp.progress, periods + 1
    usage = max(usage, float(np.max(np.abs(sp.input) / u_max)))
print(f"followed: {periods} periods ({periods * follower.h:.3f} s), {paused} paused, max |u|/u_max = {usage:.6f}")
