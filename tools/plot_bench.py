#!/usr/bin/python3
"""Figures of a `carrt bench` sweep (docs/benchmarks.md), PNG and SVG.

    python3 tools/plot_bench.py OUT_DIR [OUT_DIR ...] --out-dir figures/ [--scenarios p1-s1 p2-hill]

Reads rows.csv of every OUT_DIR (a carrt and a carrt_ompl sweep can go into one
figure) and writes:

  cost.png / cost.svg     mean cost +- one standard deviation against time, one
                          line per planner, one panel per scenario (the paper's
                          Figs. 5-6, 10-11, 14); the mean is over the seeds solved
                          by that deadline, and points with fewer than half of the
                          seeds solved are drawn hollow
  gap.png / gap.svg       the same for the median gap to c_ref, in percent (log
                          scale), with the interquartile range shaded (scenarios
                          with a c_ref only; none at all: no gap figure)
  fig7.png / fig7.svg     share of long (CE) extensions and tree size against the
                          number of extensions (iterations), CARRT* planners (Fig. 7)
  fig8.png / fig8.svg     time against tree size |V_e| (Fig. 8)

Needs python3-matplotlib (Debian). Exit code 2 for unreadable or empty input.
"""
import argparse
import math
import os
import statistics
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_profile import twin_share_axis  # noqa: E402
from bench_targets import num, quantile, read_csv  # noqa: E402  (standard library only)

# One colour per planner, stable across figures (paper: RRT* red, SCERRT* blue,
# TCERRT* magenta, CARRT*(M) green, CARRT*(W) black).
COLOURS = {"rrt": "tab:orange", "rrtstar": "tab:red", "scerrt": "tab:blue", "tcerrt": "magenta",
           "carrt-m": "tab:green", "carrt-w": "black", "ompl-rrtstar": "tab:brown",
           "ompl-informed-rrtstar": "tab:pink", "ompl-bitstar": "tab:cyan", "ompl-trrt": "tab:olive"}
POLISH = "+polish"
GAP_FLOOR = 1e-6  # gaps at or below it (1e-4 %) are drawn there


def style(planner):
    """(colour, line style): a polished planner ('<name>+polish') is drawn dashed in its planner's colour."""
    if planner.endswith(POLISH):
        return COLOURS.get(planner[: -len(POLISH)]), "--"
    return COLOURS.get(planner), "-"


def read_rows(dirs):
    rows = read_csv(dirs, "rows.csv", "plot_bench")
    if not rows:
        raise SystemExit("plot_bench: no rows")
    return rows


def grouped(rows):
    """{scenario: {planner: {deadline: [row, ...]}}}"""
    g = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    for r in rows:
        g[r["scenario"]][r["planner"]][float(r["deadline"])].append(r)
    return g


def save(fig, out_dir, stem):
    paths = []
    for ext in ("png", "svg"):
        p = os.path.join(out_dir, f"{stem}.{ext}")
        fig.savefig(p, dpi=110)
        paths.append(p)
    plt.close(fig)
    return paths


