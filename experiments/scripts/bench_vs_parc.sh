#!/usr/bin/env bash
# PARC (its own PyTorch code, ../shared/parc/python, Debian's python3-torch) and motionopt on
# the same machine in one run: PARC's two shared cases (TEASER_TERRAIN 58 frames, SFU 15) and
# TEASER played back and forth to 254 and 1000 frames. Prints one table: ms per iteration of
# each, their ratio, and the time to PARC's final TOTAL (the TOTAL after PARC's num_iters,
# measured live) for PARC, our adam and our lbfgs. Our ms per iteration is the median of 6 runs,
# 3 just before PARC's run of the same case and 3 just after.
#   experiments/scripts/bench_vs_parc.sh [--motionopt PATH] [--shared DIR] [--threads N]
#                                        [--out DIR] [--quick] [--reuse-parc]
# --shared defaults to $MOTIONOPT_SHARED_DIR, else ../shared beside the checkout.
# --quick: fewer PARC iterations (the per-iteration times get noisier) and no 1000-frame clip
# (PARC's body-constraint projection alone takes minutes there). --reuse-parc: keep PARC's
# results already in --out (from an earlier run with the same --quick) and run ours only.
# PARC's full runs of the long clips would take many minutes, so there only its s/it is
# measured (few iterations), and the time-to-TOTAL columns cover the shared cases. Measure on
# a quiet machine: the script prints the load average before and after.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
exe=$root/build/experiments/cli/motionopt
shared=${MOTIONOPT_SHARED_DIR:-$root/../shared}
threads=2
out=$(mktemp -d /tmp/bench_vs_parc.XXXXXX)
quick=0
reuse_parc=0
speed_runs=6
while [ $# -gt 0 ]; do
  case "$1" in
    --motionopt) exe=$2; shift 2 ;;
    --shared) shared=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    --reuse-parc) reuse_parc=1; shift ;;
    -h|--help) awk 'NR > 1 && !/^#/ {exit} NR > 1' "$0"; exit 0 ;;
    *) echo "bench_vs_parc.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
python=/usr/bin/python3  # Debian's, with torch and numpy (plain python3 may lack them)
parc_py=$shared/parc/python
cases=$shared/parc/cases
char=$shared/parc/humanoid.xml
for need in "$exe" "$parc_py/parc_reference.py" "$cases/teaser/input.pkl" "$char"; do
  [ -e "$need" ] || { echo "bench_vs_parc.sh: missing $need" >&2; exit 1; }
done
"$python" -c "import torch" 2>/dev/null ||
  { echo "bench_vs_parc.sh: $python has no torch (apt-get install python3-torch)" >&2; exit 1; }
mkdir -p "$out"
echo "== $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(uname -m); load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== work files in $out"

# Longer clips: TEASER forward, backward, forward... (a continuous motion), through PARC's own
# file_io so that both programs read the very same file.
if [ "$quick" = 1 ]; then clip_frames=(254); else clip_frames=(254 1000); fi
for frames in "${clip_frames[@]}"; do
  [ "$reuse_parc" = 1 ] && [ -s "$out/teaser_$frames.pkl" ] && continue
  PARC_SRC=$parc_py "$python" - "$cases/teaser/input.pkl" "$out/teaser_$frames.pkl" "$frames" <<'EOF'
import os, sys
sys.path.insert(0, os.environ["PARC_SRC"]); sys.path.insert(0, os.path.join(os.environ["PARC_SRC"], "stubs"))
import numpy as np
import parc.util.file_io as file_io
src, dst, frames = sys.argv[1], sys.argv[2], int(sys.argv[3])
ms = file_io.load_ms_file(src)
m = ms.motion_data
T = m.root_pos.shape[0]
period = 2 * (T - 1)
idx = np.array([k % period if k % period < T else period - k % period for k in range(frames)])
pick = lambda a: np.asarray(a)[idx]
md = file_io.MSMotionData(root_pos=pick(m.root_pos), root_rot=pick(m.root_rot), joint_rot=pick(m.joint_rot),
                          body_contacts=pick(m.body_contacts), fps=m.fps, loop_mode="CLAMP")
file_io.save_ms_file(file_io.MSFileData(motion_data=md, terrain_data=ms.terrain_data, misc_data=None), dst)
EOF
done

# PARC's stdout: its progress table, then one JSON object (parc_reference.py).
# name  motion  PARC iterations (full run for the shared cases: its final TOTAL is the target)
names=(teaser sfu teaser_254)
motions=("$cases/teaser/input.pkl" "$cases/sfu/input.pkl" "$out/teaser_254.pkl")
if [ "$quick" = 1 ]; then
  parc_iters=(50 100 3)
else
  parc_iters=(200 100 5 2)
  names+=(teaser_1000)
  motions+=("$out/teaser_1000.pkl")
fi

