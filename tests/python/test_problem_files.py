"""One problem file, one answer in every face: for every bundled example, `pvc.load_problem`
+ `pvc.solve` gives `pvc-cli solve`'s traversal time and profile bit for bit (and
`pvc.simulate` the CLI's run); the kinematic-only file gives what the Python API gives for
the same path and limits, and the user-rows file what `pvc.GridConstraint` gives for the same
table. The CLI binary as in test_cli_mcap.py ($PVC_CLI, else target/debug/pvc-cli)."""
from __future__ import annotations

import json
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import pytest

import pvc
from test_cli_mcap import REPO, _cli

EXAMPLES = sorted((REPO / "examples").glob("*.toml"))


def _cli_json(*args: str) -> dict:
    done = subprocess.run([str(_cli()), *args, "--json", "--quiet"], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_the_examples_are_there():
    assert [p.name for p in EXAMPLES][:4] == [
        "01_thesis_2axis.toml", "02_irb140.toml", "03_six_axis_waypoints.toml", "04_user_rows.toml"]


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.stem)
def test_python_solves_the_problem_file_to_the_cli_profile_bit_for_bit(example, tmp_path):
    out = tmp_path / "r.json"
    done = subprocess.run([str(_cli()), "solve", str(example), "-q", "-o", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    cli = json.loads(out.read_text())
    result = pvc.solve(pvc.load_problem(example))
    assert result.T == cli["traversal_time"]  # JSON floats round-trip exactly
    for key in ["s", "b", "v1", "v2", "a"]:
        assert getattr(result, key).tolist() == cli[key], key
    assert result.status == cli["status"] and result.backend == cli["backend"]


@pytest.mark.parametrize("example", [e for e in EXAMPLES if "simulate" in tomllib.loads(e.read_text())],
                         ids=lambda p: p.stem)
def test_python_simulates_the_problem_file_as_the_cli_does(example):
    cli = _cli_json("simulate", str(example))
    run = pvc.simulate(pvc.solve(pvc.load_problem(example)))
    assert run.T == cli["traversal_time"]
    assert run.metrics["steps"] == cli["steps"]
    assert run.metrics["max_joint_error"] == cli["max_joint_error"]
    assert run.metrics["final_gamma"] == cli["final_gamma"]


def test_the_kinematic_only_file_is_the_python_api_problem_bit_for_bit():
    file = REPO / "examples" / "03_six_axis_waypoints.toml"
    toml = tomllib.loads(file.read_text())
    limits = {c["kind"]: c["max"] for c in toml["constraint"]}
    spline = pvc.Spline.through_waypoints(toml["path"]["points"])
    api = pvc.solve(spline, pvc.VelocityLimits(limits["velocity_limits"]),
                    pvc.AccelerationLimits(limits["acceleration_limits"]), intervals=toml["grid"]["intervals"])
    from_file = pvc.solve(pvc.load_problem(file))
    assert from_file.T == api.T
    assert from_file.b.tolist() == api.b.tolist()


def test_user_rows_from_a_csv_are_the_grid_constraint_bit_for_bit():
    file = REPO / "examples" / "04_user_rows.toml"
    table = np.loadtxt(REPO / "examples" / "04_user_rows.csv", delimiter=",", comments="#", skiprows=3)
    n = (table.shape[1] - 1) // 6
    s, cols = table[:, 0], [table[:, 1 + k * n: 1 + (k + 1) * n] for k in range(6)]
    rows = pvc.GridConstraint(s, *cols, kind="input")
    api = pvc.solve(pvc.Line([0.0, 0.0], [4.0, 1.0]), rows, intervals=200)
    from_file = pvc.solve(pvc.load_problem(file))
    assert from_file.T == api.T
    assert from_file.b.tolist() == api.b.tolist()
    # and both are the thesis's linear model written as rows
    linear = pvc.solve(pvc.load_problem(REPO / "examples" / "01_thesis_2axis.toml"))
    assert from_file.T == linear.T


def test_keywords_replace_the_file_settings():
    problem = pvc.load_problem(REPO / "examples" / "01_thesis_2axis.toml")
    assert problem.intervals == 200 and problem.constraints == ["linear"] and problem.dof == 2
    coarse = pvc.solve(problem, intervals=50, refinement=False)
    assert coarse.intervals == 50
    with pytest.raises(pvc.InputError, match="problem file's"):
        pvc.solve(problem, pvc.VelocityLimits([1.0, 1.0]))


def test_a_bad_problem_file_raises_with_its_location(tmp_path):
    p = tmp_path / "p.toml"
    p.write_text('[path]\nkind = "line"\nstart = [0.0, 0.0]\nend = [1.0, 1.0]\n\n'
                 '[[constraint]]\nkind = "velocity_limits"\nmax = [1.0, -1.0]\n')
    with pytest.raises(pvc.ModelError) as info:
        pvc.load_problem(p)
    assert "p.toml:8:1: `constraint[1].max`: q2 is -1; must be > 0" in str(info.value)
    p.write_text('[path]\nkind = "line"\nstart = [0.0]\nend = [1.0]\n[model]\nkind = "linear"\n')
    with pytest.raises(pvc.InputError, match=r"\[\[constraint\]\]"):
        pvc.load_problem(p)


# (the file's table and key, the keyword and its value, what both say after the key): one
# rule (pvc_opt::solve::rules) for the library, the problem file and the keywords
SETTINGS = [
    ("solver", "solver_tolerance", {"solver_tolerance": 5.0}, "5.0", "is 5; must be in (0, 1)"),
    ("solver", "feasibility_tolerance", {"feasibility_tolerance": -1.0}, "-1.0", "is -1; must be > 0"),
    ("solver", "scp_max_iterations", {"scp_max_iterations": 10001}, "10001", "is 10001; the limit is 10000"),
    ("grid", "dense_factor", {"dense_factor": 0}, "0", "is 0; must be at least 1"),
    ("grid.refinement", "max_rounds", {"refinement": {"max_rounds": 101}}, "101", "is 101; the limit is 100"),
    ("smoothing", "time_slack", {"smoothing": 2.0}, "2.0", "is 2; must be in (0, 1] (at most T = 2·T*)"),
]


@pytest.mark.parametrize("table, key, keywords, value, words", SETTINGS)
def test_a_bad_setting_gets_the_same_verdict_and_words_from_the_file_and_the_keyword(
        tmp_path, table, key, keywords, value, words):
    p = tmp_path / "p.toml"
    good = ('[path]\nkind = "line"\nstart = [0.0, 0.0]\nend = [1.0, 1.0]\n\n'
            '[[constraint]]\nkind = "velocity_limits"\nmax = [1.0, 1.0]\n')
    p.write_text(good + f"[{table}]\n{key} = {value}\n")
    with pytest.raises(pvc.PvcError) as info:
        pvc.load_problem(p)
    assert f"`{table}.{key}`: {words}" in str(info.value), str(info.value)
    p.write_text(good)
    problem = pvc.load_problem(p)
    line, limits = pvc.Line([0.0, 0.0], [1.0, 1.0]), pvc.VelocityLimits([1.0, 1.0])
    for call in (lambda: pvc.solve(line, limits, **keywords), lambda: pvc.solve(problem, **keywords)):
        with pytest.raises(pvc.InputError) as info:
            call()
        assert str(info.value).endswith(f"`: {words}"), str(info.value)


def test_one_interval_is_accepted_from_the_file_and_the_keyword(tmp_path):
    p = tmp_path / "p.toml"
    p.write_text('[path]\nkind = "line"\nstart = [0.0, 0.0]\nend = [1.0, 1.0]\n\n'
                 '[[constraint]]\nkind = "velocity_limits"\nmax = [1.0, 1.0]\n'
                 '[boundary]\nstart_speed = 0.5\nend_speed = 0.5\n[grid]\nintervals = 1\n')
    problem = pvc.load_problem(p)
    assert problem.intervals == 1
    line, limits = pvc.Line([0.0, 0.0], [1.0, 1.0]), pvc.VelocityLimits([1.0, 1.0])
    keyword = pvc.solve(line, limits, intervals=1, s_dot_start=0.5, s_dot_end=0.5, refinement=False)
    from_file = pvc.solve(problem, refinement=False)
    # one interval of s in [0, 1] between fixed speeds 0.5: T = 2·1 / (0.5 + 0.5)
    assert keyword.intervals == from_file.intervals == 1
    assert keyword.T == pytest.approx(2.0, rel=1e-12) and from_file.T == pytest.approx(2.0, rel=1e-12)
