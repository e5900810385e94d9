#!/usr/bin/python3
"""Writes scenarios/toy-valley.json and its height map: the toy example of the
paper's Section IV (Fig. 1), rebuilt from its description.

    python3 tools/make_toy_valley.py [--out-dir scenarios]

A gently tilted plain (the goal lies 5 cm below the start) with a valley of
depth 0.1 m across the straight line from the start to the goal. Under the
mechanical-work cost (eqs. 6-8, Pioneer 3DX parameters) going down into the
valley is free but climbing out costs m g h = 8.8 J, whereas going around its
end costs little more than the length regulariser: the cheap path leaves the
straight line. Standard library only; deterministic.
"""
import argparse
import json
import math
import os

X0, X1, Y0, Y1 = -10.0, 10.0, -6.0, 6.0
H = 0.1  # grid spacing, metres
DEPTH = 0.1  # valley depth, metres
TILT = 0.05  # the goal end of the plain is this much lower, metres


def height(x, y):
    plain = 0.5 - TILT * (x - X0) / (X1 - X0)
    across = math.exp(-x * x / (2 * 1.2 ** 2))  # valley floor along x = 0
    ay = abs(y)
    along = 1.0 if ay <= 3.0 else math.exp(-((ay - 3.0) ** 2) / (2 * 0.8 ** 2))  # ends at |y| ~ 3-5 m
    return plain - DEPTH * across * along


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out-dir", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios"))
    a = ap.parse_args()
    cols = int(round((X1 - X0) / H)) + 1
    rows = int(round((Y1 - Y0) / H)) + 1
    csv = "toy-valley-height.csv"
    with open(os.path.join(a.out_dir, csv), "w") as f:
        for i in range(rows):  # row 0 is y = ymin (docs/scenario-format.md)
            y = Y0 + i * (Y1 - Y0) / (rows - 1)
            f.write(",".join("%.6g" % height(X0 + j * (X1 - X0) / (cols - 1), y) for j in range(cols)) + "\n")
    scenario = {
        "name": "toy-valley",
        "space": {"type": "plane", "bounds": [[X0, X1], [Y0, Y1]]},
        "start": [-8.0, 0.0],
        "goal": {"center": [8.0, 0.0], "radius": 0.5},
        "obstacles": [],
        "robot": {"type": "unicycle", "speed": 2.0, "dt": 0.01},
        "cost": {"type": "mechanical_work", "epsilon": 0.01, "mass": 9.0, "mu": 0.001, "rho": 1.22,
                 "area": 0.087, "cd": 0.05, "speed": 2.0,
                 "map": {"file": csv, "bounds": [[X0, X1], [Y0, Y1]]}},
        "generator": {"tool": "tools/make_toy_valley.py", "depth": DEPTH, "tilt": TILT},
    }
    path = os.path.join(a.out_dir, "toy-valley.json")
    with open(path, "w") as f:
        json.dump(scenario, f, indent=2)
        f.write("\n")
    print(path)


if __name__ == "__main__":
    main()
