#pragma once
// Unicycle rollouts of CE motion-primitive samples, one sample per SIMD lane:
// x, y, theta are integrated at dt while the step cost and the feasibility
// mask are accumulated in the same pass; a batch stops as soon as no lane is
// still running. The plain scalar reference is rollout_unicycle (unicycle.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "carrt/kernels/grid.hpp"
#include "carrt/kernels/planar_feasibility.hpp"
#include "carrt/kernels/segment_cost.hpp"
#include "carrt/kernels/simd.hpp"
#include "carrt/kernels/unicycle.hpp"

namespace carrt::kernels {

/// Integral cost per rollout step, trapezoid rule: (C(p0) + C(p1))/2 ds + eps ds.
/// `carry` holds C at the current point, so each step samples the map once.
struct IntegralStepCost {
  const Grid2* map;
  double epsilon;
  template <class T>
  T start(T x, T y) const {
    return bilinear(*map, x, y);
  }
  template <class T>
  T step(T& carry, T x1, T y1, double ds) const {
    const T c1 = bilinear(*map, x1, y1);
    const T r = ((carry + c1) * 0.5 + epsilon) * ds;
    carry = c1;
    return r;
  }
};

/// Mechanical work per rollout step (carry = height at the current point).
struct WorkStepCost {
  const Grid2* height;
  MechanicalWorkParams params;
  template <class T>
  T start(T x, T y) const {
    return bilinear(*height, x, y);
  }
  template <class T>
  T step(T& carry, T x1, T y1, double ds) const {
    const T h1 = bilinear(*height, x1, y1);
    const T dh = h1 - carry;
    carry = h1;
    return mechanical_work_step(params, ds, dh);
  }
};

namespace detail {
/// The body of rollout_unicycle_batch, for one choice of the feasibility test
/// (kIndexed: PlanarFeasibility's cell index is active), so the step loop holds
/// no branch on it. Inlined into both branches of the caller: against the scan
/// alone, BM_Rollout_Batch measured a branch per step 7 % slower, two calls
/// 5 %, and this 1-2 % (the layout noise of any change there).
template <bool kIndexed, class StepCost>
[[gnu::always_inline]] inline void rollout_unicycle_batch_as(
    const UnicycleParams& p, double x0, double y0, const double* theta, const double* const* prim,
    std::size_t count, std::size_t m, const PlanarFeasibility& feasible, const StepCost& cost_model,
    double* cost, double* end_x, double* end_y) {
  using simd::Batch;
  using simd::kLanes;
  using simd::Mask;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  alignas(64) std::array<double, kLanes> u_now{}, th0{}, total{};
  std::array<std::int64_t, kLanes> next_switch{};
  std::array<std::size_t, kLanes> prim_index{};
  auto steps_of = [&](std::size_t l, std::size_t j) {
    const double t = std::fmax(0.0, std::fmin(p.t_max, prim[l][2 * j + 1]));
    return static_cast<std::int64_t>(std::lround(t / p.dt));
  };
  auto u_of = [&](std::size_t l, std::size_t j) {
    return std::fmax(-p.u_max, std::fmin(p.u_max, prim[l][2 * j]));
  };
  std::int64_t max_total = 0, min_switch = kNever;
  for (std::size_t l = 0; l < kLanes; ++l) {
    if (l >= count) {
      total[l] = 0;
      next_switch[l] = kNever;
      continue;
    }
    th0[l] = theta[l];
    std::int64_t n = 0;
    for (std::size_t j = 0; j < m; ++j) n += steps_of(l, j);
    total[l] = static_cast<double>(n);
    max_total = std::max(max_total, n);
    prim_index[l] = 0;
    next_switch[l] = steps_of(l, 0);
    while (next_switch[l] == 0 && prim_index[l] + 1 < m)
      next_switch[l] += steps_of(l, ++prim_index[l]);
    if (prim_index[l] + 1 == m) next_switch[l] = kNever;  // in the last primitive: no more switches
    u_now[l] = u_of(l, prim_index[l]);
    min_switch = std::min(min_switch, next_switch[l]);
  }
  const double step = p.speed * p.dt;
  Batch x(x0), y(y0), th = simd::load(th0.data()), u = simd::load(u_now.data());
  const Batch total_b = simd::load(total.data());
  Batch carry = cost_model.start(x, y), acc(0.0);
  Mask dead(false);
  for (std::int64_t k = 0; k < max_total; ++k) {
    if (k == min_switch) {  // some lanes enter their next primitive (m times per lane at most)
      min_switch = kNever;
      for (std::size_t l = 0; l < count; ++l) {
        while (k == next_switch[l] && prim_index[l] + 1 < m)
          next_switch[l] += steps_of(l, ++prim_index[l]);
        if (prim_index[l] + 1 == m) next_switch[l] = kNever;
        u_now[l] = u_of(l, prim_index[l]);
        min_switch = std::min(min_switch, next_switch[l]);
      }
      u = simd::load(u_now.data());
    }
    Mask running = (Batch(static_cast<double>(k)) < total_b) & !dead;
    if (!simd::any(running)) break;
    Batch s, c;
    simd::sincos(th, s, c);
    const Batch nx = x + step * c;
    const Batch ny = y + step * s;
    th = th + u * p.dt;
    const Mask ok = feasible.template free_as<kIndexed>(nx, ny);
    dead = dead | (running & !ok);
    running = running & ok;
    Batch next_carry = carry;
    const Batch dc = cost_model.step(next_carry, nx, ny, step);
    carry = simd::select(running, next_carry, carry);
    acc = acc + simd::select(running, dc, Batch(0.0));
    x = simd::select(running, nx, x);
    y = simd::select(running, ny, y);
  }
  alignas(64) std::array<double, kLanes> c_out{}, x_out{}, y_out{};
  simd::store(simd::select(dead, Batch(kInf), acc), c_out.data());
  simd::store(x, x_out.data());
  simd::store(y, y_out.data());
  for (std::size_t l = 0; l < count; ++l) {
    cost[l] = c_out[l];
    end_x[l] = x_out[l];
    end_y[l] = y_out[l];
  }
}
}  // namespace detail

/// Rolls out up to simd::kLanes samples at once. Lane l starts at (x0, y0) with
/// heading theta[l] and applies the m primitives prim[l][2j] (angular velocity,
/// clamped to +-u_max) for prim[l][2j+1] seconds (clamped to [0, t_max], rounded
/// to whole steps). Per lane: cost[l] is the summed step cost, or +inf when a
/// reached point is infeasible; end_x/end_y the last position. Lanes >= count
/// are ignored. Same arithmetic as rollout_unicycle with the same step cost.
template <class StepCost>
void rollout_unicycle_batch(const UnicycleParams& p, double x0, double y0, const double* theta,
                            const double* const* prim, std::size_t count, std::size_t m,
                            const PlanarFeasibility& feasible, const StepCost& cost_model,
                            double* cost, double* end_x, double* end_y) {
  if (feasible.index.active())
    detail::rollout_unicycle_batch_as<true>(p, x0, y0, theta, prim, count, m, feasible, cost_model,
                                            cost, end_x, end_y);
  else
    detail::rollout_unicycle_batch_as<false>(p, x0, y0, theta, prim, count, m, feasible, cost_model,
                                             cost, end_x, end_y);
}

}  // namespace carrt::kernels
