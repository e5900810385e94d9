#pragma once
// The public entry points of the engine: plan on a scenario, check a path,
// and the result format shared with the CLI.
//
//   carrt::PlaneScenario s = carrt::load_scenario("scenarios/p1-s1.json");
//   carrt::PlannerSettings ps;  ps.time_limit_s = 2;  ps.seed = 1;
//   carrt::PlanResult r = carrt::plan(s, carrt::parse_planner_kind("carrt-w"), ps);
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "carrt/engine/errors.hpp"
#include "carrt/engine/result.hpp"
#include "carrt/engine/scenario.hpp"
#include "carrt/engine/settings.hpp"

namespace carrt {

/// Plans on the scenario with the named planner. Throws InputError for invalid
/// settings. Deterministic for a fixed seed and thread count when the iteration
/// limit (not the clock) ends the solve.
PlanResult plan(const PlaneScenario& scenario, PlannerKind kind, const PlannerSettings& settings);

struct PathCheck {
  bool valid = false;
  std::string problem;  // why not, when !valid
  double cost = 0.0;    // the scenario's cost of the polyline
};

/// Validity (bounds, obstacles, start, goal) and the exact cost of a polyline
/// under the scenario's cost definition.
PathCheck check_path(const PlaneScenario& scenario, const std::vector<std::vector<double>>& path);

/// The result document of `carrt plan` (docs/scenario-format.md).
nlohmann::json result_to_json(const PlanResult& r, const std::string& scenario_name,
                              PlannerKind kind, const PlannerSettings& settings);

/// {"dim", "vertices": [[...], ...], "parent": [...] (-1 for the root), "in_T": [...]}
nlohmann::json tree_to_json(const TreeDump& t);

/// Library version, "MAJOR.MINOR.PATCH".
const char* version();

}  // namespace carrt
