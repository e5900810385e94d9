#pragma once
// The Nao arm problems (P3) in 5-D (one arm) and 10-D (both arms) for
// carrt::Planner: joint limits, capsule collision checks, goal ball, energy objective.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "carrt/engine/arm_scenario.hpp"
#include "carrt/engine/cost.hpp"
#include "carrt/kernels/nao_arm.hpp"
#include "carrt/spatial/collision3d.hpp"

namespace carrt {

/// Collision geometry of the robot and its surroundings: each moving arm is two
/// capsules (upper arm, forearm + hand) checked against the torso box, the legs
/// box, the head sphere, the scenario's boxes, the other moving arm and the fixed
/// arms' capsules. Threading: immutable after construction, safe to share.
class ArmCollisionModel {
 public:
  ArmCollisionModel() = default;
  ArmCollisionModel(std::vector<kernels::ArmSide> arms, std::vector<spatial::Box3> obstacles,
                    const std::vector<FixedArm>& fixed);
  /// True when the arms at q (5 angles per moving arm) touch anything. O(arms x (obstacles +
  /// arms)).
  bool collides(const double* q) const;
  /// "" when q is free, else what touches what ("right forearm meets obstacle 0").
  std::string describe(const double* q) const;
  /// True when every configuration a + (k / n)(b - a), k = 1 .. n - 1, is free:
  /// the interior points of an edge cut into n equal steps. Batched: one point per
  /// SIMD lane through the arm chain and a bounding-box pass against every shape
  /// (padded by kBatchMargin, so it never clears a point the exact test would not);
  /// only the points it cannot clear go through collides(), in order. The same
  /// answer as motion_free_scalar, which tests check.
  bool motion_free(const double* a, const double* b, std::size_t n) const;
  /// The scalar reference: collides() at every interior point, in order.
  bool motion_free_scalar(const double* a, const double* b, std::size_t n) const;
  static constexpr double kBatchMargin = 1e-9;  // m; far above the rounding of the batched chain

  static spatial::Box3 torso();
  static spatial::Box3 legs();
  static spatial::Sphere3 head();

 private:
  template <class OnHit>
  bool scan(const double* q, OnHit&& on_hit) const;
  std::vector<kernels::ArmSide> arms_;
  std::vector<spatial::Box3> boxes_;  // body boxes first, then the scenario's
  std::vector<std::string> box_names_;
  std::vector<spatial::Capsule3> fixed_caps_;
  std::vector<std::string> fixed_names_;
  std::vector<spatial::Box3>
      fixed_bounds_;  // fixed_caps_' bounding boxes, grown by their radii (motion_free)
};

/// The two capsules of an arm at joint angles q: upper arm (shoulder -> elbow), forearm (elbow ->
/// tip).
std::array<spatial::Capsule3, 2> arm_capsules(kernels::ArmSide side, const double* q);

/// Arm energy (kernels::arm_edge_energy) as a planner objective. kSymmetric holds
/// for Abs (|tau dq| does not depend on the direction) and not for MechanicalWork.
/// The heuristic epsilon * length is a lower bound of every edge cost.
template <int D, kernels::ArmEnergyModel M>
struct ArmEnergyObjective : AdditiveCost {
  static constexpr bool kSymmetric = M == kernels::ArmEnergyModel::Abs;
  static constexpr std::size_t kArms = D / kernels::kArmJoints;
  std::array<kernels::ArmSide, kArms> sides{};
  kernels::ArmEnergyParams params;

  Cost motion_cost(const std::array<double, D>& a, const std::array<double, D>& b) const {
    return {kernels::arm_edge_energy(sides.data(), kArms, a.data(), b.data(), params)};
  }
  Cost heuristic(const std::array<double, D>& a, const std::array<double, D>& b) const {
    double s = 0;
    for (int k = 0; k < D; ++k) s += (b[k] - a[k]) * (b[k] - a[k]);
    // Slightly below epsilon * length, so that rounding never lifts it above the
    // exact cost (which adds the same term to a sum of non-negative steps).
    return {params.epsilon * std::sqrt(s) * (1 - 1e-12)};
  }
};

/// A PlanningProblem over the joint angles of D / 5 arms. Threading: immutable, safe to share.
/// valid(): within the joint limits and collision-free; segment_valid(): both ends
/// and every point at most collision_step apart (equal steps) along the straight
/// joint-space motion are valid (the limits are a box, so the motion stays inside).
template <int D, kernels::ArmEnergyModel M>
struct ArmProblem {
  static_assert(D == 5 || D == 10, "one or two arms");
  static constexpr int kDim = D;
  using State = std::array<double, D>;
  using Objective = ArmEnergyObjective<D, M>;

  double lo[D];
  double hi[D];
  State start;
  State goal_center;
  double goal_radius;
  Objective objective;
  ArmCollisionModel collision;
  double collision_step = 0.02;
  double free_volume_value = 0;

  bool within_limits(const State& q) const {
    for (int k = 0; k < D; ++k)
      if (!(q[k] >= lo[k] && q[k] <= hi[k])) return false;
    return true;
  }
  bool valid(const State& q) const { return within_limits(q) && !collision.collides(q.data()); }
  bool segment_valid(const State& a, const State& b) const {
    return valid(a) && valid(b) && collision.motion_free(a.data(), b.data(), steps(a, b));
  }
  /// Equal steps of at most collision_step along a -> b.
  std::size_t steps(const State& a, const State& b) const {
    double s = 0;
    for (int k = 0; k < D; ++k) s += (b[k] - a[k]) * (b[k] - a[k]);
    return static_cast<std::size_t>(std::max(1.0, std::ceil(std::sqrt(s) / collision_step)));
  }
  bool in_goal(const State& q) const {
    double s = 0;
    for (int k = 0; k < D; ++k) s += (q[k] - goal_center[k]) * (q[k] - goal_center[k]);
    return std::sqrt(s) <= goal_radius;
  }
  double free_volume() const { return free_volume_value; }
};

/// The problem of an ArmScenario with arms.size() * 5 == D and energy.model == M
/// (throws InputError otherwise). The free volume is the joint-limit box times the
/// free share of 4096 fixed pseudo-random configurations (deterministic).
template <int D, kernels::ArmEnergyModel M>
ArmProblem<D, M> make_arm_problem(const ArmScenario& s);

extern template ArmProblem<5, kernels::ArmEnergyModel::Abs> make_arm_problem(const ArmScenario&);
extern template ArmProblem<5, kernels::ArmEnergyModel::MechanicalWork> make_arm_problem(
    const ArmScenario&);
extern template ArmProblem<10, kernels::ArmEnergyModel::Abs> make_arm_problem(const ArmScenario&);
extern template ArmProblem<10, kernels::ArmEnergyModel::MechanicalWork> make_arm_problem(
    const ArmScenario&);

}  // namespace carrt
