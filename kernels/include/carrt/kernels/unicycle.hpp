#pragma once
// Unicycle motion-primitive rollouts (paper Section VII-A1) for CARRT*(M).
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace carrt::kernels {

struct UnicycleParams {
  double speed = 2.0;                 // constant translational speed v, m/s
  double dt = 0.01;                   // integration step, s
  double u_max = 1.5707963267948966;  // bound on |angular velocity|, rad/s
  double t_max = 1e9;                 // bound on one primitive's duration, s
};

/// Rolls out m primitives (u_j, t_j) = (prim[2j], prim[2j+1]) from (x0, y0, theta0)
/// with forward Euler at dt: x += v cos(theta) dt, y += v sin(theta) dt,
/// theta += u dt. Controls are clamped to [-u_max, u_max], durations to
/// [0, t_max] and rounded to whole steps. step_cost(x0, y0, x1, y1) is summed
/// over the steps; feasible(x, y) is checked at every reached point and the
/// rollout stops with +inf at the first infeasible one. If `points` is given,
/// the visited positions (including the start) are appended as x, y pairs.
/// Returns the accumulated cost. O(total steps).
template <class StepCost, class Feasible>
double rollout_unicycle(const UnicycleParams& p, double x0, double y0, double theta0,
                        const double* prim, std::size_t m, StepCost&& step_cost,
                        Feasible&& feasible, std::vector<double>* points = nullptr) {
  double x = x0, y = y0, th = theta0, cost = 0.0;
  if (points) {
    points->push_back(x);
    points->push_back(y);
  }
  const double step = p.speed * p.dt;
  for (std::size_t j = 0; j < m; ++j) {
    const double u = std::fmax(-p.u_max, std::fmin(p.u_max, prim[2 * j]));
    const double t = std::fmax(0.0, std::fmin(p.t_max, prim[2 * j + 1]));
    const auto n = static_cast<long>(std::lround(t / p.dt));
    for (long k = 0; k < n; ++k) {
      const double nx = x + step * std::cos(th);
      const double ny = y + step * std::sin(th);
      th += u * p.dt;
      if (!feasible(nx, ny)) return std::numeric_limits<double>::infinity();
      cost += step_cost(x, y, nx, ny);
      x = nx;
      y = ny;
      if (points) {
        points->push_back(x);
        points->push_back(y);
      }
    }
  }
  return cost;
}

}  // namespace carrt::kernels
