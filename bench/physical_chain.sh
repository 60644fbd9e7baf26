#!/usr/bin/env bash
# physical_chain.sh [BUILD_DIR] [SEEDS]
#
# The whole chain on the physical process, through the tools as a user runs
# them: for each of three physical parameter sets (gmaw-physical/1, below)
# and each seed (default 5),
#   1. gmaw-sim --process physical writes a 1-s open-loop log (50 kHz, the
#      acquisition's defaults: 12-bit ADC, 2 A and 0.25 V of noise) at the
#      set's E_W, with its truth;
#   2. gmaw-ident fits the switched circuit to it with the source's L and
#      R_L as the set gives them (not the cable's, which the fit has to
#      absorb); a fit it refuses as unusable (exit 3) is taken again with
#      --accept-poor-fit, and counted;
#   3. gmaw-design designs the switched PID for data/spec-paper.json on that
#      model (--allow-miss: a design that misses its spec is still written;
#      its meets_spec and exit status are counted); when gmaw-design --help
#      lists --robust, a second design with --robust as well;
#   4. gmaw-sim --process physical --design closes the loop with the
#      firmware's controller core on the same physical process (not on the
#      identified circuit), same seed, for 2 s: once with the acquisition's
#      noise and ADC (the run measured) and once without (noise 0, ideal
#      ADC: the transient and the oscillation, as gmaw-design's loop health
#      judges them);
#   5. bench/physical_chain.py measures each closed-loop run: dI/dt of the
#      short circuit and of the arc (gmaw-metrics --json on the closed-loop
#      log) against +60 and -20 A/ms; lost current (the log's arc samples,
#      u_arc >= the spec's 14.4 V, after the first 10 ms, below 50 A); the
#      phase detector's delay after every true phase change (the closed-loop
#      truth's results.PHASE.detection, the worse of the two runs); the
#      residual oscillation (the truth's results.PHASE.oscillation.rms_A of
#      the run without noise: the true current about its least-squares line
#      over the second half of each ramp); E_W at its limits (the truth's
#      results.fraction_at_limits, the run with noise);
#   6. and prints a markdown table, a row per set and design: the worst of
#      each figure over the seeds and how many seeds meet each target
#      (dI/dt within 3 % of both ramps, no lost current, every phase change
#      detected within 100 us and none missed, oscillation at most 1 A rms,
#      the loop_health default, E_W at its limits under 10 % of the steps),
#      then the total wall time.
# Durations: open loop 1 s, closed loop 2 s (each run takes well under a
# second); 3 sets x 5 seeds take about 35 s on 2 cores with the nominal
# design alone, about 105 s with --robust as well (2026-12-22).
# PHYSICAL_CHAIN_KEEP=1 keeps the runs' files and says where.
# PHYSICAL_CHAIN_VRFT=1 adds the data-driven design (gmaw-design
# --from-logs, below) beside the nominal and robust ones.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
seeds=${2:-5}
python=/usr/bin/python3
sim=$build/apps/gmaw-sim
ident=$build/apps/gmaw-ident
design=$build/apps/gmaw-design
metrics=$build/apps/gmaw-metrics
source "$root/bench/require_built.sh"
require_built physical_chain.sh "$build" "$sim" "$ident" "$design" "$metrics"
work=$(mktemp -d)
# PHYSICAL_CHAIN_KEEP=1 keeps every run's files (logs, models, designs, truths) there.
if [[ ${PHYSICAL_CHAIN_KEEP:-0} == 1 ]]; then
  echo "physical_chain: the runs are kept in $work" >&2
else
  trap 'rm -rf "$work"' EXIT
fi
spec=$root/data/spec-paper.json
open_loop_s=1
closed_loop_s=2
started=$(date +%s%N)

# The parameter sets: every key left out is at its default
# (libident/sim/include/gmaw/sim/physical_process.h, docs/INTERFACES.md).
cat >"$work/default.json" <<'EOF'
{ "schema": "gmaw-physical/1",
  "description": "The defaults (data/physical-default.json): 1.2 mm steel wire at 5.4 m/min, 15 mm CTWD, the paper's source with a 20 us inverter lag after a 10 us PWM period, Hall-class sensors (3 us, 5 us), voltage at the torch." }
