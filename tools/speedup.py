#!/usr/bin/env python3
"""Parallel speed-up: time to reach (1 + gap) * c_ref, median over seeds, for
several thread counts, plus iterations per second, from `carrt plan` runs.

  python3 tools/speedup.py --carrt build/tools/carrt --planner carrt-w \
      --scenarios scenarios/p1-s1.json scenarios/p1o-s2.json ../shared/scenarios/p1*-s*.json \
      --ref ../shared/scenarios/README.md --seeds 5 --budget 1 --threads 1 2

c_ref comes from the README table (| name | c_ref |) for the scenarios in the
README's directory, otherwise from `carrt reference`. Runs one solve at a time. A seed that
never reaches the target counts as +inf (the median is then +inf when more
than half do). Standard library only.
"""
import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile


def ref_table(path):
    table = {}
    if path:
        for line in open(path):
            m = re.match(r"\|\s*([\w-]+)\s*\|\s*([0-9.]+)\s*\|", line)
            if m:
                table[m.group(1)] = float(m.group(2))
    return table


def c_ref(carrt, scenario, table, ref_dir):
    name = os.path.splitext(os.path.basename(scenario))[0]
    name = json.load(open(scenario)).get("name", name)
    # The table describes the scenarios next to it only (scenarios/ has its own p1-s1).
    if name in table and os.path.realpath(os.path.dirname(scenario)) == ref_dir:
        return name, table[name]
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        subprocess.run([carrt, "reference", scenario, "--out", f.name], check=True, stdout=subprocess.DEVNULL)
        return name, json.load(open(f.name))["cost"]


def run(carrt, scenario, planner, seed, threads, budget):
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        subprocess.run([carrt, "plan", scenario, "--planner", planner, "--time", str(budget), "--seed", str(seed),
                        "--threads", str(threads), "--out", f.name, "--quiet"], check=True)
        return json.load(open(f.name))


def median(xs):
    xs = sorted(xs)
    return statistics.median(xs) if all(math.isfinite(x) for x in xs[: len(xs) // 2 + 1]) else math.inf


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--carrt", default="build/tools/carrt")
    ap.add_argument("--planner", default="carrt-w")
    ap.add_argument("--scenarios", nargs="+", required=True)
    ap.add_argument("--ref", help="README with a | scenario | c_ref | table")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--budget", type=float, default=1.0)
    ap.add_argument("--gap", type=float, default=0.05)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    a = ap.parse_args()
    table = ref_table(a.ref)
    ref_dir = os.path.realpath(os.path.dirname(a.ref)) if a.ref else None
    head = "| scenario | c_ref | " + " | ".join(f"t to {a.gap:.0%}, {t} thr" for t in a.threads)
    head += " | ratio | " + " | ".join(f"it/s, {t} thr" for t in a.threads) + " | it/s ratio |"
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    ratios, it_ratios = [], []
    for scen in a.scenarios:
        name, ref = c_ref(a.carrt, scen, table, ref_dir)
        if os.path.realpath(os.path.dirname(scen)) != ref_dir:
            name = os.path.relpath(scen)
        target = (1 + a.gap) * ref
        reach = {t: [] for t in a.threads}
        rates = {t: [] for t in a.threads}
        # Thread counts alternate seed by seed, so a slow spell of a shared
        # machine hits both sides of the ratio alike.
        for seed in range(1, a.seeds + 1):
            for t in a.threads:
                r = run(a.carrt, scen, a.planner, seed, t, a.budget)
                hit = [e["t"] for e in r["trace"] if e["cost"] <= target]
                reach[t].append(hit[0] if hit else math.inf)
                rates[t].append(r["stats"]["iterations"] / r["stats"]["time_s"])
        t_med = {t: median(reach[t]) for t in a.threads}
        it_med = {t: statistics.median(rates[t]) for t in a.threads}
        t1, tn = t_med[a.threads[0]], t_med[a.threads[-1]]
        ratio = t1 / tn if math.isfinite(t1) and math.isfinite(tn) and tn > 0 else math.nan
        it_ratio = it_med[a.threads[-1]] / it_med[a.threads[0]]
        if math.isfinite(ratio):
            ratios.append(ratio)
        it_ratios.append(it_ratio)
        cells = [f"{t_med[t] * 1e3:.1f} ms" if math.isfinite(t_med[t]) else "not reached" for t in a.threads]
        rate_cells = [f"{it_med[t] / 1e3:.1f}k" for t in a.threads]
        print(f"| {name} | {ref:.4f} | " + " | ".join(cells) + f" | {ratio:.2f}x | " + " | ".join(rate_cells) +
              f" | {it_ratio:.2f}x |", flush=True)
    if ratios:
        print(f"\nmedian time ratio over scenarios: {statistics.median(ratios):.2f}x; "
              f"median iterations/s ratio: {statistics.median(it_ratios):.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
