#include "carrt/kernels/segment_cost.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "grid_walk.hpp"

namespace carrt::kernels {

namespace {
// Where a piece of the segment lies along one axis, as the local cell coordinate
// w(t) = w0 + sw t in [0, 1] of cell `cell`; outside the grid the clamped map is
// constant along the axis (sw = 0).
struct AxisPiece {
  std::size_t cell;
  double w0, sw;
};

AxisPiece axis_piece(double a, double d, double tm, double lo, double inv_h, std::size_t n) {
  const double g_mid = (a + tm * d - lo) * inv_h;
  if (g_mid <= 0.0) return {0, 0.0, 0.0};
  const double last = static_cast<double>(n - 1);
  if (g_mid >= last) return {n - 2, 1.0, 0.0};
  const auto cell = std::min(static_cast<std::size_t>(g_mid), n - 2);
  return {cell, (a - lo) * inv_h - static_cast<double>(cell), d * inv_h};
}

// The clamped bilinear map along a + t d inside the cell piece [t0, t1], as
// c0 + c1 t + c2 t^2 (one polynomial per piece, in the segment's own t).
struct CellQuadratic {
  double c0, c1, c2;
};

// Always inlined: left to GCC it stayed a call per cell piece, and the scalar
// kernels took 5-20 % longer (docs/performance.md, edge costs).
[[gnu::always_inline]] inline CellQuadratic cell_quadratic(const Grid2& map, const double a[2],
                                                           double dx, double dy, double t0,
                                                           double t1, double inv_hx,
                                                           double inv_hy) {
  const double tm = 0.5 * (t0 + t1);
  const AxisPiece px = axis_piece(a[0], dx, tm, map.xmin, inv_hx, map.cols);
  const AxisPiece py = axis_piece(a[1], dy, tm, map.ymin, inv_hy, map.rows);
  const double* r0 = &map.values[py.cell * map.cols + px.cell];
  const double* r1 = r0 + map.cols;
  const double A = r0[0], B = r0[1] - r0[0], C = r1[0] - r0[0], E = r1[1] - r1[0] - r0[1] + r0[0];
  return {A + B * px.w0 + C * py.w0 + E * px.w0 * py.w0,
          B * px.sw + C * py.sw + E * (px.w0 * py.sw + py.w0 * px.sw), E * px.sw * py.sw};
}
}  // namespace

double line_integral_exact(const Grid2& map, const double a[2], const double b[2]) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length = planar_length(dx, dy);
  if (length == 0.0) return 0.0;
  const double inv_hx = static_cast<double>(map.cols - 1) / (map.xmax - map.xmin);
  const double inv_hy = static_cast<double>(map.rows - 1) / (map.ymax - map.ymin);
  double sum = 0.0;
  // Inside one cell the bilinear map along the line is c0 + c1 t + c2 t^2:
  // integrate it in closed form from the cell's four corner values.
  detail::for_each_cell_piece(map, a, b, [&](double t0, double t1) {
    const auto [c0, c1, c2] = cell_quadratic(map, a, dx, dy, t0, t1, inv_hx, inv_hy);
    const double s1 = t1 + t0, s2 = t1 * t1 + t1 * t0 + t0 * t0;
    sum += (t1 - t0) * (c0 + c1 * s1 * 0.5 + c2 * s2 / 3.0);
  });
  return sum * length;
}

