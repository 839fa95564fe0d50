#!/usr/bin/env bash
# Speed of every SDF backend on the bundled examples: ms per iteration and ns per
# point-iteration at 1 and 2 threads, the median of --reps runs (the optimize phase's wall
# time over its iterations, from the summary), and one run's whole wall time with loading.
# Prints a Markdown table. Usage:
#   experiments/scripts/backend_speed.sh [--build DIR] [--iters N] [--reps K] [--quick]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$root/build
iters=100
reps=3
quick=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --iters) iters=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --quick) quick=1; shift ;;  # two backends, one repetition: a smoke test of the script
    *) echo "backend_speed.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
exe=$build/experiments/cli/motionopt
[ -x "$exe" ] || { echo "backend_speed.sh: $exe not built (ninja -C $build motionopt)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$exe" example --out-dir "$work/example" >/dev/null

cases=(
  "heightfield example.yaml heightfield"
  "overhang example_overhang.yaml vdb"
  "overhang example_overhang.yaml embree"
  "overhang example_overhang.yaml mesh-exact"
  "scene example_scene.yaml primitives"
  "scene example_scene.yaml vdb"
  "scene example_scene.yaml embree"
  "scene example_scene.yaml mesh-exact"
)
if [ "$quick" = 1 ]; then cases=("${cases[0]}" "${cases[2]}"); reps=1; fi

run_once() {  # config backend threads -> "seconds_per_iter points_per_frame frames wall"
  local summary=$work/summary.json start end
  start=$(date +%s.%N)
  "$exe" optimize -c "$work/example/$1" -m "$work/example/walk_stairs.pkl" \
         --out "$work/out.pkl" --summary "$summary" --set "num_iters=$iters" \
         --set "terrain.backend=$2" --set "threads=$3" --quiet
  end=$(date +%s.%N)
  /usr/bin/python3 - "$summary" "$start" "$end" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(s["seconds_per_iter"], s["points_per_frame"], s["frames"], float(sys.argv[3]) - float(sys.argv[2]))
PY
}

echo "motionopt $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?'), $(nproc) cores," \
     "load $(cut -d' ' -f1 /proc/loadavg), $iters iterations, median of $reps"
echo
echo "| example (config) | backend | 1 thread | 2 threads | run, 2 threads |"
echo "|---|---|---|---|---|"
for c in "${cases[@]}"; do
  read -r name config backend <<<"$c"
  cells=()
  for threads in 1 2; do
    rows=()
    for ((k = 0; k < reps; ++k)); do rows+=("$(run_once "$config" "$backend" "$threads")"); done
    cells+=("$(printf '%s\n' "${rows[@]}" | /usr/bin/python3 -c '
import statistics, sys
rows = [list(map(float, l.split())) for l in sys.stdin if l.strip()]
spi = statistics.median(r[0] for r in rows)
points = rows[0][1] * rows[0][2]
wall = statistics.median(r[3] for r in rows)
print(f"{spi * 1e3:.3g} ms, {spi / points * 1e9:.0f} ns|{wall:.2f} s")')")
  done
  echo "| $name (\`$config\`) | $backend | ${cells[0]%%|*} | ${cells[1]%%|*} | ${cells[1]##*|} |"
done
