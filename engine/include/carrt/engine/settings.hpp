#pragma once
// Planner settings: a plain struct with the defaults of the paper's Table I.
// Parameter names follow OMPL where one exists (range, rewire_factor, goal_bias).
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace carrt {

enum class PlannerKind { Rrt, RrtStar, CarrtW, CarrtM };

/// "rrt", "rrtstar", "carrt-w", "carrt-m". Throws InputError for anything else.
PlannerKind parse_planner_kind(std::string_view name);
std::string_view planner_name(PlannerKind kind);

struct PlannerSettings {
  // Stopping: whichever comes first. time_limit_s <= 0 is invalid.
  double time_limit_s = 1.0;
  std::uint64_t max_iterations = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t seed = 1;
  unsigned threads = 0;  // CE sample evaluation; 0 = all cores
  bool record_tree = false;  // copy both trees into PlanResult::tree

  // RRT* (OMPL names)
  double range = 1.0;          // rho: steering range / extension unit
  double rewire_factor = 1.1;  // gamma = rewire_factor * gamma* of Theorem 3
  double goal_bias = 0.05;     // probability of sampling the goal disk

  // CARRT* (Table I)
  double ce_threshold = 6.0;       // eta: long extension when ||x_nearest - x_rand|| > eta
  unsigned ce_primitives = 6;      // m
  double ce_elite_near = 0.3;      // eta_a: share kept by terminal distance (motion primitives)
  double ce_elite = 0.1;           // eta_b: share kept by cost
  unsigned ce_samples = 100;       // N_t
  unsigned ce_iterations = 10;     // N_iter (not fixed by the paper)
  double ce_init_sigma = 0.5;      // waypoints: initial std. dev. = this * ||x_rand - x_nearest||
  double ce_min_sigma = 1e-3;      // floor on every refitted std. dev.
  double u_max = 1.5707963267948966;  // motion primitives: |angular velocity| bound, rad/s
  double ce_heading_sigma = 1.0;      // motion primitives: initial std. dev. of the start heading, rad

  /// Throws InputError naming the first invalid parameter.
  void validate() const;
};

}  // namespace carrt
