#include "carrt/kernels/segment_cost.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace carrt::kernels {
namespace {

// Parameter values t in (0,1) where a + t (b - a) crosses the grid lines of one axis,
// walked in increasing order.
struct AxisCrossings {
  double t_next = std::numeric_limits<double>::infinity();
  double t_step = std::numeric_limits<double>::infinity();
  double t_end = std::numeric_limits<double>::infinity();

  AxisCrossings(double a, double b, double lo, double h, std::size_t n) {
    const double d = b - a;
    if (d == 0.0) return;
    const double hi = lo + h * static_cast<double>(n - 1);
    // Restrict to the part of the segment inside [lo, hi]; outside, the clamped map is
    // constant along this axis and contributes no breakpoints except the bounds.
    const double g0 = (a - lo) / h;
    double first_line;
    if (d > 0) {
      first_line = std::floor(g0) + 1.0;
      if (g0 < 0) first_line = 0.0;
    } else {
      first_line = std::ceil(g0) - 1.0;
      if (g0 > static_cast<double>(n - 1)) first_line = static_cast<double>(n - 1);
    }
    const double x_line = lo + first_line * h;
    t_next = (x_line - a) / d;
    t_step = h / std::abs(d);
    const double x_last = d > 0 ? hi : lo;
    t_end = (x_last - a) / d + 0.5 * t_step;  // beyond the last line there are no more
    if (t_next < 0) t_next = 0;               // guards rounding at exact grid lines
  }
  double peek() const { return t_next < t_end ? t_next : std::numeric_limits<double>::infinity(); }
  void advance() { t_next += t_step; }
};

}  // namespace

double line_integral_exact(const Grid2& map, const double a[2], const double b[2]) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length = std::hypot(dx, dy);
  if (length == 0.0) return 0.0;
  AxisCrossings cx(a[0], b[0], map.xmin, map.hx(), map.cols);
  AxisCrossings cy(a[1], b[1], map.ymin, map.hy(), map.rows);
  double t0 = 0.0;
  double f0 = map.sample(a[0], a[1]);
  double sum = 0.0;
  while (t0 < 1.0) {
    double t1 = std::min({cx.peek(), cy.peek(), 1.0});
    if (cx.peek() <= t1) cx.advance();
    if (cy.peek() <= t1) cy.advance();
    if (t1 <= t0) continue;
    const double tm = 0.5 * (t0 + t1);
    const double fm = map.sample(a[0] + tm * dx, a[1] + tm * dy);
    const double f1 = t1 >= 1.0 ? map.sample(b[0], b[1]) : map.sample(a[0] + t1 * dx, a[1] + t1 * dy);
    sum += (t1 - t0) * (f0 + 4.0 * fm + f1);
    t0 = t1;
    f0 = f1;
  }
  return sum * length / 6.0;
}

double line_integral_midpoint(const Grid2& map, const double a[2], const double b[2],
                              std::size_t steps) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length = std::hypot(dx, dy);
  double sum = 0.0;
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = (static_cast<double>(k) + 0.5) / static_cast<double>(steps);
    sum += map.sample(a[0] + t * dx, a[1] + t * dy);
  }
  return sum * length / static_cast<double>(steps);
}

double mechanical_work_segment(const Grid2& height, const MechanicalWorkParams& p,
                               const double a[2], const double b[2]) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length = std::hypot(dx, dy);
  if (length == 0.0) return 0.0;
  const auto n = static_cast<std::size_t>(std::ceil(length / p.max_step - 1e-9));
  const double ds = length / static_cast<double>(n);
  double h_prev = height.sample(a[0], a[1]);
  double sum = 0.0;
  for (std::size_t k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(n);
    const double h = k == n ? height.sample(b[0], b[1]) : height.sample(a[0] + t * dx, a[1] + t * dy);
    sum += mechanical_work_step(p, ds, h - h_prev);
    h_prev = h;
  }
  return sum;
}

}  // namespace carrt::kernels
