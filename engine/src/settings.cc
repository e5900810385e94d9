#include "carrt/engine/settings.hpp"

#include <cmath>
#include <type_traits>
#include <utility>

#include "carrt/engine/errors.hpp"

namespace carrt {

PlannerKind parse_planner_kind(std::string_view name) {
  if (name == "rrt") return PlannerKind::Rrt;
  if (name == "rrtstar") return PlannerKind::RrtStar;
  if (name == "carrt-w") return PlannerKind::CarrtW;
  if (name == "carrt-m") return PlannerKind::CarrtM;
  if (name == "scerrt") return PlannerKind::Scerrt;
  if (name == "tcerrt") return PlannerKind::Tcerrt;
  throw InputError("unknown planner '" + std::string(name) +
                   "' (expected rrt, rrtstar, carrt-w, carrt-m, scerrt or tcerrt)");
}

std::string_view planner_name(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::Rrt:
      return "rrt";
    case PlannerKind::RrtStar:
      return "rrtstar";
    case PlannerKind::CarrtW:
      return "carrt-w";
    case PlannerKind::CarrtM:
      return "carrt-m";
    case PlannerKind::Scerrt:
      return "scerrt";
    case PlannerKind::Tcerrt:
      return "tcerrt";
  }
  return "?";
}

unsigned ce_iterations_for(const PlannerSettings& settings, PlannerKind kind) {
  if (settings.ce_iterations > 0) return settings.ce_iterations;
  return kind == PlannerKind::CarrtM ? kCeIterationsMotion : kCeIterationsWaypoints;
}

namespace {
template <auto Member>
SettingField real_field(const char* name) {
  return {name, false, [](PlannerSettings& s, double v) { s.*Member = v; },
          [](const PlannerSettings& s) { return s.*Member; }};
}
template <auto Member>
SettingField integer_field(const char* name) {
  using T = std::remove_reference_t<decltype(std::declval<PlannerSettings&>().*Member)>;
  return {name, true, [](PlannerSettings& s, double v) { s.*Member = static_cast<T>(v); },
          [](const PlannerSettings& s) { return static_cast<double>(s.*Member); }};
}
}  // namespace

std::span<const SettingField> setting_fields() {
  using S = PlannerSettings;
  static const SettingField fields[] = {
      real_field<&S::range>("range"),
      real_field<&S::rewire_factor>("rewire_factor"),
      real_field<&S::max_near_radius>("max_near_radius"),
      real_field<&S::goal_bias>("goal_bias"),
      real_field<&S::goal_shell>("goal_shell"),
      real_field<&S::ce_threshold>("ce_threshold"),
      integer_field<&S::ce_primitives>("ce_primitives"),
      real_field<&S::ce_elite_near>("ce_elite_near"),
      real_field<&S::ce_elite>("ce_elite"),
      integer_field<&S::ce_samples>("ce_samples"),
      integer_field<&S::ce_iterations>("ce_iterations"),
      real_field<&S::ce_init_sigma>("ce_init_sigma"),
      real_field<&S::ce_min_sigma>("ce_min_sigma"),
      real_field<&S::u_max>("u_max"),
      real_field<&S::ce_heading_sigma>("ce_heading_sigma"),
      real_field<&S::ce_sampling_share>("ce_sampling_share"),
      real_field<&S::ce_sampling_elite>("ce_sampling_elite"),
      real_field<&S::ce_sampling_smoothing>("ce_sampling_smoothing"),
      real_field<&S::ce_sampling_min_sigma>("ce_sampling_min_sigma"),
      integer_field<&S::ce_sampling_archive>("ce_sampling_archive"),
      integer_field<&S::scerrt_components>("scerrt_components"),
      integer_field<&S::tcerrt_waypoints>("tcerrt_waypoints"),
      integer_field<&S::max_vertices>("max_vertices"),
      real_field<&S::polish>("polish"),
      integer_field<&S::polish_rounds>("polish_rounds"),
  };
  return fields;
}

double rewire_factor_for(const PlannerSettings& settings, PlannerKind kind, std::size_t dimension) {
  if (settings.rewire_factor > 0) return settings.rewire_factor;
  const bool spread = kind == PlannerKind::RrtStar || kind == PlannerKind::CarrtW ||
                      kind == PlannerKind::CarrtM;  // samples not focused on the best paths
  return spread && dimension <= kRewireFactorSpreadMaxDim ? kRewireFactorSpread
                                                          : kRewireFactorOther;
}

namespace {
void require(bool ok, const char* name, const char* rule) {
  if (!ok) throw InputError(std::string("planner setting '") + name + "' " + rule);
}
}  // namespace

void PlannerSettings::validate() const {
  validate(PlannerKind::CarrtW);  // its rules include every other planner's
}

