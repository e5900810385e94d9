#!/usr/bin/env python3
"""Independent checker for the result JSON written by `carrt plan --out`.

    python3 tools/check_result.py SCENARIO.json RESULT.json [--tolerance 0.01]

Loads the scenario (and its CSV grid, resolved relative to the scenario file)
with nothing but the Python standard library, and checks the result:

  * solved: the path starts at the start (within 1e-9), ends inside the goal
    disk, stays inside the bounds, and no segment meets an obstacle (closed
    boxes and closed discs, tested in exact rational arithmetic); the cost
    recomputed here agrees with the reported cost within the relative
    tolerance; the anytime trace is non-increasing in cost, non-decreasing in
    time and iterations, and ends at the reported cost.
  * not solved: the path is empty.

Cost definitions (bilinear grid, clamped to the edge outside its bounds):
  integral         J = integral of C(p) ds + epsilon * length, by composite
                   Simpson with steps of at most 1e-3 (and of at most a
                   hundredth of the grid's cell);
  mechanical_work  the fine limit of the step sum (the engine computes it
                   exactly, in closed form per grid cell), approximated here
                   by cutting each segment where it crosses a grid line (the
                   bilinear map has a kink there) and each piece into equal
                   steps of at most 1e-3 (and of at most a hundredth of the
                   grid's cell); a step costs
                   max(0, m g dh + mu m g ds + 0.5 rho area cd v^2 ds3)
                   + epsilon ds, g = 9.81, ds3 = sqrt(ds^2 + dh^2).

Arm scenarios ("space": {"type": "nao_arms"}, docs/arm.md) are checked with
the independent model of tools/nao_arm.py: every path point is a joint vector
of 5 angles per moving arm within the joint limits; every segment is
collision-free (capsules against the body, the boxes, the other and the fixed
arms) at the points n = ceil(|b - a| / 0.02) equal steps apart; the energy is
recomputed with steps of at most 0.002 rad ("abs": trapezoid rule on |tau_j|
per joint; "mw": positive increments of V) plus epsilon * length.

Prints one line, `OK ...` or `FAIL: <reason>`. Exit status: 0 OK, 1 FAIL,
2 bad arguments or unreadable input, 3 scenario kind this tool cannot check
(Gaussian-process maps, which are generated inside the engine).
"""

import argparse
import json
import math
import os
import sys
from fractions import Fraction

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import nao_arm  # noqa: E402  (the arm model, standard library only)

START_TOL = 1e-9
SIMPSON_MAX_STEP = 1e-3
WORK_MAX_STEP = 1e-3
GRAVITY = 9.81
TRACE_COST_REL_TOL = 1e-9


class InputProblem(Exception):
    """The scenario or result file cannot be used at all (exit 2)."""


class Unsupported(Exception):
    """A valid scenario this tool cannot check (exit 3)."""


class CheckFailed(Exception):
    """The result violates a check (exit 1)."""


# ---------------------------------------------------------------- loading ----

def read_json(path, what):
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise InputProblem("%s file '%s': cannot be read (%s)" % (what, path, e.strerror))
    except ValueError as e:
        raise InputProblem("%s file '%s': malformed JSON (%s)" % (what, path, e))


def field(obj, key, where):
    if not isinstance(obj, dict):
        raise InputProblem("scenario field '%s': must be an object" % (where or "(top level)"))
    if key not in obj:
        raise InputProblem("scenario field '%s': missing" % join(where, key))
    return obj[key]


def join(prefix, key):
    return key if not prefix else prefix + "." + key


def number(v, where):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputProblem("scenario field '%s': must be a number" % where)
    v = float(v)
    if not math.isfinite(v):
        raise InputProblem("scenario field '%s': must be finite" % where)
    return v


def number_or(obj, key, where, default):
    return number(obj[key], join(where, key)) if key in obj else default


