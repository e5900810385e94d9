#!/usr/bin/env python3
"""CTest case for tools/param_study.py: iteration-limited studies on shipped
scenarios and on the generated held-out set give one table per planner and
deadline with a row per config; each config's settings reach its solves; an
unchanged config is not rerun, a changed one is; bad input exits 2 with a
message and no traceback. Also the held-out arm scenarios of
tools/make_arm_heldout.py (one arm and, with --arms 2, two): the same files for a
seed, each loaded and planned by the engine, the path checked by tools/check_result.py.

    param_study_test.py --carrt CARRT --source-dir SRC --work-dir DIR
"""
import argparse
import csv
import json
import os
import shutil
import sys

from script_test_support import run


def costs(out, config):
    with open(os.path.join(out, config, "rows.csv")) as f:
        return [(r["scenario"], r["seed"], r["deadline"], r["cost"]) for r in csv.DictReader(f)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--carrt", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work-dir", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work_dir, ignore_errors=True)
    tool = [sys.executable, os.path.join(a.source_dir, "tools", "param_study.py"), "--carrt", a.carrt]
    shipped = [os.path.join(a.source_dir, "scenarios", s) for s in ("p1-s1.json", "p2-s3.json")]
    # Iteration-limited jobs with budgets to spare: every cost is deterministic.
    common = ["--planners", "carrt-w", "--seeds", "2", "--deadlines", "50", "100",
              "--iterations", "150", "--jobs", "2"]
    out = os.path.join(a.work_dir, "shipped")
    study = tool + ["--out", out, "--scenarios"] + shipped + common + \
        ["--config", "default=", "--config", "small=ce_samples=20,ce_iterations=2"]
    text = run(study).stdout
    for want in ("## carrt-w at 50 s", "## carrt-w at 100 s", "| default |", "| small |",
                 "| config | p1-s1 | p2-s3 | mean integral | mean mechanical_work |"):
        if want not in text:
            sys.exit("the study's tables lack %r:\n%s" % (want, text))
    with open(os.path.join(out, "study.md")) as f:
        if f.read() != text:
            sys.exit("study.md differs from the printed tables")
    default, small = costs(out, "default"), costs(out, "small")
    if len(default) != 8 or len(small) != 8:  # 2 scenarios x 2 seeds x 2 deadlines
        sys.exit("expected 8 rows per config, got %d and %d" % (len(default), len(small)))
    if default == small:
        sys.exit("ce_samples = 20, ce_iterations = 2 changed no cost: the settings did not reach the solves")

    # Unchanged configs are reused; a changed one reruns and, being the same
    # settings as 'small', gives its costs.
    stamp = os.path.getmtime(os.path.join(out, "default", "rows.csv"))
    if run(study).stdout != text or os.path.getmtime(os.path.join(out, "default", "rows.csv")) != stamp:
        sys.exit("rerunning an unchanged study changed its output or reran a config")
    run(tool + ["--out", out, "--scenarios"] + shipped + common +
        ["--config", "default=ce_samples=20,ce_iterations=2"])
    if costs(out, "default") != small:
        sys.exit("a changed config was not rerun with its new settings")

    # The generated held-out set: eight scenarios, four of each cost type.
    held = os.path.join(a.work_dir, "held-out")
    text = run(tool + ["--out", held, "--planners", "carrt-w", "--seeds", "1", "--deadlines", "100",
                       "--iterations", "40", "--config", "default=", "--jobs", "2"]).stdout
    names = ["g1", "g2", "g3", "g4", "t5", "t6", "t7", "t8"]
    if "| config | " + " | ".join(names) + " | mean integral | mean mechanical_work |" not in text:
        sys.exit("the held-out table lacks the eight generated scenarios:\n" + text)

    # Held-out one-arm scenarios: deterministic, loadable, plannable, checked.
    gen = [sys.executable, os.path.join(a.source_dir, "tools", "make_arm_heldout.py"), "--count", "2"]
    arms = [os.path.join(a.work_dir, d) for d in ("arms-a", "arms-b")]
    files = [run(gen + ["--out-dir", d]).stdout.split() for d in arms]
    if len(files[0]) != 2:
        sys.exit("make_arm_heldout.py --count 2 wrote %r" % files[0])
    for x, y in zip(*files):
        with open(x) as f, open(y) as g:
            if f.read() != g.read():
                sys.exit("make_arm_heldout.py wrote different scenarios for the same seed: %s, %s" % (x, y))
    checker = os.path.join(a.source_dir, "tools", "check_result.py")

    def plan_and_check(f, iterations):
        res = f + ".result.json"
        run([a.carrt, "plan", f, "--planner", "rrtstar", "--iterations", str(iterations), "--time", "100",
             "--threads", "1", "--quiet", "--out", res])
        run([sys.executable, checker, f, res])

    for f in files[0]:
        plan_and_check(f, 1500)
    p = run(gen + ["--out-dir", arms[0], "--count", "0"], want_rc=2)
    if "--count" not in p.stderr or "Traceback" in p.stderr:
        sys.exit("no clear message for --count 0: %r" % p.stderr)
    # Two arms (10-D): both arms move, nothing fixed; planned and checked the same way.
    two = run(gen + ["--out-dir", os.path.join(a.work_dir, "arms-2"), "--arms", "2"]).stdout.split()
    for f in two:
        with open(f) as fh:
            sc = json.load(fh)
        if sc["space"]["arms"] != ["right", "left"] or "fixed_arms" in sc["space"] or len(sc["start"]) != 10:
            sys.exit("make_arm_heldout.py --arms 2 wrote no two-arm scenario: %s" % f)
        plan_and_check(f, 800)
    p = run(gen + ["--out-dir", arms[0], "--arms", "3"], want_rc=2)
    if "--arms" not in p.stderr or "Traceback" in p.stderr:
        sys.exit("no clear message for --arms 3: %r" % p.stderr)

    bad = os.path.join(a.work_dir, "bad")
    one = ["--out", bad, "--scenarios", shipped[0], "--planners", "carrt-w", "--seeds", "1",
           "--iterations", "20"]
    for args, want in ((["--config", "nonsense"], "--config"),
                       (["--config", "x=ce_samples"], "not key=value"),
                       (["--config", "x=ce_samples=many"], "not a number"),
                       (["--config", "x=", "--config", "x=ce_samples=5"], "same name"),
                       (["--config", "x=ce_nonsense=1"], "ce_nonsense"),
                       (["--config", "x=ce_samples=0"], "ce_samples"),
                       (["--deadlines", "1", "0.5"], "--deadlines"),
                       (["--seeds", "0"], "--seeds")):
        p = run(tool + one + args, want_rc=2)
        if not p.stderr.startswith("param_study:") or want not in p.stderr or "Traceback" in p.stderr:
            sys.exit("no clear message for %s: %r" % (args, p.stderr))
    p = run(tool + ["--out", bad, "--scenarios", os.path.join(a.work_dir, "missing.json")], want_rc=2)
    if "missing.json" not in p.stderr or "Traceback" in p.stderr:
        sys.exit("no clear message for a missing scenario: %r" % p.stderr)
    print("ok")


if __name__ == "__main__":
    main()
