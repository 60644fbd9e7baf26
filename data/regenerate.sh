#!/usr/bin/env bash
# Regenerates the simulated sample data from data/model-paper.json:
#   openloop-paper.csv         the paper's identification experiment, open loop
#   openloop-paper.truth.json  the parameters, seed and switching instants behind it
#   openloop-physical.csv      the physical process (physical-default.json), open loop
#   openloop-physical.truth.json  its parameters, seed and switching instants
# Usage: data/regenerate.sh [OUT_DIR]   (default: data/ itself)
# gmaw-sim is taken from $GMAW_BIN_DIR (default build/release/apps).
# tests/sample_data_test.cc runs this script and compares its output with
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
