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

--core-check N runs a fixed one-thread solve (the first scenario, seed 1,
--core-check-iterations iterations, default 2000) N times pinned to each core
alone, and N times on all cores at once, before and after the sittings, and
prints the median times. On a shared or virtual machine the cores need not be
equally fast, nor as fast with all of them busy as with one; threads sharing
the work can at best gain fast_alone * sum(1 / t_all_busy) over one thread on
the fastest core, which is printed as the ceiling to read the ratio against.
Unpinned, a one-thread solve runs wherever the scheduler puts it, so a slow
core inflates the ratio; --pin-one runs the one-thread solves on the core the
first check found fastest, the case the ceiling assumes.

--round-trip BIN runs BIN (build/bench/machine_bench) before each scenario's
solves and after the last, and prints the cross-core round trip of one cache
line next to each row: the core checks share nothing between the cores, the
two-thread solves do, and on a virtual machine that latency moves with where
the host puts the vCPUs (docs/performance.md).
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


def plan_cmd(carrt, scenario, planner, seed, threads, budget, out, iterations=None):
    cmd = [carrt, "plan", scenario, "--planner", planner, "--time", str(budget), "--seed", str(seed),
           "--threads", str(threads), "--out", out, "--quiet"]
    return cmd + ["--iterations", str(iterations)] if iterations else cmd


def run(carrt, scenario, planner, seed, threads, budget, core=None):
    """One solve; pinned to `core` when it is not None."""
    pin = (lambda: os.sched_setaffinity(0, {core})) if core is not None else None
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        subprocess.run(plan_cmd(carrt, scenario, planner, seed, threads, budget, f.name), check=True,
                       preexec_fn=pin)
        return json.load(open(f.name))


def pinned_solve(carrt, scenario, planner, iterations, core):
    """Starts the fixed one-thread solve pinned to `core`; returns (process, result file)."""
    f = tempfile.NamedTemporaryFile(suffix=".json")
    p = subprocess.Popen(plan_cmd(carrt, scenario, planner, 1, 1, 1000, f.name, iterations),
                         preexec_fn=lambda: os.sched_setaffinity(0, {core}))
    return p, f


def solve_time(p, f):
    if p.wait() != 0:
        raise SystemExit("speedup.py: a solve of the core check failed")
    t = json.load(open(f.name))["stats"]["time_s"]
    f.close()
    return t


def core_times(carrt, scenario, planner, iterations, runs):
    """Median solve time of a fixed one-thread solve pinned to each core, alone
    (one core at a time) and with every core running one at once."""
    cores = sorted(os.sched_getaffinity(0))
    alone = {c: [] for c in cores}
    together = {c: [] for c in cores}
    for _ in range(runs):
        for c in cores:
            alone[c].append(solve_time(*pinned_solve(carrt, scenario, planner, iterations, c)))
        started = {c: pinned_solve(carrt, scenario, planner, iterations, c) for c in cores}
        for c, (p, f) in started.items():
            together[c].append(solve_time(p, f))
    med = statistics.median
    return {c: med(v) for c, v in alone.items()}, {c: med(v) for c, v in together.items()}


def print_core_check(label, times):
    alone, together = times
    fast = min(alone.values())
    # Work shared dynamically runs at the sum of the cores' rates while all are
    # busy; one thread runs at best at the fastest core's rate alone.
    ceiling = fast * sum(1 / t for t in together.values())
    cells = ", ".join(f"core {c} {alone[c] * 1e3:.1f} ms alone / {together[c] * 1e3:.1f} ms all busy" for c in alone)
    print(f"core check ({label}): {cells}; ceiling over one thread on the fastest core = {ceiling:.2f}x",
          flush=True)
    # 95 % of the ideal: below it a core was slow or shared (a 1.74x ceiling on
    # two cores came with a 1.37x sitting against 1.50x on the next; docs/performance.md).
    if ceiling < 0.95 * len(alone):
        print(f"core check ({label}): the cores are not {len(alone)} equal free ones; "
              "this sitting does not measure the code", flush=True)