void line_integral_exact_batch(const Grid2& map, const double* ax, const double* ay,
                               const double* bx, const double* by, std::size_t n, double* out) {
  if constexpr (!simd::kGathersPay) {
    for (std::size_t i = 0; i < n; ++i) {
      const double a[2] = {ax[i], ay[i]}, b[2] = {bx[i], by[i]};
      out[i] = line_integral_exact(map, a, b);
    }
    return;
  }
  using simd::Batch;
  using simd::kLanes;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::size_t base = 0; base < n; base += kLanes) {
    const std::size_t count = std::min(kLanes, n - base);
    alignas(64) std::array<double, kLanes> a0{}, a1{}, d0{}, d1{}, len{}, xn{}, xs{}, xe{}, yn{},
        ys{}, ye{}, t_start{};
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::size_t i = base + (l < count ? l : 0);
      a0[l] = ax[i];
      a1[l] = ay[i];
      d0[l] = bx[i] - ax[i];
      d1[l] = by[i] - ay[i];
      len[l] = planar_length(d0[l], d1[l]);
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
    Batch sum(0.0);
    const double inv_hx = static_cast<double>(map.cols - 1) / (map.xmax - map.xmin);
    const double inv_hy = static_cast<double>(map.rows - 1) / (map.ymax - map.ymin);
    // The same closed form per cell as line_integral_exact, one segment per lane.
    auto axis = [](const Batch& a, const Batch& d, const Batch& tm, double lo, double inv_h,
                   std::size_t points, Batch& cell, Batch& w0, Batch& sw) {
      const Batch g_mid = (a + tm * d - lo) * inv_h;
      const double last = static_cast<double>(points - 1);
      const simd::Mask below = g_mid <= 0.0, above = g_mid >= last;
      const Batch inside_cell = simd::vmin(simd::vfloor(g_mid), Batch(last - 1.0));
      cell = simd::select(below, Batch(0.0), simd::select(above, Batch(last - 1.0), inside_cell));
      w0 = simd::select(below, Batch(0.0),
                        simd::select(above, Batch(1.0), (a - lo) * inv_h - inside_cell));
      sw = simd::select(below | above, Batch(0.0), d * inv_h);
    };
    const auto cols = static_cast<std::int64_t>(map.cols);
    const double* v = map.values.data();
    simd::Mask active = t0 < 1.0;
    while (simd::any(active)) {
      const Batch px = simd::select(txn < txe, txn, Batch(kInf));
      const Batch py = simd::select(tyn < tye, tyn, Batch(kInf));
      const Batch t1 = simd::vmin(simd::vmin(px, py), Batch(1.0));
      txn = simd::select(px <= t1, txn + txs, txn);
      tyn = simd::select(py <= t1, tyn + tys, tyn);
      const simd::Mask step = active & (t1 > t0);
      const Batch tm = (t0 + t1) * 0.5;
      Batch cx, ux, sux, cy, uy, suy;
      axis(pax, dx, tm, map.xmin, inv_hx, map.cols, cx, ux, sux);
      axis(pay, dy, tm, map.ymin, inv_hy, map.rows, cy, uy, suy);
      const auto idx = simd::to_index(cy) * cols + simd::to_index(cx);
      const Batch v00 = simd::gather(v, idx), v01 = simd::gather(v, idx + 1);
      const Batch v10 = simd::gather(v, idx + cols), v11 = simd::gather(v, idx + cols + 1);
      const Batch B = v01 - v00, C = v10 - v00, E = v11 - v10 - v01 + v00;
      const Batch c0 = v00 + B * ux + C * uy + E * ux * uy;
      const Batch c1 = B * sux + C * suy + E * (ux * suy + uy * sux);
      const Batch c2 = E * sux * suy;
      const Batch s1 = t1 + t0, s2 = t1 * t1 + t1 * t0 + t0 * t0;
      sum = sum + simd::select(step, (t1 - t0) * (c0 + c1 * s1 * 0.5 + c2 * s2 / 3.0), Batch(0.0));
      t0 = simd::select(step, t1, t0);
      active = t0 < 1.0;
    }
    alignas(64) std::array<double, kLanes> o{};
    simd::store(sum * simd::load(len.data()), o.data());
    for (std::size_t l = 0; l < count; ++l) out[base + l] = o[l];
  }
}

