#!/usr/bin/env bash
# The test command: installs what is missing, builds gmaw (with warnings as
# errors) and runs every test; then the same tests under AddressSanitizer
# and UndefinedBehaviorSanitizer; then the weld-log reader's fuzzer for a
# bounded time, with its past crash inputs as regression tests. Each stage
# is a preset of CMakePresets.json, so a developer can run any one alone
# (README: "The inner loop"). Prints how long each stage took.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
fuzz_seconds=${GMAW_FUZZ_SECONDS:-60}
start=$(date +%s)
stage_start=$start
stage_done() {
  local now
  now=$(date +%s)
  echo "== $1 took $(( now - stage_start )) s"
  stage_start=$now
}

"$root/scripts/install-deps.sh"

echo "== release build and tests"
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
stage_done "release build"
ctest --preset release -j "$(nproc)"
stage_done "release tests"

echo "== sanitizer build (ASan + UBSan) and tests"
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize -j "$(nproc)"
stage_done "sanitizer build"
ctest --preset sanitize -j "$(nproc)"
stage_done "sanitizer tests"

echo "== fuzzing the weld-log reader for ${fuzz_seconds} s"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
"$root/tests/fuzz/run_fuzzer.sh" build/fuzz/tests/fuzz/fuzz_weld_log "$fuzz_seconds"
stage_done "fuzzing"

echo "== all tests passed in $(( $(date +%s) - start )) s"
