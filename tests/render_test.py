#!/usr/bin/env python3
"""CTest cases for tools/render.py and `carrt render` (one case per CTest entry).

    render_test.py CASE --carrt CARRT --render RENDER_PY --source-dir SRC --work-dir DIR

`plan` (the fixture) plans on scenarios/p1o-s2.json with --iterations 500 and
--dump-tree into DIR; the other cases render from those files with the Python
running this script (which must have matplotlib), and `carrt render` is run with
CARRT_PYTHON set to it.
"""

import argparse
import copy
import json
import os
import struct
import subprocess
import sys

SCENARIO = "scenarios/p1o-s2.json"
# Default picture: 900 px wide; height = (900 - 70 - 105) * aspect + 70 + 95 for a
# square map (render.py's margins).
DEFAULT_SIZE = (900, 890)


CASES = ("plan", "png", "png_custom_size", "svg", "unsolved", "other_scenario", "path_3d",
         "missing_path", "malformed", "cli", "arm_png", "arm_wrong_dimension", "arm_missing_path")
# Arm pictures (tools/render_arm.py): a dual-arm plan, 1000 x 800 px by default.
ARM_SCENARIO = "scenarios/p3-s2-2arm.json"
ARM_SIZE = (1000, 800)


class Failed(Exception):
    pass


def png_size(path):
    if not os.path.isfile(path):
        raise Failed("%s was not written" % path)
    with open(path, "rb") as f:
        head = f.read(24)
    if os.path.getsize(path) == 0:
        raise Failed("%s is empty" % path)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise Failed("%s is not a PNG file (header %r)" % (path, head[:16]))
    return struct.unpack(">II", head[16:24])


def run(cmd, env=None):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    print("$ %s\n-> %d\n%s%s" % (" ".join(cmd), p.returncode, p.stdout, p.stderr))
    return p


