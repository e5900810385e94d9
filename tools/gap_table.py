#!/usr/bin/env python3
"""Median gap to a reference cost at a few deadlines, over seeds, for every planner.

    python3 tools/gap_table.py --carrt build/tools/carrt --scenarios DIR \
        --ref DIR/README.md --seeds 5 --budget 10 --deadlines 0.1 1 10 [--jobs 1]

Each (scenario, planner, seed) is one `carrt plan` run of --budget seconds; the best
cost at each deadline is read off its anytime trace (no rerun per deadline). The
reference costs c_ref are read from a Markdown table "| name | c_ref |". Writes a
Markdown table to stdout and the raw rows (CSV) to --csv if given.
"""
import argparse
import concurrent.futures as cf
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile


def read_refs(path):
    refs = {}
    with open(path) as f:
        for line in f:
            m = re.match(r"\|\s*([\w.-]+)\s*\|\s*([0-9.]+)\s*\|", line)
            if m:
                refs[m.group(1)] = float(m.group(2))
    return refs


def run_one(carrt, scenario, planner, seed, budget, threads):
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as tmp:
        out = tmp.name
    try:
        subprocess.run([carrt, "plan", scenario, "--planner", planner, "--seed", str(seed),
                        "--time", str(budget), "--threads", str(threads), "--quiet", "--out", out],
                       check=True)
        with open(out) as f:
            return json.load(f)
    finally:
        os.unlink(out)


def best_at(trace, t):
    best = None
    for e in trace:
        if e["t"] <= t:
            best = e["cost"]
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--carrt", required=True)
    ap.add_argument("--scenarios", required=True)
    ap.add_argument("--ref", required=True)
    ap.add_argument("--planners", nargs="+", default=["rrt", "rrtstar", "carrt-w", "carrt-m"])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--budget", type=float, default=10.0)
    ap.add_argument("--deadlines", type=float, nargs="+", default=[0.1, 1.0, 10.0])
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--only", nargs="*", default=None, help="scenario names to run")
    ap.add_argument("--csv")
    a = ap.parse_args()
    refs = read_refs(a.ref)
    names = sorted(refs) if a.only is None else a.only
    jobs = [(n, p, s) for n in names for p in a.planners for s in range(1, a.seeds + 1)]
    rows = []
    with cf.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = {ex.submit(run_one, a.carrt, os.path.join(a.scenarios, n + ".json"), p, s, a.budget, a.threads): (n, p, s)
                for (n, p, s) in jobs}
        for i, fut in enumerate(cf.as_completed(futs), 1):
            n, p, s = futs[fut]
            r = fut.result()
            row = {"scenario": n, "planner": p, "seed": s, "iterations": r["stats"]["iterations"],
                   "final_cost": r["cost"]}
            for d in a.deadlines:
                row[f"cost@{d:g}"] = best_at(r["trace"], d)
            rows.append(row)
            print(f"[{i}/{len(jobs)}] {n} {p} seed {s}: {r['cost']}", file=sys.stderr)
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(sorted(rows, key=lambda r: (r["scenario"], r["planner"], r["seed"])))
    head = "| scenario | c_ref | planner | " + " | ".join(f"gap @ {d:g} s" for d in a.deadlines) + " |"
    print(head)
    print("|" + "---|" * (3 + len(a.deadlines)))
    for n in names:
        for p in a.planners:
            rs = [r for r in rows if r["scenario"] == n and r["planner"] == p]
            cells = []
            for d in a.deadlines:
                vals = [r[f"cost@{d:g}"] for r in rs]
                solved = [v for v in vals if v is not None]
                if len(solved) * 2 <= len(vals):  # median undefined when most runs are unsolved
                    cells.append(f"unsolved ({len(solved)}/{len(vals)})")
                    continue
                # unsolved runs count as +inf, so the median is taken over all seeds
                ordered = sorted(solved) + [float("inf")] * (len(vals) - len(solved))
                med = statistics.median(ordered)
                cells.append(f"{100 * (med - refs[n]) / refs[n]:.2f} %")
            print(f"| {n} | {refs[n]:g} | {p} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
