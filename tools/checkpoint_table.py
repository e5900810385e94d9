#!/usr/bin/env python3
"""Median best cost at each checkpoint, per scenario and planner, from result files.

    python3 tools/checkpoint_table.py RESULT.json... [--ref SCENARIO=C_REF ...]

Each RESULT.json is a `carrt plan ... --checkpoints 0.1,1,10 --out RESULT.json`
file. An unsolved checkpoint counts as +inf, so a median of "unsolved" means at
least half the seeds had no solution yet. With --ref, the gap (median - c_ref) /
c_ref is printed next to the cost. Writes a Markdown table to stdout.
"""
import argparse
import json
import math
import statistics
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+")
    ap.add_argument("--ref", nargs="*", default=[], help="SCENARIO=C_REF pairs")
    a = ap.parse_args()
    refs = {}
    for r in a.ref:
        name, _, value = r.partition("=")
        refs[name] = float(value)
    rows = {}  # (scenario, planner) -> {at: [costs]}
    order = []
    for path in a.results:
        with open(path) as f:
            j = json.load(f)
        if "checkpoints" not in j:
            sys.exit(f"{path}: no checkpoints (run carrt plan with --checkpoints)")
        key = (j["scenario"], j["planner"])
        if key not in rows:
            rows[key] = {}
            order.append(key)
        for c in j["checkpoints"]:
            rows[key].setdefault(c["at"], []).append(c["cost"] if c["solved"] else math.inf)
    ats = sorted({at for v in rows.values() for at in v})
    head = "| scenario | planner | seeds | " + " | ".join(f"median @ {at:g} s" for at in ats) + " |"
    print(head)
    print("|" + "---|" * (3 + len(ats)))
    for key in sorted(order):
        cells = []
        for at in ats:
            costs = rows[key].get(at, [])
            m = statistics.median(costs) if costs else math.inf
            if not math.isfinite(m):
                cells.append("unsolved")
            elif key[0] in refs:
                cells.append(f"{m:.4f} ({100 * (m - refs[key[0]]) / refs[key[0]]:+.2f} %)")
            else:
                cells.append(f"{m:.4f}")
        n = max(len(v) for v in rows[key].values())
        print(f"| {key[0]} | {key[1]} | {n} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
