#!/usr/bin/env bash
# memory.sh [BUILD_DIR] [DURATION_S...]
#
# Peak memory of the tools on large weld logs, against the file's size:
# for each duration (default 400 s, a 1 GB log at 100 kHz), gmaw-sim
# writes the open-loop log of the paper's model, then gmaw-metrics and
# gmaw-ident read it; GNU time gives each process's peak resident set and
# its wall time. The target (INTERFACES.md, "Memory") is a peak under 0.6x
# the file. The logs are written in a fresh folder under WORK (default
# /var/tmp; 4000 s takes 11 GB of disk) and removed afterwards.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
shift || true
durations=("$@")
[[ ${#durations[@]} -gt 0 ]] || durations=(400)
apps=$build/apps
source "$root/bench/require_built.sh"
require_built memory.sh "$build" "$apps/gmaw-sim" "$apps/gmaw-metrics" "$apps/gmaw-ident"
if [[ ! -x /usr/bin/time ]]; then
  echo "memory.sh: GNU time is not installed (apt-get install time)" >&2
  exit 2
fi
work=$(mktemp -d "${WORK:-/var/tmp}/gmaw-memory.XXXXXX")
trap 'rm -rf "$work"' EXIT

# Runs a command under GNU time; prints "peak_kB wall_s".
measure() {
  local report=$work/time.txt
  /usr/bin/time -f '%M %e' -o "$report" "$@" >/dev/null 2>"$work/stderr.txt" || {
    echo "memory.sh: $* failed:" >&2
    cat "$work/stderr.txt" >&2
    exit 1
  }
  cat "$report"
}

printf '%-10s %10s  %-12s %10s %8s %8s\n' "duration" "log" "tool" "peak" "x log" "wall"
for duration in "${durations[@]}"; do
  log=$work/open-loop-${duration}s.csv
  read -r sim_kB sim_s < <(measure "$apps/gmaw-sim" --model "$root/data/model-paper.json" \
    --e-w-V 21.1 --duration-s "$duration" --rate-Hz 100000 -o "$log")
  bytes=$(stat -c %s "$log")
  read -r metrics_kB metrics_s < <(measure "$apps/gmaw-metrics" --json "$log")
  read -r ident_kB ident_s < <(measure "$apps/gmaw-ident" "$log" \
    --known L_H=1.8e-4,RL_ohm=0.016 -o "$work/model.json")
  for row in "gmaw-sim $sim_kB $sim_s" "gmaw-metrics $metrics_kB $metrics_s" \
             "gmaw-ident $ident_kB $ident_s"; do
    read -r tool kB s <<<"$row"
    awk -v d="$duration" -v b="$bytes" -v t="$tool" -v k="$kB" -v s="$s" 'BEGIN {
      printf "%-10s %7.2f GB  %-12s %7.2f GB %8.3f %7.1fs\n", d " s", b / 1e9, t, k * 1024 / 1e9,
             k * 1024 / b, s
    }'
  done
  rm -f "$log"
done
echo "target: peak under 0.6 x the log's size"
