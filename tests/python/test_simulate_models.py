"""Every model simulates in Python as in the CLI (one loop, pvc-spec's): for the kinematic-only
(double integrator) and the coupled linear problem files, `pvc.simulate` on
`pvc.load_problem` gives `pvc-cli simulate`'s run bit for bit (T, steps, errors, γ), follows
its profile (T/T* within 0.5 %), and logs the same topics. The CLI binary as in
test_cli_mcap.py ($PVC_CLI, else target/debug/pvc-cli)."""
from __future__ import annotations

from pathlib import Path

import pytest
from mcap.reader import make_reader

import pvc
from test_cli_mcap import REPO
from test_problem_files import _cli_json

PROBLEMS = [REPO / "crates/pvc-spec/tests/problems" / n for n in ["sim_kinematic.toml", "sim_linear.toml"]]


def _topics(path: Path) -> set[str]:
    with open(path, "rb") as f:
        return {c.topic for c in make_reader(f).get_summary().channels.values()}


@pytest.mark.parametrize("problem", PROBLEMS, ids=lambda p: p.stem)
def test_python_runs_the_model_as_the_cli_bit_for_bit(problem, tmp_path):
    cli_log = tmp_path / "cli.mcap"
    cli = _cli_json("simulate", str(problem), "--mcap", str(cli_log))
    run = pvc.simulate(pvc.solve(pvc.load_problem(problem)))
    assert run.T == cli["traversal_time"]
    assert run.metrics["steps"] == cli["steps"]
    assert run.metrics["max_joint_error"] == cli["max_joint_error"]
    assert run.metrics["final_gamma"] == cli["final_gamma"]
    assert abs(run.time_ratio - 1.0) < 0.005
    py_log = Path(run.write_mcap(tmp_path / "py.mcap"))
    assert _topics(py_log) == _topics(cli_log)
