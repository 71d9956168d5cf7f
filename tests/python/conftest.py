"""Shared fixtures of the Python module's tests: the source tree, the CLI, and
the module (PYTHONPATH=build/python, or the build/ of the source tree)."""

import csv
import json
import os
import pathlib
import subprocess
import sys

import pytest

SOURCE_DIR = pathlib.Path(
    os.environ.get("PISTONOPT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2])
)
BINARY = pathlib.Path(os.environ.get("PISTONOPT_BINARY", SOURCE_DIR / "build" / "pistonopt"))
BASE = SOURCE_DIR / "configs" / "base.toml"
OPTIMISE = SOURCE_DIR / "configs" / "optimise.toml"

if "PYTHONPATH" not in os.environ:
    sys.path.insert(0, str(SOURCE_DIR / "build" / "python"))


def run_cli(*args, check=True):
    """Runs the pistonopt executable; returns the completed process."""
    process = subprocess.run(
        [str(BINARY), *map(str, args)], capture_output=True, text=True, check=False
    )
    if check and process.returncode != 0:
        raise AssertionError(f"pistonopt {' '.join(map(str, args))}: {process.stderr}")
    return process


def cli_json(*args):
    """The JSON a CLI command prints on stdout."""
    return json.loads(run_cli(*args).stdout)


def read_csv_columns(path):
    """A CSV file as {column: [cell text, ...]}."""
    with open(path, newline="", encoding="utf-8") as file:
        rows = list(csv.reader(file))
    return {name: [row[i] for row in rows[1:]] for i, name in enumerate(rows[0])}


@pytest.fixture(scope="session")
def base_config():
    return BASE


@pytest.fixture(scope="session")
def optimise_config():
    return OPTIMISE
