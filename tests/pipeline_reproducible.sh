#!/usr/bin/env bash
# The main job is reproducible: run again on the same inputs, into another
# output folder, gmaw-pipeline writes every file byte for byte as the
# pipeline_sample_run fixture did (the firmware image included, whatever
# the staging folder's name was).
#   pipeline_reproducible.sh GMAW_PIPELINE SAMPLE_DIR
set -euo pipefail
pipeline=$1 sample=$2
rm -rf "$sample/again"
"$pipeline" --quiet -o "$sample/again" --firmware "$sample/firmware"
status=0
for file in "$sample"/out/*; do
  name=$(basename "$file")
  [[ -d $file ]] && continue
  if ! cmp -s "$file" "$sample/again/$name"; then
    echo "pipeline_reproducible.sh: $name differs between two runs on the same inputs" >&2
    status=1
  fi
done
exit $status
