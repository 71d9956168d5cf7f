#!/usr/bin/env python3
"""The study's cases with the three cavitation models: the table of
docs/model.md ("Mass-conserving cavitation", results). Runs
`pistonopt study configs/study.toml` on the published 17 x 11 mesh at 1 deg
with half-Sommerfeld, Reynolds and mass-conserving cavitation, then prints,
for every case that converged with all three, P_total, h_min, the head-land
flow and the unloaded-side film (the cycle mean of the largest of the four
corner films of cycle.csv) as HS / R / mass-conserving, and the cycles of the
mass-conserving orbit search (cut steps of its cycle in brackets); then the
mass-conserving changes against HS and the cases that did not converge.

    bench/mass_conserving_table.py [BINARY] [OUT_DIR]    (build/pistonopt, /tmp/mc-table)
"""
import csv
import json
import os
import subprocess
import sys

MODELS = ("half_sommerfeld", "reynolds", "mass_conserving")
CORNERS = ("h_skirt_thrust_um", "h_skirt_anti_um", "h_head_thrust_um", "h_head_anti_um")


def study(binary, out, model):
    directory = os.path.join(out, model)
    subprocess.run([binary, "study", "configs/study.toml", "--jobs", "2", "--set",
                    "numerics.grid=thesis", "--set", "numerics.step_deg=1", "--set",
                    f"model.cavitation={model}", "--out", directory],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(directory, "study.json")) as f:
        cases = json.load(f)["cases"]
    for case in cases:
        if case["converged"]:
            with open(os.path.join(directory, case["name"], "cycle.csv")) as f:
                rows = list(csv.DictReader(f))
            case["unloaded_um"] = sum(max(float(r[k]) for k in CORNERS) for r in rows) / len(rows)
    return cases


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/pistonopt"
    out = sys.argv[2] if len(sys.argv) > 2 else "/tmp/mc-table"
    runs = {m: {c["name"]: c for c in study(binary, out, m)} for m in MODELS}
    order = list(runs["mass_conserving"])
    both = [n for n in order if all(runs[m][n]["converged"] for m in MODELS)]
    keys = ("power_total_W", "min_film_um", "head_land_flow_mm3_per_s", "unloaded_um")
    print("| case | P_total [W] | h_min [µm] | head-land flow [mm³/s] | unloaded-side film [µm] "
          "| cycles (cut steps) |")
    print("|---|---|---|---|---|---|")
    for n in both:
        cells = [" / ".join(f"{runs[m][n][k]:.3f}" for m in MODELS) for k in keys]
        mc = runs["mass_conserving"][n]
        cut = f" ({mc['cut_steps']})" if mc["cut_steps"] else ""
        print(f"| {n} | " + " | ".join(cells) + f" | {mc['cycles']}{cut} |")
    print("\nmass-conserving against half-Sommerfeld [%]: P_total, h_min, head-land flow, unloaded film")
    for n in both:
        hs, mc = runs["half_sommerfeld"][n], runs["mass_conserving"][n]
        print(f"  {n:34s}" + "".join(f" {100 * (mc[k] / hs[k] - 1):+6.1f}" for k in keys))
    worst = max(abs(runs["mass_conserving"][n]["mass_balance_error"]) for n in both)
    print(f"largest |mass_balance_error|: {worst:.2g}")
    for n in order:
        c = runs["mass_conserving"][n]
        if not c["converged"]:
            print(f"not converged: {n}: {c['status']} after {c['cycles']} cycles: {c['message']}")


if __name__ == "__main__":
    main()
