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

for tool in gmaw-metrics gmaw-sim gmaw-ident gmaw-design gmaw-codegen gmaw-pipeline; do
  grep -q "^.TH" "$prefix/share/man/man1/$tool.1" || fail "no man page for $tool"
done
[[ -s $prefix/share/doc/gmaw/INTERFACES.md ]] || fail "docs/INTERFACES.md is not installed"

# No LOG, spec or firmware given: the installed defaults, from another folder.
installed_header_before=$out/installed-header-before.hpp
cp "$share/firmware_template/generated/gain_table.hpp" "$installed_header_before"
cd "$out"
gmaw-pipeline --quiet -o out
for file in model.json design.json gain_table.hpp gmaw_fw.elf gmaw_fw.bin gmaw_fw.hex metrics.json report.html; do
  [[ -s out/$file ]] || fail "the installed pipeline wrote no out/$file"
done
# The installed log, recorded relative to the working folder when it lies
# under it (as here: the prefix is inside this folder).
grep -Eq "\"($share/|${share#"$out"/}/)data/openloop-paper.csv\"" out/model.json ||
  fail "out/model.json was not fitted to the installed sample log $share/data/openloop-paper.csv"
# Package data is never written: the firmware it built is the output
# folder's own copy of the template.
cmp -s "$share/firmware_template/generated/gain_table.hpp" "$installed_header_before" ||
  fail "the pipeline wrote into the installed firmware template $share/firmware_template"
cmp -s out/gain_table.hpp out/firmware/generated/gain_table.hpp ||
  fail "out/firmware does not hold the gain table the pipeline generated"
# With the user's own logs, the source's L and R_L must be given.
status=0
gmaw-pipeline --quiet -o out-no-known "$share/data/openloop-paper.csv" 2>no-known.txt || status=$?
[[ $status -eq 2 ]] || fail "a log without --known gave exit $status, not 2"
grep -q -- "--known" no-known.txt || fail "the refusal does not say to give --known"
# An installed codegen has no firmware tree of its own to write into.
status=0
gmaw-codegen --design out/design.json 2>codegen-no-firmware.txt || status=$?
[[ $status -eq 2 ]] || fail "an installed gmaw-codegen without --firmware gave exit $status, not 2"
grep -q -- "--firmware" codegen-no-firmware.txt || fail "the refusal does not say to give --firmware"
cmp -s "$share/firmware_template/generated/gain_table.hpp" "$installed_header_before" ||
  fail "gmaw-codegen wrote into the installed firmware template"
gmaw-codegen --design out/design.json --firmware out/firmware >/dev/null ||
  fail "the installed gmaw-codegen refused the pipeline's own design and firmware copy"
gmaw-design --example-machine >example-machine.json || fail "--example-machine failed"
grep -q '"schema": "gmaw-machine/1"' example-machine.json || fail "--example-machine printed no machine"
echo "installed into $prefix; the pipeline ran on $share/data/openloop-paper.csv"
