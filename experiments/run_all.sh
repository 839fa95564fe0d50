#!/usr/bin/env bash
# Rebuilds the experiment programs and runs all of them into
# experiments/results/<date>-<git-rev>/<program>/, then writes manifest.json and the plots.
#
#   experiments/run_all.sh [--quick] [--build-dir DIR] [--out DIR] [--only a,b] [-- ARGS...]
#
# --quick      small cases (what CI runs); the full runs take long and need several GiB.
# --build-dir  CMake build folder (default: <repo>/build); configured when missing.
# --out        result folder (default: experiments/results/<UTC date>-<short rev>[-dirty]).
# --only       comma-separated subset of the programs.
# ARGS after -- go to every program. nonheightfield_terrain, parc_parity, footskate and
# scaling take --threads N; compare_sdf_backends always measures 1 and 2 threads, so pair
# --threads with --only.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
programs=(compare_sdf_backends nonheightfield_terrain parc_parity scaling footskate)
quick=""
build="$root/build"
out=""
only=""
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick="--quick"; shift ;;
    --build-dir) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "run_all.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [ -n "$only" ]; then
  IFS=',' read -r -a programs <<< "$only"
fi

if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
# Build only the programs that this checkout can build (a module may not have landed yet).
available=$(ninja -C "$build" -t targets all 2>/dev/null | sed 's/:.*//')
to_build=()
for p in "${programs[@]}"; do
  if grep -qx "$p" <<< "$available"; then to_build+=("$p"); fi
done
if [ ${#to_build[@]} -gt 0 ]; then
  ninja -C "$build" -j2 "${to_build[@]}"
fi

rev=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo norev)
if [ -n "$(git -C "$root" status --porcelain --untracked-files=no 2>/dev/null)" ]; then
  rev="$rev-dirty"
fi
out=${out:-"$root/experiments/results/$(date -u +%Y-%m-%d)-$rev"}
mkdir -p "$out"
runs="$out/runs.tsv"
printf 'program\texit_code\tseconds\tcommand\n' > "$runs"

failed=0
for p in "${programs[@]}"; do
  exe="$build/experiments/programs/$p"
  mkdir -p "$out/$p"
  if [ ! -x "$exe" ]; then
    echo "run_all.sh: $p not built (its libraries have not landed?); skipped" | tee "$out/$p/log.txt"
    printf '%s\t%s\t%s\t%s\n' "$p" "skipped" "0" "-" >> "$runs"
    continue
  fi
  cmd=("$exe" $quick --out "$out/$p" "${extra[@]}")
  echo "== $p: ${cmd[*]}"
  start=$(date +%s.%N)
  set +e
  "${cmd[@]}" > "$out/$p/log.txt" 2>&1
  code=$?
  set -e
  seconds=$(echo "$(date +%s.%N) - $start" | bc)
  tail -n 40 "$out/$p/log.txt"
  printf '%s\t%s\t%s\t%s\n' "$p" "$code" "$seconds" "${cmd[*]}" >> "$runs"
  if [ "$code" -ne 0 ]; then
    echo "run_all.sh: $p failed with exit code $code (log: $out/$p/log.txt)" >&2
    failed=1
  fi
done

py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" "$root/experiments/scripts/make_manifest.py" --results "$out" --build-dir "$build" $quick
"$py" "$root/experiments/scripts/plot_results.py" "$out" || echo "run_all.sh: plotting failed" >&2
echo "results: $out"
exit $failed
