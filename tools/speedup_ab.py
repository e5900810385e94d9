#!/usr/bin/env python3
"""Two builds' two-thread speed-up to 5 % of c_ref, measured against each other in one run.

  python3 tools/speedup_ab.py --old /tmp/carrt_old --new build/tools/carrt \
      --scenarios scenarios/p1-s1.json scenarios/p1o-s2.json scenarios/shared/p1-s*.json scenarios/shared/p1o-s*.json \
      --ref scenarios/shared/README.md --seeds 6 --reps 5

tools/speedup.py reads the time to 5 % off each build's anytime trace, one sitting per
build; on a shared 2-core machine two sittings minutes apart differ by more than most
changes do (docs/performance.md). This script takes the noise out of the comparison:

1. For every scenario and seed, a one-thread solve of --old (--budget seconds) gives
   the iteration at which the best cost first came within --gap of c_ref. That
   iteration is the same for every thread count and for any build that grows the
   same trees (parallel growth reproduces the one-thread trees bit for bit).
2. Iteration-bounded solves to that iteration (so their stats.time_s is the time to
   the gap, plus the solve's last bookkeeping) are then run --reps times in rotated
   order: old on one thread (pinned to --pin-core), old on two threads, new on two
   threads. Each configuration's median per case, then the median over the seeds
   per scenario, then each scenario's ratio to old on one thread; the last line is
   the median of those ratios over the scenarios, for old and new.
3. Every solve's cost must equal the first one's of its case (the same trees);
   a difference stops the run (exit status 1).

c_ref as in tools/speedup.py: the README table next to the scenarios, else
`carrt reference`. Seeds that never reach the gap in the budget are left out.
Standard library only.
"""
import argparse
import collections
import json
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from speedup import c_ref, plan_cmd, ref_table  # noqa: E402


def solve(carrt, scenario, planner, seed, threads, out, iterations=None, budget=None, pin=None):
    """One solve (speedup.py's command line), pinned to core `pin` when it is not None."""
    cmd = plan_cmd(carrt, scenario, planner, seed, threads, 1000 if iterations else budget, out, iterations)
    subprocess.run(cmd, check=True, preexec_fn=(lambda: os.sched_setaffinity(0, {pin})) if pin is not None else None)
    return json.load(open(out))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--old", required=True, help="the reference carrt binary")
    ap.add_argument("--new", required=True, help="the carrt binary to compare")
    ap.add_argument("--scenarios", nargs="+", required=True)
    ap.add_argument("--ref", help="README with a | name | c_ref | table")
    ap.add_argument("--planner", default="carrt-w")
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--gap", type=float, default=0.05)
    ap.add_argument("--budget", type=float, default=0.5, help="seconds of the one-thread solve that finds the iteration")
    ap.add_argument("--search-iterations", type=int, default=0,
                    help="bound that solve by iterations instead of --budget (deterministic; for tests)")
    ap.add_argument("--pin-core", type=int, default=1, help="core for the one-thread solves (-1: none)")
    a = ap.parse_args()
    table = ref_table(a.ref)
    ref_dir = os.path.realpath(os.path.dirname(a.ref)) if a.ref else None
    pin = None if a.pin_core < 0 else a.pin_core
    configs = [("old 1 thread", a.old, 1, pin), ("old 2 threads", a.old, 2, None), ("new 2 threads", a.new, 2, None)]
    per = collections.defaultdict(lambda: collections.defaultdict(list))
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "r.json")
        for scenario in a.scenarios:
            name, ref = c_ref(a.old, scenario, table, ref_dir)
            for seed in range(1, a.seeds + 1):
                d = solve(a.old, scenario, a.planner, seed, 1, out, budget=a.budget, pin=pin,
                          iterations=a.search_iterations or None)
                it = next((e["iterations"] for e in d.get("trace", []) if e["cost"] <= (1 + a.gap) * ref), None)
                if it is None:
                    print(f"{scenario} seed {seed}: not within {a.gap:.0%} of c_ref in the search solve; left out",
                          file=sys.stderr)
                    continue
                times = collections.defaultdict(list)
                cost = None
                for r in range(a.reps):
                    k = r % len(configs)
                    for label, binary, threads, core in configs[k:] + configs[:k]:
                        d = solve(binary, scenario, a.planner, seed, threads, out, iterations=it, pin=core)
                        if cost is None:
                            cost = d["cost"]
                        elif d["cost"] != cost:
                            sys.exit(f"{scenario} seed {seed}: {label} gave cost {d['cost']!r}, not {cost!r}")
                        times[label].append(d["stats"]["time_s"])
                for label, _, _, _ in configs:
                    per[scenario][label].append(statistics.median(times[label]))
                print(f"{scenario} seed {seed}: {it} iterations, " + ", ".join(
                    f"{label} {statistics.median(times[label]) * 1e3:.1f} ms" for label, _, _, _ in configs),
                    file=sys.stderr, flush=True)
    base = configs[0][0]
    print(f"| scenario | {' | '.join(label for label, _, _, _ in configs)} | old speed-up | new speed-up |")
    print("|---|" + "---|" * (len(configs) + 2))
    ratios = collections.defaultdict(list)
    for scenario, d in per.items():
        med = {label: statistics.median(v) for label, v in d.items()}
        row = [f"{med[label] * 1e3:.1f} ms" for label, _, _, _ in configs]
        for label in ("old 2 threads", "new 2 threads"):
            ratios[label].append(med[base] / med[label])
            row.append(f"{ratios[label][-1]:.2f}x")
        print(f"| {scenario} | " + " | ".join(row) + " |")
    if ratios:
        print(f"median over scenarios: old {statistics.median(ratios['old 2 threads']):.3f}x, "
              f"new {statistics.median(ratios['new 2 threads']):.3f}x")


if __name__ == "__main__":
    main()
