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

ObstacleIndex2::ObstacleIndex2(Obstacles2 obstacles) : o_(std::move(obstacles)) {
  std::vector<kernels::CellLists2::Bounds> bounds;
  bounds.reserve(o_.boxes.size() + o_.circles.size());
  for (const Box2& b : o_.boxes) bounds.push_back({b.min[0], b.max[0], b.min[1], b.max[1]});
  for (const Circle2& c : o_.circles)
    bounds.push_back(kernels::padded_disc_bounds(c.center[0], c.center[1], c.radius));
  grid_ = kernels::CellLists2(bounds);
}

template <class BoxTest, class CircleTest>
bool ObstacleIndex2::any_in_cell(std::size_t i, std::size_t j, BoxTest&& box_test,
                                 CircleTest&& circle_test) const {
  for (const std::uint32_t id : grid_.items(i, j))
    if (id < o_.boxes.size() ? box_test(o_.boxes[id])
                             : circle_test(o_.circles[id - o_.boxes.size()]))
      return true;
  return false;
}

bool ObstacleIndex2::cell_hits(std::size_t i, std::size_t j, const double a[2],
                               const double b[2]) const {
  return any_in_cell(
      i, j, [&](const Box2& box) { return segment_hits_box(box, a, b); },
      [&](const Circle2& c) { return segment_hits_circle(c, a, b); });
}

bool ObstacleIndex2::contains(double x, double y) const {
  if (!grid_.active()) return o_.contains(x, y);
  if (!grid_.covers(x, y)) return false;
  return any_in_cell(
      grid_.cell(0, x), grid_.cell(1, y), [&](const Box2& box) { return point_in_box(box, x, y); },
      [&](const Circle2& c) { return point_in_circle(c, x, y); });
}

bool ObstacleIndex2::segment_hits(const double a[2], const double b[2]) const {
  if (!grid_.active()) return o_.segment_hits(a, b);
  const double x0 = std::min(a[0], b[0]), x1 = std::max(a[0], b[0]);
  const double y0 = std::min(a[1], b[1]), y1 = std::max(a[1], b[1]);
  if (x1 < grid_.lo(0) || x0 > grid_.hi(0) || y1 < grid_.lo(1) || y0 > grid_.hi(1)) return false;
  const std::size_t i0 = grid_.cell(0, x0), i1 = grid_.cell(0, x1);
  const std::size_t j0 = grid_.cell(1, y0), j1 = grid_.cell(1, y1);
  if ((i1 - i0 + 1) * (j1 - j0 + 1) <= 16) {  // a short segment: every cell of its box
    for (std::size_t j = j0; j <= j1; ++j)
      for (std::size_t i = i0; i <= i1; ++i)
        if (cell_hits(i, j, a, b)) return true;
    return false;
  }
  // Walk the slabs of the longer axis u; across it (axis w) the segment moves at
  // most one slab width per slab, so rounding moves it far less than a cell, and
  // one cell of margin either side covers it.
  const int u = std::fabs(b[0] - a[0]) * grid_.inv_cell_size(0) >=
                        std::fabs(b[1] - a[1]) * grid_.inv_cell_size(1)
                    ? 0
                    : 1;
  const int w = 1 - u;
  const double du = b[u] - a[u], dw = b[w] - a[w];
  const std::size_t s0 = u == 0 ? i0 : j0, s1 = u == 0 ? i1 : j1;
  for (std::size_t s = s0; s <= s1; ++s) {
    const double u_lo = grid_.lo(u) + static_cast<double>(s) * grid_.cell_size(u);
    const double u_hi = u_lo + grid_.cell_size(u);
    double ta = (u_lo - a[u]) / du, tb = (u_hi - a[u]) / du;
    if (ta > tb) std::swap(ta, tb);
    ta = std::clamp(ta, 0.0, 1.0);
    tb = std::clamp(tb, 0.0, 1.0);
    const double wa = a[w] + ta * dw, wb = a[w] + tb * dw;
    std::size_t c0 = grid_.cell(w, std::min(wa, wb)), c1 = grid_.cell(w, std::max(wa, wb));
    c0 = c0 > 0 ? c0 - 1 : 0;
    c1 = std::min(c1 + 1, grid_.cells(w) - 1);
    for (std::size_t c = c0; c <= c1; ++c)
      if (u == 0 ? cell_hits(s, c, a, b) : cell_hits(c, s, a, b)) return true;
  }
  return false;
}

}  // namespace carrt::spatial
