#!/usr/bin/env bash
# Batch throughput on this machine (measured, never asserted anywhere):
#   - clips per hour of `motionopt batch` for 254-frame clips at 1000 iterations, as
#     `--jobs 2` in one process, as 2 shards in separate processes (`--shard I/2`, what a
#     Slurm array or GNU parallel does), and as `--jobs 1` with 2 threads per clip;
#   - per clip, the time spent loading (character, motion, terrain and its SDF, body
#     constraints) against optimizing, from each clip's summary "timings";
#   - the same on the example's mesh terrain with the vdb backend, whose grid build is the
#     loading that shows up, without and with the batch's shared grid cache.
#
#   experiments/scripts/batch_throughput.sh [--motionopt PATH] [--clips N] [--iters N]
#                                           [--mesh-clips N (0: no mesh runs)] [--out DIR]
# Writes DIR/results.md and DIR/results.json (default: a fresh folder under /tmp). Check that
# the machine is quiet first (`uptime`); the load averages are recorded beside the numbers.
set -euo pipefail
cd "$(dirname "$0")/../.."
motionopt=build/experiments/cli/motionopt
clips=8
iters=1000
mesh_clips=4
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --motionopt) motionopt=$2; shift 2 ;;
    --clips) clips=$2; shift 2 ;;
    --iters) iters=$2; shift 2 ;;
    --mesh-clips) mesh_clips=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "batch_throughput.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
motionopt=$(realpath "$motionopt")
[ -x "$motionopt" ] || { echo "batch_throughput.sh: no motionopt at $motionopt (build it)" >&2; exit 2; }
[ -n "$out" ] || out=$(mktemp -d /tmp/motionopt-throughput.XXXXXX)
mkdir -p "$out"
out=$(realpath "$out")
python=/usr/bin/python3  # Debian's, with numpy

# 254-frame clips: the bundled example's perturbed walks (195 frames, three seeds of three
# clips each) resampled in time (positions lerped, rotations nlerped, contacts nearest).
for seed in 1 2 3; do
  "$motionopt" example --out-dir "$out/example$seed" --seed "$seed" >/dev/null
done
mkdir -p "$out/clips"
"$python" - "$out" "$clips" <<'EOF'
import pickle, sys
import numpy as np
out, count = sys.argv[1], int(sys.argv[2])
frames = 254
sources = ["%s/example%d/clips/walk_seed%d%d.pkl" % (out, s, s, k) for s in (1, 2, 3) for k in (1, 2, 3)]
with open(out + "/manifest.yaml", "w") as manifest:
    manifest.write("motions:\n")
    for i in range(count):
        with open(sources[i % len(sources)], "rb") as f:
            ms = pickle.load(f)
        m = pickle.loads(ms["motion_data"])
        n = m["root_pos"].shape[0]
        t = np.linspace(0.0, n - 1.0, frames)
        lo = np.floor(t).astype(int).clip(0, n - 2)
        a = (t - lo).astype(np.float32)
        def lerp(x):
            w = a.reshape((-1,) + (1,) * (x.ndim - 1))
            return (x[lo] * (1 - w) + x[lo + 1] * w).astype(np.float32)
        def nlerp(q):
            q1 = q[lo + 1] * np.sign(np.sum(q[lo] * q[lo + 1], axis=-1, keepdims=True) + 1e-12)
            w = a.reshape((-1,) + (1,) * (q.ndim - 1))
            r = q[lo] * (1 - w) + q1 * w
            return (r / np.linalg.norm(r, axis=-1, keepdims=True)).astype(np.float32)
        m["root_pos"] = lerp(m["root_pos"])
        m["root_rot"] = nlerp(m["root_rot"])
        m["joint_rot"] = nlerp(m["joint_rot"])
        if m.get("body_contacts") is not None:
            m["body_contacts"] = m["body_contacts"][np.rint(t).astype(int)]
        ms["motion_data"] = pickle.dumps(m, protocol=4)
        ms["misc_data"] = None  # its body constraints count the old frames; recomputed
        path = "%s/clips/clip%02d.pkl" % (out, i)
        with open(path, "wb") as f:
            pickle.dump(ms, f, protocol=4)
        manifest.write("  - {file: %s, weight: 1.0}\n" % path)
EOF
head -n $((mesh_clips + 1)) "$out/manifest.yaml" >"$out/mesh_manifest.yaml"

