#!/usr/bin/env bash
# physical_diagnosis.sh [BUILD_DIR] [SEEDS]
#
# gmaw-ident's diagnosis of what the fitted circuit cannot explain
# (model.json's PHASE.diagnosis, libident/ident/src/ident_diagnosis.h), and
# gmaw-ident's speed on a physical log, through the tools as a user runs
# them.
#
# 1. The diagnosis on single-effect logs, as
#    tests/ident/identification_diagnosis_test.cc makes them, for each seed
#    1..SEEDS (default 5): a gmaw-physical/1 file (below) with every effect
#    off but the three that make droplets transfer (arc_length_dynamics,
#    droplet, random_rupture, left at their default, on) and the kind's:
#      neck          neck;
#      arc length    arc_voltage_length and stickout_resistance;
#      inverter lag  inverter_lag and pwm_delay;
#    gmaw-sim --process physical --physical P.json writes a 1-s open-loop
#    log at 100 kHz with a PRBS E_W (21.1 V +/- 2 V, 20 Hz to 5 kHz: the
#    simulator's defaults, as the test's ProcessSimulationOptions; the
#    acquisition's defaults too: 12-bit ADC, 2 A and 0.25 V of noise);
#    gmaw-ident fits it with --known from the file's source (L_H, RL_ohm:
#    the defaults, 180 uH and 16 mOhm, the test's SourceParameters{}); a
#    fit it refuses as unusable (exit 3) is taken again with
#    --accept-poor-fit, and counted. bench/physical_diagnosis.py then
#    decides from model.json, with the test's rules, which kinds are named:
#      neck          short_circuit.diagnosis.time_in_phase.growing and a
#                    short_circuit.warnings sentence containing "towards the
#                    end of the short circuit", or .drift and one containing
#                    "(a neck?)";
#      arc length    arc.diagnosis.spectrum.low_frequency_misfit and an
#                    arc.warnings sentence containing "at low frequency";
#      inverter lag  (short_circuit.diagnosis.delay.significant or
#                    arc.diagnosis.delay.significant) and the delay's own
#                    sentence ("the current follows E_W N samples late") in
#                    either phase's warnings.
#    The right kind is named when its rule holds (the test asks no more: the
#    others may hold too; the table says when they do, and each log's
#    findings). Target: at least 4 of 5 seeds (the test's
#    kRequiredDetections; with other SEEDS, 4/5 of them rounded up).
#    False alarms (any of the three kinds named; also any finding at all,
#    the test's AnyFinding: spectrum.low_frequency_misfit,
#    .high_frequency_misfit, time_in_phase.drift, .growing,
#    delay.significant, in either phase) on logs of the circuit itself,
#    since every effect off is not the circuit (the arc's length held,
#    contact at l = 0: no short circuit ever):
#      - gmaw-sim --model data/model-paper.json, the same 1-s 100-kHz PRBS
#        log, seeds 1..SEEDS;
#      - the test's own silence logs (StaysSilentOnTheCircuitsOwnLogs):
#        seed 40 + s, PRBS E_W for odd s and constant for even s, the
#        paper's circuit for s <= 3 and a fast-capacitor circuit (below)
#        after;
#    and, not the circuit but nearest to it, the physical process with the
#    test's effects all off and no kind's on (the bridge a constant
#    resistance, the arc a line; the cable's 5 uH and 10 mOhm still there,
#    outside --known), fitted twice: with --known the source's values, and
#    with the cable's added to them (L + L_c, R_L + R_c).
# 2. gmaw-ident's speed: gmaw-sim --process physical --physical
#    data/physical-default.json writes a 2-s, 100-kHz log (constant E_W =
#    21.1 V, seed 1), and gmaw-ident --quiet fits it 5 times (with
#    --accept-poor-fit on all 5 when the first refuses the fit), each run
#    timed by bash's time (TIMEFORMAT "%3R %3U %3S", 1 ms) around
#    /usr/bin/time -f "%e %U %S" (when installed; 10 ms, its CPU times
#    truncated, so up to 20 ms low): wall time and CPU time (user +
#    system), min and median of each timer against "under 0.1 s".
# Then the total wall time. About 45 runs of gmaw-sim and gmaw-ident with 5
# seeds: about 12 s on 2 cores with another build running (load 2.4,
# 2026-12-22).
# PHYSICAL_DIAGNOSIS_KEEP=1 keeps the runs' files and says where.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
seeds=${2:-5}
python=/usr/bin/python3
sim=$build/apps/gmaw-sim
ident=$build/apps/gmaw-ident
source "$root/bench/require_built.sh"
require_built physical_diagnosis.sh "$build" "$sim" "$ident"
work=$(mktemp -d)
if [[ ${PHYSICAL_DIAGNOSIS_KEEP:-0} == 1 ]]; then
  echo "physical_diagnosis: the runs are kept in $work" >&2
else
  trap 'rm -rf "$work"' EXIT
