#!/usr/bin/env python3
"""The issue-4 targets from `carrt bench` output directories (docs/results.md).

    python3 tools/bench_targets.py OUT_DIR [OUT_DIR ...] [--cores 2] [--time-file out/shared-1s.time]

Reads rows.csv / traces.csv / c_ref.json of every directory (standard library
only) and prints Markdown tables:
  1. per shared scenario: carrt-w / carrt-m median cost at 0.1 s against
     ompl-rrtstar's median at 10 s, and their gaps to c_ref at 1 s;
  2. the paper's ordering: at every deadline, CARRT*'s median cost against RRT*'s
     (and scerrt / tcerrt when present);
  3. the toy valley: RRT's median cost over CARRT*'s, and RRT*'s median time to
     within 5 % of c_ref over CARRT*'s;
  4. with --time-file (the output of /usr/bin/time -v of a sweep): its wall time
     against (sum of the budgets) / cores + 5 %;
  5. with --gaps D [D ...]: the median gap to c_ref of every planner at each
     deadline D, the lowest per scenario in bold;
  6. with --time-to P [P ...]: every planner's median time to within P % of
     c_ref (from the anytime traces; never reached counts as +inf).
Medians count unsolved runs as +inf.
"""
import argparse
import csv
import json
import math
import os
import re
import statistics
import sys
from collections import defaultdict


def quantile(v, q):
    v = sorted(v)
    if not v:
        return math.nan
    h = q * (len(v) - 1)
    lo = int(math.floor(h))
    hi = min(lo + 1, len(v) - 1)
    frac = h - lo
    if frac == 0 or v[lo] == v[hi]:
        return v[lo]
    if not math.isfinite(v[hi]):
        return math.inf
    return v[lo] + frac * (v[hi] - v[lo])


def num(s):
    return float(s) if s not in ("", None) else math.inf


def read_csv(dirs, name, who):
    """Every row of DIR/name over the sweep directories (plot_bench.py reads rows.csv with it too)."""
    rows = []
    for d in dirs:
        path = os.path.join(d, name)
        try:
            with open(path, newline="") as f:
                rows.extend(csv.DictReader(f))
        except OSError as e:
            raise SystemExit(f"{who}: cannot read {path}: {e}")
    return rows


def load(dirs):
    costs = defaultdict(list)  # (scenario, planner, deadline) -> [cost]
    traces = defaultdict(list)  # (scenario, planner, seed) -> [(t, cost)]
    refs = {}
    for r in read_csv(dirs, "rows.csv", "bench_targets"):
        costs[(r["scenario"], r["planner"], float(r["deadline"]))].append(num(r["cost"]))
        refs[r["scenario"]] = num(r["c_ref"])
    for r in read_csv(dirs, "traces.csv", "bench_targets"):
        traces[(r["scenario"], r["planner"], int(r["seed"]))].append((float(r["t"]), float(r["cost"])))
    return costs, traces, refs


def med(costs, s, p, d):
    v = costs.get((s, p, d))
    return quantile(v, 0.5) if v else None


def fmt_cost(c):
    if c is None:
        return "—"
    return "unsolved" if not math.isfinite(c) else f"{c:.4f}"


def fmt_gap(c, ref):
    if c is None:
        return "—"
    if not math.isfinite(c):
        return "unsolved"
    return f"{100 * (c - ref) / ref:.2f} %"


def time_to(trace, target):
    for t, c in sorted(trace):
        if c <= target:
            return t
    return math.inf


def print_row(s, cols, meds, fmt):
    """One Markdown row of per-planner medians, the lowest finite one(s) in bold; returns those planners."""
    finite = [m for m in meds.values() if m is not None and math.isfinite(m)]
    best = min(finite) if finite else None
    lowest = [p for p in cols if best is not None and meds[p] == best]
    cells = [f"**{fmt(meds[p])}**" if p in lowest else fmt(meds[p]) for p in cols]
    print(f"| {s} | " + " | ".join(cells) + " |")
    return lowest