void PlannerSettings::validate(PlannerKind kind) const {
  require(std::isfinite(time_limit_s) && time_limit_s > 0, "time_limit_s",
          "must be finite and > 0 seconds");
  require(threads <= kMaxThreads, "threads", kMaxThreadsRule);
  require(max_iterations > 0, "max_iterations", "must be > 0");
  require(std::isfinite(range) && range > 0, "range", "must be > 0");
  require(std::isfinite(rewire_factor) && rewire_factor >= 0, "rewire_factor",
          "must be >= 0 (0: the planner's default for the state space)");
  require(std::isfinite(max_near_radius) && max_near_radius >= 0, "max_near_radius",
          "must be finite and >= 0 metres (0: no cap)");
  require(goal_bias >= 0 && goal_bias < 1, "goal_bias", "must be in [0, 1)");
  require(goal_shell >= 0 && goal_shell <= 1, "goal_shell",
          "must be in [0, 1] (0: the goal region's boundary, 1: all of it)");
  require(std::isfinite(ce_threshold) && ce_threshold > 0, "ce_threshold", "(eta) must be > 0");
  // Only CARRT* reads eta, so only its planners tie it to rho: rrtstar --range 8
  // must not fail on a CE default it never uses.
  if (kind == PlannerKind::CarrtW || kind == PlannerKind::CarrtM)
    require(ce_threshold > range, "ce_threshold",
            "(eta) must be > range (rho) for CARRT* (default eta 6; raise --ce-threshold with "
            "--range)");
  // Upper bounds keep one CE iteration's single, uninterruptible steps (the
  // straight line's ranking, a refit) short; the paper uses m <= 6. The sample
  // buffer (N_t x m x dim) is bounded by Planner, which knows dim.
  require(ce_primitives >= 1 && ce_primitives <= 1000, "ce_primitives", "(m) must be in [1, 1000]");
  require(ce_elite_near > 0 && ce_elite_near <= 1, "ce_elite_near", "(eta_a) must be in (0, 1]");
  require(ce_elite > 0 && ce_elite <= ce_elite_near, "ce_elite", "(eta_b) must be in (0, eta_a]");
  require(ce_samples >= 2 && ce_elite * ce_samples >= 2, "ce_samples",
          "(N_t) must give eta_b N_t >= 2");
  require(ce_samples <= 1000000, "ce_samples", "(N_t) must be <= 1000000");
  require(std::isfinite(ce_init_sigma) && ce_init_sigma > 0, "ce_init_sigma", "must be > 0");
  require(std::isfinite(ce_min_sigma) && ce_min_sigma > 0, "ce_min_sigma", "must be > 0");
  require(std::isfinite(u_max) && u_max > 0, "u_max", "must be > 0");
  require(std::isfinite(ce_heading_sigma) && ce_heading_sigma >= 0, "ce_heading_sigma",
          "must be >= 0");
  require(max_vertices == 0 || max_vertices >= 2, "max_vertices", "must be 0 (unlimited) or >= 2");
  require(round_samples <= 4096, "round_samples", "must be <= 4096");
  require(polish >= 0 && polish < 1, "polish",
          "must be in [0, 1) (the share of the time budget for refining the best path)");
  require(polish_rounds >= 1, "polish_rounds", "must be >= 1");
  for (std::size_t i = 0; i < checkpoints_s.size(); ++i)
    require(std::isfinite(checkpoints_s[i]) && checkpoints_s[i] > 0 &&
                (i == 0 || checkpoints_s[i] > checkpoints_s[i - 1]),
            "checkpoints_s", "must be finite, > 0 and strictly increasing");
  require(ce_sampling_share >= 0 && ce_sampling_share < 1, "ce_sampling_share",
          "(p_ce) must be in [0, 1): the uniform share keeps RRT*'s guarantees");
  require(ce_sampling_elite > 0 && ce_sampling_elite <= 1, "ce_sampling_elite",
          "must be in (0, 1]");
  require(ce_sampling_smoothing > 0 && ce_sampling_smoothing <= 1, "ce_sampling_smoothing",
          "(alpha) must be in (0, 1]");
  require(std::isfinite(ce_sampling_min_sigma) && ce_sampling_min_sigma > 0,
          "ce_sampling_min_sigma", "must be > 0");
  require(ce_sampling_archive >= 1 && ce_sampling_archive <= 100000, "ce_sampling_archive",
          "must be in [1, 100000]");
  require(scerrt_components >= 1 && scerrt_components <= 1000, "scerrt_components",
          "must be in [1, 1000]");
  require(tcerrt_waypoints >= 1 && tcerrt_waypoints <= 1000, "tcerrt_waypoints",
          "must be in [1, 1000]");
}

}  // namespace carrt