fi
started=$(date +%s%N)
duration_s=1
rate_Hz=100000

# The physical files: every key left out is at its default
# (libident/sim/include/gmaw/sim/physical_process.h, docs/INTERFACES.md).
# $1 the file, $2 its description, $3 the effects turned on again.
physical_file() {
  "$python" - "$@" <<'PY'
import json, sys
path, description, on = sys.argv[1], sys.argv[2], sys.argv[3:]
# The test's PhysicalEffects `off`: the rest (arc_length_dynamics, droplet,
# random_rupture) stays at its default, on.
effects = {name: False for name in (
    "arc_voltage_length", "stickout_resistance", "neck", "inverter_lag", "pwm_delay",
    "current_sensor_lag", "voltage_sensor_lag", "gain_error", "channel_skew")}
for name in on:
    effects[name] = True
json.dump({"schema": "gmaw-physical/1", "description": description, "effects": effects},
          open(path, "w"), indent=2)
PY
}
physical_file "$work/neck.json" "The defaults with only the droplets' transfer and the neck." neck
physical_file "$work/arc-length.json" \
  "The defaults with only the droplets' transfer and the arc length's voltage and stickout." \
  arc_voltage_length stickout_resistance
physical_file "$work/inverter-lag.json" \
  "The defaults with only the droplets' transfer and the inverter's lag and PWM delay." \
  inverter_lag pwm_delay
physical_file "$work/baseline.json" "The defaults with only the droplets' transfer."
# The test's FastCapacitorCircuit (tests/testing/ident_simulated_logs.h).
cat >"$work/fast-capacitor.json" <<'EOF'
{ "schema": "gmaw-model/1",
  "description": "A circuit that is not the paper's: a bridge capacitor of 0.1 F, another arc.",
  "known": { "L_H": 1.8e-4, "RL_ohm": 0.016 },
  "short_circuit": { "parameters": { "R1_ohm": 0.015, "R2_ohm": 0.012, "C_F": 0.100 } },
  "arc": { "parameters": { "R_arc_ohm": 0.050, "E_ac_V": 14.0 } } }
EOF

run() {  # status file, command...: runs it, writes its exit status, never stops the script
  local status_file=$1 rc=0
  shift
  "$@" || rc=$?
  echo "$rc" >"$status_file"
  return 0
}

known_of() {  # a gmaw-physical/1 file: --known from its source (the defaults when absent)
  "$python" - "$1" <<'PY'
import json, sys
source = json.load(open(sys.argv[1])).get("source", {})
print(f"L_H={source.get('L_H', 1.8e-4)!r},RL_ohm={source.get('RL_ohm', 0.016)!r}")
PY
}

known_with_cable() {  # the same with the cable's L and R added: the whole loop's
  "$python" - "$1" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
source, cable = p.get("source", {}), p.get("cable", {})
L = source.get("L_H", 1.8e-4) + cable.get("L_H", 5e-6)
R = source.get("RL_ohm", 0.016) + cable.get("R_ohm", 0.010)
print(f"L_H={L:.6g},RL_ohm={R:.6g}")
PY
}

identify() {  # run folder, --known: gmaw-ident on its log.csv; poor fits taken again and marked
  local dir=$1 known=$2
  echo 0 >"$dir/poor"
  if [[ $(<"$dir/sim.rc") != 0 ]]; then
    echo skipped >"$dir/ident.rc"
    return 0
  fi
  run "$dir/ident.rc" "$ident" "$dir/log.csv" --known "$known" -o "$dir/model.json" \
    --quiet 2>"$dir/ident.err"
  if [[ $(<"$dir/ident.rc") == 3 ]]; then
    echo 1 >"$dir/poor"
    run "$dir/ident.rc" "$ident" "$dir/log.csv" --known "$known" -o "$dir/model.json" \
      --quiet --accept-poor-fit 2>>"$dir/ident.err"
  fi
}

: >"$work/runs.tsv"  # case, seed, run folder
for case in neck arc-length inverter-lag baseline; do
  physical=$work/$case.json
  known=$(known_of "$physical")
  echo "physical_diagnosis: $case (--known $known), $seeds seeds" >&2
  for ((seed = 1; seed <= seeds; ++seed)); do
    dir=$work/$case/$seed
    mkdir -p "$dir"
    run "$dir/sim.rc" "$sim" --process physical --physical "$physical" --e-w-V 21.1 \
      --excitation prbs --duration-s "$duration_s" --rate-Hz "$rate_Hz" --seed "$seed" \
      -o "$dir/log.csv" >/dev/null 2>"$dir/sim.err"
    identify "$dir" "$known"
    printf '%s\t%s\t%s\n' "$case" "$seed" "$dir" >>"$work/runs.tsv"
    if [[ $case == baseline ]]; then
      # The same log fitted with the cable inside --known.
      mkdir -p "$work/baseline-cable/$seed"
      cp "$dir/sim.rc" "$work/baseline-cable/$seed/"
      ln -s "$dir/log.csv" "$work/baseline-cable/$seed/log.csv"
      identify "$work/baseline-cable/$seed" "$(known_with_cable "$physical")"
      printf '%s\t%s\t%s\n' baseline-cable "$seed" "$work/baseline-cable/$seed" >>"$work/runs.tsv"
    fi
  done
