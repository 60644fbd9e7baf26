#!/usr/bin/env bash
# run_fuzzer.sh BINARY SECONDS
#
# Fuzzes one reader for SECONDS from its seed corpus and its past crash
# inputs, with a fixed seed. BINARY is fuzz_NAME (weld_log, model, spec,
# gains or design); its seeds are tests/fuzz/corpus/NAME/ and, for a JSON
# reader, every data/*.json and tests/golden/*.json of its schema
# ("gmaw-NAME/1"). Any input that crashes it is copied into
# tests/fuzz/regressions/NAME/ (which every build's ctest reads back, see
# tests/log/weld_log_fuzz_regressions_test.cc and
# tests/design/json_fuzz_regressions_test.cc) and the run fails. The seed
# corpus in the tree is left as it is: new inputs go to a scratch copy.
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: $0 BINARY SECONDS" >&2
  exit 2
fi
binary=$1
seconds=$2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=$(basename "$binary")
name=${target#fuzz_}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus" "$work/artifacts" "$here/regressions/$name"
shopt -s nullglob
for seed in "$here"/corpus/"$name"/*; do cp "$seed" "$work/corpus/"; done
if [[ $name == weld_log ]]; then
  dict="$here/weld_log.dict"
  max_len=4096
else
  dict="$here/json.dict"
  max_len=8192  # the seeds are under 2 KB
  for seed in "$root"/data/*.json "$root"/tests/golden/*.json; do
    if grep -q "\"gmaw-$name/1\"" "$seed"; then cp "$seed" "$work/corpus/"; fi
  done
fi

status=0
"$binary" "$work/corpus" "$here/regressions/$name" \
  -max_total_time="$seconds" -seed=1 -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
  -dict="$dict" -artifact_prefix="$work/artifacts/" \
  -print_final_stats=1 2>"$work/fuzz.log" || status=$?
grep -E '^(INFO: Seed|Done|stat::(number_of_executed_units|new_units_added|peak_rss_mb))' \
  "$work/fuzz.log" || true

crashes=("$work"/artifacts/*)
if [[ $status -ne 0 || ${#crashes[@]} -gt 0 ]]; then
  grep -v '# Uses:' "$work/fuzz.log" | tail -n 60 >&2
  for crash in "${crashes[@]}"; do
    cp "$crash" "$here/regressions/$name/"
    echo "$target: kept $(basename "$crash") in tests/fuzz/regressions/$name/" >&2
  done
  echo "$target: the reader broke a promise (exit $status); see above" >&2
  exit 1
fi
echo "$target: no crash in ${seconds} s"
