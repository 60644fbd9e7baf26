#!/usr/bin/env bash
# ident_accuracy.sh [BUILD_DIR] [SEEDS]
#
# gmaw-ident's accuracy and the calibration of its 95 % intervals, measured
# through the tools as a user runs them: for each seed, gmaw-sim writes a
# 2-s open-loop log (CSV, 12-bit ADC, 2 A and 0.25 V of noise) of a circuit
# whose parameters are known, gmaw-ident fits it from the CSV, and the
# estimates are compared with the truth. Two circuits:
#   - the paper's (data/model-paper.json) at 100 kHz;
#   - one that is not the paper's (a faster bridge capacitor, another arc),
#     E_W = 23 V, at 100 kHz and at 20 kHz (a fifth of the samples per
#     short circuit).
# Per parameter: the largest relative error over the seeds, how many of the
# 95 % intervals hold the truth, and in how many logs the parameter was well
# determined (relative standard error at most 25 %, as the identifiability
# warning has it). The fitted current MSE is compared with the noise
# variance simulated (2^2 A^2 plus the ADC's quantisation, LSB^2/12).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
seeds=${2:-20}
python=/usr/bin/python3
sim=$build/apps/gmaw-sim
ident=$build/apps/gmaw-ident
source "$root/bench/require_built.sh"
require_built ident_accuracy.sh "$build" "$sim" "$ident"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
known=L_H=1.8e-4,RL_ohm=0.016

cat >"$work/other-circuit.json" <<'EOF'
{ "schema": "gmaw-model/1",
  "description": "A circuit that is not the paper's: a bridge capacitor of 0.1 F, another arc.",
  "known": { "L_H": 1.8e-4, "RL_ohm": 0.016 },
  "short_circuit": { "parameters": { "R1_ohm": 0.015, "R2_ohm": 0.012, "C_F": 0.100 } },
  "arc": { "parameters": { "R_arc_ohm": 0.050, "E_ac_V": 14.0 } } }
EOF

run_case() {  # name, model, rate, E_W
  local name=$1 model=$2 rate=$3 e_w=$4
  for ((seed = 1; seed <= seeds; ++seed)); do
    "$sim" --model "$model" --e-w-V "$e_w" --duration-s 2 --rate-Hz "$rate" --seed "$seed" \
      -o "$work/log.csv" >/dev/null
    "$ident" "$work/log.csv" --known "$known" -o "$work/$name-$seed.json" --quiet
  done
  "$python" - "$name" "$model" "$rate" "$e_w" "$seeds" "$work" <<'PY'
import json, sys
name, model_path, rate, e_w, seeds, work = sys.argv[1:]
seeds = int(seeds)
truth = json.load(open(model_path))
lsb = 2 * 1024 / 4096  # the simulator's current ADC: 12 bits over [-1024, 1024) A
noise_variance = 2.0 ** 2 + lsb ** 2 / 12
print(f"{name}: {seeds} logs of 2 s at {float(rate) / 1e3:g} kHz, E_W = {e_w} V")
print(f"  {'parameter':<10} {'truth':>9} {'max |error|':>12} {'interval holds truth':>21} {'well determined':>16}")
for phase in ("short_circuit", "arc"):
    for p, value in truth[phase]["parameters"].items():
        errors, covered, determined = [], 0, 0
        for seed in range(1, seeds + 1):
            m = json.load(open(f"{work}/{name}-{seed}.json"))[phase]
            estimate = m["parameters"][p]
            # A bound of the interval is null where it is unbounded.
            low, high = m["ci95"][p]
            low = float("-inf") if low is None else low
            high = float("inf") if high is None else high
            rse = m["relative_std_error"][p]
            errors.append(abs(estimate - value) / value)
            covered += low <= value <= high
            determined += rse is not None and rse <= 0.25
        print(f"  {p:<10} {value:>9g} {100 * max(errors):>11.3f}% {covered:>14d} of {seeds:<4d}"
              f" {determined:>9d} of {seeds}")
ratios = [json.load(open(f"{work}/{name}-{seed}.json"))["fit"]["mse_current_A2"] / noise_variance
          for seed in range(1, seeds + 1)]
print(f"  current MSE / simulated noise variance ({noise_variance:.4f} A^2): "
      f"{min(ratios):.4f} to {max(ratios):.4f} (mean {sum(ratios) / len(ratios):.4f})")
PY
}

run_case paper "$root/data/model-paper.json" 100000 21.1
run_case other-100kHz "$work/other-circuit.json" 100000 23
run_case other-20kHz "$work/other-circuit.json" 20000 23
