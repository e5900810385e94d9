#!/usr/bin/env python3
"""Draws a carrt plan: the map, the obstacles, start, goal, the best path and,
optionally, both trees (T solid, T_e-only edges dashed, as in Fig. 3 of the paper).

    python3 tools/render.py SCENARIO.json RESULT.json --out plan.png
                            [--tree tree.json] [--title TEXT] [--width PX] [--height PX]

RESULT.json is the file of `carrt plan --out`, tree.json that of
`carrt plan --dump-tree` (both from the same run). The output format follows the
extension of --out: .png (Agg, --width x --height pixels) or .svg. The map is
read from the scenario's CSV grid (resolved relative to the scenario file) and
drawn over the map bounds: a grey colormap for an `integral` cost map, a terrain
colormap for a `mechanical_work` height map. An unsolved result is drawn
without a path, with "no solution" in the title.

All inputs are validated before anything is drawn (standard library only), so
the checks do not need matplotlib. Exit status:
  0  picture written
  2  bad arguments; an unreadable or malformed file; a result or tree that does
     not belong to the scenario (other scenario name, path points that are not
     2-D, a missing "path", a path that does not start at the start ...); a
     Gaussian-process map ("type": "gp"), whose grid exists only inside the
     engine (write it to a CSV with `carrt gen` instead); an unwritable --out
  3  matplotlib or numpy is missing (Debian: apt-get install python3-matplotlib
     python3-numpy)
Errors are one line on stderr: `render.py: error: <message>`.
"""

import argparse
import importlib
import json
import math
import os
import re
import sys

from render_io import InputProblem, is_number, read_json

PROG = "render.py"
DPI = 100
DEFAULT_WIDTH = 900
# Margins around the map axes, in pixels (title, labels, colour bar); the bottom
# margin is LEGEND_BASE + LEGEND_ROW per row of legend entries.
MARGIN_LEFT, MARGIN_RIGHT, MARGIN_TOP = 70, 105, 70
LEGEND_BASE, LEGEND_ROW, LEGEND_COLUMN = 70, 25, 145


