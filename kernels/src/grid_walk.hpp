#pragma once
// Walking a straight segment through the cells of a Grid2 (private to kernels/).
#include <algorithm>
#include <cmath>
#include <limits>

#include "carrt/kernels/grid.hpp"

namespace carrt::kernels::detail {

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

/// Calls piece(t0, t1) for consecutive parameter intervals of a -> b inside which
/// the clamped bilinear map restricted to the segment is one polynomial of
/// degree <= 2 (the breakpoints are the grid lines the segment crosses).
template <class F>
void for_each_cell_piece(const Grid2& map, const double a[2], const double b[2], F&& piece) {
  AxisCrossings cx(a[0], b[0], map.xmin, map.hx(), map.cols);
  AxisCrossings cy(a[1], b[1], map.ymin, map.hy(), map.rows);
  double t0 = 0.0;
  while (t0 < 1.0) {
    const double t1 = std::min({cx.peek(), cy.peek(), 1.0});
    if (cx.peek() <= t1) cx.advance();
    if (cy.peek() <= t1) cy.advance();
    if (t1 <= t0) continue;
    piece(t0, t1);
    t0 = t1;
  }
}

}  // namespace carrt::kernels::detail
