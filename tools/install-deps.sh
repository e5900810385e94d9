#!/usr/bin/env bash
# Installs the Debian 12 packages carrt builds with, if any is missing.
# Uses apt-get directly as root, or through sudo; otherwise prints what to install.
set -euo pipefail

packages=(
  build-essential cmake ninja-build git
  libeigen3-dev libtbb-dev libnanoflann-dev libxsimd-dev
  libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev
  python3 python3-matplotlib python3-numpy
  openmpi-bin libopenmpi-dev
)
# --bench: also what the benchmark suite's OMPL side by side needs (carrt_ompl):
# OMPL 1.5.2, ompl_benchmark_statistics (ompl-demos), and the Boost libraries whose
# .so links Debian's omplConfig.cmake names without depending on them.
if [ "${1:-}" = "--bench" ]; then
  shift
  packages+=(libompl-dev ompl-demos libboost-serialization-dev libboost-filesystem-dev libboost-system-dev)
fi
[ "$#" -gt 0 ] && packages+=("$@")

missing=()
for p in "${packages[@]}"; do
  # No pipe into grep -q: under pipefail, grep leaving early could fail the test.
  status="$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)"
  [ "$status" = "install ok installed" ] || missing+=("$p")
done
[ "${#missing[@]}" -eq 0 ] && exit 0

echo "carrt: installing missing packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then
  apt_get=(apt-get)
elif command -v sudo >/dev/null 2>&1; then
  apt_get=(sudo apt-get)
else
  echo "carrt: please install as root: apt-get install ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${apt_get[@]}" update -qq
"${apt_get[@]}" install -y -qq --no-install-recommends "${missing[@]}"
