#!/usr/bin/env bash
# The main job as a test fixture: gmaw-pipeline into OUT/out, with a copy
# of the firmware template in OUT/firmware so that the source tree's
# generated header is not touched; on the sample log, or on the logs and
# options given after OUT (the sample procedure's fixture).
#   run_pipeline_sample.sh GMAW_PIPELINE SOURCE_DIR OUT [PIPELINE ARGUMENTS...]
set -euo pipefail
pipeline=$1 source_dir=$2 out=$3
shift 3
rm -rf "$out"
mkdir -p "$out"
cp -r "$source_dir/firmware_template" "$out/firmware"
rm -rf "$out/firmware/generated/gain_table.hpp"
"$pipeline" --quiet -o "$out/out" --firmware "$out/firmware" "$@"
