#!/usr/bin/env python3
"""Scatter many small obstacles over a plane scenario, for scaling studies of
the collision grid (docs/performance.md, "Many obstacles").

  python3 tools/scatter_obstacles.py scenarios/p1o-s2.json --count 10000 \\
      --size 0.01 0.04 --seed 1 --out /tmp/p1o-s2-10000.json

Adds random axis-aligned squares and discs (alternating; half-width or radius
drawn uniformly from --size) to the scenario's own obstacles until there are
--count in all, each kept clear of the start by --clear and of the goal disc by
--clear plus its radius, and writes the scenario to --out with its map file
referred to by an absolute path, so the output can live anywhere. The same
arguments give the same file. Standard library only.
"""
import argparse
import json
import math
import os
import random
import sys

MAX_OBSTACLES = 10000  # the loader's limit (docs/scenario-format.md)


def fail(msg):
    print(f"scatter_obstacles: {msg}", file=sys.stderr)
    sys.exit(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario")
    ap.add_argument("--count", type=int, required=True, help="obstacles in all, scenario's included")
    ap.add_argument("--size", type=float, nargs=2, default=[0.01, 0.04], metavar=("MIN", "MAX"),
                    help="half-width / radius range, metres")
    ap.add_argument("--clear", type=float, default=0.3, help="free margin around start and goal, metres")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()

    try:
        with open(args.scenario) as f:
            s = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"cannot read {args.scenario}: {e}")
    if not isinstance(s, dict) or not isinstance(s.get("space"), dict):
        fail(f"{args.scenario}: not a plane scenario (no 'space' object)")
    if s["space"].get("type", "plane") != "plane":
        fail("only plane scenarios have planar obstacles")
    lo_size, hi_size = args.size
    if not (0 < lo_size <= hi_size) or not math.isfinite(hi_size):
        fail("--size needs 0 < MIN <= MAX, both finite")
    if not (args.clear >= 0 and math.isfinite(args.clear)):
        fail("--clear must be finite and >= 0")
    obstacles = list(s.get("obstacles", []))
    if not len(obstacles) <= args.count <= MAX_OBSTACLES:
        fail(f"--count must be between the scenario's {len(obstacles)} obstacles and {MAX_OBSTACLES}")
    try:
        (x0, x1), (y0, y1) = [[float(v) for v in b] for b in s["space"]["bounds"]]
        sx, sy = [float(v) for v in s["start"]]
        gx, gy = [float(v) for v in s["goal"]["center"]]
        goal_clear = args.clear + float(s["goal"]["radius"])
    except (KeyError, TypeError, ValueError) as e:
        fail(f"{args.scenario}: not a plane scenario with space.bounds, start and goal ({e!r})")

    rng = random.Random(args.seed)
    tries = 0
    while len(obstacles) < args.count:
        tries += 1
        if tries > 100 * args.count + 1000:
            fail("could not place the obstacles clear of start and goal (space too small?)")
        x, y = rng.uniform(x0, x1), rng.uniform(y0, y1)
        r = rng.uniform(lo_size, hi_size)
        # The distance of a square's or disc's centre at which it stays clear of a point.
        if math.hypot(x - sx, y - sy) < args.clear + r * math.sqrt(2):
            continue
        if math.hypot(x - gx, y - gy) < goal_clear + r * math.sqrt(2):
            continue
        if len(obstacles) % 2 == 0:
            obstacles.append({"type": "box", "min": [x - r, y - r], "max": [x + r, y + r]})
        else:
            obstacles.append({"type": "circle", "center": [x, y], "radius": r})
    s["obstacles"] = obstacles
    s["name"] = f"{s.get('name', 'scenario')}-{args.count}"
    grid = s.get("cost", {}).get("map", {})
    if "file" in grid:
        grid["file"] = os.path.abspath(os.path.join(os.path.dirname(args.scenario), grid["file"]))
    try:
        with open(args.out, "w") as f:
            json.dump(s, f, indent=1)
            f.write("\n")
    except OSError as e:
        fail(f"cannot write {args.out}: {e}")


if __name__ == "__main__":
    main()
