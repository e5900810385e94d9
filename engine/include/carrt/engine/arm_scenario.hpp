#pragma once
// Nao arm scenarios (problem P3, docs/arm.md): the in-memory form, the loader, and
// the variant of all scenario kinds that `carrt plan` and `carrt render` accept.
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "carrt/engine/scenario.hpp"
#include "carrt/kernels/nao_arm.hpp"
#include "carrt/spatial/collision3d.hpp"

namespace carrt {

/// An arm that does not move during the plan: an obstacle for the moving arms.
struct FixedArm {
  kernels::ArmSide side = kernels::ArmSide::Left;
  std::array<double, kernels::kArmJoints> q{};  // radians, within the side's limits
};

/// An arm motion problem as data: which arms move (5 joints each; the state is
/// their joint vectors concatenated in `arms` order), start, goal ball in joint
/// space, box obstacles in the torso frame and the energy model.
/// Units: radians, metres (torso frame), joules. Threading: a plain value,
/// immutable once built. validate() enforces the contract.
struct ArmScenario {
  std::string name = "unnamed";
  std::vector<kernels::ArmSide> arms;  // 1 or 2 distinct arms
  std::vector<FixedArm> fixed_arms;    // arms held still (not in `arms`)
  std::vector<double> start;           // 5 * arms.size() joint angles
  std::vector<double> goal_center;     // same size; the goal is ||q - goal_center|| <= goal_radius
  double goal_radius = 0.1;            // rad, > 0
  std::vector<spatial::Box3> obstacles;  // closed boxes, torso frame
  kernels::ArmEnergyParams energy;       // model, epsilon, integration step (docs/arm.md)
  double collision_step = 0.02;  // rad: edges are checked at most this far apart in joint space

  /// Number of joint angles in a state (5 or 10).
  std::size_t dim() const { return arms.size() * kernels::kArmJoints; }
  /// Throws InputError naming the field: arm list, sizes, limits, collisions of
  /// start, goal centre and fixed arms, radius, epsilon and steps. O(obstacles); const.
  void validate() const;
};

/// Builds an arm scenario from parsed JSON ("space": {"type": "nao_arms", ...}),
/// validated. Throws InputError naming the field. Thread-safe; O(size of j).
ArmScenario arm_scenario_from_json(const nlohmann::json& j);

/// Every kind of scenario file.
using Scenario = std::variant<PlaneScenario, ArmScenario>;

/// Reads a scenario file of any kind: "space.type" "nao_arms" gives an
/// ArmScenario, anything else goes through load_scenario (PlaneScenario, with
/// its messages). Throws InputError naming the file and field. Thread-safe.
Scenario load_any_scenario(const std::filesystem::path& file);

/// The scenario's name (copied to results).
const std::string& scenario_name(const Scenario& s);

/// "RShoulderPitch" ... "LWristYaw": the name of joint j (0..4) of an arm.
std::string arm_joint_name(kernels::ArmSide side, int j);

}  // namespace carrt
