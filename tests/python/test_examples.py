"""The numbered examples run in every face and print the same numbers: each
`examples/NN_*.py` and its Rust twin `cargo run -p pvc-spec --example NN_*` (binaries from
$PVC_EXAMPLES, else target/debug/examples) solve the same problem file to the same T."""
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPTS = sorted((ROOT / "examples").glob("[0-9][0-9]_*.py"))


def _rust(stem: str) -> pathlib.Path:
    base = os.environ.get("PVC_EXAMPLES") or str(ROOT / "target" / "debug" / "examples")
    exe = pathlib.Path(base) / stem
    if not exe.is_file():
        pytest.skip(f"{exe} not built: cargo build -p pvc-spec --examples")
    return exe


def _run(cmd):
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


def test_every_problem_file_has_its_python_and_rust_example():
    problems = sorted(p.stem for p in (ROOT / "examples").glob("[0-9][0-9]_*.toml"))
    assert problems == [p.stem for p in SCRIPTS]
    assert all((ROOT / "examples" / f"{s}.rs").is_file() for s in problems)


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_python_and_rust_examples_print_the_same_solution(script, tmp_path):
    py = _run([sys.executable, str(script), str(tmp_path)])
    rs = _run([str(_rust(script.stem))])
    assert " T = " in py[0]
    assert py[0] == rs[0]  # the same problem, the same T to the printed digits
    if script.stem == "06_follower":
        assert py[1] == rs[1]  # pvc.Follower is pvc-core's follower: the same run
    if len(rs) > 1 and rs[1].startswith("simulated"):
        assert py[1] == rs[1]
        assert (tmp_path / f"{script.stem}.mcap").stat().st_size > 1000