class Case:
    def __init__(self, a):
        self.a = a
        self.scenario = os.path.join(a.source_dir, SCENARIO)
        self.result = os.path.join(a.work_dir, "p1o-s2-result.json")
        self.tree = os.path.join(a.work_dir, "p1o-s2-tree.json")
        self.arm_scenario = os.path.join(a.source_dir, ARM_SCENARIO)
        self.arm_result = os.path.join(a.work_dir, "p3-s2-2arm-result.json")

    def out(self, name):
        """A fresh output path; names are distinct per case, as CTest may run cases in parallel."""
        path = os.path.join(self.a.work_dir, name)
        if os.path.exists(path):
            os.remove(path)
        return path

    def render(self, result, out, *extra):
        return run([sys.executable, self.a.render, self.scenario, result, "--out", out] + list(extra))

    def expect_ok(self, p):
        if p.returncode != 0:
            raise Failed("expected exit 0, got %d" % p.returncode)

    def expect_rejected(self, p, *words):
        if p.returncode != 2:
            raise Failed("expected exit 2, got %d" % p.returncode)
        message = p.stderr.strip()
        if not message:
            raise Failed("exit 2 without a message on stderr")
        for w in words:
            if w not in message:
                raise Failed("message %r does not mention %r" % (message, w))

    def modified_result(self, name, change):
        with open(self.result, encoding="utf-8") as f:
            r = json.load(f)
        r = copy.deepcopy(r)
        change(r)
        path = os.path.join(self.a.work_dir, name)
        with open(path, "w", encoding="utf-8") as f:
            json.dump(r, f)
        return path

    # ---- cases ----
    def plan(self):
        os.makedirs(self.a.work_dir, exist_ok=True)
        p = run([self.a.carrt, "plan", self.scenario, "--planner", "carrt-w", "--iterations", "500",
                 "--time", "100", "--seed", "1", "--quiet", "--out", self.result, "--dump-tree", self.tree])
        self.expect_ok(p)
        with open(self.result, encoding="utf-8") as f:
            if not json.load(f)["solved"]:
                raise Failed("500 iterations on %s found no path" % SCENARIO)
        p = run([self.a.carrt, "plan", self.arm_scenario, "--planner", "rrtstar", "--iterations", "1000",
                 "--time", "100", "--seed", "1", "--threads", "1", "--quiet", "--out", self.arm_result])
        self.expect_ok(p)
        with open(self.arm_result, encoding="utf-8") as f:
            if not json.load(f)["solved"]:
                raise Failed("1000 iterations on %s found no path" % ARM_SCENARIO)

    def png(self):
        out = self.out("plan.png")
        p = self.render(self.result, out, "--tree", self.tree)
        self.expect_ok(p)
        size = png_size(out)
        if size != DEFAULT_SIZE:
            raise Failed("%s is %dx%d pixels, expected %dx%d" % ((out,) + size + DEFAULT_SIZE))

    def png_custom_size(self):
        out = self.out("plan-640x480.png")
        p = self.render(self.result, out, "--width", "640", "--height", "480", "--title", "small")
        self.expect_ok(p)
        if png_size(out) != (640, 480):
            raise Failed("%s is %dx%d pixels, expected 640x480" % ((out,) + png_size(out)))

    def svg(self):
        out = self.out("plan.svg")
        self.expect_ok(self.render(self.result, out, "--tree", self.tree))
        with open(out, encoding="utf-8") as f:
            text = f.read()
        if "<svg" not in text:
            raise Failed("%s is not an SVG file" % out)

    def unsolved(self):
        def unsolve(r):
            r.update(solved=False, cost=None, path=[], trace=[])
        bad = self.modified_result("unsolved.json", unsolve)
        out = self.out("unsolved.png")
        p = self.render(bad, out, "--tree", self.tree)
        self.expect_ok(p)
        png_size(out)
        if "no solution" not in p.stdout:
            raise Failed("the title of an unsolved result does not say 'no solution': %r" % p.stdout)

    def other_scenario(self):
        bad = self.modified_result("other-scenario.json", lambda r: r.update(scenario="p1-s1"))
        self.expect_rejected(self.render(bad, self.out("other-scenario.png")), "p1-s1", "p1o-s2")

    def path_3d(self):
        bad = self.modified_result("path-3d.json", lambda r: r.update(path=[p + [0.0] for p in r["path"]]))
        self.expect_rejected(self.render(bad, self.out("path-3d.png")), "path[0]", "2 finite numbers")

    def missing_path(self):
        bad = self.modified_result("no-path.json", lambda r: r.pop("path"))
        self.expect_rejected(self.render(bad, self.out("no-path.png")), "'path'", "missing")

    def malformed(self):
        broken = os.path.join(self.a.work_dir, "broken.json")
        with open(broken, "w", encoding="utf-8") as f:
            f.write('{"scenario": "p1o-s2", "path": [')
        self.expect_rejected(self.render(broken, self.out("malformed.png")), "malformed JSON")
        self.expect_rejected(self.render(os.path.join(self.a.work_dir, "absent.json"), self.out("malformed.png")),
                             "cannot be read")
        self.expect_rejected(self.render(self.result, self.out("malformed.png"), "--tree", self.result), "tree file")
        self.expect_rejected(self.render(self.result, self.out("malformed.gif")), ".png or .svg")

    def cli(self):
        env = dict(os.environ, CARRT_PYTHON=sys.executable)
        out = self.out("cli.png")
        p = run([self.a.carrt, "render", self.scenario, self.result, "--out", out, "--tree", self.tree,
                 "--title", "carrt render"], env=env)
        self.expect_ok(p)
        if png_size(out) != DEFAULT_SIZE:
            raise Failed("carrt render wrote %dx%d pixels" % png_size(out))
        bad = self.modified_result("cli-other-scenario.json", lambda r: r.update(scenario="elsewhere"))
        self.expect_rejected(run([self.a.carrt, "render", self.scenario, bad, "--out", self.out("cli-bad.png")],
                                 env=env), "elsewhere")
        self.expect_rejected(run([self.a.carrt, "render", self.scenario, self.result], env=env), "--out")

    def modified_arm_result(self, name, change):
        with open(self.arm_result, encoding="utf-8") as f:
            r = json.load(f)
        change(r)
        path = os.path.join(self.a.work_dir, name)
        with open(path, "w", encoding="utf-8") as f:
            json.dump(r, f)
        return path

    def render_arm(self, result, out, *extra):
        return run([sys.executable, self.a.render, self.arm_scenario, result, "--out", out] + list(extra))

    def arm_png(self):
        out = self.out("arm.png")
        p = self.render_arm(self.arm_result, out)
        self.expect_ok(p)
        if png_size(out) != ARM_SIZE:
            raise Failed("%s is %dx%d pixels, expected %dx%d" % ((out,) + png_size(out) + ARM_SIZE))
        if os.path.getsize(out) < 20000:
            raise Failed("%s is suspiciously small (%d bytes)" % (out, os.path.getsize(out)))
        env = dict(os.environ, CARRT_PYTHON=sys.executable)
        out = self.out("arm-cli.png")
        self.expect_ok(run([self.a.carrt, "render", self.arm_scenario, self.arm_result, "--out", out,
                            "--width", "800", "--height", "600"], env=env))
        if png_size(out) != (800, 600):
            raise Failed("carrt render wrote %dx%d pixels, expected 800x600" % png_size(out))

    def arm_wrong_dimension(self):
        bad = self.modified_arm_result("arm-5d.json", lambda r: r.update(path=[q[:5] for q in r["path"]]))
        self.expect_rejected(self.render_arm(bad, self.out("arm-5d.png")), "path[0]", "10 joint angles")
        # A plane result drawn on an arm scenario: other name, and 2-D points.
        self.expect_rejected(self.render_arm(self.result, self.out("arm-plane.png")), "p1o-s2", "p3-s2-2arm")

    def arm_missing_path(self):
        bad = self.modified_arm_result("arm-no-path.json", lambda r: r.pop("path"))
        self.expect_rejected(self.render_arm(bad, self.out("arm-no-path.png")), "'path'", "missing")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--carrt", required=True)
    ap.add_argument("--render", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work-dir", required=True)
    a = ap.parse_args()
    c = Case(a)
    name = a.case.replace("-", "_")
    if name not in CASES:
        print("unknown case %r (expected one of %s)" % (a.case, ", ".join(CASES)), file=sys.stderr)
        return 2
    try:
        getattr(c, name)()
    except Failed as e:
        print("FAIL (%s): %s" % (a.case, e), file=sys.stderr)
        return 1
    print("OK (%s)" % a.case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