def vec2(v, where):
    if not isinstance(v, list) or len(v) != 2:
        raise InputProblem("scenario field '%s': must be an array of 2 numbers" % where)
    return (number(v[0], where + "[0]"), number(v[1], where + "[1]"))


def bounds2(v, where):
    if not isinstance(v, list) or len(v) != 2:
        raise InputProblem("scenario field '%s': must be [[xmin, xmax], [ymin, ymax]]" % where)
    out = []
    for k in range(2):
        lo, hi = vec2(v[k], "%s[%d]" % (where, k))
        if not lo < hi:
            raise InputProblem("scenario field '%s[%d]': min must be < max" % (where, k))
        out.append((lo, hi))
    return out


class Grid:
    """Value (i, j) sits at x = xmin + j (xmax - xmin)/(C - 1),
    y = ymin + i (ymax - ymin)/(R - 1); bilinear between, clamped outside."""

    def __init__(self, rows, bounds):
        self.rows = rows
        self.nr = len(rows)
        self.nc = len(rows[0])
        (self.xmin, self.xmax), (self.ymin, self.ymax) = bounds

    def sample(self, x, y):
        u = (x - self.xmin) / (self.xmax - self.xmin)
        v = (y - self.ymin) / (self.ymax - self.ymin)
        u = min(max(u, 0.0), 1.0) * (self.nc - 1)
        v = min(max(v, 0.0), 1.0) * (self.nr - 1)
        j = min(int(math.floor(u)), self.nc - 2)
        i = min(int(math.floor(v)), self.nr - 2)
        a = u - j
        b = v - i
        r0 = self.rows[i]
        r1 = self.rows[i + 1]
        return ((1.0 - a) * (1.0 - b) * r0[j] + a * (1.0 - b) * r0[j + 1] +
                (1.0 - a) * b * r1[j] + a * b * r1[j + 1])


def read_grid_csv(path, bounds):
    try:
        with open(path, "r", encoding="utf-8") as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise InputProblem("grid file '%s': cannot be read (%s)" % (path, e.strerror))
    rows = []
    for lineno, line in enumerate(lines, 1):
        if not line.strip():
            continue
        row = []
        for col, cell in enumerate(line.split(","), 1):
            try:
                v = float(cell)
            except ValueError:
                raise InputProblem("grid file '%s': row %d, column %d: not a number" % (path, lineno, col))
            if not math.isfinite(v):
                raise InputProblem("grid file '%s': row %d, column %d: NaN or infinite" % (path, lineno, col))
            row.append(v)
        if rows and len(row) != len(rows[0]):
            raise InputProblem("grid file '%s': ragged rows (row %d has %d values, the first %d)"
                               % (path, lineno, len(row), len(rows[0])))
        rows.append(row)
    if len(rows) < 2 or len(rows[0]) < 2:
        raise InputProblem("grid file '%s': needs at least 2 rows and 2 columns" % path)
    return Grid(rows, bounds)


class Scenario:
    pass


