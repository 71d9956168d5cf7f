"""The examples of examples/python run as documented (docs/python.md)."""

import os
import subprocess
import sys

import pytest

from conftest import BASE, OPTIMISE, SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run_example(name, *args):
    process = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *map(str, args)],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)},
        check=False,
    )
    assert process.returncode == 0, process.stderr
    return process.stdout


def test_film_sweep_draws_the_plot(tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "film_sweep.png"
    out = run_example("film_sweep.py", BASE, png)
    assert png.stat().st_size > 0
    assert "groove.width_mm =  2.82  power 2.68231 W" in out


@pytest.mark.slow
def test_scipy_cobyla_finds_a_feasible_optimum():
    pytest.importorskip("scipy")
    out = run_example("scipy_cobyla.py", OPTIMISE)
    assert "feasible: True" in out