IntegralEdgeBound make_integral_edge_bound(const Grid2& g, double tolerance) {
  IntegralEdgeBound b;
  const double hx = g.hx(), hy = g.hy();
  const GridCurvature k = grid_curvature(g);
  const double lo = k.min_value, fxx = k.fxx, fyy = k.fyy, fxy = k.fxy;
  b.max_abs = k.max_abs;
  b.min_value = lo;
  b.xmin = g.xmin;
  b.xmax = g.xmax;
  b.ymin = g.ymin;
  b.ymax = g.ymax;
  // A slope jump at a vertical grid line is |u_x| times the x-slope's change there,
  // at most fxx / hx; the same for rows. Both are at most curv_edge * cell.
  b.curv_edge = std::fmax(fxx / (hx * hx), fyy / (hy * hy));
  b.curv_xy = fxy / (hx * hy);
  b.diagonal = planar_length(hx, hy);
  const double rate = k.mean_abs;
  const double cell = std::fmin(hx, hy);
  const double span = planar_length(g.xmax - g.xmin, g.ymax - g.ymin);
  if (!std::isfinite(rate) || !std::isfinite(b.curv_edge) || !std::isfinite(b.curv_xy) ||
      !std::isfinite(lo)) {
    b.step = 0;  // never loaded (NaN or infinite values): the bound falls back to min_value
    b.min_value = std::isfinite(lo) ? lo : 0.0;
    b.max_abs = 0.0;  // a finite floor_rate(): an infinite one times a zero length is NaN
    return b;
  }
  // Error rate per metre at step s: s^2 (curv_xy / 24 + curv_edge / 8) + s curv_edge d / 8.
  const double qa = b.curv_xy / 24 + b.curv_edge / 8, qb = b.curv_edge * b.diagonal / 8;
  const double target = tolerance * rate;
  double s = span;
  if (qa > 0 || qb > 0) {
    s = qa > 0 ? (-qb + std::sqrt(qb * qb + 4 * qa * target)) / (2 * qa) : target / qb;
  }
  b.step = std::clamp(s, cell, std::fmax(cell, span));
  return b;
}

double IntegralEdgeBound::lower(const Grid2& map, const double a[2], const double b[2]) const {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length = planar_length(dx, dy);
  const double floor_bound = floor_rate() * length;
  if (!(step > 0) || length == 0.0 || !contains(a[0], a[1]) || !contains(b[0], b[1]))
    return floor_bound;
  // The step count of polyline_costs_batch (detail::steps_for), which the batch form uses.
  const double n = std::fmax(1.0, std::ceil(length / step - 1e-9));
  const double s = length / n;
  return std::fmax(floor_bound, line_integral_midpoint(map, a, b, static_cast<std::size_t>(n)) -
                                    length * error_rate(s));
}

double line_integral_midpoint(const Grid2& map, const double a[2], const double b[2],
                              std::size_t steps) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length = planar_length(dx, dy);
  double sum = 0.0;
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = (static_cast<double>(k) + 0.5) / static_cast<double>(steps);
    sum += map.sample(a[0] + t * dx, a[1] + t * dy);
  }
  return sum * length / static_cast<double>(steps);
}

double mechanical_work_segment_sampled(const Grid2& height, const MechanicalWorkParams& p,
                                       const double a[2], const double b[2]) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length = planar_length(dx, dy);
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
      const double t =
          k == n ? t1 : t0 + (t1 - t0) * static_cast<double>(k) / static_cast<double>(n);
      const double h =
          t >= 1.0 ? height.sample(b[0], b[1]) : height.sample(a[0] + t * dx, a[1] + t * dy);
      sum += mechanical_work_step(p, ds, h - h_prev);
      h_prev = h;
    }
  });
  return sum;
}

namespace {
// The mean of sqrt(1 + u^2) over u in [u0, u1]: the 3-D length of a piece per
// unit of horizontal length when the slope u runs linearly from u0 to u1.
// 1 + u^2 cannot overflow: the loader's limits (|h| <= 1e15, cells >= 1e-5 of a
// space whose sides are >= 1e-100) keep |u| below ~1e121.
inline double mean_secant(double u0, double u1) {
  const double du = u1 - u0, mid = 0.5 * (u0 + u1);
  const double s2 = 1.0 + mid * mid, s = std::sqrt(s2);
  if (std::fabs(du) < 0.05 * s) {
    // The closed form below would subtract two nearly equal values here. The
    // mean of an analytic f over [mid - du/2, mid + du/2] is f + f'' du^2 / 24
    // + O(du^4); f'' = 1 / s^3, and the next term is below 4e-9 relative.
    return s + du * du / (24.0 * s * s2);
  }
  // The antiderivative of sqrt(1 + u^2) is (u sqrt(1 + u^2) + asinh u) / 2.
  const auto g = [](double u) { return 0.5 * (u * std::sqrt(1.0 + u * u) + std::asinh(u)); };
  return (g(u1) - g(u0)) / du;
}
}  // namespace