def round_trip_ns(binary):
    """Median cross-core round trip of one cache line, ns (machine_bench's BM_CrossCoreRoundTrip)."""
    out = subprocess.run([binary, "--benchmark_filter=BM_CrossCoreRoundTrip", "--benchmark_min_time=0.05",
                          "--benchmark_repetitions=3", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    if not runs or any(b.get("error_occurred") for b in runs):
        raise SystemExit(f"speedup.py: {binary} measured no round trip")
    return statistics.median(b["round_trip_ns"] for b in runs)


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
    ap.add_argument("--core-check", type=int, default=0, metavar="N",
                    help="time a fixed one-thread solve N times on each core alone and on all at once, before and after (0: off)")
    ap.add_argument("--core-check-iterations", type=int, default=2000, help="iterations of the core check's solve")
    ap.add_argument("--round-trip", metavar="BIN",
                    help="machine_bench binary: the cross-core round trip before each scenario and at the end")
    ap.add_argument("--pin-one", action="store_true",
                    help="run the one-thread solves pinned to the core the first core check found fastest alone "
                         "(needs --core-check), so the ratio is against one thread at its best")
    a = ap.parse_args()
    if a.pin_one and a.core_check <= 0:
        ap.error("--pin-one needs --core-check N")
    one_core = None
    if a.core_check > 0:
        before = core_times(a.carrt, a.scenarios[0], a.planner, a.core_check_iterations, a.core_check)
        print_core_check("before", before)
        if a.pin_one:
            one_core = min(before[0], key=before[0].get)
            print(f"one-thread solves pinned to core {one_core}", flush=True)
    table = ref_table(a.ref)
    ref_dir = os.path.realpath(os.path.dirname(a.ref)) if a.ref else None
    head = "| scenario | c_ref | " + " | ".join(f"t to {a.gap:.0%}, {t} thr" for t in a.threads)
    head += " | ratio | " + " | ".join(f"it/s, {t} thr" for t in a.threads) + " | it/s ratio |"
    if a.round_trip:
        head += " round trip |"
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    ratios, it_ratios = [], []
    # Solves that ran on fewer threads than asked (stats.threads_used): a helper
    # that never joined, which a busy host causes (docs/parallel.md).
    short = {t: 0 for t in a.threads}
    for scen in a.scenarios:
        name, ref = c_ref(a.carrt, scen, table, ref_dir)
        if os.path.realpath(os.path.dirname(scen)) != ref_dir:
            name = os.path.relpath(scen)
        target = (1 + a.gap) * ref
        trip = round_trip_ns(a.round_trip) if a.round_trip else None
        reach = {t: [] for t in a.threads}
        rates = {t: [] for t in a.threads}
        # Thread counts alternate seed by seed, so a slow spell of a shared
        # machine hits both sides of the ratio alike.
        for seed in range(1, a.seeds + 1):
            for t in a.threads:
                r = run(a.carrt, scen, a.planner, seed, t, a.budget, one_core if t == 1 else None)
                hit = [e["t"] for e in r["trace"] if e["cost"] <= target]
                reach[t].append(hit[0] if hit else math.inf)
                rates[t].append(r["stats"]["iterations"] / r["stats"]["time_s"])
                short[t] += r["stats"].get("threads_used", 1) < t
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
              f" | {it_ratio:.2f}x |" + (f" {trip:.0f} ns |" if trip is not None else ""), flush=True)
    if ratios:
        print(f"\nmedian time ratio over scenarios: {statistics.median(ratios):.2f}x; "
              f"median iterations/s ratio: {statistics.median(it_ratios):.2f}x")
    for t in a.threads:
        if short[t]:
            print(f"{short[t]} of {a.seeds * len(a.scenarios)} solves with {t} threads ran on fewer "
                  "(stats.threads_used): the host was busy, and their ratios understate the speed-up")
    if a.round_trip:
        print(f"cross-core round trip at the end: {round_trip_ns(a.round_trip):.0f} ns")
    if a.core_check > 0:
        print_core_check("after", core_times(a.carrt, a.scenarios[0], a.planner, a.core_check_iterations, a.core_check))
    return 0


if __name__ == "__main__":
    sys.exit(main())
