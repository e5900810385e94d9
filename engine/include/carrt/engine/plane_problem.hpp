#pragma once
// The 2-D problems P1 (integral cost over a costmap) and P2 (mechanical work
// over a height map): state space, validity, goal and the cost objectives.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "carrt/engine/cost.hpp"
#include "carrt/engine/scenario.hpp"
#include "carrt/kernels/planar_feasibility.hpp"
#include "carrt/kernels/polyline_batch.hpp"
#include "carrt/kernels/rollout_batch.hpp"
#include "carrt/kernels/segment_cost.hpp"

namespace carrt {

using Point2 = std::array<double, 2>;

/// J(path) = integral of C ds + epsilon * length, C the bilinear costmap (the
/// additive form of the paper's eq. 5). Exact per grid cell.
struct IntegralObjective : AdditiveCost {
  static constexpr bool kSymmetric = true;
  std::shared_ptr<const kernels::Grid2> map;
  std::shared_ptr<const kernels::RankGrid2>
      rank_map;  // map's ranking copy (make_integral_problem sets it)
  double epsilon = 0.01;
  double min_cost = 0.0;   // min of the map, for the heuristic
  double rank_step = 0.0;  // the CE ranking's midpoint step (kernels::ranking_step of the map)
  kernels::IntegralEdgeBound bound;  // edge_bound's parameters (make_integral_problem sets them)
  /// The map's finest grid spacing: the scale of the polish's moves.
  double grid_spacing() const { return std::min(map->hx(), map->hy()); }

  Cost motion_cost(const Point2& a, const Point2& b) const {
    return {kernels::line_integral_exact(*map, a.data(), b.data()) +
            epsilon * kernels::planar_length(b[0] - a[0], b[1] - a[1])};
  }
  Cost heuristic(const Point2& a, const Point2& b) const {
    return {(min_cost + epsilon) * kernels::planar_length(b[0] - a[0], b[1] - a[1])};
  }
  /// A lower bound of motion_cost(a, b) (kernels::IntegralEdgeBound; min_cost *
  /// length where the bound was not prepared). Choose_Parent and rewiring
  /// integrate exactly only the edges it cannot rule out, and still choose the
  /// cheapest candidate and make the same rewires.
  Cost edge_bound(const Point2& a, const Point2& b) const {
    return {bound.lower(*map, a.data(), b.data()) +
            epsilon * kernels::planar_length(b[0] - a[0], b[1] - a[1])};
  }
  /// edge_bound(from[i], to) for i < n, several per SIMD batch (on the ranking
  /// copy, so not the same bits as edge_bound; both are lower bounds).
  void edge_bounds_to(const Point2* const* from, std::size_t n, const Point2& to,
                      double* out) const {
    in_chunks(from, n, to, out, [&](const double* ax, const double* ay, std::size_t c, double* o) {
      kernels::integral_edge_bounds(bound, *rank_map, ax, ay, to[0], to[1], c, o);
    });
  }
  /// Exact costs of the segments from[i] -> to, several per SIMD batch.
  void motion_costs_to(const Point2* const* from, std::size_t n, const Point2& to,
                       double* out) const {
    std::array<double, kChunk> bx, by;
    bx.fill(to[0]);
    by.fill(to[1]);
    in_chunks(from, n, to, out, [&](const double* ax, const double* ay, std::size_t c, double* o) {
      kernels::line_integral_exact_batch(*map, ax, ay, bx.data(), by.data(), c, o);
    });
  }
  /// Segments from[i] -> to in chunks of kChunk on stack buffers (no allocation
  /// per Choose_Parent): f(ax, ay, count, out) fills the integrals of a chunk,
  /// epsilon * length is added here.
  static constexpr std::size_t kChunk = 64;
  template <class F>
  void in_chunks(const Point2* const* from, std::size_t n, const Point2& to, double* out,
                 F&& f) const {
    std::array<double, kChunk> ax, ay;
    for (std::size_t base = 0; base < n; base += kChunk) {
      const std::size_t c = std::min(kChunk, n - base);
      for (std::size_t i = 0; i < c; ++i) {
        ax[i] = (*from[base + i])[0];
        ay[i] = (*from[base + i])[1];
      }
      f(ax.data(), ay.data(), c, out + base);
      for (std::size_t i = 0; i < c; ++i)
        out[base + i] += epsilon * kernels::planar_length(to[0] - ax[i], to[1] - ay[i]);
    }
  }
  /// Cost of one rollout step (trapezoid rule), used only to rank CE samples.
  double step_cost(double x0, double y0, double x1, double y1) const {
    const double ds = kernels::planar_length(x1 - x0, y1 - y0);
    return (0.5 * (map->sample(x0, y0) + map->sample(x1, y1)) + epsilon) * ds;
  }
  kernels::IntegralStepCost rollout_model() const { return {map.get(), epsilon}; }
  /// CE waypoint ranking: the midpoint rule with steps of at most rank_step, at
  /// least one grid cell (0, an objective built by hand: one cell).
  kernels::IntegralPolylineCost polyline_model() const {
    return {rank_map.get(), epsilon, std::max(rank_step, std::min(map->hx(), map->hy()))};
  }
};

/// Mechanical work on a height map (paper eqs. 6-8), integrated exactly per grid
/// cell. Direction matters: climbing costs, descending only epsilon.
struct MechanicalWorkObjective : AdditiveCost {
  static constexpr bool kSymmetric = false;
  std::shared_ptr<const kernels::Grid2> height;
  std::shared_ptr<const kernels::RankGrid2>
      rank_height;  // height's ranking copy (make_work_problem sets it)
  kernels::MechanicalWorkParams params;
  double grid_spacing() const { return std::min(height->hx(), height->hy()); }