def gap_table(costs, refs, scenarios, planners, d):
    """Every planner's median gap at deadline d; the lowest median per scenario in bold."""
    have = [p for p in planners if any((s, p, d) in costs for s in scenarios)]
    print(f"### Median gap to c_ref at {d:g} s\n")
    print("| scenario | " + " | ".join(have) + " |")
    print("|---|" + "---|" * len(have))
    lowest = defaultdict(int)
    for s in scenarios:
        for p in print_row(s, have, {p: med(costs, s, p, d) for p in have}, lambda m: fmt_gap(m, refs[s])):
            lowest[p] += 1
    print("\nlowest median (ties count for each): " +
          ", ".join(f"{p} {lowest[p]}" for p in have) + f" of {len(scenarios)}\n")


def time_table(traces, refs, scenarios, planners, pct):
    """Every planner's median time to within pct % of c_ref; the shortest per scenario in bold."""
    seeds = defaultdict(list)  # (scenario, planner) -> seeds with a trace
    for s, p, sd in traces:
        seeds[(s, p)].append(sd)

    def fmt(m):
        return "—" if m is None else ("not reached" if not math.isfinite(m) else f"{m:.3g} s")

    print(f"### Median time to within {pct:g} % of c_ref\n")
    print("| scenario | " + " | ".join(planners) + " |")
    print("|---|" + "---|" * len(planners))
    for s in scenarios:
        target = (1 + pct / 100) * refs[s]
        meds = {p: quantile([time_to(traces[(s, p, sd)], target) for sd in seeds[(s, p)]], 0.5)
                if seeds[(s, p)] else None for p in planners}
        print_row(s, planners, meds, fmt)
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--time-file", help="/usr/bin/time -v output of one sweep, with its directory as --sweep")
    ap.add_argument("--sweep", help="the output directory the --time-file belongs to")
    ap.add_argument("--gaps", nargs="*", type=float, default=[], metavar="D",
                    help="also print every planner's median gap at these deadlines")
    ap.add_argument("--time-to", nargs="*", type=float, default=[], metavar="P",
                    help="also print every planner's median time to within P %% of c_ref")
    a = ap.parse_args()
    try:
        costs, traces, refs = load(a.dirs)
    except SystemExit as e:
        print(e, file=sys.stderr)
        return 2
    scenarios = sorted({k[0] for k in costs if k[0] != "toy-valley"})
    planners = sorted({k[1] for k in costs})

    print("### carrt-w / carrt-m at 0.1 s against OMPL RRT* at 10 s; gap at 1 s\n")
    print("| scenario | c_ref | carrt-w @ 0.1 s | carrt-m @ 0.1 s | ompl-rrtstar @ 10 s | best CARRT* @ 0.1 s ≤ OMPL @ 10 s? "
          "| carrt-w gap @ 1 s | carrt-m gap @ 1 s | within 1 % @ 1 s? | best CARRT* @ 1 s ≤ OMPL @ 10 s? |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    n_ok = n_gap = n = n_ok1 = 0
    for s in scenarios:
        ref = refs[s]
        w01, m01 = med(costs, s, "carrt-w", 0.1), med(costs, s, "carrt-m", 0.1)
        o10 = med(costs, s, "ompl-rrtstar", 10.0)
        w1, m1 = med(costs, s, "carrt-w", 1.0), med(costs, s, "carrt-m", 1.0)
        best01 = min(x for x in (w01, m01, math.inf) if x is not None)
        ok = o10 is not None and best01 <= o10
        best1 = min(x for x in (w1, m1, math.inf) if x is not None)
        within = math.isfinite(best1) and (best1 - ref) / ref <= 0.01
        n += 1
        n_ok += ok
        n_gap += within
        ok1 = o10 is not None and best1 <= o10
        n_ok1 += ok1
        print(f"| {s} | {ref:.4f} | {fmt_cost(w01)} | {fmt_cost(m01)} | {fmt_cost(o10)} | {'yes' if ok else 'no'} "
              f"| {fmt_gap(w1, ref)} | {fmt_gap(m1, ref)} | {'yes' if within else 'no'} | {'yes' if ok1 else 'no'} |")
    print(f"\n{n_ok}/{n} scenarios: the better CARRT* median at 0.1 s is ≤ OMPL RRT*'s median at 10 s; "
          f"{n_gap}/{n}: within 1 % of c_ref at 1 s; {n_ok1}/{n}: the better CARRT* median at 1 s is ≤ OMPL RRT*'s at 10 s.\n")

    print("### The paper's ordering: CARRT* median ≤ RRT* median at each deadline\n")
    deadlines = sorted({k[2] for k in costs if k[1] == "rrtstar"})
    rivals = [p for p in ("rrtstar", "scerrt", "tcerrt") if p in planners]
    print("| planner | rival | " + " | ".join(f"{d:g} s" for d in deadlines) + " |")
    print("|---|---|" + "---|" * len(deadlines))
    for p in ("carrt-w", "carrt-m"):
        for rv in rivals:
            cells = []
            for d in deadlines:
                wins = both = losses = 0
                for s in scenarios:
                    x, y = med(costs, s, p, d), med(costs, s, rv, d)
                    if x is None or y is None:
                        continue
                    if not math.isfinite(x) and not math.isfinite(y):
                        both += 1
                    elif x <= y:
                        wins += 1
                    else:
                        losses += 1
                cells.append(f"{wins} / {both} / {losses}")
            print(f"| {p} | {rv} | " + " | ".join(cells) + " |")
    print("\n(scenarios where the CARRT* median is ≤ the rival's / both medians unsolved / CARRT*'s is higher)\n")

    if any(k[0] == "toy-valley" for k in costs):
        s = "toy-valley"
        ref = refs[s]
        last = max(k[2] for k in costs if k[0] == s)
        print(f"### Toy valley (c_ref {ref:.4f}, budget {last:g} s)\n")
        rrt = med(costs, s, "rrt", last)
        print("| CARRT* | median cost | RRT median / it | median t to 5 % | RRT* median t to 5 % / it |")
        print("|---|---|---|---|---|")
        seeds = sorted({k[2] for k in traces if k[0] == s})
        t5 = {p: quantile([time_to(traces.get((s, p, sd), []), 1.05 * ref) for sd in seeds], 0.5)
              for p in planners}
        for p in ("carrt-w", "carrt-m"):
            c = med(costs, s, p, last)
            if c is None or rrt is None or "rrtstar" not in t5:
                continue
            ratio_t = t5["rrtstar"] / t5[p] if math.isfinite(t5[p]) and t5[p] > 0 else math.nan
            print(f"| {p} | {c:.4f} | {rrt / c:.1f}× | {t5[p]:.3g} s | {ratio_t:.2f}× |")
        if rrt is not None and "rrtstar" in t5:
            print(f"\nRRT median cost {rrt:.4f}; RRT* median cost {med(costs, s, 'rrtstar', last):.4f}, "
                  f"median time to 5 %: {t5['rrtstar']:.3g} s. Paper: 17× and 5×.\n")

    for d in a.gaps:
        gap_table(costs, refs, scenarios, planners, d)
    for pct in a.time_to:
        time_table(traces, refs, scenarios, planners, pct)

    if a.time_file:
        text = open(a.time_file).read()
        m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)", text)
        wall = (int(m.group(1) or 0) * 3600 + int(m.group(2)) * 60 + float(m.group(3))) if m else math.nan
        sweep = a.sweep
        journal = [json.loads(line) for line in open(os.path.join(sweep, "journal.jsonl"))]
        suite = journal[0]["suite"]
        jobs = len(journal) - 1
        budget = jobs * max(suite["deadlines"])
        refs_time = sum(v.get("time_s", 0) for v in json.load(open(os.path.join(sweep, "c_ref.json"))).values())
        bound = budget / a.cores * 1.05
        print(f"### Wall time of {sweep}\n")
        print(f"{jobs} jobs × {max(suite['deadlines']):g} s = {budget:.0f} s of budgets; / {a.cores} cores = "
              f"{budget / a.cores:.0f} s; + 5 % = {bound:.0f} s. Measured wall time {wall:.0f} s, of which "
              f"{refs_time:.0f} s computing c_ref (cached afterwards): jobs {wall - refs_time:.0f} s = "
              f"{(wall - refs_time) / (budget / a.cores):.3f} × budget/cores.")


if __name__ == "__main__":
    sys.exit(main())
