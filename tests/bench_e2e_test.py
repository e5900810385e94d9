#!/usr/bin/python3
"""End-to-end tests of `carrt bench` (run by CTest, one case per invocation).

    bench_e2e_test.py CASE --carrt build/tools/carrt --source-dir . --work-dir DIR

cases:
  quick-like  a tiny suite (2 scenarios x 3 planners x 2 seeds, iteration-bounded)
              end to end: every output file, row counts, summary columns; the
              OMPL logs parsed by ompl_benchmark_statistics when it is installed
              (Debian's ompl-demos), else by a parser following it; the figures
  kill        SIGKILL a sweep after two finished jobs, then --resume: only the
              missing jobs run, no job twice, the outputs complete
"""
import argparse
import csv
import json
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import time


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def suite(src, planners, seeds, deadlines, iterations=None):
    s = {"name": "e2e",
         "scenarios": [os.path.join(src, "scenarios/shared/p1o-s2.json"),
                       {"file": os.path.join(src, "scenarios/toy-valley.json"), "c_ref": 0.1873}],
         "planners": planners, "seeds": seeds, "deadlines": deadlines}
    if iterations:
        s["max_iterations"] = iterations
    return s


def parse_ompl_log_like_ompl(path):
    """A reader that follows ompl_benchmark_statistics.readBenchmarkLog line by line."""
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0

    def take(prefix=None):
        nonlocal i
        line = lines[i]
        i += 1
        if prefix and not line.startswith(prefix):
            fail(f"{path} line {i}: expected '{prefix}', got '{line}'")
        return line

    assert take().split()[1] == "version"
    take("Experiment ")
    for _ in range(int(take().split()[0])):
        assert " = " in take()
    take("Running on ")
    take("Starting at ")
    for _ in range(2):
        take("<<<|")
        while not lines[i].startswith("|>>>"):
            i += 1
        i += 1
    for suffix in ("is the random seed", "seconds per run", "MB per run", "runs per planner",
                   "seconds spent to collect the data"):
        line = take()
        if not line.endswith(suffix):
            fail(f"{path}: expected '... {suffix}', got '{line}'")
    n_enum = int(take().split()[0])
    for _ in range(n_enum):
        take()
    planners = {}
    for _ in range(int(take().split()[0])):
        name = take()
        for _ in range(int(take().split()[0])):
            take()
        props = [take() for _ in range(int(take().split()[0]))]
        runs = []
        for _ in range(int(take().split()[0])):
            vals = take().split("; ")[:-1]
            if len(vals) != len(props):
                fail(f"{path}: {name}: {len(vals)} values for {len(props)} properties")
            runs.append(dict(zip(props, vals)))
        nxt = take()
        if nxt != ".":
            pprops = [take() for _ in range(int(nxt.split()[0]))]
            for _ in range(int(take().split()[0])):
                for sample in take().split(";")[:-1]:
                    if len(sample.split(",")[:-1]) != len(pprops):
                        fail(f"{path}: {name}: progress sample '{sample}'")
            take(".")
        planners[name] = runs
    return planners


