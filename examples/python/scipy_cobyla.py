"""The design problem of an optimisation file solved by SciPy's COBYLA.

    PYTHONPATH=build/python python3 examples/python/scipy_cobyla.py configs/optimise.toml

pistonopt.Problem gives the variables, bounds, baseline, objective and
constraints of the file with the evaluator and cache of `pistonopt optimise`
(one simulation per distinct design). SciPy's COBYLA (before SciPy 1.11) takes
no bounds, so scipy_constraints() passes them as constraints with the file's
figure and land constraints (g(x) >= 0 satisfied).
"""

import sys

import scipy.optimize

import pistonopt


def main(path):
    problem = pistonopt.Problem(path)
    baseline = problem.evaluate(problem.initial)
    result = scipy.optimize.minimize(
        problem.objective,
        problem.initial,
        method="COBYLA",
        constraints=problem.scipy_constraints(),
        options={"rhobeg": 1.0, "maxiter": 80, "tol": 1e-3},
    )
    optimum = problem.evaluate(result.x)
    figure = problem.objective_figure
    print(f"{'variable':32} {'lower':>7} {'upper':>7} {'baseline':>10} {'optimum':>10}")
    for key, (lower, upper), x0, x in zip(
        problem.variables, problem.bounds, problem.initial, result.x
    ):
        print(f"{key:32} {lower:7g} {upper:7g} {x0:10.5g} {x:10.5g}")
    print(f"{figure:32} {'':7} {'':7} {baseline[figure]:10.5g} {optimum[figure]:10.5g}")
    for name, g in zip(problem.constraint_names, problem.constraints(result.x)):
        print(f"constraint {name}: margin {g:.3g} (>= 0 satisfied)")
    print(f"feasible: {optimum['feasible']}; {problem.simulations} simulations; {result.message}")
    return 0 if optimum["feasible"] else 1


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: scipy_cobyla.py OPTIMISE.toml")
    sys.exit(main(sys.argv[1]))