double mechanical_work_segment(const Grid2& height, const MechanicalWorkParams& p,
                               const double a[2], const double b[2]) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length = planar_length(dx, dy);
  if (length == 0.0) return 0.0;
  const double inv_hx = static_cast<double>(height.cols - 1) / (height.xmax - height.xmin);
  const double inv_hy = static_cast<double>(height.rows - 1) / (height.ymax - height.ymin);
  const double mg = p.mass * MechanicalWorkParams::kGravity, drag = p.drag_force();
  const double inv_length = 1.0 / length;
  // The energy rate per horizontal metre at slope u is
  // q(u) = mg (u + mu) + F sqrt(1 + u^2), with F >= 0 the drag.
  const auto climbing = [&](double u) {
    return u + p.mu >= 0.0 ? mg * (u + p.mu) + drag > 0.0
                           : mg * (u + p.mu) + drag * std::sqrt(1.0 + u * u) > 0.0;
  };
  // The slopes where q changes sign (at most two; squaring q = 0 gives
  // (mg^2 - F^2) u^2 + 2 mg^2 mu u + mg^2 mu^2 - F^2 = 0, whose discriminant is
  // 4 F^2 (mg^2 (1 + mu^2) - F^2)). A root that squaring added only splits a
  // piece where the sign does not change, which costs nothing.
  std::array<double, 2> roots{};
  std::size_t n_roots = 0;
  {
    const double m2 = mg * mg, f2 = drag * drag, disc = m2 * (1.0 + p.mu * p.mu) - f2;
    const double lead = m2 - f2;
    if (disc >= 0.0 && lead != 0.0) {
      const double w = drag * std::sqrt(disc);
      roots = {(-m2 * p.mu - w) / lead, (-m2 * p.mu + w) / lead};
      n_roots = 2;
    } else if (lead == 0.0 && p.mu != 0.0) {  // mg = F: the one root of a linear equation
      roots[0] = -(m2 * p.mu * p.mu - f2) / (2.0 * m2 * p.mu);
      n_roots = 1;
    }
  }
  double work = 0.0;
  // Inside one cell piece the height along the line is h(t) = c0 + c1 t + c2 t^2
  // (see line_integral_exact), so the slope u(t) = (c1 + 2 c2 t) / length is
  // linear in t: cut the piece where q(u(t)) changes sign and integrate q in
  // closed form over the climbing parts. This is the limit of ever finer steps,
  // which mechanical_work_segment_sampled approaches from below.
  const auto add = [&](double c1, double c2, double ta, double tb, double ua, double ub) {
    if (!(tb > ta) || !climbing(0.5 * (ua + ub))) return;
    const double ds = (tb - ta) * length, dh = (tb - ta) * (c1 + c2 * (ta + tb));
    work += mg * (dh + p.mu * ds) + drag * ds * mean_secant(ua, ub);
  };
  detail::for_each_cell_piece(height, a, b, [&](double t0, double t1) {
    const auto [c0, c1, c2] = cell_quadratic(height, a, dx, dy, t0, t1, inv_hx, inv_hy);
    const double u0 = (c1 + 2.0 * c2 * t0) * inv_length, u1 = (c1 + 2.0 * c2 * t1) * inv_length;
    const double lo = std::min(u0, u1), hi = std::max(u0, u1);
    // The roots strictly inside (lo, hi), in the order the piece meets them.
    std::array<double, 2> in{};
    std::size_t n_in = 0;
    for (std::size_t r = 0; r < n_roots; ++r)
      if (roots[r] > lo && roots[r] < hi) in[n_in++] = roots[r];
    if (n_in == 2 && (in[0] > in[1]) != (u0 > u1)) std::swap(in[0], in[1]);
    double ta = t0, ua = u0;
    for (std::size_t r = 0; r < n_in; ++r) {
      const double tb = std::clamp((in[r] * length - c1) / (2.0 * c2), ta, t1);
      add(c1, c2, ta, tb, ua, in[r]);
      ta = tb;
      ua = in[r];
    }
    add(c1, c2, ta, t1, ua, u1);
  });
  return work + p.epsilon * length;
}

}  // namespace carrt::kernels