def quick_like(a):
    work = os.path.join(a.work_dir, "quick-like")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    s = suite(a.source_dir, ["rrt", "rrtstar", "carrt-w"], 2, [100.0, 200.0], iterations=300)
    with open(os.path.join(work, "suite.json"), "w") as f:
        json.dump(s, f)
    out = os.path.join(work, "out")
    t0 = time.time()
    p = subprocess.run([a.carrt, "bench", os.path.join(work, "suite.json"), "--out", out, "--jobs", "2"],
                       capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"carrt bench exited {p.returncode}: {p.stderr}")
    print(f"carrt bench: {time.time() - t0:.1f} s")
    for f in ("journal.jsonl", "rows.csv", "rows.json", "traces.csv", "summary.csv", "summary.md", "c_ref.json",
              "ompl/p1o-s2.log", "ompl/toy-valley.log"):
        if not os.path.isfile(os.path.join(out, f)):
            fail(f"missing {f}")
    with open(os.path.join(out, "rows.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    if len(rows) != 2 * 3 * 2 * 2:
        fail(f"{len(rows)} rows, expected 24")
    for r in rows:
        if r["solved"] != "1" or float(r["cost"]) <= 0 or int(r["iterations"]) != 300:
            fail(f"row {r}")
        if r["scenario"] == "toy-valley" and abs(float(r["c_ref"]) - 0.1873) > 1e-12:
            fail("the suite's c_ref was not used")
        gap = (float(r["cost"]) - float(r["c_ref"])) / float(r["c_ref"])
        if abs(gap - float(r["gap"])) > 1e-9 * max(1, abs(gap)):
            fail(f"gap {r['gap']} != (cost - c_ref) / c_ref = {gap}")
    cache = json.load(open(os.path.join(out, "c_ref.json")))
    if cache["p1o-s2"]["source"] != "reference" or cache["toy-valley"]["source"] != "suite":
        fail(f"c_ref cache {cache}")
    with open(os.path.join(out, "summary.csv"), newline="") as f:
        summary = list(csv.DictReader(f))
    if len(summary) != 2 * 3 * 2:
        fail(f"{len(summary)} summary rows")
    if "## p1o-s2" not in open(os.path.join(out, "summary.md")).read():
        fail("summary.md lacks the p1o-s2 table")
    # The OMPL logs as OMPL's own tools read them.
    logs = [os.path.join(out, "ompl", n) for n in ("p1o-s2.log", "toy-valley.log")]
    for log in logs:
        planners = parse_ompl_log_like_ompl(log)
        if sorted(planners) != ["carrt-w", "rrt", "rrtstar"] or any(len(v) != 2 for v in planners.values()):
            fail(f"{log}: planners {sorted(planners)}")
    stats = shutil.which("ompl_benchmark_statistics") or shutil.which("ompl_benchmark_statistics.py")
    if stats:
        db = os.path.join(work, "bench.db")
        p = subprocess.run([sys.executable, stats, *logs, "-d", db], capture_output=True, text=True)
        if p.returncode != 0:
            fail(f"{stats} failed: {p.stdout} {p.stderr}")
        c = sqlite3.connect(db)
        n_exp = c.execute("select count(*) from experiments").fetchone()[0]
        names = sorted(r[0] for r in c.execute("select distinct name from plannerConfigs"))
        n_runs = c.execute("select count(*) from runs").fetchone()[0]
        n_prog = c.execute("select count(*) from progress").fetchone()[0]
        solved = c.execute("select count(*) from runs where solved = 1 and best_cost > 0").fetchone()[0]
        if n_exp != 2 or names != ["carrt-w", "rrt", "rrtstar"] or n_runs != 12 or solved != 12 or n_prog < 12:
            fail(f"{stats}: experiments {n_exp}, planners {names}, runs {n_runs}, solved {solved}, progress {n_prog}")
        print(f"{stats}: 2 experiments, 12 runs, {n_prog} progress samples")
    else:
        print("ompl_benchmark_statistics not installed (apt-get install ompl-demos): checked with the built-in reader")
    # tools/bench_targets.py's gap and time tables (standard library only).
    p = subprocess.run([sys.executable, os.path.join(a.source_dir, "tools/bench_targets.py"), out,
                        "--gaps", "200", "--time-to", "5"], capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"bench_targets.py exited {p.returncode}: {p.stderr}")
    gap_part = p.stdout.split("### Median gap to c_ref at 200 s")[-1].split("###")[0]
    header = next((ln for ln in gap_part.splitlines() if ln.startswith("| scenario |")), None)
    line = next((ln for ln in gap_part.splitlines() if ln.startswith("| p1o-s2 |")), None)
    if header is None or line is None or "### Median time to within 5 % of c_ref" not in p.stdout:
        fail(f"bench_targets.py output lacks its tables: {p.stdout}")
    col = [c.strip() for c in header.strip("|").split("|")].index("rrtstar")
    cell = [c.strip().strip("*") for c in line.strip("|").split("|")][col]
    costs = sorted(float(r["cost"]) for r in rows
                   if r["scenario"] == "p1o-s2" and r["planner"] == "rrtstar" and float(r["deadline"]) == 200.0)
    ref = float(cache["p1o-s2"]["c_ref"])
    want = f"{100 * ((costs[0] + costs[1]) / 2 - ref) / ref:.2f} %"
    if cell != want:
        fail(f"bench_targets.py: rrtstar's median gap on p1o-s2 at 200 s is {cell}, rows give {want}")
    # Figures, when matplotlib is there.
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("matplotlib missing: figures not checked")
        return
    figs = os.path.join(work, "figs")
    p = subprocess.run([sys.executable, os.path.join(a.source_dir, "tools/plot_bench.py"), out, "--out-dir", figs],
                       capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"plot_bench.py: {p.stderr}")
    for stem in ("cost", "gap", "fig7", "fig8"):
        for ext in ("png", "svg"):
            f = os.path.join(figs, f"{stem}.{ext}")
            if not os.path.isfile(f) or os.path.getsize(f) < 1000:
                fail(f"figure {f}")


def kill(a):
    work = os.path.join(a.work_dir, "kill")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    # Time-limited jobs of 0.3 s: the kill lands while jobs are running.
    s = suite(a.source_dir, ["rrt", "rrtstar"], 3, [0.1, 0.3])
    s["scenarios"][0] = {"file": s["scenarios"][0], "c_ref": 10.57}
    with open(os.path.join(work, "suite.json"), "w") as f:
        json.dump(s, f)
    out = os.path.join(work, "out")
    cmd = [a.carrt, "bench", os.path.join(work, "suite.json"), "--out", out, "--jobs", "1", "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = os.path.join(out, "journal.jsonl")
    deadline = time.time() + 60
    while time.time() < deadline:
        if os.path.exists(journal) and open(journal).read().count("\n") >= 3:  # header + 2 jobs
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = open(journal).read().count("\n") - 1
    if not 2 <= before < 12:
        fail(f"{before} jobs in the journal at the kill")
    if os.path.exists(os.path.join(out, "rows.csv")):
        fail("outputs written by a killed sweep")
    p = subprocess.run(cmd + ["--resume"], capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"--resume exited {p.returncode}: {p.stderr}")
    if f"resuming: {before} of 12 jobs" not in p.stderr:
        fail(f"resume message: {p.stderr}")
    lines = open(journal).read().splitlines()
    keys = [json.dumps(json.loads(line)["key"], sort_keys=True) for line in lines[1:]]
    if len(keys) != 12 or len(set(keys)) != 12:
        fail(f"{len(keys)} job lines, {len(set(keys))} distinct")
    with open(os.path.join(out, "rows.csv"), newline="") as f:
        if len(list(csv.DictReader(f))) != 12 * 2:
            fail("rows.csv incomplete")
    print(f"killed after {before} jobs; --resume ran {12 - before}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["quick-like", "kill"])
    ap.add_argument("--carrt", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work-dir", required=True)
    a = ap.parse_args()
    a.source_dir = os.path.abspath(a.source_dir)
    a.carrt = os.path.abspath(a.carrt)
    {"quick-like": quick_like, "kill": kill}[a.case](a)
    print("PASS")


if __name__ == "__main__":
    main()