EOF
cat >"$work/slow-source.json" <<'EOF'
{ "schema": "gmaw-physical/1",
  "description": "A slower source and sensors: a 50 kHz inverter (20 us PWM delay) with a heavier output filter (50 us lag), a current transducer of 16 kHz (10 us) and a voltage channel of 10 kHz (15 us); the rest at the defaults.",
  "inverter": { "time_constant_s": 50e-6, "pwm_delay_s": 20e-6 },
  "sensors":  { "current_time_constant_s": 10e-6, "voltage_time_constant_s": 15e-6 } }
EOF
cat >"$work/fast-feed.json" <<'EOF'
{ "schema": "gmaw-physical/1",
  "description": "More wire and a longer stickout: 6.6 m/min feed at 20 mm CTWD, on 2 x 10 m of cable (20 mOhm, 10 uH), welded at E_W = 23 V in open loop; the rest at the defaults.",
  "cable": { "R_ohm": 0.02, "L_H": 10e-6 },
  "wire":  { "feed_m_per_s": 0.11, "ctwd_m": 0.020 } }
EOF
# The slow source again, with its converter's lag declared in the spec's
# scenarios (the paper's spec otherwise): what a user who knows the
# machine's inverter gives the design.
"$python" - "$spec" "$work/spec-slow-lag.json" <<'PY'
import json, sys
spec = json.load(open(sys.argv[1]))
spec["description"] = ("data/spec-paper.json with the slow source's converter lag "
                       "(50 us after a 20 us PWM delay) among the scenarios")
spec["scenarios"] = {"converter_lag_s": [30e-6, 50e-6, 70e-6]}
json.dump(spec, open(sys.argv[2], "w"), indent=2)
PY
# name, physical set, open-loop E_W (V), spec
sets=("default default 21.1 $spec" "slow-source slow-source 21.1 $spec"
      "slow-source+lag slow-source 21.1 $work/spec-slow-lag.json" "fast-feed fast-feed 23 $spec")

# --robust when this build has it: captured first, so that a --help that
# fails or a grep that stops reading does not stop the script.
help_text=$("$design" --help 2>&1 || true)
designs=(nominal)
if grep -Eq '(^|[[:space:],])--robust([[:space:],=]|$)' <<<"$help_text"; then
  designs+=(robust)
else
  echo "robust: not available in this build" >&2
fi
# PHYSICAL_CHAIN_VRFT=1: a third design, VRFT from two excited logs of
# the same physical process (gmaw-sim --excitation prbs, +/- 3 V about the
# set's E_W, a 3-sample clock, 2 s at 100 kHz, 3 A of current noise: the
# issue's experiment; seeds 100 + 2 seed and 101 + 2 seed), judged on the
# model gmaw-ident fitted (--model) and run in the same closed loop.
if [[ ${PHYSICAL_CHAIN_VRFT:-0} == 1 ]]; then
  designs+=(vrft)
fi
# The nominal design alone: gmaw-design takes the robust one for a phase
# that fails a scenario unless told not to.
nominal_flags=()
if grep -Eq '(^|[[:space:],])--nominal-only([[:space:],=]|$)' <<<"$help_text"; then
  nominal_flags=(--nominal-only)
fi

run() {  # status file, command...: runs it, writes its exit status, never stops the script
  local status_file=$1 rc=0
  shift
  "$@" || rc=$?
  echo "$rc" >"$status_file"
  return 0
}

