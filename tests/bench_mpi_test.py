#!/usr/bin/env python3
"""CTest cases for `carrt bench --mpi` (docs/cluster.md), one case per CTest entry.

    bench_mpi_test.py CASE --carrt CARRT --mpiexec MPIEXEC --source-dir SRC --work-dir DIR

`single` (the fixture) runs a tiny sweep (2 scenarios x 3 planners x 4 seeds,
3 000 iterations per job, deadlines far beyond the job time so that every row is
the final state) in one process; the other cases run the same sweep under
MPIEXEC and compare their outputs with it, leaving out the fields that are wall
times or name the host and start time (RUN_DEPENDENT below).
"""

import argparse
import csv
import io
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

CASES = ("single", "np2", "np1", "master_only", "stop_resume", "kill_resume", "kill_launcher",
         "dead_rank", "lost_rank", "no_flag")

# Run-dependent fields: wall-clock times (rows.csv time, traces.csv t, the
# summary's median times to first solution / 5 % / 1 %, rows.json times, the
# OMPL logs' time columns and "seconds spent") and the journal header's host and
# start time in the OMPL logs. Everything else must match byte for byte.
CSV_DROP = {
    "rows.csv": {"time"},
    "traces.csv": {"t"},
    "summary.csv": {"t_first_median", "t_5pct_median", "t_1pct_median"},
}

# Generous bound on one sweep of the tiny suite (it takes one or two seconds).
SWEEP_TIMEOUT_S = 120


class Failed(Exception):
    pass


def suite(src):
    return {
        "name": "mpi-tiny",
        "scenarios": [
            {"file": os.path.join(src, "scenarios", "shared", "p1o-s2.json"), "c_ref": 10.0},
            {"file": os.path.join(src, "scenarios", "toy-valley.json"), "c_ref": 1.0},
        ],
        "planners": ["rrt", "rrtstar", "carrt-w"],
        "seeds": 4,
        "deadlines": [500, 1000],
        # Enough work per job (~50 ms) that a kill after the first journal line
        # lands before the last: at 300 iterations the faster kernels of
        # 2026-12-13 let the whole sweep finish first, three attempts in a row.
        "max_iterations": 3000,
    }


N_JOBS = 2 * 3 * 4


def mpi_env():
    env = dict(os.environ)
    # Open MPI refuses to start as root without these (CI containers run as root).
    env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
    env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    # A plain TCP / shared-memory set-up: no probing of InfiniBand or other fabrics.
    env.setdefault("OMPI_MCA_btl", "self,vader,tcp")
    env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
    return env


def bench_args(a, out, extra=()):
    return [a.carrt, "bench", os.path.join(a.work_dir, "suite.json"), "--out", out, "--jobs", "1",
            "--no-progress"] + list(extra)


def mpirun(a, n, args):
    return [a.mpiexec, "-n", str(n), "--oversubscribe"] + args


def run(cmd, env=None, expect=0):
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=SWEEP_TIMEOUT_S)
    if expect is not None and p.returncode != expect:
        raise Failed("%s: exit code %d, expected %d\nstdout:\n%s\nstderr:\n%s" %
                     (" ".join(cmd), p.returncode, expect, p.stdout, p.stderr))
    return p


def journal_keys(out):
    """Keys of the complete job lines of a journal, in file order (a torn last line is skipped)."""
    path = os.path.join(out, "journal.jsonl")
    if not os.path.exists(path):
        return []
    with open(path, "rb") as f:
        data = f.read()
    lines = data.split(b"\n")[:-1]  # the part after the last newline is torn or empty
    keys = []
    for line in lines[1:]:
        k = json.loads(line)["key"]
        keys.append((k["scenario"], k["planner"], k["seed"]))
    return keys


def drop_columns(text, drop):
    rows = list(csv.reader(io.StringIO(text)))
    keep = [i for i, name in enumerate(rows[0]) if name not in drop]
    if len(keep) != len(rows[0]) - len(drop):
        raise Failed("columns %s not all in the header %s" % (sorted(drop), rows[0]))
    return "\n".join(",".join(r[i] for i in keep) for r in rows)


def strip_rows_json(doc):
    for r in doc["rows"]:
        del r["time"]
    for run_ in doc["runs"]:
        for r in run_["rows"]:
            del r["time"]
        for e in run_["trace"]:
            e[0] = None
        del run_["final"]["time_s"]
    return json.dumps(doc, sort_keys=True, indent=1)


def strip_ompl(text):
    out = []
    for line in text.split("\n"):
        if line.startswith(("Running on ", "Starting at ")) or line.endswith(" seconds spent to collect the data"):
            continue
        if re.fullmatch(r"([^;]+; ){9}", line):  # one run: the 9th value is its time
            line = "; ".join(line.split("; ")[:8])
        elif ",;" in line:  # progress: cost,iterations,time,; per point
            line = ";".join(",".join(p.split(",")[:2]) for p in line.split(",;") if p)
        out.append(line)
    return "\n".join(out)