def legend_layout(width, entries):
    """(columns, bottom margin in pixels) of a legend with `entries` items."""
    columns = max(1, min(entries, (width - 20) // LEGEND_COLUMN))
    rows = -(-entries // columns)
    return columns, LEGEND_BASE + LEGEND_ROW * rows


def legend_entries(s, r, tree):
    return 2 + (2 if tree is not None else 0) + (1 if r.path else 0) + (1 if s.boxes or s.circles else 0)


def fail(status, message):
    print("%s: error: %s" % (PROG, message), file=sys.stderr)
    sys.exit(status)


# ---------------------------------------------------------------- reading ----

class Fields:
    """Typed access to one JSON document, with messages naming the file and field."""

    def __init__(self, what, path):
        self.prefix = "%s file '%s'" % (what, path)

    def error(self, where, message):
        return InputProblem("%s: field '%s': %s" % (self.prefix, where or "(top level)", message))

    def obj(self, v, where):
        if not isinstance(v, dict):
            raise self.error(where, "must be a JSON object")
        return v

    def get(self, obj, key, where, default=KeyError):
        if key not in obj:
            if default is KeyError:
                raise self.error(join(where, key), "missing")
            return default
        return obj[key]

    def number(self, v, where):
        if not is_number(v):
            raise self.error(where, "must be a finite number")
        return float(v)

    def vec2(self, v, where):
        if not isinstance(v, list) or len(v) != 2 or not all(is_number(c) for c in v):
            got = "%d values" % len(v) if isinstance(v, list) else type(v).__name__
            raise self.error(where, "must be [x, y] (2 finite numbers), got %s" % got)
        return (float(v[0]), float(v[1]))

    def bounds(self, v, where):
        if not isinstance(v, list) or len(v) != 2:
            raise self.error(where, "must be [[xmin, xmax], [ymin, ymax]]")
        (x0, x1), (y0, y1) = self.vec2(v[0], where + "[0]"), self.vec2(v[1], where + "[1]")
        if not (x0 < x1 and y0 < y1):
            raise self.error(where, "min must be < max")
        return ((x0, x1), (y0, y1))


def join(prefix, key):
    return key if not prefix else prefix + "." + key


class Scenario:
    pass


def load_scenario(path):
    f = Fields("scenario", path)
    j = f.obj(read_json(path, "scenario"), "")
    s = Scenario()
    s.name = f.get(j, "name", "", "unnamed")
    if not isinstance(s.name, str):
        raise f.error("name", "must be a string")
    space = f.obj(f.get(j, "space", ""), "space")
    s.bounds = f.bounds(f.get(space, "bounds", "space"), "space.bounds")
    s.start = f.vec2(f.get(j, "start", ""), "start")
    goal = f.obj(f.get(j, "goal", ""), "goal")
    s.goal_center = f.vec2(f.get(goal, "center", "goal"), "goal.center")
    s.goal_radius = f.number(f.get(goal, "radius", "goal"), "goal.radius")
    if not s.goal_radius > 0:
        raise f.error("goal.radius", "must be > 0")
    s.boxes, s.circles = [], []
    obstacles = f.get(j, "obstacles", "", [])
    if not isinstance(obstacles, list):
        raise f.error("obstacles", "must be an array")
    for i, o in enumerate(obstacles):
        where = "obstacles[%d]" % i
        kind = f.get(f.obj(o, where), "type", where)
        if kind == "box":
            lo = f.vec2(f.get(o, "min", where), where + ".min")
            hi = f.vec2(f.get(o, "max", where), where + ".max")
            if not (lo[0] < hi[0] and lo[1] < hi[1]):
                raise f.error(where, "box min must be < max")
            s.boxes.append((lo, hi))
        elif kind == "circle":
            c = f.vec2(f.get(o, "center", where), where + ".center")
            r = f.number(f.get(o, "radius", where), where + ".radius")
            if not r > 0:
                raise f.error(where + ".radius", "must be > 0")
            s.circles.append((c, r))
        else:
            raise f.error(where + ".type", "unknown obstacle type %r (expected box or circle)" % (kind,))
    cost = f.obj(f.get(j, "cost", ""), "cost")
    s.cost_type = f.get(cost, "type", "cost")
    if s.cost_type not in ("integral", "mechanical_work"):
        raise f.error("cost.type", "unknown cost type %r (expected integral or mechanical_work)"
                      % (s.cost_type,))
    m = f.obj(f.get(cost, "map", "cost"), "cost.map")
    map_type = f.get(m, "type", "cost.map", "file")
    if map_type == "gp":
        raise InputProblem("%s: cannot draw a Gaussian-process map (cost.map.type 'gp'): its grid "
                           "is generated inside the engine; use `carrt gen` to write a CSV map"
                           % f.prefix)
    if map_type != "file":
        raise f.error("cost.map.type", "unknown map type %r (expected file or gp)" % (map_type,))
    s.map_bounds = (f.bounds(m["bounds"], "cost.map.bounds") if "bounds" in m else s.bounds)
    mfile = f.get(m, "file", "cost.map")
    if not isinstance(mfile, str) or not mfile:
        raise f.error("cost.map.file", "must be a non-empty string")
    s.map_file = os.path.join(os.path.dirname(os.path.abspath(path)), mfile)
    return s


NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\Z")


def read_grid_csv(path, nonnegative):
    """Rows of the CSV grid (row 0 is y = ymin), as lists of floats."""
    prefix = "grid file '%s'" % path
    try:
        with open(path, "r", encoding="utf-8") as fh:
            lines = fh.read().splitlines()
    except OSError as e:
        raise InputProblem("%s: cannot be read (%s)" % (prefix, e.strerror or e))
    except UnicodeDecodeError:
        raise InputProblem("%s: not a text file" % prefix)
    rows = []
    for ln, line in enumerate(lines, 1):
        if not line.strip(" \t\r"):
            continue
        row = []
        for col, cell in enumerate(line.rstrip("\r").split(","), 1):
            cell = cell.strip(" \t")
            v = float(cell) if NUMBER.match(cell) else None
            if v is None or not math.isfinite(v):
                raise InputProblem("%s: row %d, column %d: not a finite number (%r)" % (prefix, ln, col, cell))
            if nonnegative and v < 0:
                raise InputProblem("%s: row %d, column %d: cost map holds a negative value (%g)"
                                   % (prefix, ln, col, v))
            row.append(v)
        if rows and len(row) != len(rows[0]):
            raise InputProblem("%s: ragged rows (line %d has %d values, the first row %d)"
                               % (prefix, ln, len(row), len(rows[0])))
        rows.append(row)
    if not rows:
        raise InputProblem("%s: empty" % prefix)
    if len(rows) < 2 or len(rows[0]) < 2:
        raise InputProblem("%s: needs at least 2 rows and 2 columns" % prefix)
    return rows


class Result:
    pass


def load_result(path, s):
    f = Fields("result", path)
    j = f.obj(read_json(path, "result"), "")
    r = Result()
    name = f.get(j, "scenario", "")
    if name != s.name:
        raise InputProblem("%s: field 'scenario': %s does not match the scenario file's name %s"
                           % (f.prefix, json.dumps(name), json.dumps(s.name)))
    raw = f.get(j, "path", "")
    if not isinstance(raw, list):
        raise f.error("path", "must be an array of [x, y] points")
    r.path = [f.vec2(p, "path[%d]" % i) for i, p in enumerate(raw)]
    r.solved = f.get(j, "solved", "", bool(r.path))
    if not isinstance(r.solved, bool):
        raise f.error("solved", "must be true or false")
    if r.solved and not r.path:
        raise f.error("path", "is empty although the result is solved")
    if not r.solved and r.path:
        raise f.error("path", "is not empty although the result is not solved")
    r.cost = f.get(j, "cost", "", None)
    if r.cost is not None:
        r.cost = f.number(r.cost, "cost")
    if r.solved and r.cost is None:
        raise f.error("cost", "missing or null although the result is solved")
    r.planner = f.get(j, "planner", "", "")
    if not isinstance(r.planner, str):
        raise f.error("planner", "must be a string")
    stats = f.get(j, "stats", "", {})
    r.stats = stats if isinstance(stats, dict) else {}
    tol = 1e-6 * max(1.0, extent(s))
    if r.path:
        if dist(r.path[0], s.start) > tol:
            raise InputProblem("%s: the path starts at (%g, %g), not at the scenario's start (%g, %g)"
                               % ((f.prefix,) + r.path[0] + s.start))
        for i, p in enumerate(r.path):
            if not inside(s.bounds, p, tol):
                raise InputProblem("%s: path[%d] = (%g, %g) lies outside the scenario's bounds"
                                   % ((f.prefix, i) + p))
    return r


def load_tree(path, s):
    f = Fields("tree", path)
    j = f.obj(read_json(path, "tree"), "")
    dim = f.get(j, "dim", "")
    if dim != 2 or isinstance(dim, bool):
        raise f.error("dim", "must be 2 (got %s)" % json.dumps(dim))
    verts = f.get(j, "vertices", "")
    parent = f.get(j, "parent", "")
    in_t = f.get(j, "in_T", "")
    for key, v in (("vertices", verts), ("parent", parent), ("in_T", in_t)):
        if not isinstance(v, list):
            raise f.error(key, "must be an array")
    n = len(verts)
    if len(parent) != n or len(in_t) != n:
        raise f.error("", "'vertices', 'parent' and 'in_T' must have the same length (%d, %d, %d)"
                      % (n, len(parent), len(in_t)))
    if n == 0:
        raise f.error("vertices", "is empty (the tree has at least its root)")
    pts = [f.vec2(v, "vertices[%d]" % i) for i, v in enumerate(verts)]
    for i, p in enumerate(parent):
        if isinstance(p, bool) or not isinstance(p, int) or p < -1 or p >= n or p == i:
            raise f.error("parent[%d]" % i, "must be -1 or the index of another vertex (got %s)"
                          % json.dumps(p))
    if parent[0] != -1:
        raise f.error("parent[0]", "the root (vertex 0) must have parent -1")
    for i, t in enumerate(in_t):
        if t not in (0, 1) or isinstance(t, float):
            raise f.error("in_T[%d]" % i, "must be 0 or 1 (got %s)" % json.dumps(t))
    tol = 1e-6 * max(1.0, extent(s))
    if dist(pts[0], s.start) > tol:
        raise InputProblem("%s: the root (%g, %g) is not the scenario's start (%g, %g)"
                           % ((f.prefix,) + pts[0] + s.start))
    for i, p in enumerate(pts):
        if not inside(s.bounds, p, tol):
            raise InputProblem("%s: vertices[%d] = (%g, %g) lies outside the scenario's bounds"
                               % ((f.prefix, i) + p))
    return pts, [int(p) for p in parent], [bool(t) for t in in_t]


def extent(s):
    (x0, x1), (y0, y1) = s.bounds
    return max(x1 - x0, y1 - y0)


def dist(a, b):
    return math.hypot(a[0] - b[0], a[1] - b[1])


def inside(bounds, p, tol):
    (x0, x1), (y0, y1) = bounds
    return x0 - tol <= p[0] <= x1 + tol and y0 - tol <= p[1] <= y1 + tol


# ---------------------------------------------------------------- drawing ----

def import_plotting():
    """numpy and matplotlib (Agg). If this interpreter lacks them (a pyenv or venv
    python3 shadowing Debian's), runs the script again with /usr/bin/python3,
    where python3-matplotlib installs them."""
    try:
        importlib.import_module("numpy")
        matplotlib = importlib.import_module("matplotlib")
    except ImportError as e:
        system = "/usr/bin/python3"
        if (os.environ.get("CARRT_RENDER_REEXEC") != "1" and os.path.exists(system)
                and os.path.realpath(sys.executable) != os.path.realpath(system)):
            os.environ["CARRT_RENDER_REEXEC"] = "1"
            sys.stdout.flush()
            os.execv(system, [system, os.path.abspath(__file__)] + sys.argv[1:])
        fail(3, "%s (%s); install python3-matplotlib and python3-numpy" % (e, sys.executable))
    matplotlib.use("Agg")


def title_lines(s, r, user_title):
    head = user_title if user_title is not None else (
        "%s: %s" % (s.name, r.planner) if r.planner else s.name)
    st = r.stats
    parts = []
    if r.solved:
        parts.append("cost %.6g" % r.cost)
    elif "no solution" not in head:
        parts.append("no solution")
    if is_number(st.get("iterations")):
        parts.append("%d iterations" % st["iterations"])
    if is_number(st.get("vertices_T")) and is_number(st.get("vertices_Te")):
        parts.append("|V| = %d, |V$_e$| = %d" % (st["vertices_T"], st["vertices_Te"]))
    if is_number(st.get("time_s")):
        parts.append("%.3g s" % st["time_s"])
    return head, "  \u00b7  ".join(parts)


def draw(s, grid, r, tree, out, user_title, width, height):
    import_plotting()
    import matplotlib
    import numpy as np
    from matplotlib import patheffects
    from matplotlib.collections import LineCollection
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch, Rectangle
    from mpl_toolkits.axes_grid1 import make_axes_locatable

    (x0, x1), (y0, y1) = s.bounds
    columns, margin_bottom = legend_layout(width, legend_entries(s, r, tree))
    fig = Figure(figsize=(width / DPI, height / DPI), dpi=DPI)
    fig.patch.set_facecolor("white")
    ax = fig.add_axes([MARGIN_LEFT / width, margin_bottom / height,
                       1 - (MARGIN_LEFT + MARGIN_RIGHT) / width,
                       1 - (MARGIN_TOP + margin_bottom) / height])

    # The map: grid values sit at the pixel centres, interpolated bilinearly like the engine.
    values = np.asarray(grid, dtype=float)
    (mx0, mx1), (my0, my1) = s.map_bounds
    hx, hy = (mx1 - mx0) / (values.shape[1] - 1), (my1 - my0) / (values.shape[0] - 1)
    if s.cost_type == "integral":
        # Light = cheap, dark = expensive; stop short of black so the trees stay visible.
        cmap = ListedColormap(matplotlib.colormaps["Greys"](np.linspace(0.02, 0.72, 256)))
        label = "cost C(x, y) per metre"
        t_color, te_color, path_color = "#1f5fbf", "#e66100", "#d7191c"
        obstacle_face, obstacle_edge = "#26324a", "#0b1020"
        goal_face, goal_edge = "#33a02c", "#0d5e0d"
    else:
        cmap = matplotlib.colormaps["terrain"]
        label = "height h(x, y) [m]"
        t_color, te_color, path_color = "#202020", "#8e1c8e", "#e3001b"
        obstacle_face, obstacle_edge = "#4a4a4a", "#101010"
        goal_face, goal_edge = "#ffffff", "#000000"  # green would vanish on the terrain colours
    lo, hi = float(values.min()), float(values.max())
    if hi <= lo:
        hi = lo + 1.0
    im = ax.imshow(values, origin="lower", cmap=cmap, vmin=lo, vmax=hi, interpolation="bilinear",
                   extent=(mx0 - hx / 2, mx1 + hx / 2, my0 - hy / 2, my1 + hy / 2), zorder=0)
    im.set_clip_path(Rectangle((mx0, my0), mx1 - mx0, my1 - my0, transform=ax.transData))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_facecolor("#f4f4f4")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    cax = make_axes_locatable(ax).append_axes("right", size="3.5%", pad=0.12)
    fig.colorbar(im, cax=cax).set_label(label)

    for (lo_, hi_) in s.boxes:
        ax.add_patch(Rectangle(lo_, hi_[0] - lo_[0], hi_[1] - lo_[1], facecolor=obstacle_face,
                               edgecolor=obstacle_edge, linewidth=1.0, zorder=2))
    for (c, rad) in s.circles:
        ax.add_patch(Circle(c, rad, facecolor=obstacle_face, edgecolor=obstacle_edge,
                            linewidth=1.0, zorder=2))

    handles = []
    if tree is not None:
        pts, parent, in_t = tree
        v = np.asarray(pts, dtype=float)
        p = np.asarray(parent)
        child = np.nonzero(p >= 0)[0]
        segs = np.stack([v[p[child]], v[child]], axis=1)
        t_mask = np.asarray(in_t)[child]
        n = len(child)
        # Thinner, lighter lines for bigger trees, so a dense tree does not hide the map.
        scale = math.sqrt(3000.0 / max(n, 1))
        lw = float(min(0.9, max(0.15, 0.9 * scale)))
        alpha = float(min(0.9, max(0.35, 0.9 * scale)))
        # Dash lengths scale with the line width; keep them at 3 pt on, 2 pt off.
        ax.add_collection(LineCollection(segs[~t_mask], colors=te_color, linewidths=max(lw, 0.5),
                                         linestyles=(0, (3.0 / max(lw, 0.5), 2.0 / max(lw, 0.5))),
                                         alpha=max(alpha, 0.7), zorder=3))
        ax.add_collection(LineCollection(segs[t_mask], colors=t_color, linewidths=lw,
                                         alpha=alpha, zorder=4))
        n_t, n_te = int(t_mask.sum()), int((~t_mask).sum())
        handles += [Line2D([], [], color=t_color, lw=1.2, label="T (%d edge%s)" % (n_t, "" if n_t == 1 else "s")),
                    Line2D([], [], color=te_color, lw=1.2, ls=(0, (2.5, 1.7)),
                           label="T$_e$ only (%d edge%s)" % (n_te, "" if n_te == 1 else "s"))]

    if r.path:
        px, py = zip(*r.path)
        ax.plot(px, py, color=path_color, lw=2.8, solid_capstyle="round", solid_joinstyle="round",
                zorder=6, path_effects=[patheffects.Stroke(linewidth=5.0, foreground="white"),
                                        patheffects.Normal()])
        handles.append(Line2D([], [], color=path_color, lw=2.8, label="best path"))

    ax.add_patch(Circle(s.goal_center, s.goal_radius, facecolor=goal_face, alpha=0.4,
                        edgecolor="none", zorder=5))
    ax.add_patch(Circle(s.goal_center, s.goal_radius, facecolor="none", edgecolor=goal_edge,
                        linewidth=2.0, zorder=7))
    ax.plot([s.start[0]], [s.start[1]], marker="o", markersize=11, markerfacecolor="#ffd700",
            markeredgecolor="black", markeredgewidth=1.5, linestyle="none", zorder=8)
    handles += [Line2D([], [], marker="o", markersize=10, markerfacecolor="#ffd700",
                       markeredgecolor="black", linestyle="none", label="start"),
                Patch(facecolor=goal_face, alpha=0.6, edgecolor=goal_edge, label="goal")]
    if s.boxes or s.circles:
        handles.append(Patch(facecolor=obstacle_face, edgecolor=obstacle_edge, label="obstacle"))

    head, details = title_lines(s, r, user_title)
    # Shrink the two title lines on narrow pictures (about 0.47 em per character, 0.6 bold).
    def fit(text, size, em):
        return max(6.0, min(size, (width - 20) * 72.0 / (DPI * em * max(len(text), 1))))
    fig.text(0.5, 1 - 22 / height, head.replace("$", r"\$"), ha="center", va="center",
             fontsize=fit(head, 14, 0.6), weight="bold")
    fig.text(0.5, 1 - 47 / height, details, ha="center", va="center", fontsize=fit(details, 11, 0.47),
             color="#333333")
    fig.legend(handles=handles, loc="lower center", ncol=columns, frameon=False,
               fontsize=10, bbox_to_anchor=(0.5, 6 / height), handlelength=2.4)

    fmt = os.path.splitext(out)[1].lower().lstrip(".")
    try:
        fig.savefig(out, format=fmt, dpi=DPI)
    except OSError as e:
        raise InputProblem("--out: cannot write '%s' (%s)" % (out, e.strerror or e))
    size = "%dx%d px" % (width, height) if fmt == "png" else "%gx%g in" % (width / DPI, height / DPI)
    print("wrote %s (%s): %s; %s" % (out, size, head, details.replace("$_e$", "_e")))


def is_arm_scenario(path):
    """True for a readable scenario whose space.type is "nao_arms"; anything else
    (also an unreadable file) takes the 2-D path, which reports the problem."""
    try:
        with open(path, "r", encoding="utf-8") as f:
            j = json.load(f)
        return isinstance(j, dict) and isinstance(j.get("space"), dict) and j["space"].get("type") == "nao_arms"
    except (OSError, ValueError, UnicodeDecodeError):
        return False


def main(argv):
    ap = argparse.ArgumentParser(prog=PROG, description="Draw a carrt plan (map, obstacles, path, trees).")
    ap.add_argument("scenario", help="scenario JSON file")
    ap.add_argument("result", help="result JSON of `carrt plan --out`")
    ap.add_argument("--out", required=True, help="picture to write: .png or .svg")
    ap.add_argument("--tree", help="trees JSON of `carrt plan --dump-tree` (same run)")
    ap.add_argument("--title", help="heading line (default: scenario and planner)")
    ap.add_argument("--width", type=int, default=DEFAULT_WIDTH, help="picture width in pixels")
    ap.add_argument("--height", type=int, help="picture height in pixels (default: from the map's aspect)")
    a = ap.parse_args(argv)
    if is_arm_scenario(a.scenario):  # Nao arm scenarios: tools/render_arm.py (docs/arm.md)
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import render_arm
        if a.width == DEFAULT_WIDTH and "--width" not in argv:
            a.width = None
        return render_arm.main(a, import_plotting, fail)
    try:
        if os.path.splitext(a.out)[1].lower() not in (".png", ".svg"):
            raise InputProblem("--out: '%s' must end in .png or .svg" % a.out)
        if not 400 <= a.width <= 10000 or (a.height is not None and not 300 <= a.height <= 10000):
            raise InputProblem("--width must be in [400, 10000] and --height in [300, 10000] pixels")
        s = load_scenario(a.scenario)
        grid = read_grid_csv(s.map_file, s.cost_type == "integral")
        r = load_result(a.result, s)
        tree = load_tree(a.tree, s) if a.tree else None
        height = a.height
        if height is None:
            (x0, x1), (y0, y1) = s.bounds
            aspect = min(4.0, max(0.25, (y1 - y0) / (x1 - x0)))
            margin_bottom = legend_layout(a.width, legend_entries(s, r, tree))[1]
            height = int(round((a.width - MARGIN_LEFT - MARGIN_RIGHT) * aspect)) + MARGIN_TOP + margin_bottom
        draw(s, grid, r, tree, a.out, a.title, a.width, height)
    except InputProblem as e:
        fail(2, str(e))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
