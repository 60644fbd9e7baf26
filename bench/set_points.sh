#!/usr/bin/env bash
# set_points.sh [BUILD_DIR] [SEED_SETS]
#
# The model family across a welding procedure (operating_points.h) through
# the tools as a user runs them, on the sample procedure
# data/procedure-family.json (E_ac and R_arc rising with the wire feed on
# quadratics, the short circuit shared). For each seed set k = 1..SEED_SETS
# (default 5), gmaw-sim --set-point writes four open-loop logs, 0.5 s at
# 50 kHz each, with the commands of data/regenerate.sh (E_W on the
# synergic line 1.2 V per m/min through 21.1 V at 7 m/min, the transfer
# faster with the feed):
#   4, 7 and 10 m/min (seeds 4k-3, 4k-2, 4k-1: set 1 is data/procedure-*.csv)
#   5.5 m/min, held out (seed 4k), never shown to the family's fit;
# gmaw-ident fits the family from the three logs (-o family.json, its
# "operating_points"), and the held-out log alone (-o held-out.json).
#
# Printed: for set 1, each point's parameters against the truth and the
# family's degrees; for every set, the family's prediction of E_ac and
# R_arc at 5.5 m/min (family.At) against the held-out truth, whether its
# 95 % interval holds the truth, and the held-out log's own
# identification beside it. Target (the feature's): the prediction within
# 2 % of the truth. 20 runs of gmaw-sim and 10 of gmaw-ident with 5 sets:
# about 2 s on 2 cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
sets=${2:-5}
python=/usr/bin/python3
sim=$build/apps/gmaw-sim
ident=$build/apps/gmaw-ident
source "$root/bench/require_built.sh"
require_built set_points.sh "$build" "$sim" "$ident"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
family=$root/data/procedure-family.json
known=L_H=1.8e-4,RL_ohm=0.016

# As in data/regenerate.sh: wire feed (m/min), E_W (V), arc mean and sd,
# short-circuit mean and sd (s), seed, output name.
procedure() {
  "$sim" --model "$family" --set-point "$1 m/min" --e-w-V "$2" \
    --arc-mean-s "$3" --arc-sd-s "$4" --sc-mean-s "$5" --sc-sd-s "$6" \
    --duration-s 0.5 --rate-Hz 50000 --seed "$7" \
    --truth "$work/$8.truth.json" -o "$work/$8.csv" >/dev/null
}

for ((k = 1; k <= sets; ++k)); do
  procedure 4 17.5 0.012 0.0033 0.0028 0.0007 $((4 * k - 3)) "set$k-4"
  procedure 7 21.1 0.0087 0.0024 0.0025 0.0006 $((4 * k - 2)) "set$k-7"
  procedure 10 24.7 0.006 0.0017 0.0022 0.00055 $((4 * k - 1)) "set$k-10"
  procedure 5.5 19.3 0.0102 0.00285 0.00265 0.00065 $((4 * k)) "set$k-5.5"
  "$ident" "$work/set$k-4.csv" "$work/set$k-7.csv" "$work/set$k-10.csv" --known "$known" \
    -o "$work/set$k-family.json" --quiet || true
  "$ident" "$work/set$k-5.5.csv" --known "$known" -o "$work/set$k-held-out.json" --quiet || true
done

PYTHONPATH="$root/bench" "$python" - "$work" "$sets" <<'PY'
import math, sys
from run_files import read_json

work, sets = sys.argv[1], int(sys.argv[2])
names = ["R1_ohm", "R2_ohm", "C_F", "R_arc_ohm", "E_ac_V"]
phase = {n: ("short_circuit" if i < 3 else "arc") for i, n in enumerate(names)}
held_out = 5.5
target = 0.02  # the feature's: the family's prediction within 2 % of the truth


def truth_of(name):
    t = read_json(f"{work}/{name}.truth.json")
    return {n: t["model"][phase[n]]["parameters"][n] for n in names}


def family_at(op, n, s):
    """p(s) and its standard error (operating_points.h)."""
    f = op["family"]
    x = (s - f["centre"]) / f["half_width"]
    p = f[n]
    phi = [x ** j for j in range(p["degree"] + 1)]
    value = sum(c * q for c, q in zip(p["coefficients"], phi))
    var = sum(phi[i] * p["covariance"][i][j] * phi[j]
              for i in range(len(phi)) for j in range(len(phi)))
    return value, math.sqrt(max(var, 0.0))


first = read_json(f"{work}/set1-family.json")
if first is None or "operating_points" not in first:
    print("set_points.sh: gmaw-ident wrote no \"operating_points\" for logs at 4, 7 and "
          "10 m/min: the family is not identified, nothing to compare")
    sys.exit(1)
op = first["operating_points"]
print("Set 1 (data/procedure-*.csv): each point identified alone, against its truth")
print(f"  {'m/min':>5} {'parameter':<10} {'truth':>10} {'estimate':>10} {'error':>8} {'+/- 1 sd':>9}")
for point in op["points"]:
    s = point["set_point"]
    truth = truth_of(f"set1-{s:g}")
    for n in names:
        estimate = point[phase[n]]["parameters"][n]
        sd = point[phase[n]]["std_error"][n]
        print(f"  {s:>5g} {n:<10} {truth[n]:>10.6g} {estimate:>10.6g} "
              f"{100 * (estimate - truth[n]) / truth[n]:>7.2f}% {100 * sd / truth[n]:>8.2f}%")
shared = op["shared"]
print("  degrees: " + ", ".join(f"{n} {op['family'][n]['degree']}" for n in names) +
      f"; short circuit shared: {shared['short_circuit']['shared']}"
      f" (p = {shared['short_circuit']['p_value']}), arc shared: {shared['arc']['shared']}")

print(f"\nHeld out, {held_out:g} m/min: the family from 4, 7, 10 m/min against the truth"
      " (and the held-out log identified alone)")
print(f"  {'set':>3} {'parameter':<10} {'truth':>10} {'family':>10} {'error':>8} {'in ci95':>7}"
      f" {'alone':>10} {'error':>8}")
worst = {"E_ac_V": 0.0, "R_arc_ohm": 0.0}
held = {"E_ac_V": 0, "R_arc_ohm": 0}
counted = 0
for k in range(1, sets + 1):
    model = read_json(f"{work}/set{k}-family.json")
    alone = read_json(f"{work}/set{k}-held-out.json")
    truth = truth_of(f"set{k}-5.5")
    if model is None or "operating_points" not in model:
        print(f"  {k:>3} (no family identified)")
        continue
    counted += 1
    for n in ("E_ac_V", "R_arc_ohm"):
        value, sd = family_at(model["operating_points"], n, held_out)
        error = (value - truth[n]) / truth[n]
        inside = abs(value - truth[n]) <= 1.959963984540054 * sd
        worst[n] = max(worst[n], abs(error))
        held[n] += inside
        own = alone[phase[n]]["parameters"][n] if alone else float("nan")
        print(f"  {k:>3} {n:<10} {truth[n]:>10.6g} {value:>10.6g} {100 * error:>7.3f}%"
              f" {'yes' if inside else 'no':>7} {own:>10.6g} {100 * (own - truth[n]) / truth[n]:>7.3f}%")
for n in ("E_ac_V", "R_arc_ohm"):
    verdict = "within" if worst[n] <= target else "NOT within"
    print(f"  {n}: largest |error| {100 * worst[n]:.3f}% over {counted} sets, {verdict} "
          f"{100 * target:g}%; the 95 % interval holds the truth in {held[n]} of {counted}")
PY
