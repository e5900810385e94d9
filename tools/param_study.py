#!/usr/bin/env python3
"""Parameter study: how CARRT*'s cost at each deadline depends on the settings
the paper leaves open (N_iter) or fixes by experience (N_t, eta), on scenarios
that are not the benchmark's own (docs/benchmarks.md, "Parameter study").

  python3 tools/param_study.py --carrt build/tools/carrt --out out/params \\
      --planners carrt-w carrt-m --seeds 10 --deadlines 0.05 0.1 0.2 0.5 1 --jobs 2

Without --scenarios it generates a held-out set with `carrt gen` (fixed seeds
201-208: four P1 costmaps, two of them with 6 obstacles, and four P2 terrains,
two of them rougher), so settings chosen here are not fitted to the shared
scenarios the issue-4 targets are measured on. Every --config NAME=SETTINGS
(SETTINGS: key=value pairs joined by ',' with PlannerSettings field names, or
empty for the defaults) is one `carrt bench` run in OUT/NAME over the same
scenarios, planners, seeds and deadlines; c_ref comes from `carrt reference`,
once per scenario (OUT/c_ref.json). A config whose suite is unchanged is not
rerun. The tables (OUT/study.md, also printed) give each config's median gap
to c_ref per scenario at every deadline and the mean of those medians per
cost type; an unsolved median is +inf. Bad input exits 2 with a message.
Standard library only.
"""
import argparse
import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys

# (name, carrt gen arguments): the held-out set.
HELD_OUT = [
    ("g1", ["--seed", "201"]),
    ("g2", ["--seed", "202"]),
    ("g3", ["--seed", "203", "--obstacles", "6"]),
    ("g4", ["--seed", "204", "--obstacles", "6"]),
    ("t5", ["--seed", "205", "--type", "mechanical_work"]),
    ("t6", ["--seed", "206", "--type", "mechanical_work"]),
    ("t7", ["--seed", "207", "--type", "mechanical_work", "--height", "3", "--length-scale", "2"]),
    ("t8", ["--seed", "208", "--type", "mechanical_work", "--height", "3", "--length-scale", "2"]),
]
DEFAULT_CONFIGS = [
    "default=",
    "iter10=ce_iterations=10",  # CARRT*(M)'s N_iter before the study; CARRT*(W)'s default
    "iter5=ce_iterations=5",
    "iter3=ce_iterations=3",
    "samples50=ce_samples=50",
    "iter5-samples50=ce_iterations=5,ce_samples=50",
    "eta10=ce_threshold=10",
]


def fail(msg):
    print(f"param_study: {msg}", file=sys.stderr)
    sys.exit(2)


def parse_config(spec):
    name, sep, body = spec.partition("=")
    if not sep or not name or not all(c.isalnum() or c in "-_." for c in name):
        fail(f"--config '{spec}': expected NAME=key=value[,key=value...] with a name of letters, "
             "digits, '-', '_' or '.'")
    settings = {}
    for pair in filter(None, body.split(",")):
        key, sep, value = pair.partition("=")
        if not sep or not key or not value:
            fail(f"--config '{spec}': '{pair}' is not key=value")
        try:
            settings[key] = int(value) if value.lstrip("-").isdigit() else float(value)
        except ValueError:
            fail(f"--config '{spec}': the value of '{key}' is not a number")
        if not math.isfinite(settings[key]):
            fail(f"--config '{spec}': the value of '{key}' is not finite")
    return name, settings


def run(cmd, what):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode == 2:  # carrt's bad-input exit: pass its message on
        fail(f"{what}: {p.stderr.strip()}")
    if p.returncode != 0:
        sys.exit(f"param_study: {what} failed (exit {p.returncode}):\n{p.stderr}")
    return p


def scenarios(args):
    if args.scenarios:
        for s in args.scenarios:
            if not os.path.isfile(s):
                fail(f"no scenario file '{s}'")
        return [os.path.abspath(s) for s in args.scenarios]
    out_dir = os.path.join(args.out, "scenarios")
    os.makedirs(out_dir, exist_ok=True)
    files = []
    for name, gen in HELD_OUT:
        f = os.path.join(out_dir, name + ".json")
        if not os.path.exists(f):
            run([args.carrt, "gen", "--name", name, "--out-dir", out_dir] + gen, f"carrt gen {name}")
        files.append(f)
    return files


def reference_costs(args, files):
    path = os.path.join(args.out, "c_ref.json")
    cache = json.load(open(path)) if os.path.exists(path) else {}
    for f in files:
        if f not in cache:
            ref = os.path.join(args.out, "ref-" + os.path.basename(f))
            run([args.carrt, "reference", f, "--out", ref], f"carrt reference {f}")
            cache[f] = json.load(open(ref))["cost"]
            with open(path, "w") as out:
                json.dump(cache, out, indent=1)
    return cache


