#!/usr/bin/env python3
"""Draws a carrt plan on a Nao arm scenario (docs/arm.md), as in Fig. 17 of the paper:
joint angles, joint torques and power over time along the path, and a 3-D view of
the hand trajectory with the obstacle boxes and the robot's body.

    python3 tools/render.py ARM_SCENARIO.json RESULT.json --out arm.png   (render.py calls this)

Time is the path parameter at a constant joint-space speed of JOINT_SPEED rad/s
(the energy models are quasi-static, so the speed only scales the time axis);
the path is sampled every SAMPLE_STEP rad. Power is sum_j |tau_j dq_j/dt| for the
"abs" energy model and max(0, dV/dt) for "mw" (per moving arm, then summed).
Inputs are validated before drawing: a result for another scenario, path points
with the wrong number of joint angles, a missing "path" or a path that does not
start at the start is rejected (exit status 2). --tree is accepted and ignored
(joint-space trees are not drawn).
"""

import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import nao_arm  # noqa: E402
from render_io import InputProblem, is_number, read_json  # noqa: E402

JOINT_SPEED = 0.5   # rad/s along the joint-space path
SAMPLE_STEP = 0.02  # rad between plotted samples
DPI = 100
DEFAULT_SIZE = (1000, 800)
COLOURS = ("tab:red", "tab:green", "tab:blue", "tab:orange", "tab:purple")


def load(scenario_path, result_path):
    s = read_json(scenario_path, "scenario")
    arms = s["space"]["arms"]
    dim = 5 * len(arms)
    boxes = [(o["min"], o["max"]) for o in s.get("obstacles", [])]
    fixed = [(f["arm"], f["q"]) for f in s["space"].get("fixed_arms", [])]
    r = read_json(result_path, "result")
    prefix = "result file '%s'" % result_path
    if not isinstance(r, dict):
        raise InputProblem("%s: must be a JSON object" % prefix)
    name = s.get("name", "unnamed")
    if r.get("scenario") != name:
        raise InputProblem("%s: field 'scenario': %s does not match the scenario file's name %s"
                           % (prefix, json.dumps(r.get("scenario")), json.dumps(name)))
    if "path" not in r:
        raise InputProblem("%s: field 'path': missing" % prefix)
    path = r["path"]
    if not isinstance(path, list):
        raise InputProblem("%s: field 'path': must be an array of joint vectors" % prefix)
    for i, q in enumerate(path):
        if not isinstance(q, list) or len(q) != dim or not all(is_number(v) for v in q):
            got = "%d values" % len(q) if isinstance(q, list) else type(q).__name__
            raise InputProblem("%s: field 'path[%d]': must be %d joint angles (%s), got %s"
                               % (prefix, i, dim, " + ".join(arms), got))
    solved = r.get("solved", bool(path))
    if solved and not path:
        raise InputProblem("%s: field 'path': is empty although the result is solved" % prefix)
    if path and math.dist(path[0], s["start"]) > 1e-6:
        raise InputProblem("%s: the path does not start at the scenario's start" % prefix)
    return s, arms, boxes, fixed, r, path


def samples(path):
    """(time, joint vector) along the path every SAMPLE_STEP rad."""
    out = [(0.0, list(path[0]))] if path else []
    t = 0.0
    for a, b in zip(path, path[1:]):
        length = math.dist(a, b)
        n = max(1, math.ceil(length / SAMPLE_STEP))
        for k in range(1, n + 1):
            out.append((t + length * k / n / JOINT_SPEED, [x + (y - x) * k / n for x, y in zip(a, b)]))
        t += length / JOINT_SPEED
    return out


