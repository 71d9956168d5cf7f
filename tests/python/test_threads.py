"""Simulations in threads (the GIL is released while one runs): the figures do
not depend on how many run at once."""

import concurrent.futures

import pistonopt

DESIGNS = [
    {"numerics.grid": "thesis", "groove.width_mm": 2.82},
    {"numerics.grid": "thesis", "groove.width_mm": 5.0},
    {"numerics.grid": "thesis", "piston.wristpin_from_skirt_mm": 9.0},
    {"numerics.grid": "thesis", "lubricant.viscosity_Pa_s": 0.004},
]


def figures(result):
    return {key: value for key, value in result.summary.items() if key != "wall_time_s"}


def test_two_threads_give_the_figures_of_one_after_the_other(base_config):
    one_by_one = [figures(pistonopt.simulate(base_config, set=design)) for design in DESIGNS]
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda d: pistonopt.simulate(base_config, set=d), DESIGNS))
    assert [figures(result) for result in results] == one_by_one
    assert len({result.summary["power_total_W"] for result in results}) == len(DESIGNS)