def panels(n):
    cols = min(n, 4)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    return fig, [axes[k // cols][k % cols] for k in range(n)]


def cost_figure(g, scenarios, out_dir):
    fig, axes = panels(len(scenarios))
    for ax, sc in zip(axes, scenarios):
        for planner in sorted(g[sc]):
            ts, mean, std, full = [], [], [], []
            for d in sorted(g[sc][planner]):
                rs = g[sc][planner][d]
                costs = [num(r["cost"]) for r in rs if r["solved"] == "1"]
                if not costs:
                    continue
                ts.append(d)
                mean.append(statistics.fmean(costs))
                std.append(statistics.pstdev(costs) if len(costs) > 1 else 0.0)
                full.append(2 * len(costs) > len(rs))
            if not ts:
                continue
            c, ls = style(planner)
            ax.errorbar(ts, mean, yerr=std, color=c, ls=ls, label=planner, capsize=2, lw=1.2)
            ax.scatter([t for t, f in zip(ts, full) if not f], [m for m, f in zip(mean, full) if not f],
                       facecolors="white", edgecolors=c, zorder=3, s=18)
        ref = next((num(r["c_ref"]) for p in g[sc].values() for rs in p.values() for r in rs), math.inf)
        if math.isfinite(ref):
            ax.axhline(ref, color="grey", ls=":", lw=1, label="c_ref")
        ax.set_xscale("log")
        ax.set_title(sc)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("cost")
    axes[0].legend(fontsize=7)
    fig.suptitle("mean cost ± one standard deviation (solved runs; hollow: under half solved)")
    fig.tight_layout()
    return save(fig, out_dir, "cost")


def gap_series(g, sc):
    """[(planner, deadlines, median, Q1, Q3)] of the gaps in percent, deadlines with a finite median only.

    c_ref is an upper bound on the optimum, so a path may beat it (a gap <= 0, as
    polished paths do): the log axis draws such gaps at GAP_FLOOR.
    """
    series = []
    for planner in sorted(g[sc]):
        ts, med, q1, q3 = [], [], [], []
        for d in sorted(g[sc][planner]):
            gaps = sorted(num(r["gap"]) for r in g[sc][planner][d])
            m = quantile(gaps, 0.5)
            if not math.isfinite(m):
                continue
            ts.append(d)
            med.append(100 * max(m, GAP_FLOOR))
            q1.append(100 * max(quantile(gaps, 0.25), GAP_FLOOR))
            q3.append(100 * max(quantile(gaps, 0.75), GAP_FLOOR))
        if ts:
            series.append((planner, ts, med, q1, q3))
    return series


def gap_figure(g, scenarios, out_dir):
    """One panel per scenario with gaps; none at all (no c_ref, e.g. the arms): no figure."""
    by_scenario = [(sc, gap_series(g, sc)) for sc in scenarios]
    by_scenario = [(sc, series) for sc, series in by_scenario if series]
    if not by_scenario:
        return []
    fig, axes = panels(len(by_scenario))
    for ax, (sc, series) in zip(axes, by_scenario):
        # An unsolved upper quartile (+inf) would stretch the axis over decades
        # of nothing: its band stops at twice the panel's largest finite value.
        finite = [v for _, _, med, _, q3 in series for v in med + q3 if math.isfinite(v)]
        top = 2 * max(finite) if finite else 1.0
        for planner, ts, med, q1, q3 in series:
            c, ls = style(planner)
            ax.plot(ts, med, color=c, ls=ls, label=planner, lw=1.2)
            ax.fill_between(ts, q1, [min(v, top) for v in q3], color=c, alpha=0.15)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(sc)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("gap to c_ref [%]")
    axes[0].legend(fontsize=7)
    fig.suptitle("median gap to c_ref, interquartile range shaded (unsolved = +inf; such a band stops at the panel "
                 "top; gaps <= 1e-4 %, i.e. at or below c_ref, are drawn at 1e-4 %)")
    fig.tight_layout()
    return save(fig, out_dir, "gap")


def tree_figures(g, scenarios, out_dir):
    fig7, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    fig8, b = plt.subplots(1, 1, figsize=(6, 4))
    for sc in scenarios:
        # Tree statistics do not depend on the polish (it leaves the trees alone).
        for planner in sorted(p for p in g[sc] if not p.endswith(POLISH)):
            its, share, vt, vte, times = [], [], [], [], []
            for d in sorted(g[sc][planner]):
                rs = g[sc][planner][d]
                it = statistics.fmean(float(r["iterations"]) for r in rs)
                if it <= 0:
                    continue
                its.append(it)
                share.append(statistics.fmean(float(r["long_extensions"]) / max(1.0, float(r["iterations"])) for r in rs))
                vt.append(statistics.fmean(float(r["vertices_T"]) for r in rs))
                vte.append(statistics.fmean(float(r["vertices_Te"]) for r in rs))
                times.append(statistics.fmean(float(r["time"]) for r in rs))
            if not its:
                continue
            c = COLOURS.get(planner)
            label = f"{sc} {planner}" if len(scenarios) > 1 else planner
            if planner.startswith("carrt"):
                a1.plot(its, share, color=c, label=label, marker=".")
                a2.plot(its, vt, color=c, ls="-", label=f"{label} |V|")
                a2.plot(its, vte, color=c, ls="--", label=f"{label} |V_e|")
            b.plot(vte, times, color=c, label=label, marker=".")
    a1.set_xscale("log")
    a1.set_xlabel("extensions (iterations)")
    a1.set_ylabel("share of long (CE) extensions")
    a1.set_ylim(0, 1)
    a1.legend(fontsize=7)
    a2.set_xscale("log")
    a2.set_yscale("log")
    a2.set_xlabel("extensions (iterations)")
    a2.set_ylabel("vertices")
    a2.legend(fontsize=7)
    fig7.suptitle("Fig. 7: long extensions and tree size (means over seeds at each deadline)")
    fig7.tight_layout()
    b.set_xscale("log")
    b.set_yscale("log")
    b.set_xlabel("vertices of T_e")
    b.set_ylabel("time [s]")
    b.legend(fontsize=7)
    fig8.suptitle("Fig. 8: time against tree size")
    fig8.tight_layout()
    return save(fig7, out_dir, "fig7") + save(fig8, out_dir, "fig8")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+", help="output directories of carrt bench / carrt_ompl bench")
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--scenarios", nargs="*", help="only these scenarios (default: all)")
    ap.add_argument("--tree-scenarios", nargs="*", help="scenarios of Figs. 7-8 (default: the first one)")
    a = ap.parse_args()
    try:
        rows = read_rows(a.dirs)
    except SystemExit as e:
        print(e, file=sys.stderr)
        return 2
    g = grouped(rows)
    scenarios = a.scenarios or sorted(g)
    missing = [s for s in scenarios if s not in g]
    if missing:
        print(f"plot_bench: no rows for scenario(s) {', '.join(missing)}", file=sys.stderr)
        return 2
    os.makedirs(a.out_dir, exist_ok=True)
    written = cost_figure(g, scenarios, a.out_dir) + gap_figure(g, scenarios, a.out_dir)
    written += tree_figures(g, a.tree_scenarios or scenarios[:1], a.out_dir)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
