#include "carrt/engine/arm_scenario.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "carrt/engine/arm_problem.hpp"
#include "carrt/engine/errors.hpp"
#include "json_fields.hpp"

namespace carrt {
namespace {

using kernels::ArmSide;
using nlohmann::json;
using namespace json_fields;

std::vector<double> numbers(const json& v, const std::string& path, std::size_t n) {
  if (!v.is_array() || v.size() != n)
    fail_field(path, "must be an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(number(v[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

ArmSide side_of(const json& v, const std::string& path) {
  const std::string s = string_at(v, path);
  if (s == "right") return ArmSide::Right;
  if (s == "left") return ArmSide::Left;
  fail_field(path, "unknown arm '" + s + "' (expected \"right\" or \"left\")");
}

const char* side_word(ArmSide s) { return s == ArmSide::Right ? "right" : "left"; }

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(9);
  o << v;
  return o.str();
}

// Limits, then collisions, of a joint vector for `arms` (field names for the messages).
void check_configuration(const std::vector<ArmSide>& arms, const std::vector<double>& q,
                         const std::string& field, const ArmCollisionModel& model) {
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const auto lim = kernels::nao_arm_limits(arms[a]);
    for (int j = 0; j < kernels::kArmJoints; ++j) {
      const std::size_t i = a * kernels::kArmJoints + static_cast<std::size_t>(j);
      const auto ju = static_cast<std::size_t>(j);
      if (!(q[i] >= lim.lo[ju] && q[i] <= lim.hi[ju]))
        fail_field(field + "[" + std::to_string(i) + "]",
                   fmt(q[i]) + " is outside the limits of " + arm_joint_name(arms[a], j) + " [" +
                       fmt(lim.lo[ju]) + ", " + fmt(lim.hi[ju]) + "]");
    }
  }
  const std::string hit = model.describe(q.data());
  if (!hit.empty()) fail_field(field, "in collision (" + hit + ")");
}

}  // namespace

std::string arm_joint_name(ArmSide side, int j) {
  static constexpr const char* kNames[kernels::kArmJoints] = {"ShoulderPitch", "ShoulderRoll",
                                                              "ElbowYaw", "ElbowRoll", "WristYaw"};
  return std::string(side == ArmSide::Right ? "R" : "L") + kNames[j];
}

void ArmScenario::validate() const {
  if (arms.empty() || arms.size() > 2) fail_field("space.arms", "must name 1 or 2 arms");
  if (arms.size() == 2 && arms[0] == arms[1]) fail_field("space.arms", "names the same arm twice");
  for (std::size_t i = 0; i < fixed_arms.size(); ++i) {
    for (const auto a : arms)
      if (a == fixed_arms[i].side)
        fail_field("space.fixed_arms[" + std::to_string(i) + "]",
                   std::string("the ") + side_word(a) + " arm is already a moving arm");
    for (std::size_t k = 0; k < i; ++k)
      if (fixed_arms[k].side == fixed_arms[i].side)
        fail_field("space.fixed_arms[" + std::to_string(i) + "]", "names the same arm twice");
  }
  if (start.size() != dim())
    fail_field("start", "must be an array of " + std::to_string(dim()) + " numbers");
  if (goal_center.size() != dim())
    fail_field("goal.center", "must be an array of " + std::to_string(dim()) + " numbers");
  if (!(goal_radius > 0) || !std::isfinite(goal_radius)) fail_field("goal.radius", "must be > 0");
  if (!(energy.epsilon >= 0) || !std::isfinite(energy.epsilon))
    fail_field("cost.epsilon", "must be >= 0");
  if (!(energy.step > 0) || !std::isfinite(energy.step)) fail_field("cost.step", "must be > 0");
  if (!(collision_step > 0) || !std::isfinite(collision_step))
    fail_field("collision_step", "must be > 0");
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!(obstacles[i].min[k] < obstacles[i].max[k]))
        fail_field("obstacles[" + std::to_string(i) + "]", "box min must be < max");
  // Fixed arms: within limits and clear of the body and the boxes.
  for (std::size_t i = 0; i < fixed_arms.size(); ++i) {
    const ArmCollisionModel alone({fixed_arms[i].side}, obstacles, {});
    check_configuration({fixed_arms[i].side}, {fixed_arms[i].q.begin(), fixed_arms[i].q.end()},
                        "space.fixed_arms[" + std::to_string(i) + "].q", alone);
  }
  const ArmCollisionModel model(arms, obstacles, fixed_arms);
  check_configuration(arms, start, "start", model);
  check_configuration(arms, goal_center, "goal.center", model);
}