def load_scenario(path):
    j = read_json(path, "scenario")
    if not isinstance(j, dict):
        raise InputProblem("scenario file '%s': must be a JSON object" % path)
    s = Scenario()
    s.name = j.get("name", "unnamed")
    space = field(j, "space", "")
    stype = field(space, "type", "space")
    if stype == "nao_arms":
        return load_arm_scenario(j)
    if stype != "plane":
        raise Unsupported("space type '%s' (only \"plane\" is supported)" % stype)
    s.bounds = bounds2(field(space, "bounds", "space"), "space.bounds")
    s.start = vec2(field(j, "start", ""), "start")
    goal = field(j, "goal", "")
    s.goal_center = vec2(field(goal, "center", "goal"), "goal.center")
    s.goal_radius = number(field(goal, "radius", "goal"), "goal.radius")
    if not s.goal_radius > 0:
        raise InputProblem("scenario field 'goal.radius': must be > 0")

    s.boxes = []
    s.circles = []
    obstacles = j.get("obstacles", [])
    if not isinstance(obstacles, list):
        raise InputProblem("scenario field 'obstacles': must be an array")
    for i, o in enumerate(obstacles):
        where = "obstacles[%d]" % i
        t = field(o, "type", where)
        if t == "box":
            mn = vec2(field(o, "min", where), where + ".min")
            mx = vec2(field(o, "max", where), where + ".max")
            if not (mn[0] < mx[0] and mn[1] < mx[1]):
                raise InputProblem("scenario field '%s': box min must be < max" % where)
            s.boxes.append((mn, mx))
        elif t == "circle":
            c = vec2(field(o, "center", where), where + ".center")
            r = number(field(o, "radius", where), where + ".radius")
            if not r > 0:
                raise InputProblem("scenario field '%s.radius': must be > 0" % where)
            s.circles.append((c, r))
        else:
            raise InputProblem("scenario field '%s.type': unknown obstacle type '%s'" % (where, t))

    robot_speed = 2.0
    if "robot" in j:
        robot_speed = number_or(j["robot"], "speed", "robot", 2.0)

    cost = field(j, "cost", "")
    s.cost_type = field(cost, "type", "cost")
    s.epsilon = number_or(cost, "epsilon", "cost", 0.01)
    if s.cost_type == "mechanical_work":
        s.mass = number_or(cost, "mass", "cost", 9.0)
        s.mu = number_or(cost, "mu", "cost", 0.001)
        s.rho = number_or(cost, "rho", "cost", 1.22)
        s.area = number_or(cost, "area", "cost", 0.087)
        s.cd = number_or(cost, "cd", "cost", 0.05)
        s.speed = number_or(cost, "speed", "cost", robot_speed)
    elif s.cost_type != "integral":
        raise InputProblem("scenario field 'cost.type': unknown cost type '%s'" % s.cost_type)

    m = field(cost, "map", "cost")
    if not isinstance(m, dict):
        raise InputProblem("scenario field 'cost.map': must be an object")
    mtype = m.get("type", "file")
    if mtype == "gp":
        raise Unsupported("the map is a Gaussian-process map (\"type\": \"gp\"), generated inside "
                          "the engine; this tool can only check scenarios whose map is a CSV file")
    if mtype != "file":
        raise InputProblem("scenario field 'cost.map.type': unknown map type '%s'" % mtype)
    map_bounds = bounds2(m["bounds"], "cost.map.bounds") if "bounds" in m else s.bounds
    mfile = field(m, "file", "cost.map")
    if not isinstance(mfile, str):
        raise InputProblem("scenario field 'cost.map.file': must be a string")
    s.grid = read_grid_csv(os.path.join(os.path.dirname(os.path.abspath(path)), mfile), map_bounds)
    return s


# --------------------------------------------------------- exact geometry ----

def segment_hits_box(a, e, box):
    """Closed segment a-e against the closed box, Liang-Barsky in exact rationals."""
    (mn, mx) = box
    t0, t1 = Fraction(0), Fraction(1)
    for k in range(2):
        ak, ek = Fraction(a[k]), Fraction(e[k])
        lo, hi = Fraction(mn[k]), Fraction(mx[k])
        d = ek - ak
        if d == 0:
            if ak < lo or ak > hi:
                return False
            continue
        ta = (lo - ak) / d
        tb = (hi - ak) / d
        if ta > tb:
            ta, tb = tb, ta
        t0 = max(t0, ta)
        t1 = min(t1, tb)
        if t0 > t1:
            return False
    return True


