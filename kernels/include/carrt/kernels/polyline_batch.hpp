#pragma once
// Ranking costs of CE waypoint polylines, one polyline per SIMD lane. Each
// segment of lane l is walked in K_l = ceil(len_l / max_step) equal steps (lanes
// with fewer steps are masked), so a lane's cost depends on its own polyline
// only and the batch equals the scalar instantiation. These costs only rank CE
// samples, so where lanes gather they read the single-precision PairGrid2 (two
// gathers per lookup instead of four; RankGrid2); the tree's edge costs come
// from the exact segment kernels.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "carrt/kernels/grid.hpp"
#include "carrt/kernels/segment_cost.hpp"
#include "carrt/kernels/simd.hpp"

namespace carrt::kernels {

/// The share of a map's mean |value| per metre that ranking_step lets the
/// midpoint rule's error bound reach. At 1 % the shared P1 maps rank with steps of
/// 7.7-8.9 cells, which cut one thread's time to 5 % of c_ref on the eight shared
/// P1 scenarios by 48 % against one cell (sum of the medians over eight seeds, both
/// builds in one sitting) with 0.1 s gaps no worse (docs/performance.md, "A CE
/// ranking step from the map's curvature").
inline constexpr double kRankingTolerance = 0.01;

/// The CE waypoint ranking's midpoint step on an integral cost map: the longest
/// step whose midpoint-rule error bound along any line, h^2 M / 24 per metre,
/// stays within `tolerance` of the map's mean |value|. M bounds the bilinear
/// map's curvature along every line: max(|f_xx|, |f_yy|) from the grid's second
/// differences (the slope jumps at cell edges, spread over their cell) plus the
/// largest |f_xy| of a cell. On smooth maps the worst error seen is about a
/// seventh of the bound (tests/kernels_batch_test.cc, RankingStep).
/// Never below one grid cell (the finest step, which rough maps get), at most
/// the map's diagonal (a plane has M = 0: one step per segment is exact). The
/// ranking only orders CE samples, so the step changes which sample wins, never a
/// reported cost. O(cells).
inline double ranking_step(const Grid2& g, double tolerance = kRankingTolerance) {
  const double hx = g.hx(), hy = g.hy(), cell = std::min(hx, hy);
  const double diagonal = planar_length(g.xmax - g.xmin, g.ymax - g.ymin);
  const GridCurvature k = grid_curvature(g);
  const double curvature = std::fmax(k.fxx / (hx * hx), k.fyy / (hy * hy)) + k.fxy / (hx * hy);
  const double rate = k.mean_abs;
  // A map no loader accepts (NaN or infinite values) gets the finest step.
  if (!std::isfinite(rate) || !std::isfinite(curvature)) return cell;
  if (!(curvature > 0)) return std::fmax(cell, diagonal);
  return std::clamp(std::sqrt(24.0 * tolerance * rate / curvature), cell,
                    std::fmax(cell, diagonal));
}

/// Integral cost by the midpoint rule with steps of at most max_step (the
/// planners use ranking_step of the map; the error is second order on smooth maps).
struct IntegralPolylineCost {
  const RankGrid2* map;
  double epsilon;
  double max_step;
  template <class T, class M>
  T segment(T ax, T ay, T bx, T by, T len, T steps, double max_k, M active) const {
    using namespace simd;
    T sum(0.0);
    const T dx = bx - ax, dy = by - ay;
    for (double k = 0; k < max_k; k += 1.0) {
      const auto on = active & (T(k) < steps);
      const T t = (T(k) + 0.5) / steps;
      sum = sum + select(on, bilinear(*map, ax + t * dx, ay + t * dy), T(0.0));
    }
    return sum * len / steps + len * epsilon;
  }
};

/// Mechanical work with steps of at most max_step (the planners rank with one
/// grid cell; edges use the exact kernel).
struct WorkPolylineCost {
  const RankGrid2* height;
  MechanicalWorkParams params;
  double max_step;
  template <class T, class M>
  T segment(T ax, T ay, T bx, T by, T len, T steps, double max_k, M active) const {
    using namespace simd;
    const T dx = bx - ax, dy = by - ay, ds = len / steps;
    T h0 = bilinear(*height, ax, ay), sum(0.0);
    for (double k = 1; k <= max_k; k += 1.0) {
      const auto on = active & (T(k) <= steps);
      const T t = T(k) / steps;
      const T h1 = bilinear(*height, ax + t * dx, ay + t * dy);
      sum = sum + select(on, mechanical_work_step(params, ds, h1 - h0), T(0.0));
      h0 = h1;
    }
    return sum;
  }
};

namespace detail {
inline double steps_for(double len, double max_step) {
  const double k = std::ceil(len / max_step - 1e-9);
  return k > 1.0 ? k : 1.0;  // std::fmax(1, k) (NaN gives 1), inline: fmax is a libm call here
}
}  // namespace detail

/// Cost of one polyline pts[0..n) (x, y interleaved) with the given model; the
/// scalar reference of polyline_costs_batch.
template <class Model>
double polyline_cost(const Model& model, const double* pts, std::size_t n) {
  double total = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double ax = pts[2 * i - 2], ay = pts[2 * i - 1], bx = pts[2 * i], by = pts[2 * i + 1];
    const double len = planar_length(bx - ax, by - ay);
    if (len == 0.0) continue;
    const double k = detail::steps_for(len, model.max_step);
    total += model.segment(ax, ay, bx, by, len, k, k, true);
  }
  return total;
}

