#!/usr/bin/env bash
# Configures (once) and builds carrt, Release.
#   tools/build.sh [--portable] [TARGET...]
# Default: build/ with -DCARRT_NATIVE=ON (-march=native on the SIMD kernels and
# everything that includes them). --portable: build-portable/ without native
# flags (x86-64 baseline SSE2), the configuration a binary package would use.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
native=ON
build="${CARRT_BUILD_DIR:-$root/build}"
if [ "${1:-}" = "--portable" ]; then
  shift
  native=OFF
  build="${CARRT_BUILD_DIR:-$root/build-portable}"
fi
generator=()
command -v ninja >/dev/null 2>&1 && [ ! -f "$build/CMakeCache.txt" ] && generator=(-G Ninja)
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DCARRT_NATIVE="$native" >/dev/null
if [ "$#" -gt 0 ]; then
  for t in "$@"; do cmake --build "$build" --parallel "$(nproc)" --target "$t"; done
else
  cmake --build "$build" --parallel "$(nproc)"
fi
