// plan() and check_path() for arm scenarios, and the versions over carrt::Scenario.
#include <cmath>

#include "carrt/engine/api.hpp"
#include "carrt/engine/arm_problem.hpp"
#include "carrt/engine/planner.hpp"

namespace carrt {
namespace {

using kernels::ArmEnergyModel;

// Calls f(problem) with the problem type that matches the scenario's arms and model.
template <class F>
auto with_arm_problem(const ArmScenario& s, F&& f) {
  const bool abs = s.energy.model == ArmEnergyModel::Abs;
  if (s.arms.size() == 1) {
    if (abs) return f(make_arm_problem<5, ArmEnergyModel::Abs>(s));
    return f(make_arm_problem<5, ArmEnergyModel::MechanicalWork>(s));
  }
  if (abs) return f(make_arm_problem<10, ArmEnergyModel::Abs>(s));
  return f(make_arm_problem<10, ArmEnergyModel::MechanicalWork>(s));
}

}  // namespace

PlanResult plan(const ArmScenario& scenario, PlannerKind kind, const PlannerSettings& settings) {
  settings.validate(kind);
  scenario.validate();
  if (kind == PlannerKind::CarrtM)
    throw InputError(
        "planner 'carrt-m' (unicycle motion primitives) does not apply to arm scenario '" +
        scenario.name + "'; use rrt, rrtstar, carrt-w, scerrt or tcerrt");
  return with_arm_problem(scenario, [&](const auto& problem) {
    Planner<std::decay_t<decltype(problem)>> planner(problem, kind, settings);
    return planner.solve();
  });
}

PathCheck check_path(const ArmScenario& s, const std::vector<std::vector<double>>& path) {
  return with_arm_problem(s, [&](const auto& p) {
    using State = typename std::decay_t<decltype(p)>::State;
    PathCheck out;
    if (path.empty()) {
      out.problem = "empty path";
      return out;
    }
    std::vector<State> qs;
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (path[i].size() != s.dim()) {
        out.problem = "point " + std::to_string(i) + " has " + std::to_string(path[i].size()) +
                      " joint angles, not " + std::to_string(s.dim());
        return out;
      }
      State q;
      std::copy(path[i].begin(), path[i].end(), q.begin());
      qs.push_back(q);
    }
    double d0 = 0;
    for (std::size_t k = 0; k < s.dim(); ++k)
      d0 += (qs[0][k] - p.start[k]) * (qs[0][k] - p.start[k]);
    if (std::sqrt(d0) > 1e-9) {
      out.problem = "path does not start at the start";
      return out;
    }
    if (!p.in_goal(qs.back())) {
      out.problem = "path does not end inside the goal region";
      return out;
    }
    for (std::size_t i = 0; i < qs.size(); ++i) {
      if (!p.within_limits(qs[i])) {
        out.problem = "point " + std::to_string(i) + " is outside the joint limits";
        return out;
      }
    }
    if (!p.valid(qs[0])) {
      out.problem = "start is in collision";
      return out;
    }
    double cost = 0;
    for (std::size_t i = 1; i < qs.size(); ++i) {
      if (!p.segment_valid(qs[i - 1], qs[i])) {
        out.problem = "segment " + std::to_string(i - 1) + " collides at the checking resolution";
        return out;
      }
      cost += p.objective.motion_cost(qs[i - 1], qs[i]).value;
    }
    out.valid = true;
    out.cost = cost;
    return out;
  });
}

PlanResult plan(const Scenario& scenario, PlannerKind kind, const PlannerSettings& settings) {
  return std::visit([&](const auto& s) { return plan(s, kind, settings); }, scenario);
}

PathCheck check_path(const Scenario& scenario, const std::vector<std::vector<double>>& path) {
  return std::visit([&](const auto& s) { return check_path(s, path); }, scenario);
}

}  // namespace carrt