def segment_hits_circle(a, e, circle):
    """Closed segment a-e against the closed disc, exact: the squared distance from
    the centre to the nearest point of the segment is <= r^2."""
    (c, r) = circle
    ax, ay = Fraction(a[0]), Fraction(a[1])
    dx, dy = Fraction(e[0]) - ax, Fraction(e[1]) - ay
    fx, fy = ax - Fraction(c[0]), ay - Fraction(c[1])
    len2 = dx * dx + dy * dy
    t = Fraction(0) if len2 == 0 else -(fx * dx + fy * dy) / len2
    t = min(max(t, Fraction(0)), Fraction(1))
    px, py = fx + t * dx, fy + t * dy
    rr = Fraction(r)
    return px * px + py * py <= rr * rr


def segment_near(a, e, lo, hi, margin):
    """Cheap float pre-filter: can the segment's bounding box come within margin of [lo, hi]?"""
    return not (max(a[0], e[0]) < lo[0] - margin or min(a[0], e[0]) > hi[0] + margin or
                max(a[1], e[1]) < lo[1] - margin or min(a[1], e[1]) > hi[1] + margin)


# ----------------------------------------------------------------- costs ----

def step_limit(g, limit):
    """The step bound: `limit` metres, or a hundredth of the grid's cell on maps
    finer than 0.1 m (a 1e-50 m map needs steps relative to its cells)."""
    cell = min((g.xmax - g.xmin) / (g.nc - 1), (g.ymax - g.ymin) / (g.nr - 1))
    return min(limit, cell / 100.0)


def integral_segment(s, a, b):
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length == 0.0:
        return 0.0
    n = max(2, int(math.ceil(length / step_limit(s.grid, SIMPSON_MAX_STEP))))
    if n % 2:
        n += 1
    dx, dy = b[0] - a[0], b[1] - a[1]
    f = s.grid.sample
    acc = f(a[0], a[1]) + f(b[0], b[1])
    odd = 0.0
    even = 0.0
    for k in range(1, n):
        t = k / n
        v = f(a[0] + t * dx, a[1] + t * dy)
        if k % 2:
            odd += v
        else:
            even += v
    acc += 4.0 * odd + 2.0 * even
    return acc * (length / n) / 3.0 + s.epsilon * length


def grid_crossings(g, a, b):
    """Parameters t in (0, 1) where a + t (b - a) crosses a grid line inside the map."""
    ts = []
    for lo, hi, n, p, q in ((g.xmin, g.xmax, g.nc, a[0], b[0]), (g.ymin, g.ymax, g.nr, a[1], b[1])):
        d = q - p
        if d == 0.0:
            continue
        h = (hi - lo) / (n - 1)
        for k in range(n):
            t = (lo + k * h - p) / d
            if 0.0 < t < 1.0:
                ts.append(t)
    return sorted(ts)


def work_segment(s, a, b):
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length == 0.0:
        return 0.0
    dx, dy = b[0] - a[0], b[1] - a[1]
    mg = s.mass * GRAVITY
    drag = 0.5 * s.rho * s.area * s.cd * s.speed * s.speed
    f = s.grid.sample
    cuts = [0.0] + grid_crossings(s.grid, a, b) + [1.0]
    total = 0.0
    h_prev = f(a[0], a[1])
    for t0, t1 in zip(cuts, cuts[1:]):
        piece = (t1 - t0) * length
        if piece <= 0.0:
            continue
        n = max(1, int(math.ceil(piece / step_limit(s.grid, WORK_MAX_STEP))))
        ds = piece / n
        for k in range(1, n + 1):
            t = t1 if k == n else t0 + (t1 - t0) * k / n
            h = f(b[0], b[1]) if t >= 1.0 else f(a[0] + t * dx, a[1] + t * dy)
            dh = h - h_prev
            de = mg * dh + s.mu * mg * ds + drag * math.sqrt(ds * ds + dh * dh)
            total += max(0.0, de) + s.epsilon * ds
            h_prev = h
    return total


def path_cost(s, path):
    seg = integral_segment if s.cost_type == "integral" else work_segment
    return sum(seg(s, path[i - 1], path[i]) for i in range(1, len(path)))


# ----------------------------------------------------------------- checks ----

def as_number(v):
    return not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(float(v))


