"""simulate() against the CLI: the summary of --json, cycle.csv and the
pressure maps of --pressure-at, number for number."""

import math

import numpy as np
import pytest

import pistonopt
from conftest import read_csv_columns, run_cli, cli_json

GRIDS = {"default": {}, "thesis": {"numerics.grid": "thesis"}}


def without_time(summary):
    return {key: value for key, value in summary.items() if key != "wall_time_s"}


def set_args(overrides):
    return [arg for key, value in overrides.items() for arg in ("--set", f"{key}={value}")]


@pytest.fixture(scope="module", params=sorted(GRIDS))
def cli_run(request, base_config, tmp_path_factory):
    """The CLI's --json summary and --out directory of the base case on one grid."""
    overrides = GRIDS[request.param]
    out = tmp_path_factory.mktemp(f"cli_{request.param}")
    summary = cli_json("simulate", base_config, "--json", "--out", out, *set_args(overrides))
    return overrides, summary, out


def test_summary_equals_cli_json(cli_run, base_config):
    overrides, cli_summary, _ = cli_run
    result = pistonopt.simulate(base_config, set=overrides)
    cli_summary = dict(cli_summary)
    cli_warnings = cli_summary.pop("warnings")
    # The JSON's provenance (the program and every input) is not a summary figure.
    assert ", commit " in cli_summary.pop("version")
    inputs = cli_summary.pop("inputs")
    for key, value in overrides.items():
        assert inputs[key] == value
    assert list(result.summary) == list(cli_summary)
    assert without_time(result.summary) == without_time(cli_summary)
    assert result.warnings[: len(cli_warnings)] == cli_warnings
    assert isinstance(result.summary["cycles"], int)
    assert result.status == "converged" and result.converged
    assert result.warnings == []


def test_cycle_equals_cycle_csv(cli_run, base_config):
    overrides, _, out = cli_run
    result = pistonopt.simulate(base_config, set=overrides)
    columns = read_csv_columns(out / "cycle.csv")
    assert list(result.cycle) == list(columns)
    for name, cells in columns.items():
        expected = np.array([float(cell) for cell in cells])
        np.testing.assert_array_equal(result.cycle[name], expected, err_msg=name)


def read_pressure_csv(path):
    """(theta_deg, axial_mm, cells) of a pressure_<deg>deg.csv, the cells as text."""
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    header = lines[0].split(",")
    axial = [float(name[len("xi_") : -len("_mm")]) for name in header[1:]]
    rows = [line.split(",") for line in lines[1:]]
    return [float(row[0]) for row in rows], axial, [row[1:] for row in rows]


def ten_digits(value):
    """A number as the CLI's CSV prints it (ten significant digits)."""
    return format(value, ".10g")


@pytest.mark.parametrize("angle", [37.0, 180.0])
def test_pressure_map_equals_cli_csv(base_config, tmp_path, angle):
    overrides = GRIDS["thesis"]
    run_cli("simulate", base_config, "--out", tmp_path, "--pressure-at", angle, *set_args(overrides))
    result = pistonopt.simulate(base_config, set=overrides, maps_at=[angle])
    pressure = result.pressure_at(angle)
    (csv_file,) = tmp_path.glob("pressure_*deg.csv")
    assert csv_file.name == f"pressure_{pressure.crank_deg:g}deg.csv"
    theta, axial, cells = read_pressure_csv(csv_file)
    assert [ten_digits(t) for t in pressure.theta_deg] == [ten_digits(t) for t in theta]
    assert [ten_digits(x) for x in pressure.axial_mm] == [ten_digits(x) for x in axial]
    assert [[ten_digits(p) for p in row] for row in pressure.values] == cells
    assert pressure.unit == "bar" and pressure.quantity == "pressure"


def test_map_shapes_and_unpacking(base_config):
    result = pistonopt.simulate(base_config, maps_at=[0, 90])
    assert result.maps_at == [90.0, 360.0]
    for field in (result.pressure_at, result.film_at, result.contact_at):
        theta, axial, values = field(90)
        assert theta.ndim == 1 and axial.ndim == 1
        assert values.shape == (theta.size, axial.size)
    assert any("0 deg" in w and "360 deg" in w for w in result.warnings)


def test_film_map_is_the_film_of_that_step(base_config):
    result = pistonopt.simulate(base_config, maps_at=[90])
    film = result.film_at(90)
    step = int(np.flatnonzero(result.cycle["crank_deg"] == film.crank_deg)[0])
    # The map is of the film evaluation the step was accepted with: its minimum
    # is the step's minimum film (the ends of the piston are lands), its corner
    # the film at the accepted pose to within the last Newton update.
    assert film.values.min() == result.cycle["h_min_um"][step]
    assert film.theta_deg[0] == 0.0 and film.axial_mm[0] == 0.0
    assert math.isclose(film.values[0, 0], result.cycle["h_skirt_thrust_um"][step], rel_tol=1e-6)
    contact = result.contact_at(90)
    assert contact.unit == "bar" and (contact.values >= 0.0).all()


def test_contact_map_has_contact_where_the_film_is_thin(base_config):
    # Rougher surfaces (0.85 um rms combined) touch at the base case's films.
    overrides = {
        "surface.roughness_um": 0.8485281374,
        "surface.piston_roughness_um": 0.6,
        "surface.bore_roughness_um": 0.6,
        "numerics.grid": "thesis",
    }
    result = pistonopt.simulate(base_config, set=overrides, check=False)
    angle = result.summary["min_film_crank_deg"]
    result = pistonopt.simulate(base_config, set=overrides, maps_at=[angle], check=False)
    film, contact = result.film_at(angle).values, result.contact_at(angle).values
    assert contact.max() > 0.0
    assert contact[film == film.min()].max() == contact.max()


def test_an_angle_not_captured_names_the_captured_ones(base_config):
    result = pistonopt.simulate(base_config, set=GRIDS["thesis"], maps_at=[180])
    with pytest.raises(ValueError, match=r"no map at 90 deg: maps were captured at 180 deg"):
        result.pressure_at(90)
    result = pistonopt.simulate(base_config, set=GRIDS["thesis"])
    with pytest.raises(ValueError, match="captured at none"):
        result.film_at(0)


def test_not_converged_raises_with_the_result(base_config):
    overrides = {"numerics.max_cycles": 2, "numerics.grid": "thesis"}
    with pytest.raises(pistonopt.NotConvergedError) as caught:
        pistonopt.simulate(base_config, set=overrides)
    result = caught.value.result
    assert result.status == "not_converged" and not result.converged
    assert "periodic" in str(caught.value) and result.warnings
    assert result.summary["power_total_W"] > 0.0
    unchecked = pistonopt.simulate(base_config, set=overrides, check=False)
    assert without_time(unchecked.summary) == without_time(result.summary)