done

known=L_H=1.8e-4,RL_ohm=0.016
echo "physical_diagnosis: the circuit's own logs, $seeds seeds x 2" >&2
for ((seed = 1; seed <= seeds; ++seed)); do
  dir=$work/circuit-paper-prbs/$seed
  mkdir -p "$dir"
  run "$dir/sim.rc" "$sim" --model "$root/data/model-paper.json" --e-w-V 21.1 \
    --excitation prbs --duration-s "$duration_s" --rate-Hz "$rate_Hz" --seed "$seed" \
    -o "$dir/log.csv" >/dev/null 2>"$dir/sim.err"
  identify "$dir" "$known"
  printf '%s\t%s\t%s\n' circuit-paper-prbs "$seed" "$dir" >>"$work/runs.tsv"

  # As StaysSilentOnTheCircuitsOwnLogs.
  dir=$work/circuit-test/$seed
  mkdir -p "$dir"
  if ((seed % 2)); then excitation=prbs; else excitation=constant; fi
  if ((seed <= 3)); then model=$root/data/model-paper.json; else model=$work/fast-capacitor.json; fi
  echo "$(basename "$model" .json), $excitation, seed $((40 + seed))" >"$dir/what"
  run "$dir/sim.rc" "$sim" --model "$model" --e-w-V 21.1 --excitation "$excitation" \
    --duration-s "$duration_s" --rate-Hz "$rate_Hz" --seed "$((40 + seed))" \
    -o "$dir/log.csv" >/dev/null 2>"$dir/sim.err"
  identify "$dir" "$known"
  printf '%s\t%s\t%s\n' circuit-test "$seed" "$dir" >>"$work/runs.tsv"
done

# 2. Speed.
echo "physical_diagnosis: gmaw-ident's speed on a 2-s 100-kHz physical log" >&2
speed=$work/speed
mkdir -p "$speed"
physical=$root/data/physical-default.json
known=$(known_of "$physical")
"$sim" --process physical --physical "$physical" --e-w-V 21.1 --duration-s 2 \
  --rate-Hz 100000 --seed 1 -o "$speed/log.csv" >/dev/null 2>"$speed/sim.err"
speed_flags=(--quiet)
rc=0
"$ident" "$speed/log.csv" --known "$known" -o "$speed/model.json" "${speed_flags[@]}" \
  2>"$speed/ident.err" || rc=$?
if [[ $rc == 3 ]]; then
  speed_flags+=(--accept-poor-fit)
elif [[ $rc != 0 ]]; then
  echo "physical_diagnosis: gmaw-ident failed on the speed log (exit $rc):" >&2
  cat "$speed/ident.err" >&2
  exit 1
fi
echo "${speed_flags[*]}" >"$speed/flags"
# Each run timed twice at once: bash's time (TIMEFORMAT, 1 ms: the wait of
# the shell counts the grandchild's CPU that /usr/bin/time waited for)
# around /usr/bin/time -f "%e %U %S" (10 ms, CPU truncated), when installed.
timer=()
if [[ -x /usr/bin/time ]]; then timer=(/usr/bin/time -f "%e %U %S" -o "$speed/time.txt"); fi
: >"$speed/times.tsv"  # bash: wall, user, system s; /usr/bin/time: wall, user, system s (or -)
# The machine's load around the runs: another job on the cores shows in the
# wall time (not in the CPU time).
load_of() { if [[ -r /proc/loadavg ]]; then cut -d' ' -f1 /proc/loadavg; else echo "?"; fi; }
echo "$(nproc 2>/dev/null || echo "?") $(load_of)" >"$speed/load"
TIMEFORMAT="%3R %3U %3S"
for ((run = 1; run <= 5; ++run)); do
  echo "- - -" >"$speed/time.txt"
  { time "${timer[@]}" "$ident" "$speed/log.csv" --known "$known" -o "$speed/model.json" \
      "${speed_flags[@]}" 2>>"$speed/ident.err"; } 2>"$speed/bash-time.txt"
  printf '%s %s\n' "$(tail -n 1 "$speed/bash-time.txt")" "$(tail -n 1 "$speed/time.txt")" \
    >>"$speed/times.tsv"
done
echo "$(load_of)" >>"$speed/load"

ended=$(date +%s%N)
"$python" "$root/bench/physical_diagnosis.py" "$work" "$seeds" "$duration_s" "$rate_Hz"
finished=$(date +%s%N)
echo
echo "total wall time: $(( (finished - started) / 1000000 )) ms" \
  "(tools $(( (ended - started) / 1000000 )) ms, measuring $(( (finished - ended) / 1000000 )) ms)"