def comparable(out):
    """The output files of a finished sweep with the run-dependent fields removed."""
    files = {}
    for name, drop in CSV_DROP.items():
        with open(os.path.join(out, name)) as f:
            files[name] = drop_columns(f.read(), drop)
    with open(os.path.join(out, "rows.json")) as f:
        files["rows.json"] = strip_rows_json(json.load(f))
    ompl = os.path.join(out, "ompl")
    for name in sorted(os.listdir(ompl)):
        with open(os.path.join(ompl, name)) as f:
            files["ompl/" + name] = strip_ompl(f.read())
    return files


def same_as_single(a, out):
    ref = comparable(os.path.join(a.work_dir, "single"))
    got = comparable(out)
    if sorted(ref) != sorted(got):
        raise Failed("%s holds %s, the single-process run %s" % (out, sorted(got), sorted(ref)))
    for name in ref:
        if ref[name] != got[name]:
            raise Failed("%s/%s differs from the single-process run's (run-dependent fields excluded)" % (out, name))
    keys = journal_keys(out)
    if len(keys) != N_JOBS or len(set(keys)) != N_JOBS:
        raise Failed("%s/journal.jsonl: %d job lines, %d distinct; expected %d" %
                     (out, len(keys), len(set(keys)), N_JOBS))
    if not os.path.exists(os.path.join(out, "summary.md")):
        raise Failed("%s/summary.md was not written" % out)


def fresh(a, name):
    out = os.path.join(a.work_dir, name)
    shutil.rmtree(out, ignore_errors=True)
    return out


def session_pids(sid):
    pids = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % d) as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid:  # field 6 of stat: the session id
            pids.append(int(d))
    return pids


def wait_for_lines(out, k, proc):
    """Polls the journal until it holds k job lines; fails if the sweep ends first."""
    deadline = time.monotonic() + SWEEP_TIMEOUT_S
    while time.monotonic() < deadline:
        n = len(journal_keys(out))
        if n >= k:
            return n
        if proc.poll() is not None:
            raise Failed("the sweep ended (exit code %d) with %d job lines, before the kill at %d" %
                         (proc.returncode, n, k))
        time.sleep(0.002)
    raise Failed("no %d journal lines within %d s" % (k, SWEEP_TIMEOUT_S))


def kill_and_resume(a, name, kill_all):
    # The kill races the sweep's last jobs: on a loaded machine the sweep can finish
    # between the first journal line and the kill. Then nothing was interrupted and
    # the attempt says nothing about --resume, so it is repeated (at most 10 times;
    # with two CPU hogs beside it, 11 of 12 runs of three attempts won the race).
    for attempt in range(10):
        if kill_once(a, name, kill_all, last=attempt == 9):
            return


def kill_once(a, name, kill_all, last):
    out = fresh(a, name)
    # Own session: Open MPI puts every rank in a process group of its own, so the
    # session is what holds mpirun and its ranks together.
    proc = subprocess.Popen(mpirun(a, 2, bench_args(a, out, ["--mpi"])), env=mpi_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    try:
        wait_for_lines(out, 1, proc)  # as early as possible: the kill must land before the last line
        if kill_all:  # the whole allocation goes at once (node loss, pre-emption)
            for pid in session_pids(proc.pid):
                os.kill(pid, signal.SIGKILL)
        else:  # only the launcher: the ranks must notice and stop writing
            os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=SWEEP_TIMEOUT_S)
        deadline = time.monotonic() + 30
        while session_pids(proc.pid) and time.monotonic() < deadline:
            time.sleep(0.05)
        left = session_pids(proc.pid)
        if left:
            for pid in left:
                os.kill(pid, signal.SIGKILL)
            raise Failed("ranks %s were still running 30 s after mpirun was killed" % left)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()
    before = journal_keys(out)
    if len(before) == N_JOBS and not last:
        print("%s: the sweep finished before the kill landed; again" % name)
        return False
    if not 1 <= len(before) < N_JOBS:
        raise Failed("after the kill the journal holds %d job lines; expected 1 .. %d" % (len(before), N_JOBS - 1))
    if os.path.exists(os.path.join(out, "rows.csv")):
        raise Failed("a killed sweep wrote rows.csv")
    print("%s: killed with %d of %d jobs journalled" % (name, len(before), N_JOBS))
    p = run(mpirun(a, 2, bench_args(a, out, ["--mpi", "--resume"])), env=mpi_env())
    if "resuming: %d of %d" % (len(before), N_JOBS) not in p.stderr:
        raise Failed("resume did not report %d of %d jobs done:\n%s" % (len(before), N_JOBS, p.stderr))
    after = journal_keys(out)
    if after[:len(before)] != before:
        raise Failed("resume changed the finished lines of the journal")
    same_as_single(a, out)
    return True


