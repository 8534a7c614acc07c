"""Plan files from Python: ``Result.write_plan`` writes the bytes ``pvc-cli solve --plan``
writes for the same problem file, the CLI's ``inspect`` and ``pvc.load_plan`` read them back,
and a damaged plan is refused with the loader's reason."""
import subprocess

import json

import pytest

import pvc
from test_cli_mcap import REPO, _cli

# a joint-models line, the thesis's diagonal linear model (carried as joint models) and a
# kinematic problem (carried as acceleration limits)
PROBLEMS = [
    ("examples/driver/line.toml", "joint_models"),
    ("examples/01_thesis_2axis.toml", "joint_models"),
    ("examples/03_six_axis_waypoints.toml", "joint_acceleration"),
    # the fitted recording with smoothing: the problem of crates/pvc-cli/tests/plan_follower.rs
    ("examples/02_irb140.toml", "joint_models"),
]


def _cli_plan(tmp_path, problem):
    out = tmp_path / "cli.plan"
    cmd = [str(_cli()), "solve", str(REPO / problem), "--plan", str(out), "--quiet"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return out.read_bytes()


@pytest.mark.parametrize("problem,model", PROBLEMS)
def test_python_and_cli_write_the_same_plan_bytes(tmp_path, problem, model):
    result = pvc.solve(pvc.load_problem(REPO / problem))
    file = tmp_path / "py.plan"
    result.write_plan(file)
    assert file.read_bytes() == result.plan_bytes() == _cli_plan(tmp_path, problem)
    plan = pvc.load_plan(file)
    assert plan.model == model and plan.dof == result.dof
    assert plan.profile_points == len(result.s) and plan.traversal_time == result.T
    assert len(plan) == file.stat().st_size and plan.to_bytes() == file.read_bytes()


def test_the_cli_inspects_a_python_plan(tmp_path):
    result = pvc.solve(pvc.load_problem(REPO / "examples/driver/line.toml"))
    file = tmp_path / "line.dat"  # told apart from an MCAP log by content, not name
    result.write_plan(file)
    done = subprocess.run([str(_cli()), "--json", "inspect", str(file)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    info = json.loads(done.stdout)
    assert info["kind"] == "plan" and info["dof"] == 6 and info["traversal_time"] == result.T


def test_a_damaged_plan_is_refused_with_the_loaders_reason(tmp_path):
    good = pvc.solve(pvc.load_problem(REPO / "examples/driver/line.toml")).plan_bytes()
    flipped = bytearray(good)
    flipped[len(good) // 2] ^= 0x01
    cases = {"truncated": good[:-8], "payload corrupted": bytes(flipped), "not a plan file": b"MCAP" + good[4:]}
    for reason, data in cases.items():
        file = tmp_path / "bad.plan"
        file.write_bytes(data)
        with pytest.raises(pvc.InputError, match=reason) as e:
            pvc.load_plan(file)
        assert str(file) in str(e.value)
        done = subprocess.run([str(_cli()), "inspect", str(file)], capture_output=True, text=True)
        assert done.returncode == 2, done.stderr
        if data[:8] == good[:8]:  # a plan by its magic: the loader's reason; else read as MCAP
            assert reason in done.stderr, done.stderr


def test_a_plan_carries_the_joint_models_a_result_was_solved_with(tmp_path):
    line = pvc.Line([0.0, 0.0], [1.0, 1.0])
    joint = pvc.solve(line, pvc.JointModels([1.0, 1.0], [0.02, 0.02], -1.0, 1.0), intervals=50)
    joint.write_plan(tmp_path / "j.plan")
    plan = pvc.load_plan(tmp_path / "j.plan")
    assert plan.model == "joint_models" and plan.traversal_time == joint.T and plan.profile_points == 51
    linear = pvc.solve(line, pvc.LinearDynamics([1.0, 1.5], [0.5, 0.3], -1.0, 1.0), intervals=50)
    with pytest.raises(pvc.ModelError, match="joint models"):
        linear.write_plan(tmp_path / "x.plan")
    assert not (tmp_path / "x.plan").exists()
