#!/usr/bin/python3
"""Phase shares against iterations, from a `carrt plan --profile-every N` result.

    python3 tools/plot_profile.py result.json --out phases.png

Top panel: the share of each phase in the time of each interval between two
snapshots (stacked); bottom panel: the time per iteration and the share of long
(CE) extensions, against the number of vertices of T_e (the paper's Figs. 7-8).
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def twin_share_axis(ax, x, share, **style):
    """Draws the share of long (CE) extensions on a right-hand axis of `ax` (0..1),
    the red curve of Fig. 7; also used by tools/plot_bench.py."""
    twin = ax.twinx()
    twin.plot(x, share, color=style.pop("color", "tab:red"), **style)
    twin.set_ylabel("share of long (CE) extensions", color="tab:red")
    twin.set_ylim(0, 1)
    return twin


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("result")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    try:
        with open(a.result) as f:
            r = json.load(f)
    except (OSError, ValueError) as e:
        print(f"plot_profile: cannot read {a.result}: {e}", file=sys.stderr)
        return 2
    samples = r.get("profile_samples")
    if not samples or len(samples) < 2:
        print("plot_profile: the result has fewer than two profile samples (run carrt plan with --profile-every N)",
              file=sys.stderr)
        return 2
    phases = list(samples[0]["phases"].keys())
    its, shares, per_it, long_share, verts = [], {p: [] for p in phases}, [], [], []
    for prev, cur in zip(samples, samples[1:]):
        dt = {p: cur["phases"][p]["time_s"] - prev["phases"][p]["time_s"] for p in phases}
        total = sum(dt.values()) or 1e-300
        for p in phases:
            shares[p].append(dt[p] / total)
        di = cur["iterations"] - prev["iterations"]
        its.append(cur["iterations"])
        per_it.append(total / di * 1e6)
        ext = (cur["long_extensions"] - prev["long_extensions"]) + (cur["standard_extensions"] - prev["standard_extensions"])
        long_share.append((cur["long_extensions"] - prev["long_extensions"]) / ext if ext else 0.0)
        verts.append(cur["vertices_Te"])
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 8), sharex=False)
    ax1.stackplot(its, [shares[p] for p in phases], labels=phases, colors=plt.cm.tab20.colors[: len(phases)])
    ax1.set_xlabel("iterations")
    ax1.set_ylabel("share of interval time")
    ax1.set_ylim(0, 1)
    ax1.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8)
    ax1.set_title(f"{r.get('scenario', '?')} — {r.get('planner', '?')}: phase shares")
    ax2.plot(verts, per_it, color="black", label="µs per iteration")
    ax2.set_xlabel("vertices of T_e")
    ax2.set_ylabel("µs per iteration")
    twin_share_axis(ax2, verts, long_share, label="long-extension share")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
