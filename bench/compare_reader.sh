#!/usr/bin/env bash
# compare_reader.sh [BUILD_DIR]
#
# The weld-log reader beside numpy.loadtxt on one 50-MB log, in the same
# run: generates the log once (weld_log_bench --write-log), times gmaw's
# ReadWeldLog with Google Benchmark (median of 5 repetitions, one core)
# and numpy.loadtxt (best of 3), and prints the MB/s (10^6 bytes/s) of
# each and their ratio. BUILD_DIR (default build/release) holds
# bench/weld_log_bench.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
bench=$build/bench/weld_log_bench
python=/usr/bin/python3  # Debian's, with python3-numpy
source "$root/bench/require_built.sh"
require_built compare_reader.sh "$build" "$bench"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
log=$work/weld-log-50MB.csv

"$bench" --write-log="$log"
size=$(stat -c %s "$log")
"$bench" --log="$log" --benchmark_filter='^BM_ReadWeldLog$' --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true --benchmark_format=json >"$work/gmaw.json"
gmaw=$("$python" -c '
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
print("%.1f" % (next(r for r in runs if r.get("aggregate_name") == "median")["bytes_per_second"] / 1e6))
' "$work/gmaw.json")
numpy=$("$python" "$root/bench/numpy_loadtxt.py" "$log" 3)

awk -v size="$size" -v gmaw="$gmaw" -v numpy="$numpy" 'BEGIN {
  printf "weld log: %d bytes (%.1f MB)\n", size, size / 1e6
  printf "gmaw ReadWeldLog:  %8.1f MB/s\n", gmaw
  printf "numpy.loadtxt:     %8.1f MB/s\n", numpy
  printf "ratio:             %8.2f\n", gmaw / numpy
}'
