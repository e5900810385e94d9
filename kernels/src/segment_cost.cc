#include "carrt/kernels/segment_cost.hpp"

#include "grid_walk.hpp"

#include <algorithm>
#include <array>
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

void line_integral_exact_batch(const Grid2& map, const double* ax, const double* ay, const double* bx,
                               const double* by, std::size_t n, double* out) {
  using simd::Batch;
  using simd::kLanes;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::size_t base = 0; base < n; base += kLanes) {
    const std::size_t count = std::min(kLanes, n - base);
    alignas(64) std::array<double, kLanes> a0{}, a1{}, d0{}, d1{}, len{}, xn{}, xs{}, xe{}, yn{}, ys{}, ye{}, t_start{};
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::size_t i = base + (l < count ? l : 0);
      a0[l] = ax[i];
      a1[l] = ay[i];
      d0[l] = bx[i] - ax[i];
      d1[l] = by[i] - ay[i];
      len[l] = std::hypot(d0[l], d1[l]);
      const detail::AxisCrossings cx(ax[i], bx[i], map.xmin, map.hx(), map.cols);
      const detail::AxisCrossings cy(ay[i], by[i], map.ymin, map.hy(), map.rows);
      xn[l] = cx.t_next;
      xs[l] = cx.t_step;
      xe[l] = cx.t_end;
      yn[l] = cy.t_next;
      ys[l] = cy.t_step;
      ye[l] = cy.t_end;
      t_start[l] = (l < count && len[l] > 0) ? 0.0 : 1.0;  // idle lanes start finished
    }
    const Batch pax = simd::load(a0.data()), pay = simd::load(a1.data());
    const Batch dx = simd::load(d0.data()), dy = simd::load(d1.data());
    Batch txn = simd::load(xn.data()), tyn = simd::load(yn.data());
    const Batch txs = simd::load(xs.data()), txe = simd::load(xe.data());
    const Batch tys = simd::load(ys.data()), tye = simd::load(ye.data());
    Batch t0 = simd::load(t_start.data());
    Batch f0 = bilinear(map, pax, pay);
    const Batch fb = bilinear(map, pax + dx, pay + dy);
    Batch sum(0.0);
    simd::Mask active = t0 < 1.0;
    while (simd::any(active)) {
      const Batch px = simd::select(txn < txe, txn, Batch(kInf));
      const Batch py = simd::select(tyn < tye, tyn, Batch(kInf));
      const Batch t1 = simd::vmin(simd::vmin(px, py), Batch(1.0));
      txn = simd::select(px <= t1, txn + txs, txn);
      tyn = simd::select(py <= t1, tyn + tys, tyn);
      const simd::Mask step = active & (t1 > t0);
      const Batch tm = (t0 + t1) * 0.5;
      const Batch fm = bilinear(map, pax + tm * dx, pay + tm * dy);
      const Batch f1 = simd::select(t1 >= 1.0, fb, bilinear(map, pax + t1 * dx, pay + t1 * dy));
      sum = sum + simd::select(step, (t1 - t0) * (f0 + 4.0 * fm + f1), Batch(0.0));
      f0 = simd::select(step, f1, f0);
      t0 = simd::select(step, t1, t0);
      active = t0 < 1.0;
    }
    alignas(64) std::array<double, kLanes> o{};
    simd::store(sum * simd::load(len.data()) / 6.0, o.data());
    for (std::size_t l = 0; l < count; ++l) out[base + l] = o[l];
  }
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