def case(a):
    if a.case == "single":
        with open(os.path.join(a.work_dir, "suite.json"), "w") as f:
            json.dump(suite(a.source_dir), f, indent=1)
        run(bench_args(a, fresh(a, "single")))
        if len(journal_keys(os.path.join(a.work_dir, "single"))) != N_JOBS:
            raise Failed("the single-process sweep did not journal %d jobs" % N_JOBS)
    elif a.case in ("np2", "np1"):
        n = 2 if a.case == "np2" else 1
        out = fresh(a, a.case)
        p = run(mpirun(a, n, bench_args(a, out, ["--mpi"])), env=mpi_env())
        if "on %d MPI ranks" % n not in p.stdout:
            raise Failed("no 'on %d MPI ranks' in the output:\n%s" % (n, p.stdout))
        same_as_single(a, out)
    elif a.case == "master_only":
        # Rank 0 only hands out and journals; all jobs cross the wire to rank 1.
        out = fresh(a, "master_only")
        run(mpirun(a, 2, bench_args(a, out, ["--mpi", "--mpi-master-jobs", "0"])), env=mpi_env())
        same_as_single(a, out)
    elif a.case == "stop_resume":
        out = fresh(a, "stop_resume")
        p = run(mpirun(a, 2, bench_args(a, out, ["--mpi", "--stop-after", "5"])), env=mpi_env(), expect=3)
        if len(journal_keys(out)) != 5:
            raise Failed("--stop-after 5 left %d job lines:\n%s" % (len(journal_keys(out)), p.stderr))
        # The rest on one process without MPI: the journal does not care who wrote it.
        run(bench_args(a, out, ["--resume"]))
        same_as_single(a, out)
    elif a.case == "kill_resume":
        kill_and_resume(a, "kill_resume", kill_all=True)
    elif a.case == "kill_launcher":
        kill_and_resume(a, "kill_launcher", kill_all=False)
    elif a.case in ("dead_rank", "lost_rank"):
        out = fresh(a, a.case)
        if a.case == "dead_rank":  # rank 1 _exit()s when handed a job after its first result
            extra, want = ["--mpi-test-fail", "exit"], "terminated by SIGTERM (an MPI rank died"
        else:  # rank 1 stops answering; the master gives up after --mpi-timeout
            extra, want = ["--mpi-test-fail", "hang", "--mpi-timeout", "2"], "rank 1 holds job"
        t0 = time.monotonic()
        p = run(mpirun(a, 2, bench_args(a, out, ["--mpi"] + extra)), env=mpi_env(), expect=None)
        took = time.monotonic() - t0
        if p.returncode == 0:
            raise Failed("a sweep with a dead rank exited 0:\n%s" % p.stderr)
        if want not in p.stderr or "--resume" not in p.stderr:
            raise Failed("no message %r (with --resume) on stderr:\n%s" % (want, p.stderr))
        if a.case == "lost_rank" and p.returncode != 4:
            raise Failed("a lost rank gave exit code %d, expected 4" % p.returncode)
        before = journal_keys(out)
        if not 1 <= len(before) < N_JOBS:
            raise Failed("the journal holds %d job lines; expected 1 .. %d" % (len(before), N_JOBS - 1))
        print("%s: exit code %d after %.1f s with %d jobs journalled" % (a.case, p.returncode, took, len(before)))
        run(mpirun(a, 2, bench_args(a, out, ["--mpi", "--resume"])), env=mpi_env())
        same_as_single(a, out)
    elif a.case == "no_flag":
        # Under mpirun without --mpi every rank would run the whole sweep: refused.
        p = run(mpirun(a, 2, bench_args(a, fresh(a, "no_flag"))), env=mpi_env(), expect=None)
        if p.returncode != 2 or "without --mpi" not in p.stderr:
            raise Failed("expected exit code 2 and 'without --mpi', got %d:\n%s" % (p.returncode, p.stderr))
        if os.path.exists(os.path.join(a.work_dir, "no_flag", "journal.jsonl")):
            raise Failed("the refused run wrote a journal")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=CASES)
    ap.add_argument("--carrt", required=True)
    ap.add_argument("--mpiexec", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work-dir", required=True)
    a = ap.parse_args()
    os.makedirs(a.work_dir, exist_ok=True)
    try:
        case(a)
    except (Failed, subprocess.TimeoutExpired) as e:
        print("FAILED: %s" % e, file=sys.stderr)
        return 1
    print("ok: %s" % a.case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
