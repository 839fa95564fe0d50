#!/usr/bin/env bash
# Quick start: build motionopt if needed, generate the bundled example if absent, optimize the
# perturbed stairs walk on its heightfield and print every term before and after, plus
# penetration depth, foot sliding, skating and contact distance in metres.
#   experiments/scripts/quickstart.sh            (heightfield terrain, a second or so)
#   experiments/scripts/quickstart.sh overhang   (mesh terrain with a roof slab, vdb backend)
#   experiments/scripts/quickstart.sh robot      (hinge robot with CAD meshes and joint limits)
#   experiments/scripts/quickstart.sh scene      (MJCF scene terrain, primitives backend; a
#                                                 second argument picks another backend)
# Environment: MOTIONOPT_BUILD_DIR (default: build), MOTIONOPT_JOBS (default: 2).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${MOTIONOPT_BUILD_DIR:-$root/build}
exe=$build/experiments/cli/motionopt
example=$root/example/generated

if [ ! -x "$exe" ]; then
  echo "== building motionopt in $build"
  if [ -f "$build/CMakeCache.txt" ]; then
    cmake "$build" >/dev/null  # keep that build's own options
  else
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
          -DMOTIONOPT_BUILD_TESTS=OFF -DMOTIONOPT_BUILD_BENCHMARKS=OFF >/dev/null
  fi
  ninja -C "$build" -j "${MOTIONOPT_JOBS:-2}" motionopt
fi

if [ ! -f "$example/walk_stairs.pkl" ] || { [ "${1:-}" = "scene" ] && [ ! -f "$example/scene_terrain.xml" ]; }; then
  echo "== generating the example in $example"
  "$exe" example --out-dir "$example" >/dev/null
fi

config=$example/example.yaml
out=$example/walk_stairs_opt.pkl
motion=$example/walk_stairs.pkl
character=$example/humanoid_example.xml
if [ "${1:-}" = "overhang" ]; then
  config=$example/example_overhang.yaml
  out=$example/walk_overhang_opt.pkl
fi
backend_args=()
if [ "${1:-}" = "robot" ]; then
  robot=$example/robot
  if [ ! -f "$robot/robot_walk.pkl" ]; then
    echo "== generating the robot example in $robot"
    "$exe" example --robot --out-dir "$robot" >/dev/null
  fi
  config=$robot/robot.yaml
  out=$robot/robot_walk_opt.pkl
  motion=$robot/robot_walk.pkl
  character=$robot/robot.xml
  report_dir=$robot
fi
if [ "${1:-}" = "scene" ]; then
  config=$example/example_scene.yaml
  out=$example/walk_scene_opt.pkl
  if [ -n "${2:-}" ]; then backend_args=(--set "terrain.backend=$2"); fi
fi
summary=${out%.pkl}.summary.json
log=${out%.pkl}.log.jsonl
report=${report_dir:-$example}/report.html

echo "== motionopt optimize --config $(basename "$config") --motion $(basename "$motion")"
"$exe" optimize --config "$config" --motion "$motion" --out "$out" \
                --summary "$summary" --set "log_file=$log" "${backend_args[@]}" --quiet

python3 - "$summary" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
b, a = s["before"], s["after"]
print(f"\n{'term':<24}{'before':>14}{'after':>14}")
order = ["ROOT_POS_LOSS", "ROOT_ROT_LOSS", "JOINT_ROT_LOSS", "SMOOTHNESS_LOSS",
         "PENETRATION_LOSS", "CONTACT_LOSS", "SLIDING_LOSS", "BODY_CONSTRAINT_LOSS",
         "JERK_LOSS", "JERK_SIMPLE_LOSS", "JOINT_LIMIT_LOSS", "PLANT_LOSS", "TOTAL"]
for name in sorted(b, key=lambda n: order.index(n) if n in order else len(order)):
    print(f"{name:<24}{b[name]:>14.6g}{a[name]:>14.6g}")
mb, ma = s["metrics_before"], s["metrics_after"]
rows = [("max penetration (m)", "max_penetration_m"),
        ("mean penetration (m)", "mean_penetration_m"),
        ("foot sliding (m)", "foot_sliding_m"),
        ("contact distance (m)", "contact_distance_m")]
print()
for label, key in rows:
    print(f"{label:<24}{mb[key]:>14.4f}{ma[key]:>14.4f}")
# Skating (README, "Skating metrics"): by the labels, then by height alone.
skate = [("skate distance (m)", "skate", "distance_m", ".4f"),
         ("skate ratio", "skate", "ratio", ".2%"),
         ("worst skate (m/s)", "skate", "max_speed_m_per_s", ".4f"),
         ("skate by height (m)", "skate_by_height", "distance_m", ".4f")]
for label, group, key, fmt in skate:
    if group in mb:
        print(f"{label:<24}{mb[group][key]:>14{fmt}}{ma[group][key]:>14{fmt}}")
if "contact_model" in s:
    labels = s.get("contact_labels", {})
    print(f"\ncontact model: {s['contact_model']}; labels: {labels.get('gaps_filled', 0)} gaps "
          f"filled, {labels.get('runs_dropped', 0)} runs dropped\n")
jl = s["joint_limits"]
print(f"{'joint-limit dof-frames':<24}{jl['before']['dof_frames']:>14d}{jl['after']['dof_frames']:>14d}")
print(f"{'worst past limit (rad)':<24}{jl['before']['worst_rad']:>14.4f}{jl['after']['worst_rad']:>14.4f}")
bc = s["body_constraints"]
rules = ", ".join(f"{n} {v['count']} {v['rule']}" for n, v in bc.get("by_body", {}).items())
print(f"\nbody constraints: {bc['count']} ({bc['source']}{': ' + rules if rules else ''}); "
      f"no rule: {', '.join(bc.get('no_rule', [])) or 'none'}")
print(f"{s['iterations']} iterations in {s['seconds']:.2f} s "
      f"({1000 * s['seconds_per_iter']:.1f} ms/iter, {s['threads']} threads, "
      f"{s['backend']} SDF, {s['frames']} frames x {s['points_per_frame']} points)")
print(f"result: {s['output']}")
PY

# The before/after page (needs the viewer bundle: experiments/viewer/build.sh).
if "$exe" view --char "$character" --motion "$motion" \
               --compare "$out" --log "$log" --out "$report" --force >/dev/null; then
  echo "report: $report"
else
  echo "report: not written (see the message above)"
fi
