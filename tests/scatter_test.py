#!/usr/bin/env python3
"""CTest case for tools/scatter_obstacles.py: the scattered scenario has the
asked-for obstacles, is the same for the same arguments, loads and plans (carrt-m,
whose rollouts then use the obstacle grid, and rrtstar), and the results pass
tools/check_result.py; bad arguments exit 2 with a message.

    scatter_test.py --carrt CARRT --source-dir SRC --work-dir DIR
"""
import argparse
import json
import os
import sys

from script_test_support import run


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--carrt", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work-dir", required=True)
    a = ap.parse_args()
    os.makedirs(a.work_dir, exist_ok=True)
    tool = os.path.join(a.source_dir, "tools", "scatter_obstacles.py")
    checker = os.path.join(a.source_dir, "tools", "check_result.py")
    scenario = os.path.join(a.source_dir, "scenarios", "p1o-s2.json")
    out = [os.path.join(a.work_dir, "scatter-%d.json" % k) for k in (1, 2)]
    for o in out:
        run([sys.executable, tool, scenario, "--count", "3000", "--seed", "4", "--out", o])
    with open(out[0]) as f:
        first = f.read()
    with open(out[1]) as f:
        if f.read() != first:
            sys.exit("the same arguments gave different scenarios")
    s = json.loads(first)
    if len(s["obstacles"]) != 3000:
        sys.exit("%d obstacles, expected 3000" % len(s["obstacles"]))
    for planner in ("carrt-m", "rrtstar"):
        result = os.path.join(a.work_dir, "scatter-%s.json" % planner)
        run([a.carrt, "plan", out[0], "--planner", planner, "--iterations", "1500", "--time", "100",
             "--seed", "2", "--threads", "1", "--quiet", "--out", result])
        with open(result) as f:
            if not json.load(f).get("solved"):
                sys.exit("%s did not solve the scattered scenario in 1500 iterations" % planner)
        run([sys.executable, checker, out[0], result])
    bad = os.path.join(a.work_dir, "scatter-bad.json")
    arm = os.path.join(a.source_dir, "scenarios", "p3-s1-1arm.json")
    no_goal = os.path.join(a.work_dir, "scatter-no-goal.json")
    with open(no_goal, "w") as f:
        json.dump({k: v for k, v in s.items() if k != "goal"}, f)
    for src, args in ((scenario, ["--count", "20000"]),
                      (scenario, ["--count", "100", "--size", "0", "1"]),
                      (scenario, ["--count", "2"]),  # p1o-s2 has 6 of its own
                      (arm, ["--count", "100"]), (no_goal, ["--count", "100"])):
        p = run([sys.executable, tool, src, "--out", bad] + args, want_rc=2)
        if "scatter_obstacles:" not in p.stderr or "Traceback" in p.stderr:
            sys.exit("no clear message for %s %s: %r" % (src, args, p.stderr))
    print("ok")


if __name__ == "__main__":
    main()
