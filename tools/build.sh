#!/usr/bin/env bash
# Configures (once) and builds carrt in build/ (Release, portable flags).
# Usage: tools/build.sh [TARGET...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="${CARRT_BUILD_DIR:-$root/build}"
generator=()
command -v ninja >/dev/null 2>&1 && [ ! -f "$build/CMakeCache.txt" ] && generator=(-G Ninja)
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
if [ "$#" -gt 0 ]; then
  for t in "$@"; do cmake --build "$build" --parallel "$(nproc)" --target "$t"; done
else
  cmake --build "$build" --parallel "$(nproc)"
fi
