#!/usr/bin/env bash
# Installs the Debian packages gmaw builds and tests with, those that are
# missing only. Needs root (or sudo) the first time; a no-op afterwards.
set -euo pipefail

packages=(
  cmake ninja-build g++ clang libclang-rt-14-dev pkg-config
  libceres-dev libeigen3-dev libnlopt-cxx-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev libfast-float-dev libssl-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  qemu-system-arm gnuplot-nox help2man chromium chromium-driver python3-numpy python3-scipy
)

missing=()
for package in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$package" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$package")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "installing: ${missing[*]}" >&2
sudo_cmd=()
[[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