  Cost motion_cost(const Point2& a, const Point2& b) const {
    return {kernels::mechanical_work_segment(*height, params, a.data(), b.data())};
  }
  Cost heuristic(const Point2& a, const Point2& b) const {
    return {params.epsilon * kernels::planar_length(b[0] - a[0], b[1] - a[1])};
  }
  /// A lower bound of motion_cost(a, b), and of every path from a to b, from the
  /// heights at the two ends only. The positive part of the energy rate
  /// integrates to at least the rate's integral, and sqrt(1 + u^2) >= 1, so the
  /// work is at least mg (h(b) - h(a)) + (mg mu + F) L, plus epsilon L. Where no
  /// descent is steep enough for friction and drag to cost nothing, that is the
  /// work itself up to the slopes' secant; heuristic() (epsilon L) is about a
  /// tenth of it with the default parameters. Choose_Parent and rewiring
  /// integrate exactly only the edges this bound cannot rule out, and still
  /// choose the cheapest candidate. The slack covers the rounding of the two
  /// lookups and of the exact kernel's sum.
  Cost edge_bound(const Point2& a, const Point2& b) const {
    return edge_bound(a, bound_key(a), b, bound_key(b));
  }
  /// What edge_bound reads at a state: its height. A planner that bounds many
  /// edges from one state reads it once and passes it to the form below, which
  /// returns the same bits (Grid2::sample is out of line, so no multiply-add
  /// fuses across the lookup either way).
  double bound_key(const Point2& p) const { return height->sample(p[0], p[1]); }
  /// edge_bound(a, b) with ha = bound_key(a), hb = bound_key(b).
  Cost edge_bound(const Point2& a, double ha, const Point2& b, double hb) const {
    const double length = kernels::planar_length(b[0] - a[0], b[1] - a[1]);
    const double drag = params.drag_force();
    if (!(drag >= 0.0)) return heuristic(a, b);  // the bound needs F >= 0 (the loader's rule)
    const double mg = params.mass * kernels::MechanicalWorkParams::kGravity;
    const double rise = mg * (hb - ha), flat = (mg * params.mu + drag) * length;
    const double slack =
        1e-12 * mg * (std::fabs(ha) + std::fabs(hb)) + 1e-9 * (std::fabs(rise) + std::fabs(flat));
    return {params.epsilon * length + std::max(0.0, rise + flat - slack)};
  }
  void motion_costs_to(const Point2* const* from, std::size_t n, const Point2& to,
                       double* out) const {
    for (std::size_t i = 0; i < n; ++i) out[i] = motion_cost(*from[i], to).value;
  }
  double step_cost(double x0, double y0, double x1, double y1) const {
    return kernels::mechanical_work_step(params, kernels::planar_length(x1 - x0, y1 - y0),
                                         height->sample(x1, y1) - height->sample(x0, y0));
  }
  kernels::WorkStepCost rollout_model() const { return {height.get(), params}; }
  /// CE waypoint ranking with steps of one grid cell (SIMD lanes, no sign
  /// splitting): the ranking only has to order samples; edges are exact.
  kernels::WorkPolylineCost polyline_model() const {
    return {rank_height.get(), params, std::min(height->hx(), height->hy())};
  }
};

/// A planar problem with objective O. Threading: immutable, safe to share.
template <class O>
struct PlaneProblem {
  static constexpr int kDim = 2;
  static constexpr bool kHasUnicycle = true;
  using State = Point2;
  using Objective = O;

  double lo[2];
  double hi[2];
  State start;
  State goal_center;
  double goal_radius;
  spatial::ObstacleIndex2 obstacles;  // the scenario's, behind a grid broad phase
  kernels::UnicycleParams robot;
  O objective;
  kernels::PlanarFeasibility feasibility;  // the same validity as valid(), as flat arrays

