#!/usr/bin/env bash
# Checks of the code itself, run by .ci/run after the tests (docs/reliability.md):
#  1. the unit tests built with AddressSanitizer and UndefinedBehaviorSanitizer (g++),
#     which must run clean;
#  2. the scene-loader fuzz target (libFuzzer, clang) for FUZZ_SECONDS (default 120)
#     from the configs and the inputs it found before (tests/fuzz/regressions). A new
#     crash is copied into tests/fuzz/regressions/ (commit it: it becomes a test) and fails.
# Build folders: build-asan/, build-fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=${FUZZ_SECONDS:-120}
jobs=$(nproc)

echo "[sph] == unit tests under AddressSanitizer + UndefinedBehaviorSanitizer"
# -O0 with line tables: the sanitizers see every access as written, and the template-heavy
# pair loops compile in a third of the time -O1 takes (the unit tests are small).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O0 -g1" -DSPH_SANITIZE=ON \
  -DSPH_NATIVE=OFF >/dev/null
cmake --build build-asan -j "$jobs" --target tests_unit
cmake --build build-asan -j "$jobs" --target test_fuzz_regressions
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan -L unit --output-on-failure
ctest --test-dir build-asan -R test_fuzz_regressions --output-on-failure

echo "[sph] == fuzzing the scene loader for ${fuzz_seconds} s"
cmake -S . -B build-fuzz -DSPH_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j "$jobs"
corpus=build-fuzz/corpus artifacts=build-fuzz/artifacts
mkdir -p "$corpus" "$artifacts"
cp configs/*.yaml tests/fuzz/regressions/*.yaml "$corpus/"
set +e
build-fuzz/tests/fuzz/fuzz_scene "$corpus" -max_total_time="$fuzz_seconds" -max_len=8192 -timeout=10 \
  -rss_limit_mb=2048 -artifact_prefix="$artifacts/" -print_final_stats=1 >build-fuzz/fuzz.log 2>&1
code=$?
set -e
grep -E "^stat::(number_of_executed_units|new_units_added|peak_rss_mb)" build-fuzz/fuzz.log || true
if [ "$code" -ne 0 ]; then
  tail -40 build-fuzz/fuzz.log
  for f in "$artifacts"/*; do
    [ -f "$f" ] || continue
    cp "$f" "tests/fuzz/regressions/$(basename "$f").yaml"
    echo "[sph] the fuzzer broke the loader: input kept as tests/fuzz/regressions/$(basename "$f").yaml"
  done
  exit 1
fi
echo "[sph] code checks passed"
