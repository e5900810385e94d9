#!/usr/bin/env python3
"""Write held-out Nao arm scenarios for parameter studies of the arm problems,
like the generated P1/P2 set of tools/param_study.py: a table at a random height
and depth, a random block on it, and start and goal drawn until both are
collision-free and the straight joint-space line between them is not (so every
scenario needs planning). One arm (5-D, the default): the right arm moves, the
left is fixed at a random pose. Two arms (10-D, --arms 2): both move (state: 5
right then 5 left joint angles, as in the shipped two-arm scenarios).

    python3 tools/make_arm_heldout.py --out-dir DIR [--count 8] [--seed 1] [--arms 1|2]

Deterministic for a seed. The collision model is tools/nao_arm.py's, the
independent one tools/check_result.py uses; the engine loads the files and
checks start and goal again.
"""

import argparse
import json
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import nao_arm  # noqa: E402

LINE_CHECKS = 60  # interpolated states on the start-goal line


def draw_q(rng, side, margin=0.1):
    q = []
    for lo, hi in nao_arm.LIMITS[side]:
        pad = margin * (hi - lo)
        q.append(round(rng.uniform(lo + pad, hi - pad), 3))
    q[4] = 0.0  # the wrist's yaw moves no mass and no capsule: keep it still, as the shipped ones do
    return q


def free(sides, q, boxes, fixed=()):
    return nao_arm.configuration_collision(sides, q, boxes, list(fixed)) is None


def line_blocked(sides, a, b, boxes, fixed):
    for k in range(1, LINE_CHECKS):
        t = k / LINE_CHECKS
        if not free(sides, [x + t * (y - x) for x, y in zip(a, b)], boxes, fixed):
            return True
    return False


def make(rng, name, arms=1):
    for _ in range(10000):
        z = rng.uniform(-0.08, 0.04)
        x0 = rng.uniform(0.11, 0.17)
        table = {"type": "box", "min": [round(x0, 3), -0.3, round(z - 0.02, 3)],
                 "max": [0.4, 0.3, round(z, 3)]}
        bx, by = rng.uniform(x0 + 0.02, 0.3), rng.uniform(-0.2, 0.05)
        sx, sy, sz = rng.uniform(0.03, 0.1), rng.uniform(0.03, 0.1), rng.uniform(0.04, 0.12)
        block = {"type": "box", "min": [round(bx, 3), round(by, 3), round(z, 3)],
                 "max": [round(bx + sx, 3), round(by + sy, 3), round(z + sz, 3)]}
        boxes = [(tuple(o["min"]), tuple(o["max"])) for o in (table, block)]
        if arms == 1:
            sides = ["right"]
            left = draw_q(rng, "left")
            fixed = [("left", left)]
            if not free(["left"], left, boxes):
                continue
            start, goal = draw_q(rng, "right"), draw_q(rng, "right")
            space = {"type": "nao_arms", "arms": sides, "fixed_arms": [{"arm": "left", "q": left}]}
            what, radius = "one-arm scenario (tools/make_arm_heldout.py): a table, a block, the left arm fixed", 0.1
        else:
            sides, fixed = ["right", "left"], []
            start = draw_q(rng, "right") + draw_q(rng, "left")
            goal = draw_q(rng, "right") + draw_q(rng, "left")
            space = {"type": "nao_arms", "arms": sides}
            # The shipped two-arm scenarios' goal radius (a 10-D ball of 0.1 is far smaller).
            what, radius = "two-arm scenario (tools/make_arm_heldout.py): a table, a block, both arms move", 0.15
        if not (free(sides, start, boxes, fixed) and free(sides, goal, boxes, fixed)):
            continue
        if not line_blocked(sides, start, goal, boxes, fixed):
            continue
        return {
            "name": name,
            "description": "held-out " + what + "; the straight joint-space line is blocked",
            "space": space,
            "start": start,
            "goal": {"center": goal, "radius": radius},
            "obstacles": [table, block],
            "cost": {"type": "arm_energy", "model": "abs", "epsilon": 0.01},
        }
    raise SystemExit(f"make_arm_heldout.py: no scenario for {name} in 10000 draws")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--count", type=int, default=8)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--arms", type=int, choices=(1, 2), default=1)
    a = ap.parse_args()
    if a.count < 1:
        ap.error("--count must be >= 1")
    os.makedirs(a.out_dir, exist_ok=True)
    rng = random.Random(a.seed)
    for i in range(1, a.count + 1):
        name = f"a{i}"
        path = os.path.join(a.out_dir, name + ".json")
        with open(path, "w") as f:
            json.dump(make(rng, name, a.arms), f, indent=1)
            f.write("\n")
        print(path)


if __name__ == "__main__":
    main()