/// Costs of `count` <= simd::kLanes polylines of n points each; lane l's points
/// are pts[l][0..2n). out[l] receives the cost. A batch costs as much with few
/// lanes as with all, so up to half a batch the polylines go one by one
/// (BM_CeExtend/1 took 4 % less with the CE's two trailing pairs of 100
/// samples scalar, docs/performance.md); the two forms agree to rounding.
template <class Model>
void polyline_costs_batch(const Model& model, const double* const* pts, std::size_t count,
                          std::size_t n, double* out) {
  if (!simd::kGathersPay || count <= simd::kLanes / 2) {
    for (std::size_t l = 0; l < count; ++l) out[l] = polyline_cost(model, pts[l], n);
    return;
  }
  using simd::Batch;
  using simd::kLanes;
  alignas(64) std::array<double, kLanes> ax{}, ay{}, bx{}, by{}, len{}, steps{};
  Batch total(0.0);
  for (std::size_t i = 1; i < n; ++i) {
    double max_k = 0;
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::size_t src = l < count ? l : 0;
      ax[l] = pts[src][2 * i - 2];
      ay[l] = pts[src][2 * i - 1];
      bx[l] = pts[src][2 * i];
      by[l] = pts[src][2 * i + 1];
      len[l] = planar_length(bx[l] - ax[l], by[l] - ay[l]);
      steps[l] = detail::steps_for(len[l], model.max_step);
      if (l < count) max_k = std::fmax(max_k, steps[l]);
    }
    const Batch L = simd::load(len.data());
    const simd::Mask nonzero = L > 0.0;
    const Batch c =
        model.segment(simd::load(ax.data()), simd::load(ay.data()), simd::load(bx.data()),
                      simd::load(by.data()), L, simd::load(steps.data()), max_k, nonzero);
    total = total + simd::select(nonzero, c, Batch(0.0));
  }
  alignas(64) std::array<double, kLanes> o{};
  simd::store(total, o.data());
  for (std::size_t l = 0; l < count; ++l) out[l] = o[l];
}

/// IntegralEdgeBound::lower for the segments (ax[i], ay[i]) -> (bx, by), i < n,
/// several per SIMD batch: the midpoint sums come from polyline_costs_batch on
/// the map's ranking copy `rank`, whose lookups differ from the map's by at most
/// 2^-23 of its largest |value| (PairGrid2), so the margin grows by that much.
inline void integral_edge_bounds(const IntegralEdgeBound& eb, const RankGrid2& rank,
                                 const double* ax, const double* ay, double bx, double by,
                                 std::size_t n, double* out) {
  const IntegralPolylineCost model{&rank, 0.0, eb.step};
  const bool b_inside = eb.contains(bx, by);
  std::array<double, 4 * simd::kLanes> pts{};
  std::array<const double*, simd::kLanes> lane{};
  std::array<double, simd::kLanes> sums{}, lengths{};
  std::array<std::size_t, simd::kLanes> which{};
  for (std::size_t base = 0; base < n;) {
    std::size_t count = 0;
    for (; base < n && count < simd::kLanes; ++base) {
      const double length = planar_length(bx - ax[base], by - ay[base]);
      out[base] = eb.floor_rate() * length;
      if (!(eb.step > 0) || length == 0.0 || !b_inside || !eb.contains(ax[base], ay[base]))
        continue;
      double* q = pts.data() + 4 * count;
      q[0] = ax[base];
      q[1] = ay[base];
      q[2] = bx;
      q[3] = by;
      lane[count] = q;
      lengths[count] = length;
      which[count++] = base;
    }
    if (count == 0) continue;
    polyline_costs_batch(model, lane.data(), count, 2, sums.data());
    for (std::size_t l = 0; l < count; ++l) {
      const std::size_t i = which[l];
      const double length = lengths[l];
      const double s = length / detail::steps_for(length, eb.step);
      const double slack = length * (eb.error_rate(s) + 0x1p-21 * eb.max_abs);
      const double midpoint = sums[l] - slack;
      if (midpoint > out[i]) out[i] = midpoint;
    }
  }
}

}  // namespace carrt::kernels
