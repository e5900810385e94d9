#!/usr/bin/env python3
"""Every shipped scenario through every planner, each result held against the
independent checker (tools/check_result.py).

  python3 tools/check_sweep.py --carrt build/tools/carrt \
      --seeds 7 8 --threads 1 2 --budgets 0.03 0.4

Runs `carrt plan` for each scenario x planner x thread count x seed x budget
x polish share (carrt-m and polish > 0 only on planar scenarios, not on those
whose space is "nao_arms": they need the plane), one solve at a time,
and fails when a solve exits non-zero or its result does not pass the checker:
a valid path from start to goal whose recomputed cost agrees with the reported
one within 1 %, an honest anytime trace, or an empty path when unsolved.
Prints one line per failure and a summary. Standard library only.
"""
import argparse
import glob
import itertools
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from render import is_arm_scenario  # noqa: E402  (space.type "nao_arms"; no matplotlib needed)

PLANNERS = ["rrt", "rrtstar", "carrt-w", "carrt-m", "scerrt", "tcerrt"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--carrt", default=os.path.join(ROOT, "build", "tools", "carrt"))
    ap.add_argument("--scenarios", nargs="+",
                    default=sorted(glob.glob(os.path.join(ROOT, "scenarios", "*.json")) +
                                   glob.glob(os.path.join(ROOT, "scenarios", "shared", "*.json"))))
    ap.add_argument("--planners", nargs="+", default=PLANNERS)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--seeds", type=int, nargs="+", default=[7, 8])
    ap.add_argument("--budgets", type=float, nargs="+", default=[0.03, 0.4])
    ap.add_argument("--polish", type=float, nargs="+", default=[0.0],
                    help="polish shares (carrt plan --polish); 0: off")
    ap.add_argument("--tolerance", type=float, default=0.01)
    a = ap.parse_args()
    checker = os.path.join(ROOT, "tools", "check_result.py")
    failures = solves = 0
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "result.json")
        for scen, planner, threads, seed, budget, polish in itertools.product(
                a.scenarios, a.planners, a.threads, a.seeds, a.budgets, a.polish):
            if (planner == "carrt-m" or polish > 0) and is_arm_scenario(scen):
                continue
            what = (f"{os.path.relpath(scen, ROOT)} {planner} threads {threads} seed {seed} budget {budget} s"
                    f" polish {polish}")
            solves += 1
            r = subprocess.run([a.carrt, "plan", scen, "--planner", planner, "--time", str(budget), "--seed",
                                str(seed), "--threads", str(threads), "--polish", str(polish), "--out", out,
                                "--quiet"],
                               capture_output=True, text=True)
            if r.returncode != 0:
                failures += 1
                print(f"FAIL (exit {r.returncode}) {what}: {r.stderr.strip()[-300:]}", flush=True)
                continue
            c = subprocess.run([sys.executable, checker, scen, out, "--tolerance", str(a.tolerance)],
                               capture_output=True, text=True)
            if c.returncode != 0:
                failures += 1
                print(f"FAIL (check) {what}: {(c.stdout + c.stderr).strip()[-400:]}", flush=True)
    print(f"{solves} solves, {failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
