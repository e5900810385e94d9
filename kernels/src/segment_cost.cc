#include "carrt/kernels/segment_cost.hpp"

#include "grid_walk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace carrt::kernels {

double line_integral_exact(const Grid2& map, const double a[2], const double b[2]) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length = std::hypot(dx, dy);
  if (length == 0.0) return 0.0;
  double f0 = map.sample(a[0], a[1]);
  double sum = 0.0;
  detail::for_each_cell_piece(map, a, b, [&](double t0, double t1) {
    const double tm = 0.5 * (t0 + t1);
    const double fm = map.sample(a[0] + tm * dx, a[1] + tm * dy);
    const double f1 = t1 >= 1.0 ? map.sample(b[0], b[1]) : map.sample(a[0] + t1 * dx, a[1] + t1 * dy);
    sum += (t1 - t0) * (f0 + 4.0 * fm + f1);
    f0 = f1;
  });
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
  double h_prev = height.sample(a[0], a[1]);
  double sum = 0.0;
  // Steps never straddle a grid line: there the bilinear map has a kink and the
  // positive part of a straddling step would drop climbing work.
  detail::for_each_cell_piece(height, a, b, [&](double t0, double t1) {
    const double piece = (t1 - t0) * length;
    const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(piece / p.max_step - 1e-9)));
    const double ds = piece / static_cast<double>(n);
    for (std::size_t k = 1; k <= n; ++k) {
      const double t = k == n ? t1 : t0 + (t1 - t0) * static_cast<double>(k) / static_cast<double>(n);
      const double h = t >= 1.0 ? height.sample(b[0], b[1]) : height.sample(a[0] + t * dx, a[1] + t * dy);
      sum += mechanical_work_step(p, ds, h - h_prev);
      h_prev = h;
    }
  });
  return sum;
}

}  // namespace carrt::kernels
