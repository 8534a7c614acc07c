"""The Python examples run and produce what they promise (a smoke test that keeps them working)."""
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(
    "script, outputs",
    [
        ("01_solve_irb140.py", ["irb140_profiles.png"]),
        ("02_simulate_irb140.py", ["irb140_simulation.png", "irb140_sim4.mcap"]),
    ],
)
def test_example_runs_and_writes_its_files(script, outputs, tmp_path):
    pytest.importorskip("matplotlib")
    done = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / script), str(tmp_path)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    for name in outputs:
        assert (tmp_path / name).stat().st_size > 1000, name
    assert "T = " in done.stdout
