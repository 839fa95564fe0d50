#!/usr/bin/env bash
# Builds the io libFuzzer targets with clang under ASan + UBSan and runs them from the seed
# corpus in io/fuzz/corpus: the pickle reader for FUZZ_SECONDS (default 60), then the motion
# file parsers for FUZZ_MOTION_SECONDS (default 30; 0 skips), then the MJCF loader from
# io/fuzz/mjcf_corpus for FUZZ_MJCF_SECONDS (default 30; 0 skips), then the character mesh soup
# reader from io/fuzz/soup_corpus and io/fuzz/mesh_corpus for FUZZ_SOUP_SECONDS (default 20),
# then the MJCF scene reader from io/fuzz/scene_corpus for FUZZ_SCENE_SECONDS (default 20; 0
# skips), then the terrain mesh reader (load_mesh) from io/fuzz/mesh_corpus for
# FUZZ_MESH_SECONDS (default 20; 0 skips). New inputs go to a scratch
# folder, never into the repository; crash inputs are written to FUZZ_ARTIFACTS. The mutation
# seed is fixed (FUZZ_SEED, default 1) so a CI run is repeatable; long local campaigns should
# vary it (FUZZ_SEED=0 lets libFuzzer pick one).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
seconds=${FUZZ_SECONDS:-60}
motion_seconds=${FUZZ_MOTION_SECONDS:-30}
mjcf_seconds=${FUZZ_MJCF_SECONDS:-30}
soup_seconds=${FUZZ_SOUP_SECONDS:-20}
scene_seconds=${FUZZ_SCENE_SECONDS:-20}
mesh_seconds=${FUZZ_MESH_SECONDS:-20}
artifacts=${FUZZ_ARTIFACTS:-$build/fuzz-artifacts}
seed=${FUZZ_SEED:-1}

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMOTIONOPT_BUILD_FUZZERS=ON -DMOTIONOPT_BUILD_TESTS=OFF -DMOTIONOPT_BUILD_BENCHMARKS=OFF
cmake --build "$build" --target motionopt_pickle_fuzzer motionopt_motion_file_fuzzer motionopt_mjcf_fuzzer \
  motionopt_mesh_soup_fuzzer motionopt_scene_fuzzer motionopt_mesh_file_fuzzer -j2

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

run() {  # run <fuzzer> <seconds> <seed corpus folder> [libFuzzer flags or more seed folders...]
  mkdir -p "$work/$1"
  # The first folder receives new inputs; the committed seeds are only read (libFuzzer reads
  # flags wherever they stand).
  "$build/io/fuzz/$1" -max_total_time="$2" -seed="$seed" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts/$1-" "$work/$1" "$3" "${@:4}"
  echo "fuzz: $1 ran $2 s without a finding"
}
run motionopt_pickle_fuzzer "$seconds" "$root/io/fuzz/corpus"
if [ "$motion_seconds" -gt 0 ]; then
  run motionopt_motion_file_fuzzer "$motion_seconds" "$root/io/fuzz/corpus"
fi
if [ "$mjcf_seconds" -gt 0 ]; then
  run motionopt_mjcf_fuzzer "$mjcf_seconds" "$root/io/fuzz/mjcf_corpus" -dict="$root/io/fuzz/mjcf.dict"
fi
if [ "$soup_seconds" -gt 0 ]; then
  run motionopt_mesh_soup_fuzzer "$soup_seconds" "$root/io/fuzz/soup_corpus" "$root/io/fuzz/mesh_corpus"
fi
if [ "$scene_seconds" -gt 0 ]; then
  run motionopt_scene_fuzzer "$scene_seconds" "$root/io/fuzz/scene_corpus" -dict="$root/io/fuzz/mjcf.dict"
fi
if [ "$mesh_seconds" -gt 0 ]; then
  run motionopt_mesh_file_fuzzer "$mesh_seconds" "$root/io/fuzz/mesh_corpus"
fi
