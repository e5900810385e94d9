"""The Nao H25 V5 arm model in plain Python (standard library only), written
independently of the C++ engine for tools/check_result.py and tools/render_arm.py.

Torso frame: x forward, y left, z up; metres, radians, kilograms. The right arm's
chain is below; the left arm mirrors y (origins and centres of mass), with the
same joint axes, so its angles are those of the mirrored right arm with every
joint but ShoulderPitch negated (docs/arm.md).
"""

import math

GRAVITY = 9.81
JOINTS = ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll", "WristYaw")
# (origin in the parent frame, axis) of the right arm's five joints, then the hand tip.
ORIGINS = ((0.0, -0.098, 0.100), (0.0, 0.0, 0.0), (0.105, -0.015, 0.0), (0.0, 0.0, 0.0), (0.05595, 0.0, 0.0))
AXES = ("y", "z", "x", "z", "x")
HAND = (0.05775, 0.0, -0.01213)
MASSES = (0.09304, 0.15777, 0.06483, 0.07761, 0.18533)
COMS = ((-0.00165, 0.02663, 0.00014), (0.02455, -0.00563, 0.0033), (-0.02744, 0.0, -0.00014),
        (0.02556, -0.00281, 0.00076), (0.03434, 0.00088, 0.00308))
LIMITS = {
    "right": ((-2.08567, 2.08567), (-1.32645, 0.314159), (-2.08567, 2.08567), (0.0349066, 1.54462),
              (-1.82387, 1.82387)),
    "left": ((-2.08567, 2.08567), (-0.314159, 1.32645), (-2.08567, 2.08567), (-1.54462, -0.0349066),
             (-1.82387, 1.82387)),
}
# Collision geometry (docs/arm.md): capsule radii, and the robot's own body.
UPPER_ARM_RADIUS = 0.025
FOREARM_RADIUS = 0.03
TORSO_BOX = ((-0.055, -0.07, -0.08), (0.045, 0.07, 0.12))
HEAD_SPHERE = ((0.0, 0.0, 0.18), 0.065)
LEGS_BOX = ((-0.06, -0.09, -0.333), (0.08, 0.09, -0.085))


def rot(axis, q):
    c, s = math.cos(q), math.sin(q)
    if axis == "x":
        return ((1, 0, 0), (0, c, -s), (0, s, c))
    if axis == "y":
        return ((c, 0, s), (0, 1, 0), (-s, 0, c))
    return ((c, -s, 0), (s, c, 0), (0, 0, 1))


def matmul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def apply(r, v):
    return tuple(sum(r[i][k] * v[k] for k in range(3)) for i in range(3))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def mirror(v, side):
    return v if side == "right" else (v[0], -v[1], v[2])


def fk(side, q):
    """Joint origins o_j, world axes a_j, link COMs c_j (j = 0..4) and the hand tip."""
    r = ((1, 0, 0), (0, 1, 0), (0, 0, 1))
    p = (0.0, 0.0, 0.0)
    origins, axes, coms = [], [], []
    unit = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1)}
    for j in range(5):
        p = add(p, apply(r, mirror(ORIGINS[j], side)))
        r = matmul(r, rot(AXES[j], q[j]))
        origins.append(p)
        axes.append(apply(r, unit[AXES[j]]))
        coms.append(add(p, apply(r, mirror(COMS[j], side))))
    tip = add(p, apply(r, mirror(HAND, side)))
    return origins, axes, coms, tip


def torques(side, q):
    """Static gravity torques tau_j = dV/dq_j, N m."""
    origins, axes, coms, _ = fk(side, q)
    tau = []
    for j in range(5):
        t = 0.0
        for i in range(j, 5):
            rvec = sub(coms[i], origins[j])
            a = axes[j]
            t += MASSES[i] * GRAVITY * (a[0] * rvec[1] - a[1] * rvec[0])
        tau.append(t)
    return tau


def potential(side, q):
    _, _, coms, _ = fk(side, q)
    return sum(m * GRAVITY * c[2] for m, c in zip(MASSES, coms))


def capsules(side, q):
    """(a, b, radius) of the upper arm (shoulder -> elbow) and forearm + hand (elbow -> tip)."""
    origins, _, _, tip = fk(side, q)
    return ((origins[0], origins[2], UPPER_ARM_RADIUS), (origins[2], tip, FOREARM_RADIUS))


# ---------------------------------------------------------------- geometry ----

