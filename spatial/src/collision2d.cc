#include "carrt/spatial/collision2d.hpp"

#include <algorithm>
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

}  // namespace carrt::spatial
