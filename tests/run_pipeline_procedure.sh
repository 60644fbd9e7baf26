#!/usr/bin/env bash
# The main job on the sample procedure as a test fixture: gmaw-pipeline on
# the three logs of data/procedure-*.csv (4, 7 and 10 m/min) into OUT/out,
# with a copy of the firmware template in OUT/firmware so that the source
# tree's generated header is not touched.
#   run_pipeline_procedure.sh GMAW_PIPELINE SOURCE_DIR OUT
set -euo pipefail
pipeline=$1 source_dir=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
cp -r "$source_dir/firmware_template" "$out/firmware"
rm -rf "$out/firmware/generated/gain_table.hpp"
data=$source_dir/data
"$pipeline" --quiet -o "$out/out" --firmware "$out/firmware" --machine "$data/machine-paper.json" \
  "$data/procedure-4.csv" "$data/procedure-7.csv" "$data/procedure-10.csv"