: >"$work/runs.tsv"
for entry in "${sets[@]}"; do
  read -r name set e_w spec <<<"$entry"
  physical=$work/$set.json
  known=$("$python" - "$physical" <<'PY'
import json, sys
source = json.load(open(sys.argv[1])).get("source", {})
print(f"L_H={source.get('L_H', 1.8e-4)!r},RL_ohm={source.get('RL_ohm', 0.016)!r}")
PY
)
  echo "physical_chain: $name (E_W $e_w V open loop, --known $known), $seeds seeds" >&2
  for ((seed = 1; seed <= seeds; ++seed)); do
    dir=$work/$name/$seed
    mkdir -p "$dir"
    run "$dir/openloop.rc" "$sim" --process physical --physical "$physical" --e-w-V "$e_w" \
      --duration-s "$open_loop_s" --rate-Hz 50000 --seed "$seed" \
      --truth "$dir/openloop.truth.json" -o "$dir/openloop.csv" >/dev/null 2>"$dir/openloop.err"
    poor=0
    if [[ $(<"$dir/openloop.rc") == 0 ]]; then
      run "$dir/ident.rc" "$ident" "$dir/openloop.csv" --known "$known" -o "$dir/model.json" \
        --quiet 2>"$dir/ident.err"
      if [[ $(<"$dir/ident.rc") == 3 ]]; then
        poor=1
        run "$dir/ident.rc" "$ident" "$dir/openloop.csv" --known "$known" -o "$dir/model.json" \
          --quiet --accept-poor-fit 2>>"$dir/ident.err"
      fi
    else
      echo skipped >"$dir/ident.rc"
    fi
    for kind in "${designs[@]}"; do
      flags=(--allow-miss)
      if [[ $kind == robust ]]; then flags+=(--robust); else flags+=("${nominal_flags[@]}"); fi
      if [[ $kind == vrft && $(<"$dir/ident.rc") == 0 ]]; then
        for k in 0 1; do
          "$sim" --process physical --physical "$physical" --e-w-V "$e_w" --excitation prbs \
            --amplitude-V 3 --band-high-Hz 14000 --rate-Hz 100000 --duration-s 2 \
            --current-noise-A 3 --seed $((100 + 2 * seed + k)) -o "$dir/prbs$k.csv" \
            >/dev/null 2>>"$dir/prbs.err"
        done
        run "$dir/design-$kind.rc" "$design" --from-logs "$dir/prbs0.csv" "$dir/prbs1.csv" \
          --model "$dir/model.json" --spec "$spec" -o "$dir/design-$kind.json" --allow-miss \
          >"$dir/design-$kind.out" 2>&1
        rm -f "$dir/prbs0.csv" "$dir/prbs1.csv"
      elif [[ $(<"$dir/ident.rc") == 0 ]]; then
        run "$dir/design-$kind.rc" "$design" --model "$dir/model.json" --spec "$spec" \
          -o "$dir/design-$kind.json" "${flags[@]}" >"$dir/design-$kind.out" 2>&1
      else
        echo skipped >"$dir/design-$kind.rc"
      fi
      if [[ $(<"$dir/design-$kind.rc") == 0 ]]; then
        run "$dir/closed-$kind.rc" "$sim" --process physical --physical "$physical" \
          --design "$dir/design-$kind.json" --duration-s "$closed_loop_s" --seed "$seed" \
          --truth "$dir/closed-$kind.truth.json" -o "$dir/closed-$kind.csv" \
          >/dev/null 2>"$dir/closed-$kind.err"
        run "$dir/clean-$kind.rc" "$sim" --process physical --physical "$physical" \
          --design "$dir/design-$kind.json" --duration-s "$closed_loop_s" --seed "$seed" \
          --current-noise-A 0 --voltage-noise-V 0 --adc-bits 0 \
          --truth "$dir/clean-$kind.truth.json" -o "$dir/clean-$kind.csv" \
          >/dev/null 2>"$dir/clean-$kind.err"
      else
        echo skipped >"$dir/closed-$kind.rc"
        echo skipped >"$dir/clean-$kind.rc"
      fi
      if [[ $(<"$dir/closed-$kind.rc") == 0 ]]; then
        run "$dir/metrics-$kind.rc" "$metrics" "$dir/closed-$kind.csv" --json \
          >"$dir/metrics-$kind.json" 2>"$dir/metrics-$kind.err"
      else
        echo skipped >"$dir/metrics-$kind.rc"
      fi
      printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$seed" "$kind" "$poor" "$dir" >>"$work/runs.tsv"
    done
  done
done

ended=$(date +%s%N)
"$python" "$root/bench/physical_chain.py" "$work" "$seeds" "$open_loop_s" "$closed_loop_s" \
  "$(( (ended - started) / 1000000 ))" "${designs[*]}"
finished=$(date +%s%N)
echo "total wall time: $(( (finished - started) / 1000000 )) ms" \
  "(tools $(( (ended - started) / 1000000 )) ms, measuring $(( (finished - ended) / 1000000 )) ms)"