ArmScenario arm_scenario_from_json(const json& j) {
  ArmScenario s;
  check_keys(j, "", {"name", "description", "space", "start", "goal", "obstacles", "cost"});
  if (j.contains("name")) s.name = string_at(j.at("name"), "name");

  const json& space = require(j, "", "space");
  check_keys(space, "space", {"type", "arms", "fixed_arms"});
  const std::string stype = string_at(require(space, "space", "type"), "space.type");
  if (stype != "nao_arms")
    fail_field("space.type", "unknown space type '" + stype + "' (expected \"nao_arms\")");
  const json& arms = require(space, "space", "arms");
  if (!arms.is_array() || arms.empty() || arms.size() > 2)
    fail_field("space.arms", "must be [\"right\"], [\"left\"] or [\"right\", \"left\"]");
  for (std::size_t i = 0; i < arms.size(); ++i)
    s.arms.push_back(side_of(arms[i], "space.arms[" + std::to_string(i) + "]"));
  if (s.arms.size() == 2 && s.arms[0] == s.arms[1])
    fail_field("space.arms", "names the same arm twice");
  if (space.contains("fixed_arms")) {
    const json& fa = space.at("fixed_arms");
    if (!fa.is_array()) fail_field("space.fixed_arms", "must be an array");
    for (std::size_t i = 0; i < fa.size(); ++i) {
      const std::string p = "space.fixed_arms[" + std::to_string(i) + "]";
      check_keys(fa[i], p, {"arm", "q"});
      FixedArm f;
      f.side = side_of(require(fa[i], p, "arm"), p + ".arm");
      const auto q = numbers(require(fa[i], p, "q"), p + ".q", kernels::kArmJoints);
      std::copy(q.begin(), q.end(), f.q.begin());
      s.fixed_arms.push_back(f);
    }
  }

  const std::size_t dim = s.dim();
  s.start = numbers(require(j, "", "start"), "start", dim);
  const json& goal = require(j, "", "goal");
  check_keys(goal, "goal", {"center", "radius"});
  s.goal_center = numbers(require(goal, "goal", "center"), "goal.center", dim);
  s.goal_radius = number(require(goal, "goal", "radius"), "goal.radius");
  if (!(s.goal_radius > 0)) fail_field("goal.radius", "must be > 0");

  if (j.contains("obstacles")) {
    const json& obs = j.at("obstacles");
    if (!obs.is_array()) fail_field("obstacles", "must be an array");
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string p = "obstacles[" + std::to_string(i) + "]";
      const std::string t = string_at(require(obs[i], p, "type"), p + ".type");
      if (t != "box")
        fail_field(p + ".type", "unknown obstacle type '" + t + "' (expected \"box\")");
      check_keys(obs[i], p, {"type", "min", "max"});
      const auto mn = numbers(require(obs[i], p, "min"), p + ".min", 3);
      const auto mx = numbers(require(obs[i], p, "max"), p + ".max", 3);
      if (!(mn[0] < mx[0] && mn[1] < mx[1] && mn[2] < mx[2]))
        fail_field(p, "box min must be < max");
      s.obstacles.push_back({{mn[0], mn[1], mn[2]}, {mx[0], mx[1], mx[2]}});
    }
  }

  const json& cost = require(j, "", "cost");
  check_keys(cost, "cost", {"type", "model", "epsilon"});
  const std::string ct = string_at(require(cost, "cost", "type"), "cost.type");
  if (ct != "arm_energy")
    fail_field("cost.type", "unknown cost type '" + ct + "' (expected \"arm_energy\")");
  if (cost.contains("model")) {
    const std::string m = string_at(cost.at("model"), "cost.model");
    if (m == "abs")
      s.energy.model = kernels::ArmEnergyModel::Abs;
    else if (m == "mw")
      s.energy.model = kernels::ArmEnergyModel::MechanicalWork;
    else
      fail_field("cost.model", "unknown energy model '" + m + "' (expected \"abs\" or \"mw\")");
  }
  if (cost.contains("epsilon")) s.energy.epsilon = number(cost.at("epsilon"), "cost.epsilon");
  if (!(s.energy.epsilon >= 0)) fail_field("cost.epsilon", "must be >= 0");
  s.validate();
  return s;
}

Scenario load_any_scenario(const std::filesystem::path& file) {
  const json j = read_scenario_json(file);
  const bool arm = j.is_object() && j.contains("space") && j["space"].is_object() &&
                   j["space"].contains("type") && j["space"]["type"] == "nao_arms";
  try {
    if (arm) return arm_scenario_from_json(j);
    return scenario_from_json(j, file.parent_path());
  } catch (const InputError& e) {
    throw InputError("scenario file '" + file.string() + "': " + e.what());
  }
}

const std::string& scenario_name(const Scenario& s) {
  return std::visit([](const auto& v) -> const std::string& { return v.name; }, s);
}

}  // namespace carrt
