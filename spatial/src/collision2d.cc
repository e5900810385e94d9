#include "carrt/spatial/collision2d.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace carrt::spatial {

bool point_in_box(const Box2& b, double x, double y) {
  return x >= b.min[0] && x <= b.max[0] && y >= b.min[1] && y <= b.max[1];
}

bool point_in_circle(const Circle2& c, double x, double y) {
  const double dx = x - c.center[0], dy = y - c.center[1];
  return dx * dx + dy * dy <= c.radius * c.radius;
}

bool segment_hits_box(const Box2& b, const double a[2], const double e[2]) {
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 2; ++k) {
    const double d = e[k] - a[k];
    if (d == 0.0) {
      if (a[k] < b.min[k] || a[k] > b.max[k]) return false;
      continue;
    }
    double ta = (b.min[k] - a[k]) / d;
    double tb = (b.max[k] - a[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

bool segment_hits_circle(const Circle2& c, const double a[2], const double e[2]) {
  const double dx = e[0] - a[0], dy = e[1] - a[1];
  const double fx = a[0] - c.center[0], fy = a[1] - c.center[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? -(fx * dx + fy * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double px = fx + t * dx, py = fy + t * dy;
  return px * px + py * py <= c.radius * c.radius;
}

bool Obstacles2::contains(double x, double y) const {
  for (const auto& b : boxes)
    if (point_in_box(b, x, y)) return true;
  for (const auto& c : circles)
    if (point_in_circle(c, x, y)) return true;
  return false;
}

bool Obstacles2::segment_hits(const double a[2], const double b[2]) const {
  for (const auto& box : boxes)
    if (segment_hits_box(box, a, b)) return true;
  for (const auto& c : circles)
    if (segment_hits_circle(c, a, b)) return true;
  return false;
}

namespace {
// The bounding box of obstacle `id`; a circle's is padded so that a point the
// rounded disc test accepts can never lie outside it.
std::array<double, 4> bounds_of(const Obstacles2& o, std::size_t id) {
  if (id < o.boxes.size()) {
    const Box2& b = o.boxes[id];
    return {b.min[0], b.max[0], b.min[1], b.max[1]};
  }
  const Circle2& c = o.circles[id - o.boxes.size()];
  const double pad =
      c.radius * (1.0 + 1e-9) + 1e-12 * (std::fabs(c.center[0]) + std::fabs(c.center[1]));
  return {c.center[0] - pad, c.center[0] + pad, c.center[1] - pad, c.center[1] + pad};
}
}  // namespace

ObstacleIndex2::ObstacleIndex2(Obstacles2 obstacles) : o_(std::move(obstacles)) {
  const std::size_t n = o_.boxes.size() + o_.circles.size();
  if (n < kGridFrom) return;
  lo_[0] = lo_[1] = INFINITY;
  hi_[0] = hi_[1] = -INFINITY;
  for (std::size_t id = 0; id < n; ++id) {
    const auto bb = bounds_of(o_, id);
    lo_[0] = std::min(lo_[0], bb[0]);
    hi_[0] = std::max(hi_[0], bb[1]);
    lo_[1] = std::min(lo_[1], bb[2]);
    hi_[1] = std::max(hi_[1], bb[3]);
  }
  // About one cell per obstacle, split by the aspect ratio, at most 1024 a side.
  const double wx = hi_[0] - lo_[0], wy = hi_[1] - lo_[1];
  const double side = std::sqrt(wx * wy / static_cast<double>(n));
  for (int k = 0; k < 2; ++k) {
    const double w = k == 0 ? wx : wy;
    const double cells = side > 0 ? std::ceil(w / side) : 1.0;
    n_[k] = static_cast<std::size_t>(std::clamp(cells, 1.0, 1024.0));
    h_[k] = w / static_cast<double>(n_[k]);
    inv_h_[k] = h_[k] > 0 ? 1.0 / h_[k] : 0.0;
  }
  std::vector<std::size_t> count(n_[0] * n_[1] + 1, 0);
  const auto each_cell = [&](std::size_t id, auto&& f) {
    const auto bb = bounds_of(o_, id);
    for (std::size_t j = cell(1, bb[2]); j <= cell(1, bb[3]); ++j)
      for (std::size_t i = cell(0, bb[0]); i <= cell(0, bb[1]); ++i) f(j * n_[0] + i);
  };
  for (std::size_t id = 0; id < n; ++id) each_cell(id, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  if (count.back() > 32 * n + 4 * (count.size() - 1)) {
    // Obstacles whose boxes span most cells (large, overlapping ones): the lists
    // would take memory and save little. Scan them all instead.
    n_[0] = n_[1] = 0;
    return;
  }
  first_.assign(count.begin(), count.end());
  ids_.resize(first_.back());
  for (std::size_t id = 0; id < n; ++id)
    each_cell(id, [&](std::size_t c) { ids_[count[c]++] = static_cast<std::uint32_t>(id); });
}

// Monotone in v (a rounded subtraction and product, then floor), so a point in
// an obstacle's bounding box falls in a cell the obstacle is listed in.
std::size_t ObstacleIndex2::cell(int axis, double v) const {
  const double g = std::floor((v - lo_[axis]) * inv_h_[axis]);
  if (!(g > 0)) return 0;
  return std::min(static_cast<std::size_t>(std::min(g, 1e9)), n_[axis] - 1);
}

template <class BoxTest, class CircleTest>
bool ObstacleIndex2::any_in_cell(std::size_t c, BoxTest&& box_test,
                                 CircleTest&& circle_test) const {
  for (std::uint32_t k = first_[c]; k < first_[c + 1]; ++k) {
    const std::uint32_t id = ids_[k];
    if (id < o_.boxes.size() ? box_test(o_.boxes[id])
                             : circle_test(o_.circles[id - o_.boxes.size()]))
      return true;
  }
  return false;
}

bool ObstacleIndex2::cell_hits(std::size_t i, std::size_t j, const double a[2],
                               const double b[2]) const {
  return any_in_cell(
      j * n_[0] + i, [&](const Box2& box) { return segment_hits_box(box, a, b); },
      [&](const Circle2& c) { return segment_hits_circle(c, a, b); });
}

bool ObstacleIndex2::contains(double x, double y) const {
  if (n_[0] == 0) return o_.contains(x, y);
  if (!(x >= lo_[0] && x <= hi_[0] && y >= lo_[1] && y <= hi_[1])) return false;
  return any_in_cell(
      cell(1, y) * n_[0] + cell(0, x), [&](const Box2& box) { return point_in_box(box, x, y); },
      [&](const Circle2& c) { return point_in_circle(c, x, y); });
}

bool ObstacleIndex2::segment_hits(const double a[2], const double b[2]) const {
  if (n_[0] == 0) return o_.segment_hits(a, b);
  const double x0 = std::min(a[0], b[0]), x1 = std::max(a[0], b[0]);
  const double y0 = std::min(a[1], b[1]), y1 = std::max(a[1], b[1]);
  if (x1 < lo_[0] || x0 > hi_[0] || y1 < lo_[1] || y0 > hi_[1]) return false;
  const std::size_t i0 = cell(0, x0), i1 = cell(0, x1), j0 = cell(1, y0), j1 = cell(1, y1);
  if ((i1 - i0 + 1) * (j1 - j0 + 1) <= 16) {  // a short segment: every cell of its box
    for (std::size_t j = j0; j <= j1; ++j)
      for (std::size_t i = i0; i <= i1; ++i)
        if (cell_hits(i, j, a, b)) return true;
    return false;
  }
  // Walk the slabs of the longer axis u; across it (axis w) the segment moves at
  // most one slab width per slab, so rounding moves it far less than a cell, and
  // one cell of margin either side covers it.
  const int u = std::fabs(b[0] - a[0]) * inv_h_[0] >= std::fabs(b[1] - a[1]) * inv_h_[1] ? 0 : 1;
  const int w = 1 - u;
  const double du = b[u] - a[u], dw = b[w] - a[w];
  const std::size_t s0 = u == 0 ? i0 : j0, s1 = u == 0 ? i1 : j1;
  for (std::size_t s = s0; s <= s1; ++s) {
    const double u_lo = lo_[u] + static_cast<double>(s) * h_[u], u_hi = u_lo + h_[u];
    double ta = (u_lo - a[u]) / du, tb = (u_hi - a[u]) / du;
    if (ta > tb) std::swap(ta, tb);
    ta = std::clamp(ta, 0.0, 1.0);
    tb = std::clamp(tb, 0.0, 1.0);
    const double wa = a[w] + ta * dw, wb = a[w] + tb * dw;
    std::size_t c0 = cell(w, std::min(wa, wb)), c1 = cell(w, std::max(wa, wb));
    c0 = c0 > 0 ? c0 - 1 : 0;
    c1 = std::min(c1 + 1, n_[w] - 1);
    for (std::size_t c = c0; c <= c1; ++c)
      if (u == 0 ? cell_hits(s, c, a, b) : cell_hits(c, s, a, b)) return true;
  }
  return false;
}

}  // namespace carrt::spatial
