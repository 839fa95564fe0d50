#!/usr/bin/env bash
# Builds the pickle reader's libFuzzer target with clang under ASan + UBSan and runs it for
# FUZZ_SECONDS (default 60) from the seed corpus in io/fuzz/corpus. New inputs go to a
# scratch folder, never into the repository; crashes are written to FUZZ_ARTIFACTS.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
seconds=${FUZZ_SECONDS:-60}
artifacts=${FUZZ_ARTIFACTS:-$build/fuzz-artifacts}

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMOTIONOPT_BUILD_FUZZERS=ON -DMOTIONOPT_BUILD_TESTS=OFF -DMOTIONOPT_BUILD_BENCHMARKS=OFF
cmake --build "$build" --target motionopt_pickle_fuzzer -j2

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# First folder receives new inputs; the committed seeds are read only.
"$build/io/fuzz/motionopt_pickle_fuzzer" -max_total_time="$seconds" -max_len=65536 -timeout=10 \
  -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" "$work" "$root/io/fuzz/corpus"
echo "fuzz: pickle reader ran ${seconds} s without a finding"
