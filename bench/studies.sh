#!/usr/bin/env bash
# Mesh-refinement and time-step studies of the base case (configs/base.toml),
# run through the CLI (`pistonopt simulate ... --json`); prints markdown tables.
#
#   bench/studies.sh [BUILD_DIR [--set KEY=VALUE]...]   (default: build)
#
# Every --set after BUILD_DIR applies to every run: the studies of another design
# (e.g. --set groove.width_mm=8); the grid and step keys are the study's own.
#
# Mesh study: axial x circumferential nodes (per patch) 9x6 ... 65x41 at the
# step of base.toml, and 97x61 unless it exceeds STUDY_FINEST_TIMEOUT seconds
# (default 120); deviations are relative to the finest grid that completed.
# Time-step study: step_deg = 2, 1, 0.5, 0.25, 0.125 at the grid of base.toml,
# to the periodic tolerance STUDY_STEP_TOLERANCE (default 1e-9): the step's
# effect on h_min (~3e-4) is of the size of the orbit error the default
# tolerance 1e-5 allows along the slow tilt mode, so the default would blur it;
# change relative to the previous (coarser) step and to the finest step.
# Every run must converge (exit code 0); a run that does not is marked in the
# table (exit code 3: not converged / numerical failure) and the script exits 1
# at the end. Needs python3 (standard library only).
set -u -o pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-build}
shift $(($# > 0 ? 1 : 0))
design=("$@")
# A relative BUILD_DIR is taken from the current directory, else from the repository root.
[[ "$build" != /* && ! -d "$build" && -d "$here/$build" ]] && build="$here/$build"
bin="$build/pistonopt"
config="$here/configs/base.toml"
finest_timeout=${STUDY_FINEST_TIMEOUT:-120}
step_tolerance=${STUDY_STEP_TOLERANCE:-1e-9}

if [[ ! -x "$bin" ]]; then
  echo "studies.sh: $bin not found; build first (make build, or cmake --build $build)" >&2
  exit 2
fi
command -v python3 >/dev/null || { echo "studies.sh: python3 is required" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# run NAME TIMEOUT_S [--set K=V]...: writes $work/NAME.json (the summary) and
# $work/NAME.rc (exit code; 124 = timed out).
run() {
  local name=$1 limit=$2
  shift 2
  local rc=0
  if [[ "$limit" -gt 0 ]]; then
    timeout "$limit" "$bin" simulate "$config" --json "${design[@]}" "$@" >"$work/$name.json" 2>"$work/$name.err" || rc=$?
  else
    "$bin" simulate "$config" --json "${design[@]}" "$@" >"$work/$name.json" 2>"$work/$name.err" || rc=$?
  fi
  echo "$rc" >"$work/$name.rc"
  echo "  $name: exit $rc" >&2
}

echo "mesh study..." >&2
mesh_grids="9x6 17x11 25x16 33x21 49x31 65x41 97x61"
for g in $mesh_grids; do
  limit=0
  [[ "$g" == 97x61 ]] && limit=$finest_timeout
  run "mesh_$g" "$limit" --set "numerics.axial_nodes=${g%x*}" \
    --set "numerics.circumferential_nodes=${g#*x}"
done

echo "time-step study..." >&2
steps="2 1 0.5 0.25 0.125"
for s in $steps; do
  run "step_$s" 0 --set "numerics.step_deg=$s" --set "numerics.periodic_tolerance=$step_tolerance"
done

python3 - "$work" "$config" "$mesh_grids" "$steps" "$finest_timeout" "$step_tolerance" "${design[*]}" <<'EOF'
import json, os, sys

work, config, grids, steps, finest_timeout, step_tolerance, design = sys.argv[1:8]
grids, steps = grids.split(), steps.split()
failed = False


def load(name):
    global failed
    rc = int(open(os.path.join(work, name + ".rc")).read())
    text = open(os.path.join(work, name + ".json")).read().strip()
    data = json.loads(text) if text and rc in (0, 3) else None
    if rc not in (0, 124):
        failed = True
    return rc, data


def num(x, fmt):
    return "n/a" if x is None else format(x, fmt)


def pct(x, ref):
    if x is None or ref is None or ref == 0:
        return "–"
    return f"{100.0 * (x - ref) / ref:+.3f}"


def status(rc, d):
    if rc == 124:
        return f"timed out (> {finest_timeout} s)"
    if d is None:
        return f"error (exit {rc})"
    return "yes" if d["converged"] else f"**no**: {d['status']} {d['message']}"


def cells(d):
    return [num(d["power_hydrodynamic_W"], ".5f"), num(d["power_boundary_W"], ".3g"),
            num(d["power_total_W"], ".5f"), num(d["min_film_um"], ".4f"),
            num(d["min_film_crank_deg"], "g"), str(d["cycles"]),
            num(d["wall_time_s"], ".2f")]


cols = "P_hyd [W] | P_bdy [W] | P_total [W] | h_min [µm] | at crank [deg] | cycles | wall [s]"

shown = f" with `{design}`" if design else ""
print(f"Config: `{os.path.relpath(config)}`{shown}; `numerics.step_deg` as in the config for the mesh study,\n"
      "the config's grid for the time-step study.\n")
print("**Mesh refinement** (axial nodes x circumferential nodes per patch); deviation from the finest grid")
mesh = [(g, *load("mesh_" + g)) for g in grids]
done = [(g, d) for g, rc, d in mesh if d is not None and d["converged"]]
finest_g, finest = done[-1] if done else (None, None)
print(f"that converged ({finest_g}):\n")
print(f"| grid | {cols} | converged | ΔP_total [%] | Δh_min [%] |")
print("|---|" + "---:|" * 7 + "---|---:|---:|")
for g, rc, d in mesh:
    if d is None:
        print(f"| {g} |" + " |" * 7 + f" {status(rc, d)} | | |")
        continue
    ref_p = finest["power_total_W"] if finest else None
    ref_h = finest["min_film_um"] if finest else None
    print(f"| {g} | " + " | ".join(cells(d)) + f" | {status(rc, d)} | "
          f"{pct(d['power_total_W'], ref_p)} | {pct(d['min_film_um'], ref_h)} |")

within = [g for g, rc, d in mesh
          if d is not None and d["converged"] and finest is not None
          and abs(d["power_total_W"] - finest["power_total_W"]) <= 0.01 * abs(finest["power_total_W"])
          and abs(d["min_film_um"] - finest["min_film_um"]) <= 0.01 * abs(finest["min_film_um"])]
print(f"\nWithin 1 % of {finest_g} in both P_total and h_min: {', '.join(within) or 'none'}.")
# The smallest grid from which every finer grid also stays within 1 %.
smallest = None
for g, rc, d in reversed(mesh):
    if g in within or g == finest_g:
        smallest = g
    elif d is not None:
        break
print(f"Smallest grid from which every finer grid is within 1 %: {smallest}.\n")

print(f"**Time step** (`numerics.step_deg`, periodic tolerance {step_tolerance}); change from the "
      "previous (coarser) step and from the finest step:\n")
print(f"| step [deg] | steps/cycle | {cols} | converged | ΔP_total prev [%] | Δh_min prev [%] "
      "| ΔP_total finest [%] | Δh_min finest [%] |")
print("|---:|---:|" + "---:|" * 7 + "---|---:|---:|---:|---:|")
runs = [(s, *load("step_" + s)) for s in steps]
ok = [d for s, rc, d in runs if d is not None and d["converged"]]
fin = ok[-1] if ok else None
prev = None
for s, rc, d in runs:
    if d is None:
        print(f"| {s} | |" + " |" * 7 + f" {status(rc, d)} | | | | |")
        continue
    pp = prev["power_total_W"] if prev else None
    ph = prev["min_film_um"] if prev else None
    fp = fin["power_total_W"] if fin else None
    fh = fin["min_film_um"] if fin else None
    print(f"| {s} | {d['steps_per_cycle']} | " + " | ".join(cells(d)) + f" | {status(rc, d)} | "
          f"{pct(d['power_total_W'], pp)} | {pct(d['min_film_um'], ph)} | "
          f"{pct(d['power_total_W'], fp)} | {pct(d['min_film_um'], fh)} |")
    prev = d
sys.exit(1 if failed else 0)
EOF
