#!/usr/bin/env bash
# Regenerates the simulated sample data from data/model-paper.json:
#   openloop-paper.csv         the paper's identification experiment, open loop
#   openloop-paper.truth.json  the parameters, seed and switching instants behind it
#   openloop-physical.csv      the physical process (physical-default.json), open loop
#   openloop-physical.truth.json  its parameters, seed and switching instants
#   procedure-4.csv, procedure-7.csv, procedure-10.csv
#                              the procedure of procedure-family.json at wire feeds of
#                              4, 7 and 10 m/min, open loop (and their .truth.json)
# Usage: data/regenerate.sh [OUT_DIR]   (default: data/ itself)
# gmaw-sim is taken from $GMAW_BIN_DIR (default build/release/apps).
# tests/pipeline/sample_data_test.cc runs this script and compares its output with
# the files in data/ byte for byte.
set -euo pipefail
data=$(cd "$(dirname "$0")" && pwd)
out=$(mkdir -p "${1:-$data}" && cd "${1:-$data}" && pwd)
sim=${GMAW_BIN_DIR:-$data/../build/release/apps}/gmaw-sim

"$sim" --model "$data/model-paper.json" --e-w-V 21.1 --duration-s 2 --rate-Hz 50000 \
  --seed 1 --truth "$out/openloop-paper.truth.json" -o "$out/openloop-paper.csv"

"$sim" --process physical --physical "$data/physical-default.json" --e-w-V 21.1 \
  --duration-s 0.5 --rate-Hz 50000 --seed 1 --truth "$out/openloop-physical.truth.json" \
  -o "$out/openloop-physical.csv"

# The welding procedure: the family's model at each wire feed, E_W on a
# synergic line (1.2 V per m/min through 21.1 V at 7 m/min), and the metal
# transfer faster with the feed (shorter arcs, shorter and more frequent
# short circuits); 0.5 s at 50 kHz each.
procedure() {  # wire feed (m/min), E_W (V), arc mean and sd, short-circuit mean and sd (s), seed
  "$sim" --model "$data/procedure-family.json" --set-point "$1 m/min" --e-w-V "$2" \
    --arc-mean-s "$3" --arc-sd-s "$4" --sc-mean-s "$5" --sc-sd-s "$6" \
    --duration-s 0.5 --rate-Hz 50000 --seed "$7" \
    --truth "$out/procedure-$1.truth.json" -o "$out/procedure-$1.csv"
}
procedure 4 17.5 0.012 0.0033 0.0028 0.0007 1
procedure 7 21.1 0.0087 0.0024 0.0025 0.0006 2
procedure 10 24.7 0.006 0.0017 0.0022 0.00055 3
