#!/usr/bin/env bash
# The main job: installs what is missing, builds gmaw, and runs the whole
# pipeline on the sample weld log in data/ (or on the logs and options given
# after the command, passed to gmaw-pipeline), writing everything into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DGMAW_WERROR=ON >/dev/null
# Only what the main job runs: the pipeline builds the firmware itself.
cmake --build build/release -j "$(nproc)" --target gmaw-pipeline
exec ./build/release/apps/gmaw-pipeline "$@"
