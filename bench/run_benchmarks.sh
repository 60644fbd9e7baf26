#!/usr/bin/env bash
# Runs every benchmark of gmaw on fixed inputs, beside the references the
# issues name (numpy.loadtxt for the log reader, SciPy's least_squares for
# the identification), and writes the figures with the machine they ran on
# into docs/benchmarks.md.
#
#   bench/run_benchmarks.sh [BUILD_DIR]     (default build/release, built if needed)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
out=$root/docs/benchmarks.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" >/dev/null

section() {  # title, command...: runs the command, keeps its output for the page
  local title=$1
  shift
  echo "== $title" >&2
  {
    echo
    echo "## $title"
    echo
    echo '```'
    echo "\$ ${*/#$root\//}"
    "$@" 2>&1 | sed -e "s|$root/||g" -e "s|$work/||g"
    echo '```'
  } >>"$work/page.md"
}

markdown_section() {  # title, command...: a command that prints markdown (tables), kept as it is
  local title=$1
  shift
  echo "== $title" >&2
  {
    echo
    echo "## $title"
    echo
    echo "\`${*/#$root\//}\`"
    echo
    "$@" 2>/dev/null | sed -e "s|$root/||g" -e "s|$work/||g"
  } >>"$work/page.md"
}

google_benchmark() {  # title, program
  local program=$build/bench/$2
  [[ -x $program ]] || return 0
  section "$1" "$program" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
}

main_job() {
  local scratch=$work/main-job
  mkdir -p "$scratch"
  cp -r "$root/firmware_template" "$scratch/firmware"
  local start end
  start=$(date +%s%N)
  "$build/apps/gmaw-pipeline" --quiet -o "$scratch/out" --firmware "$scratch/firmware"
  end=$(date +%s%N)
  echo "main job (gmaw-pipeline on data/openloop-paper.csv, firmware built from a fresh copy):" \
    "$(( (end - start) / 1000000 )) ms"
  printf 'report.html: %d bytes\n' "$(stat -c %s "$scratch/out/report.html")"
  /usr/bin/python3 - "$scratch/out/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["closed_loop_sim"]
print("closed-loop dI/dt: short circuit %.2f A/ms (%+.2f %% of +60), arc %.2f A/ms (%+.2f %% of -20)"
      % (m["didt_sc_A_per_ms"], 100 * (m["didt_sc_A_per_ms"] - 60) / 60,
         -m["didt_arc_A_per_ms"], 100 * (20 - m["didt_arc_A_per_ms"]) / 20))
PY
}

: >"$work/page.md"
[[ -x $root/bench/compare_reader.sh ]] && section "Weld-log reader beside numpy.loadtxt (50 MB log)" "$root/bench/compare_reader.sh" "$build"
[[ -x $root/bench/compare_ident.sh ]] && section "Identification beside SciPy least_squares (2 s, 100 kHz log)" "$root/bench/compare_ident.sh" "$build"
[[ -x $root/bench/ident_accuracy.sh ]] && section "Identification accuracy and interval calibration (20 seeds per circuit)" "$root/bench/ident_accuracy.sh" "$build"
# GMAW_BENCH_MEMORY_DURATIONS="400 4000" adds the 11-GB log (5 minutes).
[[ -x $root/bench/memory.sh ]] && section "Memory on large logs (100 kHz, open loop)" "$root/bench/memory.sh" "$build" ${GMAW_BENCH_MEMORY_DURATIONS:-400}
[[ -x $root/bench/physical_chain.sh ]] && markdown_section "The whole chain on the physical process (3 parameter sets, one also with its lag in the spec, x 5 seeds; nominal and robust)" "$root/bench/physical_chain.sh" "$build" 5
[[ -x $root/bench/physical_diagnosis.sh ]] && markdown_section "The identification's diagnosis and speed on physical logs" "$root/bench/physical_diagnosis.sh" "$build" 5
[[ -x $root/bench/set_points.sh ]] && section "The model family across a welding procedure (3 set-points, a held-out fourth, 10 seed sets)" "$root/bench/set_points.sh" "$build" 10
google_benchmark "Weld-log reader (Google Benchmark)" weld_log_bench
google_benchmark "Process simulator and CSV writer" simulator_bench
google_benchmark "Identification" identification_bench
google_benchmark "Controller design" design_bench
google_benchmark "Switched closed-loop simulation" closed_loop_bench
section "gmaw-codegen plus firmware rebuild" "$root/firmware_template/scripts/time_codegen_rebuild.sh" "$build" 6
section "The main job" main_job

{
  echo "# Benchmarks"
  echo
  echo "Made by \`bench/run_benchmarks.sh\` on $(date -u +%Y-%m-%d). Times are of one core"
  echo "unless said; Google Benchmark reports the mean, median and spread of 3 repetitions."
  echo
  echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores,"
  echo "$(free -g | awk '/^Mem:/ {print $2}') GiB; $(. /etc/os-release && echo "$PRETTY_NAME");"
  echo "$(c++ --version | head -1); $(/usr/bin/python3 -c 'import numpy, scipy; print("numpy", numpy.__version__, "scipy", scipy.__version__)' 2>/dev/null || echo 'numpy/scipy missing')."
  echo "Load average when it started: $(cut -d' ' -f1-3 /proc/loadavg)."
  cat "$work/page.md"
} >"$out"
echo "wrote $out" >&2