config() {  # name -> our config with PARC's weights and body points
  local case_dir=$cases/$1
  [ -d "$case_dir" ] || case_dir=$cases/teaser
  {
    grep -v '^num_iters' "$case_dir/weights.yaml"
    echo "char_model: $char"
    echo "body_points_file: $case_dir/body_points.json"
    echo "threads: $threads"
    [ -d "$cases/$1" ] || echo "auto_compute_body_constraints: true"
  } >"$out/$1.yaml"
}

ours() {  # name motion optimizer iterations tag [target TOTAL to stop at]
  "$exe" optimize --config "$out/$1.yaml" --motion "$2" --out "$out/ours_$1_$5.pkl" \
    --summary "$out/ours_$1_$5.json" --quiet --set optimizer="$3" --set num_iters="$4" \
    ${6:+--set stop_at_total=$6} >"$out/ours_$1_$5.log" 2>&1
}

# Per case: half of our speed runs just before PARC's run and half just after, so that both
# sample the same stretch of the machine's time (its second core has fast and slow spells of
# minutes, which a run of every PARC case first and then ours lets one side catch alone).
for k in "${!names[@]}"; do
  name=${names[$k]}
  motion=${motions[$k]}
  config "$name"
  # ms per iteration: Adam for PARC's number of iterations (200 on the long clips).
  iters=${parc_iters[$k]}
  [ "$iters" -ge 50 ] || iters=200
  # Our runs last milliseconds, so one preemption shows: the median of speed_runs runs.
  echo "== ours: $name, $((speed_runs / 2)) speed runs"
  for run in $(seq "$((speed_runs / 2))"); do ours "$name" "$motion" adam "$iters" "adam_speed_$run"; done
  if [ "$reuse_parc" = 1 ] && grep -q '"sec_per_iter"' "$out/parc_$name.json" 2>/dev/null; then
    echo "== PARC: $name, reusing $out/parc_$name.json"
  else
    echo "== PARC: $name, ${parc_iters[$k]} iterations"
    (cd "$out" && "$python" "$parc_py/parc_reference.py" "$motion" "$char" \
       --iters "${parc_iters[$k]}" --threads "$threads" >"$out/parc_$name.json" 2>"$out/parc_$name.log")
  fi
  echo "== ours: $name, $((speed_runs - speed_runs / 2)) speed runs and the runs to PARC's TOTAL"
  for run in $(seq "$((speed_runs / 2 + 1))" "$speed_runs"); do
    ours "$name" "$motion" adam "$iters" "adam_speed_$run"
  done
  target=$("$python" -c "import json,sys; t=open(sys.argv[1]).read(); print(json.loads(t[t.rindex('\n{\n') + 1:])['losses_opt']['TOTAL'])" "$out/parc_$name.json")
  if [ -d "$cases/$name" ]; then
    ours "$name" "$motion" adam 5000 adam_target "$target"
    ours "$name" "$motion" lbfgs 5000 lbfgs_target "$target"
  fi
done

"$python" - "$out" "$cases" "$speed_runs" "${names[@]}" <<'EOF'
import json, os, statistics, sys
out, cases, runs, names = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]
def load(p):
    if not os.path.exists(p):
        return None
    text = open(p).read()  # PARC prints its progress table before its JSON
    return json.loads(text[text.rfind("\n{\n") + 1:] if "\n{\n" in text else text)
print()
print(f"| case | frames | PARC s/it | ours adam ms/it: median of {runs} (before / after PARC) | ratio | PARC's final TOTAL | PARC time to it | adam: evals, time to it | lbfgs: evals, time to it |")
print("|---|---|---|---|---|---|---|---|---|")
for n in names:
    p = load(f"{out}/parc_{n}.json")
    speed = [1e3 * load(f"{out}/ours_{n}_adam_speed_{r}.json")["seconds_per_iter"]
             for r in range(1, runs + 1)]
    ms = statistics.median(speed)
    before, after = statistics.median(speed[:runs // 2]), statistics.median(speed[runs // 2:])
    cells = [n, str(p["frames"]), f"{p['sec_per_iter']:.3f}",
             f"{ms:.3f} ({before:.3f} / {after:.3f})", f"{1e3 * p['sec_per_iter'] / ms:.0f}x"]
    if os.path.isdir(f"{cases}/{n}"):
        target = p["losses_opt"]["TOTAL"]
        cells += [f"{target:.3f}", f"{p['seconds']:.1f} s"]
        for opt in ("adam", "lbfgs"):
            s = load(f"{out}/ours_{n}_{opt}_target.json")
            reached = s["after"]["TOTAL"] <= target
            cells.append(f"{s['evaluations']}, {1e3 * s['seconds']:.0f} ms" if reached else
                         f"not reached ({s['after']['TOTAL']:.3f} after {s['evaluations']})")
    else:
        cells += ["-", "-", "-", "-"]
    print("| " + " | ".join(cells) + " |")
EOF
echo "== load after: $(cut -d' ' -f1-3 /proc/loadavg)"