def box_faces(lo, hi):
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0), (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    idx = ((0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 3, 7, 4))
    return [[v[i] for i in f] for f in idx]


def draw(s, arms, boxes, fixed, r, path, out, title, width, height):
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    model = s.get("cost", {}).get("model", "abs")
    pts = samples(path)
    times = [t for t, _ in pts]
    fig = plt.figure(figsize=(width / DPI, height / DPI), dpi=DPI)
    head = title if title is not None else "%s, %s" % (s.get("name", "unnamed"), r.get("planner", "?"))
    cost = r.get("cost")
    fig.suptitle("%s: %s" % (head, "energy %.4g J" % cost if is_number(cost) else "no solution"))
    ax_q = fig.add_subplot(3, 2, 1)
    ax_t = fig.add_subplot(3, 2, 3, sharex=ax_q)
    ax_p = fig.add_subplot(3, 2, 5, sharex=ax_q)
    ax_3d = fig.add_subplot(1, 2, 2, projection="3d")
    power = [0.0] * len(pts)
    for a, side in enumerate(arms):
        style = "-" if a == 0 else "--"
        prefix = "R" if side == "right" else "L"
        qs = [q[5 * a:5 * a + 5] for _, q in pts]
        taus = [nao_arm.torques(side, q) for q in qs]
        for j in range(5):
            label = prefix + nao_arm.JOINTS[j]
            ax_q.plot(times, [q[j] for q in qs], style, color=COLOURS[j], label=label)
            ax_t.plot(times, [t[j] for t in taus], style, color=COLOURS[j], label=label)
        for k in range(1, len(pts)):
            dt = times[k] - times[k - 1]
            if dt <= 0:
                continue
            if model == "mw":
                dv = nao_arm.potential(side, qs[k]) - nao_arm.potential(side, qs[k - 1])
                power[k] += max(0.0, dv / dt)
            else:
                power[k] += sum(abs(0.5 * (taus[k][j] + taus[k - 1][j]) * (qs[k][j] - qs[k - 1][j]) / dt)
                                for j in range(5))
        tips = [nao_arm.fk(side, q)[3] for q in qs]
        if tips:
            ax_3d.plot([p[0] for p in tips], [p[1] for p in tips], [p[2] for p in tips], color="red", lw=2,
                       label="%s hand" % side if a == 0 or len(arms) > 1 else None)
            for q, colour in ((qs[0], "0.4"), (qs[-1], "black")):
                o, _, _, tip = nao_arm.fk(side, q)
                chain = [o[0], o[2], tip]
                ax_3d.plot([p[0] for p in chain], [p[1] for p in chain], [p[2] for p in chain], color=colour, lw=3)
    for side, q in fixed:
        o, _, _, tip = nao_arm.fk(side, q)
        chain = [o[0], o[2], tip]
        ax_3d.plot([p[0] for p in chain], [p[1] for p in chain], [p[2] for p in chain], color="0.6", lw=3, ls=":")
    ax_p.plot(times[1:], power[1:], color="black")  # power of the step ending at each sample
    ax_q.set_ylabel("joint angle [rad]")
    ax_t.set_ylabel("torque [N m]")
    ax_p.set_ylabel("power [W]")
    ax_p.set_xlabel("time [s] at %g rad/s" % JOINT_SPEED)
    ax_q.legend(fontsize=6, ncol=2, loc="best")
    body = [(nao_arm.TORSO_BOX, "0.8"), (nao_arm.LEGS_BOX, "0.8")] + [(b, "tab:brown") for b in boxes]
    for (lo, hi), colour in body:
        ax_3d.add_collection3d(Poly3DCollection(box_faces(lo, hi), facecolor=colour, edgecolor="k", alpha=0.25,
                                                linewidths=0.3))
    c, rad = nao_arm.HEAD_SPHERE
    u = [i * math.pi / 8 for i in range(17)]
    for lat in (-0.5, 0.0, 0.5):
        ax_3d.plot([c[0] + rad * math.cos(lat) * math.cos(t) for t in u],
                   [c[1] + rad * math.cos(lat) * math.sin(t) for t in u], [c[2] + rad * math.sin(lat)] * len(u),
                   color="0.6", lw=0.5)
    ax_3d.set_xlim(-0.15, 0.35)
    ax_3d.set_ylim(-0.35, 0.35)
    ax_3d.set_zlim(-0.3, 0.3)
    ax_3d.set_xlabel("x [m]")
    ax_3d.set_ylabel("y [m]")
    ax_3d.set_zlabel("z [m]")
    ax_3d.set_title("hand trajectory (grey: start pose, black: end pose)", fontsize=8)
    fig.subplots_adjust(left=0.08, right=0.98, top=0.92, bottom=0.07, hspace=0.3, wspace=0.15)
    fmt = "svg" if out.lower().endswith(".svg") else "png"
    try:
        fig.savefig(out, format=fmt, dpi=DPI)
    except OSError as e:
        raise InputProblem("--out: cannot write '%s' (%s)" % (out, e.strerror or e))
    plt.close(fig)
    print("wrote %s (%dx%d px): %s, %d path points" % (out, width, height, head, len(path)))


def main(args, import_plotting, fail):
    """args: the parsed arguments of render.py. import_plotting and fail come from render.py."""
    try:
        if os.path.splitext(args.out)[1].lower() not in (".png", ".svg"):
            raise InputProblem("--out: '%s' must end in .png or .svg" % args.out)
        width = args.width if args.width is not None else DEFAULT_SIZE[0]
        height = args.height if args.height is not None else DEFAULT_SIZE[1]
        if not 400 <= width <= 10000 or not 300 <= height <= 10000:
            raise InputProblem("--width must be in [400, 10000] and --height in [300, 10000] pixels")
        loaded = load(args.scenario, args.result)
        import_plotting()
        draw(*loaded, args.out, args.title, width, height)
    except InputProblem as e:
        fail(2, str(e))
    return 0