def rel_diff(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def parse_path(result):
    if "path" not in result:
        raise CheckFailed("result has no \"path\"")
    raw = result["path"]
    if not isinstance(raw, list):
        raise CheckFailed("\"path\" is not an array")
    path = []
    for i, p in enumerate(raw):
        if not isinstance(p, list) or len(p) != 2 or not all(as_number(c) for c in p):
            raise CheckFailed("path point %d is not a pair of finite numbers" % i)
        path.append((float(p[0]), float(p[1])))
    return path


def check_trace(result, cost):
    trace = result.get("trace")
    if not isinstance(trace, list) or not trace:
        raise CheckFailed("solved, but the trace is missing or empty")
    prev = None
    for i, e in enumerate(trace):
        if not isinstance(e, dict) or not all(k in e and as_number(e[k]) for k in ("t", "iterations", "cost")):
            raise CheckFailed("trace entry %d lacks numeric t, iterations and cost" % i)
        if prev is not None:
            if e["cost"] > prev["cost"]:
                raise CheckFailed("trace cost increases at entry %d (%r -> %r)" % (i, prev["cost"], e["cost"]))
            if e["t"] < prev["t"]:
                raise CheckFailed("trace time decreases at entry %d (%r -> %r)" % (i, prev["t"], e["t"]))
            if e["iterations"] < prev["iterations"]:
                raise CheckFailed("trace iterations decrease at entry %d" % i)
        prev = e
    final = float(trace[-1]["cost"])
    if rel_diff(final, cost) > TRACE_COST_REL_TOL:
        raise CheckFailed("final trace cost %r differs from the reported cost %r" % (final, cost))


def check(s, result, tolerance):
    if not isinstance(result, dict):
        raise CheckFailed("the result is not a JSON object")
    if "scenario" in result and result["scenario"] != s.name:
        raise CheckFailed("result is for scenario '%s', not '%s'" % (result["scenario"], s.name))
    if getattr(s, "kind", "plane") == "arm":
        return check_arm(s, result, tolerance)
    solved = result.get("solved")
    if not isinstance(solved, bool):
        raise CheckFailed("\"solved\" is missing or not a boolean")
    path = parse_path(result)
    if not solved:
        if path:
            raise CheckFailed("not solved, but the path has %d points" % len(path))
        return "OK not solved: path is empty (planner %s)" % result.get("planner", "?")

    if not as_number(result.get("cost")):
        raise CheckFailed("solved, but \"cost\" is not a finite number")
    cost = float(result["cost"])
    if len(path) < 1:
        raise CheckFailed("solved, but the path is empty")
    if math.hypot(path[0][0] - s.start[0], path[0][1] - s.start[1]) > START_TOL:
        raise CheckFailed("path starts at (%r, %r), not at the start (%r, %r)"
                          % (path[0][0], path[0][1], s.start[0], s.start[1]))
    end = path[-1]
    if math.hypot(end[0] - s.goal_center[0], end[1] - s.goal_center[1]) > s.goal_radius:
        raise CheckFailed("path ends at (%r, %r), outside the goal disk (centre (%r, %r), radius %r)"
                          % (end[0], end[1], s.goal_center[0], s.goal_center[1], s.goal_radius))
    (xlo, xhi), (ylo, yhi) = s.bounds
    for i, p in enumerate(path):
        if not (xlo <= p[0] <= xhi and ylo <= p[1] <= yhi):
            raise CheckFailed("path point %d (%r, %r) is outside the bounds" % (i, p[0], p[1]))
    for i in range(1, len(path)):
        a, e = path[i - 1], path[i]
        for k, box in enumerate(s.boxes):
            if segment_near(a, e, box[0], box[1], 1e-6) and segment_hits_box(a, e, box):
                raise CheckFailed("segment %d (%r, %r) -> (%r, %r) meets box obstacle %d"
                                  % (i - 1, a[0], a[1], e[0], e[1], k))
        for k, circle in enumerate(s.circles):
            (c, r) = circle
            if (segment_near(a, e, (c[0] - r, c[1] - r), (c[0] + r, c[1] + r), 1e-6)
                    and segment_hits_circle(a, e, circle)):
                raise CheckFailed("segment %d (%r, %r) -> (%r, %r) meets circle obstacle %d"
                                  % (i - 1, a[0], a[1], e[0], e[1], k))
    recomputed = path_cost(s, path)
    diff = rel_diff(cost, recomputed)
    summary = "cost reported=%.12g recomputed=%.12g rel_diff=%.3g" % (cost, recomputed, diff)
    if not diff <= tolerance:
        raise CheckFailed("%s exceeds the tolerance %g" % (summary, tolerance))
    check_trace(result, cost)
    return "OK " + summary


# ------------------------------------------------------------------ arms ----

ARM_COLLISION_STEP = 0.02  # rad, the engine's documented checking resolution
ARM_ENERGY_STEP = 0.002    # rad, ten times finer than the engine's 0.02


def load_arm_scenario(j):
    """The fields of an arm scenario this checker needs (the engine's loader
    validated the file; here only what is used is read, strictly)."""
    s = Scenario()
    s.kind = "arm"
    s.name = j.get("name", "unnamed")
    space = field(j, "space", "")
    s.arms = list(field(space, "arms", "space"))
    if not s.arms or any(a not in ("right", "left") for a in s.arms):
        raise InputProblem("scenario field 'space.arms': must name \"right\" and/or \"left\"")
    s.fixed = [(f["arm"], [float(v) for v in f["q"]]) for f in space.get("fixed_arms", [])]
    dim = 5 * len(s.arms)
    s.start = [number(v, "start") for v in field(j, "start", "")]
    goal = field(j, "goal", "")
    s.goal_center = [number(v, "goal.center") for v in field(goal, "center", "goal")]
    s.goal_radius = number(field(goal, "radius", "goal"), "goal.radius")
    if len(s.start) != dim or len(s.goal_center) != dim:
        raise InputProblem("scenario fields 'start' and 'goal.center': need %d joint angles" % dim)
    s.boxes = []
    for i, o in enumerate(j.get("obstacles", [])):
        if o.get("type") != "box":
            raise Unsupported("obstacle %d is not a box" % i)
        s.boxes.append((tuple(float(v) for v in o["min"]), tuple(float(v) for v in o["max"])))
    cost = field(j, "cost", "")
    if cost.get("type") != "arm_energy":
        raise InputProblem("scenario field 'cost.type': expected \"arm_energy\"")
    s.model = cost.get("model", "abs")
    if s.model not in ("abs", "mw"):
        raise InputProblem("scenario field 'cost.model': expected \"abs\" or \"mw\"")
    s.epsilon = number_or(cost, "epsilon", "cost", 0.01)
    return s


def arm_energy(s, a, b):
    length = math.sqrt(sum((y - x) ** 2 for x, y in zip(a, b)))
    if length == 0:
        return 0.0
    n = max(1, math.ceil(length / ARM_ENERGY_STEP))
    points = [[x + (y - x) * k / n for x, y in zip(a, b)] for k in range(n + 1)]
    energy = 0.0
    if s.model == "abs":
        for i, side in enumerate(s.arms):
            dq = [abs(b[5 * i + j] - a[5 * i + j]) / n for j in range(5)]
            prev = None
            for q in points:
                tau = [abs(t) for t in nao_arm.torques(side, q[5 * i:5 * i + 5])]
                if prev is not None:
                    energy += sum(0.5 * (tau[j] + prev[j]) * dq[j] for j in range(5))
                prev = tau
    else:
        prev = None
        for q in points:
            v = sum(nao_arm.potential(side, q[5 * i:5 * i + 5]) for i, side in enumerate(s.arms))
            if prev is not None:
                energy += max(0.0, v - prev)
            prev = v
    return energy + s.epsilon * length


def check_arm(s, result, tolerance):
    dim = 5 * len(s.arms)
    solved = result.get("solved")
    if not isinstance(solved, bool):
        raise CheckFailed("\"solved\" is missing or not a boolean")
    if "path" not in result or not isinstance(result["path"], list):
        raise CheckFailed("result has no \"path\" array")
    path = []
    for i, p in enumerate(result["path"]):
        if not isinstance(p, list) or len(p) != dim or not all(as_number(c) for c in p):
            raise CheckFailed("path point %d is not a vector of %d finite joint angles" % (i, dim))
        path.append([float(c) for c in p])
    if not solved:
        if path:
            raise CheckFailed("not solved, but the path has %d points" % len(path))
        return "OK not solved: path is empty (planner %s)" % result.get("planner", "?")
    if not as_number(result.get("cost")):
        raise CheckFailed("solved, but \"cost\" is not a finite number")
    cost = float(result["cost"])
    if not path:
        raise CheckFailed("solved, but the path is empty")
    if math.dist(path[0], s.start) > START_TOL:
        raise CheckFailed("path does not start at the start")
    if math.dist(path[-1], s.goal_center) > s.goal_radius:
        raise CheckFailed("path ends %.6g rad from the goal centre, outside the radius %g"
                          % (math.dist(path[-1], s.goal_center), s.goal_radius))
    for i, q in enumerate(path):
        for a, side in enumerate(s.arms):
            for j, (lo, hi) in enumerate(nao_arm.LIMITS[side]):
                if not lo <= q[5 * a + j] <= hi:
                    raise CheckFailed("path point %d: %s joint %s = %r is outside [%r, %r]"
                                      % (i, side, nao_arm.JOINTS[j], q[5 * a + j], lo, hi))
    for i in range(1, len(path)):
        a, b = path[i - 1], path[i]
        n = max(1, math.ceil(math.dist(a, b) / ARM_COLLISION_STEP))
        for k in range(n + 1):
            q = [x + (y - x) * k / n for x, y in zip(a, b)]
            hit = nao_arm.configuration_collision(s.arms, q, s.boxes, s.fixed)
            if hit:
                raise CheckFailed("segment %d collides at step %d of %d: %s" % (i - 1, k, n, hit))
    recomputed = sum(arm_energy(s, path[i - 1], path[i]) for i in range(1, len(path)))
    diff = rel_diff(cost, recomputed)
    summary = "cost reported=%.12g recomputed=%.12g rel_diff=%.3g" % (cost, recomputed, diff)
    if not diff <= tolerance:
        raise CheckFailed("%s exceeds the tolerance %g" % (summary, tolerance))
    check_trace(result, cost)
    return "OK " + summary



class ArgParser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        sys.stderr.write("check_result.py: error: %s\n" % message)
        sys.exit(2)


def main(argv):
    ap = ArgParser(description="Independently check a `carrt plan --out` result against its scenario.")
    ap.add_argument("scenario", help="scenario JSON file")
    ap.add_argument("result", help="result JSON written by `carrt plan --out`")
    ap.add_argument("--tolerance", type=float, default=0.01,
                    help="relative tolerance on the cost (default 0.01 = 1%%)")
    args = ap.parse_args(argv)
    if not (math.isfinite(args.tolerance) and args.tolerance >= 0):
        ap.error("--tolerance: must be a finite number >= 0")
    try:
        scenario = load_scenario(args.scenario)
        result = read_json(args.result, "result")
    except InputProblem as e:
        sys.stderr.write("check_result.py: error: %s\n" % e)
        return 2
    except Unsupported as e:
        print("CANNOT CHECK: %s: %s" % (args.scenario, e))
        return 3
    try:
        print(check(scenario, result, args.tolerance))
        return 0
    except CheckFailed as e:
        print("FAIL: %s" % e)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