def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def point_segment_distance(p, a, b):
    d = sub(b, a)
    dd = dot(d, d)
    t = 0.0 if dd == 0 else min(1.0, max(0.0, dot(sub(p, a), d) / dd))
    c = add(a, tuple(t * x for x in d))
    return math.sqrt(dot(sub(p, c), sub(p, c)))


def segment_segment_distance(p1, q1, p2, q2):
    """Closest distance of two segments (clamped normal equations, then each end re-clamped)."""
    d1, d2, r = sub(q1, p1), sub(q2, p2), sub(p1, p2)
    a, e, f = dot(d1, d1), dot(d2, d2), dot(d2, r)
    if a <= 1e-30 and e <= 1e-30:
        return math.sqrt(dot(r, r))
    if a <= 1e-30:
        s, t = 0.0, min(1.0, max(0.0, f / e))
    else:
        c = dot(d1, r)
        if e <= 1e-30:
            t, s = 0.0, min(1.0, max(0.0, -c / a))
        else:
            b = dot(d1, d2)
            den = a * e - b * b
            s = min(1.0, max(0.0, (b * f - c * e) / den)) if den > 1e-30 else 0.0
            t = (b * s + f) / e
            if t < 0:
                t, s = 0.0, min(1.0, max(0.0, -c / a))
            elif t > 1:
                t, s = 1.0, min(1.0, max(0.0, (b - c) / a))
    c1 = add(p1, tuple(s * x for x in d1))
    c2 = add(p2, tuple(t * x for x in d2))
    return math.sqrt(dot(sub(c1, c2), sub(c1, c2)))


def segment_box_distance(a, b, box):
    """Exact distance from segment a-b to an axis-aligned box: the squared distance is a
    quadratic in the segment parameter between the parameters where a coordinate
    crosses a face plane, so each piece is minimised in closed form."""
    lo, hi = box
    d = sub(b, a)
    cuts = [0.0, 1.0]
    for k in range(3):
        if d[k] != 0:
            for bound in (lo[k], hi[k]):
                t = (bound - a[k]) / d[k]
                if 0 < t < 1:
                    cuts.append(t)
    cuts.sort()
    best = float("inf")
    for i in range(len(cuts) - 1):
        t0, t1 = cuts[i], cuts[i + 1]
        tm = 0.5 * (t0 + t1)
        qa = qb = qc = 0.0  # f(t) = qa t^2 + qb t + qc on this piece
        for k in range(3):
            pk = a[k] + tm * d[k]
            if pk < lo[k]:
                bound = lo[k]
            elif pk > hi[k]:
                bound = hi[k]
            else:
                continue
            off = a[k] - bound
            qa += d[k] * d[k]
            qb += 2 * d[k] * off
            qc += off * off
        cands = [t0, t1]
        if qa > 0:
            cands.append(min(t1, max(t0, -qb / (2 * qa))))
        for t in cands:
            best = min(best, max(0.0, qa * t * t + qb * t + qc))
    return math.sqrt(best)


def configuration_collision(sides, q, boxes, fixed):
    """None when the arms at joint vector q (5 values per arm in `sides` order) touch
    nothing, else a description. `fixed` holds (side, angles) of arms that do not move."""
    caps = [(sides[i], capsules(sides[i], q[5 * i:5 * i + 5])) for i in range(len(sides))]
    names = ("upper arm", "forearm")
    body = [("torso", TORSO_BOX), ("legs", LEGS_BOX)] + [("obstacle %d" % k, b) for k, b in enumerate(boxes)]
    for side, cs in caps:
        for ci, (a, b, r) in enumerate(cs):
            for what, box in body:
                if segment_box_distance(a, b, box) <= r:
                    return "%s %s meets the %s" % (side, names[ci], what)
            if point_segment_distance(HEAD_SPHERE[0], a, b) <= r + HEAD_SPHERE[1]:
                return "%s %s meets the head" % (side, names[ci])
    fixed_caps = [(side, capsules(side, angles)) for side, angles in fixed]
    pairs = [(caps[i], caps[j]) for i in range(len(caps)) for j in range(i + 1, len(caps))]
    pairs += [(m, f) for m in caps for f in fixed_caps]
    for (side, cs), (other_side, os_) in pairs:
        for ci, (a, b, r) in enumerate(cs):
            for cj, (c, d, r2) in enumerate(os_):
                if segment_segment_distance(a, b, c, d) <= r + r2:
                    return "%s %s meets the %s %s" % (side, names[ci], other_side, names[cj])
    return None
