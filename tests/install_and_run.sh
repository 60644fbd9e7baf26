#!/usr/bin/env bash
# `cmake --install` into a fresh prefix puts the tools on PATH, and the
# installed main job runs from there on its own installed sample log and
# firmware template, with no source tree behind it.
#   install_and_run.sh BUILD_DIR OUT
set -euo pipefail
build=$1 out=$2
rm -rf "$out"
mkdir -p "$out"
prefix=$out/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
export PATH=$prefix/bin:$PATH
unset GMAW_DATA_DIR GMAW_BIN_DIR

fail() { echo "install_and_run.sh: $*" >&2; exit 1; }
for tool in gmaw-metrics gmaw-sim gmaw-ident gmaw-design gmaw-codegen gmaw-pipeline; do
  [[ $(command -v "$tool") == "$prefix/bin/$tool" ]] || fail "$tool is not on PATH from $prefix/bin"
done
share=$prefix/share/gmaw
for file in data/openloop-paper.csv data/spec-paper.json firmware_template/templates/gain_table.hpp.in; do
  [[ -s $share/$file ]] || fail "$share/$file not installed"
done

# No LOG, spec or firmware given: the installed defaults, from another folder.
cd "$out"
gmaw-pipeline --quiet -o out
for file in model.json design.json gain_table.hpp gmaw_fw.elf gmaw_fw.bin gmaw_fw.hex metrics.json report.html; do
  [[ -s out/$file ]] || fail "the installed pipeline wrote no out/$file"
done
grep -q "$share/data/openloop-paper.csv" out/model.json ||
  fail "out/model.json was not fitted to the installed sample log $share/data/openloop-paper.csv"
cmp -s out/gain_table.hpp "$share/firmware_template/generated/gain_table.hpp" ||
  fail "the installed firmware template does not hold the gain table the pipeline generated"
echo "installed into $prefix; the pipeline ran on $share/data/openloop-paper.csv"
