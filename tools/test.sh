#!/usr/bin/env bash
# Builds everything (tests and benchmarks included) and runs the whole test
# suite twice: on the native build (build/, what the main job uses) and on the
# portable build (build-portable/, no -march=native).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# clang-format: the suite's clang_format_check holds the sources to .clang-format.
"$root/tools/install-deps.sh" clang-format
for variant in native portable; do
  if [ "$variant" = native ]; then
    "$root/tools/build.sh"
    build="$root/build"
  else
    "$root/tools/build.sh" --portable
    build="$root/build-portable"
  fi
  echo "== carrt test suite, $variant build ($build)"
  ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" --timeout 600
done
