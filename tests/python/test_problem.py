"""Problem: the design problem of configs/optimise.toml with the CLI's
evaluator, and SciPy's COBYLA through it against `pistonopt optimise`."""

import json

import numpy as np
import pytest

import pistonopt
from conftest import run_cli

KEYS = ["groove.edge_from_skirt_mm", "groove.width_mm", "piston.wristpin_from_skirt_mm"]


@pytest.fixture(scope="module")
def cli_optimum(optimise_config, tmp_path_factory):
    """optimise.json of `pistonopt optimise configs/optimise.toml`."""
    out = tmp_path_factory.mktemp("optimise")
    run_cli("optimise", optimise_config, "--out", out)
    return json.loads((out / "optimise.json").read_text())


def test_variables_bounds_and_baseline(optimise_config):
    problem = pistonopt.Problem(optimise_config)
    assert problem.variables == KEYS
    assert problem.bounds == [(2.0, 12.0), (1.0, 8.0), (3.0, 13.0)]
    np.testing.assert_array_equal(problem.lower, [2.0, 1.0, 3.0])
    np.testing.assert_array_equal(problem.upper, [12.0, 8.0, 13.0])
    np.testing.assert_array_equal(problem.initial, [7.04, 2.82, 6.665])
    assert problem.objective_figure == "power_total_W"
    assert problem.constraint_names[:2] == ["min_film_um >= 1.5", "wear_rate_m3_per_s <= 6e-20"]
    assert len(problem.constraint_names) == 4  # and the two lands


def test_baseline_figures_equal_the_cli(optimise_config, cli_optimum):
    problem = pistonopt.Problem(optimise_config)
    figures = problem.evaluate(problem.initial)
    baseline = cli_optimum["baseline"]
    for name in ("power_total_W", "min_film_um", "wear_rate_m3_per_s", "head_land_flow_mm3_per_s"):
        assert figures[name] == baseline[name], name
    assert figures["feasible"] and figures["status"] == "converged"
    assert problem.objective(problem.initial) == baseline["objective"]
    assert problem.simulations == 1  # the cache answers the objective


def test_constraints_follow_scipy_sign_convention(optimise_config):
    problem = pistonopt.Problem(optimise_config, set={"numerics.max_cycles": 60})
    g = problem.constraints(problem.initial)
    assert g.shape == (4,) and (g >= 0).all()
    # A groove reaching into the head land's 2 mm violates the land constraint.
    x = np.array([12.0, 4.0, 6.665])
    assert problem.constraints(x)[3] < 0 and not problem.evaluate(x)["feasible"]
    np.testing.assert_allclose(problem.bound_margins([2.0, 8.0, 8.0]), [0, 1, 0.5, 1, 0, 0.5])
    with pytest.raises(ValueError, match="expected 3 numbers"):
        problem.objective([1.0, 2.0])


def test_set_overrides_the_files_set(optimise_config):
    with pytest.raises(pistonopt.ConfigError, match="groove.widht_mm"):
        pistonopt.Problem(optimise_config, set={"groove.widht_mm": 3.0})


@pytest.mark.slow
def test_scipy_cobyla_reaches_the_cli_optimum(optimise_config, cli_optimum):
    scipy_optimize = pytest.importorskip("scipy.optimize")
    problem = pistonopt.Problem(optimise_config)
    result = scipy_optimize.minimize(
        problem.objective,
        problem.initial,
        method="COBYLA",
        constraints=problem.scipy_constraints(),
        options={"rhobeg": 1.0, "maxiter": 80, "tol": 1e-3},
    )
    best = problem.best()
    assert best is not None and best["feasible"]
    assert problem.evaluate(result.x)["feasible"]
    cli = cli_optimum["best"]["objective"]
    assert abs(result.fun - cli) <= 0.005 * cli, (result.fun, cli, result.x)