def run_config(args, name, settings, files, refs):
    suite = {"name": name, "scenarios": [{"file": f, "c_ref": refs[f]} for f in files],
             "planners": args.planners, "seeds": args.seeds, "deadlines": args.deadlines,
             "settings": {p: settings for p in args.planners} if settings else {}}
    if args.iterations:
        suite["max_iterations"] = args.iterations
    out = os.path.join(args.out, name)
    suite_file = os.path.join(args.out, name + ".suite.json")
    if os.path.exists(os.path.join(out, "rows.csv")) and os.path.exists(suite_file):
        if json.load(open(suite_file)) == suite:
            return out
    shutil.rmtree(out, ignore_errors=True)
    with open(suite_file, "w") as f:
        json.dump(suite, f, indent=1)
    print(f"param_study: {name} ...", file=sys.stderr)
    run([args.carrt, "bench", suite_file, "--out", out, "--jobs", str(args.jobs), "--no-progress"],
        f"config '{name}'")
    return out


def tables(args, configs, files):
    kinds = {}
    for f in files:
        s = json.load(open(f))
        kinds[s.get("name", os.path.basename(f))] = s.get("cost", {}).get("type", "arm")
    names = list(kinds)
    types = sorted(set(kinds.values()))
    gaps = {}
    for cname, _ in configs:
        with open(os.path.join(args.out, cname, "rows.csv")) as f:
            for r in csv.DictReader(f):
                g = float(r["gap"]) * 100 if r["gap"] else math.inf
                gaps.setdefault((cname, r["planner"], r["scenario"], float(r["deadline"])), []).append(g)
    lines = ["# Parameter study", "",
             f"Median gap to c_ref (%) over seeds 1-{args.seeds}; mean = the mean of the "
             "per-scenario medians of a cost type (inf when one is unsolved).", ""]
    for cname, settings in configs:
        lines.append(f"- `{cname}`: " + (", ".join(f"{k} = {v}" for k, v in settings.items())
                                          or "the defaults"))
    for planner in args.planners:
        for d in args.deadlines:
            lines += ["", f"## {planner} at {d:g} s", "",
                      "| config | " + " | ".join(names) + " | " +
                      " | ".join(f"mean {t}" for t in types) + " |",
                      "|---" * (1 + len(names) + len(types)) + "|"]
            for cname, _ in configs:
                med = {n: statistics.median(gaps[(cname, planner, n, d)]) for n in names}
                means = []
                for t in types:
                    v = [med[n] for n in names if kinds[n] == t]
                    means.append(sum(v) / len(v) if all(map(math.isfinite, v)) else math.inf)
                lines.append(f"| {cname} | " + " | ".join(f"{med[n]:.2f}" for n in names) + " | " +
                             " | ".join(f"{m:.2f}" for m in means) + " |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "study.md"), "w") as f:
        f.write(text)
    print(text, end="")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--carrt", default="build/tools/carrt")
    ap.add_argument("--out", required=True)
    ap.add_argument("--scenarios", nargs="+", help="default: the generated held-out set")
    ap.add_argument("--planners", nargs="+", default=["carrt-w", "carrt-m"])
    ap.add_argument("--config", action="append", metavar="NAME=SETTINGS",
                    help="repeatable; default: " + " ".join(DEFAULT_CONFIGS))
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--deadlines", type=float, nargs="+", default=[0.05, 0.1, 0.2, 0.5, 1.0])
    ap.add_argument("--jobs", type=int, default=0)
    ap.add_argument("--iterations", type=int, default=0, help="iteration limit per job (tests)")
    args = ap.parse_args()
    if not os.access(args.carrt, os.X_OK):
        fail(f"--carrt '{args.carrt}' is not an executable")
    if not 1 <= args.seeds <= 100000:
        fail("--seeds must be in [1, 100000]")
    if args.jobs < 0 or args.iterations < 0:
        fail("--jobs and --iterations must be >= 0")
    if not all(math.isfinite(d) and d > 0 for d in args.deadlines) or \
            any(b <= a for a, b in zip(args.deadlines, args.deadlines[1:])):
        fail("--deadlines must be finite, > 0 and strictly increasing")
    configs = [parse_config(c) for c in (args.config or DEFAULT_CONFIGS)]
    if len({n for n, _ in configs}) != len(configs):
        fail("two --config entries have the same name")
    if os.path.exists(args.out) and not os.path.isdir(args.out):
        fail(f"--out '{args.out}' is not a directory")
    os.makedirs(args.out, exist_ok=True)
    files = scenarios(args)
    if len({json.load(open(f)).get("name", f) for f in files}) != len(files):
        fail("two scenarios have the same name")
    refs = reference_costs(args, files)
    for name, settings in configs:
        run_config(args, name, settings, files, refs)
    tables(args, configs, files)


if __name__ == "__main__":
    main()
