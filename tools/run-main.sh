#!/usr/bin/env bash
# The main job: install what is missing, build, and run CARRT*(W) on the
# shipped P1 scenario for 2 seconds; prints the cost-over-time table, writes
# out/p1-s1-carrt-w.json and the trees (out/p1-s1-carrt-w-tree.json), and
# draws both into out/p1-s1-carrt-w.png.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/install-deps.sh"
"$root/tools/build.sh" carrt
build="${CARRT_BUILD_DIR:-$root/build}"
mkdir -p "$root/out"
"$build/tools/carrt" plan "$root/scenarios/p1-s1.json" --planner carrt-w --time 2 --seed 1 \
  --out "$root/out/p1-s1-carrt-w.json" --dump-tree "$root/out/p1-s1-carrt-w-tree.json"
"$build/tools/carrt" render "$root/scenarios/p1-s1.json" "$root/out/p1-s1-carrt-w.json" \
  --tree "$root/out/p1-s1-carrt-w-tree.json" --out "$root/out/p1-s1-carrt-w.png" >/dev/null
echo "picture: $root/out/p1-s1-carrt-w.png"