now() { date +%s.%N; }
# run NAME CONFIG MANIFEST COMMAND...: times COMMAND, keeps its output folder out/NAME.
declare -A wall
run() {
  local name=$1
  shift
  rm -rf "${out:?}/$name"
  local start
  start=$(now)
  "$@" 2>"$out/$name.log"
  wall[$name]=$("$python" -c "print($(now) - $start)")
  echo "$name: ${wall[$name]} s" >&2
}
batch() {  # batch CONFIG MANIFEST OUT_NAME ARGS...
  local config=$1 manifest=$2 name=$3
  shift 3
  "$motionopt" batch --manifest "$manifest" --config "$config" --out-dir "$out/$name" \
    --set "num_iters=$iters" "$@"
}
two_shards() {  # two_shards CONFIG MANIFEST OUT_NAME ARGS...
  local config=$1 manifest=$2 name=$3
  shift 3
  batch "$config" "$manifest" "$name" --shard 0/2 --set threads=1 "$@" &
  local first=$!
  batch "$config" "$manifest" "$name" --shard 1/2 --set threads=1 "$@"
  wait "$first"
}

hf=$out/example1/example.yaml
mesh=$out/example1/example_overhang.yaml
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
run jobs2 batch "$hf" "$out/manifest.yaml" jobs2 --jobs 2
run shards2 two_shards "$hf" "$out/manifest.yaml" shards2
run jobs1_threads2 batch "$hf" "$out/manifest.yaml" jobs1_threads2 --jobs 1 --set threads=2
if [ "$mesh_clips" -gt 0 ]; then
  run mesh_nocache batch "$mesh" "$out/mesh_manifest.yaml" mesh_nocache --jobs 2 --no-grid-cache
  run mesh_cache batch "$mesh" "$out/mesh_manifest.yaml" mesh_cache --jobs 2
fi
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

"$python" - "$out" "$clips" "$mesh_clips" "$iters" "$load_before" "$load_after" \
  "${wall[jobs2]}" "${wall[shards2]}" "${wall[jobs1_threads2]}" "${wall[mesh_nocache]:-0}" \
  "${wall[mesh_cache]:-0}" <<'EOF'
import json, sys
out, clips, mesh_clips, iters = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
load_before, load_after = sys.argv[5], sys.argv[6]
walls = dict(zip(["jobs2", "shards2", "jobs1_threads2", "mesh_nocache", "mesh_cache"],
                 map(float, sys.argv[7:12])))
# name: terrain, how, clips, clips running at once
runs = {
    "jobs2": ("heightfield", "`batch --jobs 2` (1 thread per clip), one process", clips, 2),
    "shards2": ("heightfield", "2 shards, separate processes (`--shard I/2 --set threads=1`)", clips, 2),
    "jobs1_threads2": ("heightfield", "`batch --jobs 1 --set threads=2`", clips, 1),
    "mesh_nocache": ("vdb (mesh)", "`batch --jobs 2 --no-grid-cache`: every clip builds the grid", mesh_clips, 2),
    "mesh_cache": ("vdb (mesh)", "`batch --jobs 2`: grid shared through the batch's cache", mesh_clips, 2),
}
phases = ["character", "motion", "terrain_and_sdf", "body_constraints", "optimize", "metrics_and_write"]
results = {"iterations": iters, "frames": 254, "load_before": load_before, "load_after": load_after,
           "runs": {}}
lines = ["# Batch throughput: 254-frame clips, %d iterations" % iters, "",
         "Load average (1, 5, 15 min) before: %s, after: %s." % (load_before, load_after), "",
         "Seconds per clip (means): loading = character + motion + terrain and its SDF + body "
         "constraints; other = the clip's share of the wall time outside its optimize run's "
         "phases (process start, libraries, config, scheduling).", "",
         "| terrain | how | clips | wall s | clips/hour | loading s | of it terrain+SDF s | optimize s | metrics+write s | other s |",
         "|---|---|---|---|---|---|---|---|---|---|"]
for name, (terrain, how, n, at_once) in runs.items():
    if n == 0:
        continue
    summary = json.load(open("%s/%s/batch_summary.json" % (out, name)))
    assert summary["done"] == n, (name, summary["done"], n)
    mean = {p: sum(c["timings"][p] for c in summary["clips"]) / n for p in phases}
    loading = mean["character"] + mean["motion"] + mean["terrain_and_sdf"] + mean["body_constraints"]
    other = walls[name] * at_once / n - sum(mean.values())
    per_hour = n / walls[name] * 3600
    results["runs"][name] = {"terrain": terrain, "how": how, "clips": n, "wall_seconds": walls[name],
                             "clips_per_hour": per_hour, "mean_seconds": mean,
                             "loading_seconds": loading, "other_seconds": other}
    lines.append("| %s | %s | %d | %.1f | %.0f | %.3f | %.3f | %.2f | %.3f | %.2f |" % (
        terrain, how, n, walls[name], per_hour, loading, mean["terrain_and_sdf"],
        mean["optimize"], mean["metrics_and_write"], other))
json.dump(results, open(out + "/results.json", "w"), indent=2)
open(out + "/results.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
EOF
echo "results: $out/results.md" >&2