  bool in_bounds(const State& p) const {
    return p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1];
  }
  bool valid(const State& p) const { return in_bounds(p) && !obstacles.contains(p[0], p[1]); }
  /// Both ends must be valid; the box of bounds is convex, so the segment stays inside.
  bool segment_valid(const State& a, const State& b) const {
    return valid(a) && valid(b) && !obstacles.segment_hits(a.data(), b.data());
  }
  bool in_goal(const State& p) const {
    return kernels::planar_length(p[0] - goal_center[0], p[1] - goal_center[1]) <= goal_radius;
  }
  /// Lebesgue measure of the free space, estimated on a fixed 400 x 400 lattice
  /// (deterministic; obstacles may overlap). Row by row, each obstacle tests
  /// only the lattice points of its own x-range (plus one either side), with
  /// the exact point predicates: the same count as testing every point, in
  /// microseconds instead of milliseconds (it runs before a solve's clock).
  double free_volume() const {
    const double area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
    if (obstacles.empty()) return area;
    constexpr int n = 400;
    const double wx = (hi[0] - lo[0]) / n;
    std::vector<unsigned char> blocked(n);
    long long free = 0;
    auto columns = [&](double a, double b, auto&& inside) {
      // Clamped before the cast: an obstacle may reach far outside the space
      // (the loader allows coordinates up to 1e15), where the column number
      // would not fit an int.
      const double f0 = std::floor((a - lo[0]) / wx - 0.5) - 1;
      const double f1 = std::ceil((b - lo[0]) / wx - 0.5) + 1;
      const int j0 = static_cast<int>(std::clamp(f0, 0.0, double(n)));
      const int j1 = static_cast<int>(std::clamp(f1, -1.0, double(n - 1)));
      for (int j = j0; j <= j1; ++j)
        if (!blocked[j] && inside(lo[0] + (j + 0.5) * (hi[0] - lo[0]) / n)) blocked[j] = 1;
    };
    for (int i = 0; i < n; ++i) {
      const double y = lo[1] + (i + 0.5) * (hi[1] - lo[1]) / n;
      std::fill(blocked.begin(), blocked.end(), 0);
      for (const auto& b : obstacles.obstacles().boxes) {
        if (!(b.min[1] <= y && y <= b.max[1])) continue;
        columns(b.min[0], b.max[0], [&](double x) { return spatial::point_in_box(b, x, y); });
      }
      for (const auto& c : obstacles.obstacles().circles) {
        const double dy = y - c.center[1];
        if (!(dy * dy <= c.radius * c.radius)) continue;
        const double half = std::sqrt(std::max(0.0, c.radius * c.radius - dy * dy));
        columns(c.center[0] - half, c.center[0] + half,
                [&](double x) { return spatial::point_in_circle(c, x, y); });
      }
      for (const auto v : blocked) free += v ? 0 : 1;
    }
    return area * static_cast<double>(free) / (double(n) * n);
  }
};

using IntegralProblem = PlaneProblem<IntegralObjective>;
using WorkProblem = PlaneProblem<MechanicalWorkObjective>;

template <class O>
PlaneProblem<O> make_plane_problem(const PlaneScenario& s, O objective) {
  PlaneProblem<O> p{{s.lo[0], s.lo[1]},
                    {s.hi[0], s.hi[1]},
                    s.start,
                    s.goal_center,
                    s.goal_radius,
                    spatial::ObstacleIndex2(s.obstacles),
                    s.robot,
                    std::move(objective),
                    {}};
  auto& f = p.feasibility;
  for (int k = 0; k < 2; ++k) {
    f.lo[k] = s.lo[k];
    f.hi[k] = s.hi[k];
  }
  for (const auto& b : s.obstacles.boxes) {
    f.box_x0.push_back(b.min[0]);
    f.box_x1.push_back(b.max[0]);
    f.box_y0.push_back(b.min[1]);
    f.box_y1.push_back(b.max[1]);
  }
  for (const auto& c : s.obstacles.circles) {
    f.disc_x.push_back(c.center[0]);
    f.disc_y.push_back(c.center[1]);
    f.disc_r2.push_back(c.radius * c.radius);
  }
  f.build_index();
  return p;
}

/// The scenario's prepared ranking copy of its map, or a new one.
inline std::shared_ptr<const kernels::RankGrid2> rank_grid_of(const PlaneScenario& s) {
  return s.rank_map && s.rank_of == s.map ? s.rank_map : kernels::make_rank_grid(s.map);
}

inline IntegralProblem make_integral_problem(const PlaneScenario& s) {
  IntegralObjective o;
  o.map = s.map;
  o.rank_map = rank_grid_of(s);
  o.epsilon = s.epsilon;
  o.min_cost = s.map->min_value();
  const bool prepared = s.rank_map && s.rank_of == s.map;
  o.rank_step = prepared ? s.rank_step : kernels::ranking_step(*s.map);
  o.bound = prepared ? s.edge_bound
                     : kernels::make_integral_edge_bound(*s.map, kernels::kEdgeBoundTolerance);
  return make_plane_problem(s, std::move(o));
}

inline WorkProblem make_work_problem(const PlaneScenario& s) {
  MechanicalWorkObjective o;
  o.height = s.map;
  o.rank_height = rank_grid_of(s);
  o.params = s.work;
  o.params.epsilon = s.epsilon;
  return make_plane_problem(s, std::move(o));
}

}  // namespace carrt
