#!/usr/bin/env bash
# The test command: installs what is missing, builds gmaw (with warnings as
# errors) and runs every test; then the parts' suites under AddressSanitizer
# and UndefinedBehaviorSanitizer (clang); then the readers' fuzzers (the weld log,
# model, spec, gains and design JSON), built in the same sanitizer build (the
# parts they read carry the fuzzer's coverage instrumentation there too),
# for a bounded time shared among them (GMAW_FUZZ_SECONDS, 48 s in all:
# 16 s for the weld-log reader, 8 s for each JSON reader, from their corpora),
# with their past crash inputs as regression tests. Each stage is a preset
# of CMakePresets.json, so a developer can run any one alone (README: "The
# inner loop"; the fuzz preset builds the fuzzers alone). Prints how long
# each stage took.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
fuzz_seconds=${GMAW_FUZZ_SECONDS:-48}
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

# The fuzzing time is shared in six: the weld-log reader, which takes what
# acquisition systems write, gets two shares, each JSON reader one.
share=$(( fuzz_seconds / 6 ))
(( share > 0 )) || share=1
echo "== fuzzing the readers for about ${fuzz_seconds} s"
for reader in weld_log model spec gains design; do
  seconds=$share
  [[ $reader == weld_log ]] && seconds=$(( 2 * share ))
  "$root/tests/fuzz/run_fuzzer.sh" "build/sanitize/tests/fuzz/fuzz_$reader" "$seconds"
done
stage_done "fuzzing"

echo "== all tests passed in $(( $(date +%s) - start )) s"
