"""Minimum film against crank angle for a sweep of the groove width.

    PYTHONPATH=build/python python3 examples/python/film_sweep.py configs/base.toml film_sweep.png

Simulates the config once per width (two at a time: the simulations run in
parallel threads) and draws each cycle's minimum film h_min against the crank
angle into the PNG, with the 3 sigma contact onset.
"""

import concurrent.futures
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

import pistonopt  # noqa: E402

WIDTHS_MM = [1.0, 2.82, 5.0, 8.0]


def simulate(config, width_mm):
    return pistonopt.simulate(config, set={"groove.width_mm": width_mm})


def main(config_path, png_path):
    config = pistonopt.load_config(config_path)
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda w: simulate(config, w), WIDTHS_MM))

    figure, axes = plt.subplots(figsize=(9, 4))
    for width, result in zip(WIDTHS_MM, results):
        cycle = result.cycle
        label = f"{width:g} mm: {result.summary['power_total_W']:.3f} W"
        axes.plot(cycle["crank_deg"], cycle["h_min_um"], label=label)
        print(f"groove.width_mm = {width:5g}  power {result.summary['power_total_W']:.5f} W  "
              f"min film {result.summary['min_film_um']:.4f} um")
    onset = 3.0 * config["surface.roughness_um"]
    axes.axhline(onset, color="grey", linestyle="--", label="contact onset (3 sigma)")
    axes.set_xlabel("crank angle [deg]")
    axes.set_ylabel("minimum film h_min [um]")
    axes.set_xlim(0, 360)
    axes.set_title("groove width sweep")
    axes.legend(title="groove width: power", loc="upper left", bbox_to_anchor=(1.01, 1))
    figure.tight_layout()
    figure.savefig(png_path, dpi=120)
    print(f"wrote {png_path}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: film_sweep.py CONFIG.toml OUT.png")
    main(sys.argv[1], sys.argv[2])
