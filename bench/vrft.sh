#!/usr/bin/env bash
# vrft.sh [BUILD_DIR] [SEEDS] [FIRST_SEED]
#
# gmaw-design --from-logs (VRFT, docs/vrft.md) through the tools as a user
# runs them, on the issue's experiment: gmaw-sim on data/model-paper.json,
# 2 s at 100 kHz, E_W = 21.1 V +/- 3 V PRBS with a 3-sample clock
# (--band-high-Hz 14000), 3 A of current noise.
#
# 1. Consistency, for seeds s = FIRST_SEED..FIRST_SEED+SEEDS-1 (default 1..20):
#    two independent logs (seeds 2s-1 and 2s: other PRBS, other phases) designed together, the
#    arc's instrumental-variables and least-squares theta (design.json's
#    vrft.arc.theta_*) against the ideal PI of the reference model the
#    design took, from the true circuit (bench/vrft.py): Kp* = n0 z_c / b,
#    b_i* = n0 (1 - z_c) / b for the slow-pole reference, Kp* = b0 p / b,
#    b_i* = b0 (1 - p) / b for the integrator's, b = (1 - p) / R,
#    p = exp(-R T / L), R = R_L + R_arc. The slow-pole reference carries the
#    data's own estimate of p, so its ideal moves with it: the figure is
#    the spread and the mean of Kp / Kp*. Targets (the issue's): each within
#    2 %, the mean within 0.5 %. Beside it the Cramer-Rao bound of Kp's
#    relative spread on seed 1's two logs (bench/vrft_crb.py): the least
#    any unbiased estimator can reach on such data.
# 2. Speed: gmaw-design --from-logs on one 2 s log, both phases, no model,
#    5 runs, wall time by bash's time: min and median against "under
#    0.5 s".
# 3. With the model (--model data/model-paper.json): the VRFT gains judged
#    as given gains are, the model-based design beside them, on the first
#    seed's two logs: the verdict lines, and each phase's disturbance
#    response to a 1 V step of E_W (design.json) beside the model-based
#    design's.
# About 45 runs of gmaw-sim and 25 of gmaw-design with 20 seeds: about 40 s
# on 2 cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
seeds=${2:-20}
first=${3:-1}
sim=$build/apps/gmaw-sim
design=$build/apps/gmaw-design
source "$root/bench/require_built.sh"
require_built vrft.sh "$build" "$sim" "$design"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
spec=$root/data/spec-paper.json
model=$root/data/model-paper.json

log() {  # log SEED DURATION_S
  "$sim" --model "$model" --e-w-V 21.1 --excitation prbs --amplitude-V 3 --band-high-Hz 14000 \
    --rate-Hz 100000 --duration-s "$2" --current-noise-A 3 --seed "$1" \
    -o "$work/prbs$1.csv" >/dev/null
  echo "$work/prbs$1.csv"
}

echo "== 1. consistency over $seeds seeds from $first, two independent 2 s logs each"
for ((s = first; s < first + seeds; ++s)); do
  a=$(log $((2 * s - 1)) 2)
  b=$(log $((2 * s)) 2)
  "$design" --from-logs "$a" "$b" --spec "$spec" -o "$work/v$s.json" --allow-miss >/dev/null
  rm -f "$a" "$b"
done
/usr/bin/python3 "$root/bench/vrft.py" "$model" "$work" "$seeds" "$first"
# The least spread any unbiased estimator can have on such logs (seed 1's
# two): bench/vrft_crb.py.
/usr/bin/python3 "$root/bench/vrft_crb.py" "$model" "$spec" "$(log 1 2)" "$(log 2 2)"

echo "== 2. speed: both phases from one 2 s, 100 kHz log, no model (5 runs)"
one=$(log 101 2)
times=()
TIMEFORMAT=%3R
for r in 1 2 3 4 5; do
  t=$({ time "$design" --from-logs "$one" --spec "$spec" -o "$work/speed.json" --allow-miss \
          >/dev/null; } 2>&1)
  times+=("$t")
done
printf '%s\n' "${times[@]}" | sort -n | awk '{v[NR] = $1} END {
  printf "wall time: min %.3f s, median %.3f s (target: under 0.5 s)\n", v[1], v[3]}'

echo "== 3. with the model: the VRFT gains verified, the model-based design beside them"
a=$(log 1 2)
b=$(log 2 2)
"$design" --from-logs "$a" "$b" --spec "$spec" --model "$model" -o "$work/d.json" \
  --allow-miss --report "$work/r.html" | grep -E "^(short circuit|arc)|switched closed loop" |
  cut -c1-220
# The report's side-by-side table: both designs on the model, the response
# to a 1 V step of E_W among its columns.
echo "the report's VRFT and model-based gains on the model:"
/usr/bin/python3 - "$work/r.html" <<'PY'
import html, re, sys
for row in re.findall(r"<tr>(.*?)</tr>", open(sys.argv[1]).read(), re.S):
    cells = [html.unescape(re.sub("<[^>]+>", "", c)).strip()
             for c in re.findall(r"<t[dh][^>]*>(.*?)</t[dh]>", row, re.S)]
    if len(cells) == 10 and cells[1] in ("design", "VRFT", "model-based"):
        print("  " + " | ".join(cells))
PY
/usr/bin/python3 - "$work/d.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for phase in ("short_circuit", "arc"):
    v = d["vrft"][phase]
    print(f"{phase}: VRFT gains {d[phase]['gains']}, model-based {d['vrft']['model_based'][phase]['gains']}")
    settle = v['predicted']['disturbance_settling_time_s']
    settle = "never (within 50 ms)" if settle is None else f"in {settle * 1e6:.0f} us"
    print(f"  predicted from the data: 1 V E_W step settles {settle} "
          f"(peak {v['predicted']['disturbance_peak_A_per_V']:.3f} A)")
print(f"meets_spec: {d['meets_spec']}")
PY
