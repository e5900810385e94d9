#!/usr/bin/env python3
"""Runs the P3 (Nao arm) comparison of docs/results.md and prints its tables.

    python3 tools/p3_results.py [--carrt build/tools/carrt] [--seeds 10] [--time 30]
                                [--deadlines 1,3,10,30] [--jobs 2] [--scenarios p3-s1-1arm,...]
                                [--out-dir out/p3]

One `carrt plan` run per scenario, planner and seed (threads 1, range 1, CE
threshold 3), `--jobs` at a time; the best cost at each deadline is read off
the run's anytime trace (the last improvement at or before it). Prints, per
scenario and deadline, the median over the seeds of rrtstar and carrt-w, the
number of seeds solved, and the ratio of the medians. Standard library only.
"""

import argparse
import concurrent.futures
import json
import os
import statistics
import subprocess

SCENARIOS = ["p3-toy-1arm", "p3-toy-2arm", "p3-s1-1arm", "p3-s1-2arm", "p3-s2-1arm", "p3-s2-2arm"]
PLANNERS = ["rrtstar", "carrt-w"]


def run(carrt, root, out_dir, scenario, planner, seed, budget):
    out = os.path.join(out_dir, "%s-%s-%d.json" % (scenario, planner, seed))
    subprocess.run([carrt, "plan", os.path.join(root, "scenarios", scenario + ".json"), "--planner", planner,
                    "--seed", str(seed), "--time", str(budget), "--threads", "1", "--range", "1",
                    "--ce-threshold", "3", "--quiet", "--out", out], check=True)
    with open(out) as f:
        return json.load(f)


def best_at(result, t):
    best = None
    for e in result["trace"]:
        if e["t"] <= t:
            best = e["cost"]
    return best


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser()
    ap.add_argument("--carrt", default=os.path.join(root, "build", "tools", "carrt"))
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--time", type=float, default=30)
    ap.add_argument("--deadlines", default="1,3,10,30")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scenarios", default=",".join(SCENARIOS))
    ap.add_argument("--out-dir", default=os.path.join(root, "out", "p3"))
    a = ap.parse_args()
    deadlines = [float(d) for d in a.deadlines.split(",") if float(d) <= a.time]
    scenarios = a.scenarios.split(",")
    os.makedirs(a.out_dir, exist_ok=True)
    jobs = [(s, p, seed) for s in scenarios for p in PLANNERS for seed in range(1, a.seeds + 1)]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        futures = {j: pool.submit(run, a.carrt, root, a.out_dir, *j, a.time) for j in jobs}
        results = {j: f.result() for j, f in futures.items()}
    print("| scenario | deadline [s] | rrtstar median [J] (solved) | carrt-w median [J] (solved) | rrtstar / carrt-w |")
    print("|---|---|---|---|---|")
    for s in scenarios:
        for d in deadlines:
            cells, med = [], {}
            for p in PLANNERS:
                costs = [best_at(results[(s, p, seed)], d) for seed in range(1, a.seeds + 1)]
                solved = [c for c in costs if c is not None]
                # Unsolved seeds count as +inf: the median exists once more than half are solved.
                ranked = sorted(solved) + [float("inf")] * (len(costs) - len(solved))
                m = statistics.median(ranked)
                med[p] = m
                cells.append("%s (%d/%d)" % ("%.4f" % m if m != float("inf") else "-", len(solved), len(costs)))
            ratio = med["rrtstar"] / med["carrt-w"] if all(v != float("inf") for v in med.values()) else None
            print("| %s | %g | %s | %s | %s |" % (s, d, cells[0], cells[1], "%.3f" % ratio if ratio else "-"))


if __name__ == "__main__":
    main()
