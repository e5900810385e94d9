#pragma once
// The Nao H25 V5 arm (docs/arm.md): kinematic chain, forward kinematics, static
// gravity torques, potential energy and the energy of a straight joint-space motion.
#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace carrt::kernels {

/// Which arm. The left arm mirrors the right one in y (origins and centres of
/// mass) with the same joint axes, so left(q) = mirror(right(S q)) with
/// S = diag(1, -1, -1, -1, -1).
enum class ArmSide { Right, Left };

inline constexpr int kArmJoints = 5;  // ShoulderPitch, ShoulderRoll, ElbowYaw, ElbowRoll, WristYaw
inline constexpr double kArmGravity = 9.81;       // m/s^2, along -z of the torso frame
inline constexpr double kUpperArmRadius = 0.025;  // m, capsule shoulder -> elbow
inline constexpr double kForearmRadius = 0.03;    // m, capsule elbow -> hand tip

/// Joint limits of one arm in radians, lo[j] < hi[j]. O(1), thread-safe.
struct ArmLimits {
  std::array<double, kArmJoints> lo, hi;
};
ArmLimits nao_arm_limits(ArmSide side);

/// Forward kinematics of one arm at joint angles q[0..4], in the torso frame
/// (x forward, y left, z up; metres): joint origins, unit joint axes, link
/// centres of mass (link j is the body after joint j; link 4 is the hand) and
/// the hand tip. The elbow is origin[2]. O(1) (five 3x3 products), thread-safe.
struct ArmFrames {
  std::array<Eigen::Vector3d, kArmJoints> origin, axis, com;
  Eigen::Vector3d tip;
};
ArmFrames nao_arm_fk(ArmSide side, const double* q);

/// The three points the collision capsules need (shoulder, elbow, hand tip), by
/// the same chain as nao_arm_fk but generic over T = double or simd::Batch (one
/// configuration per lane; q[j] holds joint j of every lane): the lanes of a batched
/// edge check. Agrees with nao_arm_fk to rounding (the batch sincos is not libm's).
template <class T>
struct ArmPoints {
  T shoulder[3], elbow[3], tip[3];
};
template <class T>
ArmPoints<T> nao_arm_points(ArmSide side, const T* q);

/// Static gravity torques tau_j = dV/dq_j in N m at q (positive: gravity pulls
/// q_j down, so holding the arm costs tau_j of motor torque). O(1), thread-safe.
Eigen::Matrix<double, kArmJoints, 1> nao_arm_torques(ArmSide side, const double* q);
/// The same from frames already computed.
Eigen::Matrix<double, kArmJoints, 1> nao_arm_torques(const ArmFrames& f);
/// Potential energy V(q) = sum_i m_i g z(c_i) in joules (zero at z = 0 of the torso frame).
double nao_arm_potential(ArmSide side, const double* q);
/// Total mass of one arm, kg.
double nao_arm_mass();

/// How a straight joint-space motion is charged (docs/arm.md).
/// Abs: sum over joints of the integral of |tau_j(q) dq_j| (motor work without
/// regeneration; symmetric). MechanicalWork: the positive increments of V
/// (direction-dependent). Both plus epsilon times the joint-space length.
enum class ArmEnergyModel { Abs, MechanicalWork };

struct ArmEnergyParams {
  ArmEnergyModel model = ArmEnergyModel::Abs;
  double epsilon = 0.01;  // J per radian of joint-space length
  double step = 0.02;     // rad: the integration step along the motion (at most this, equal steps)
};

/// Energy in joules of the straight motion a -> b of `n_arms` arms, state
/// layout [arm 0 joints, arm 1 joints, ...] (5 values per arm, sides[i] the side of
/// arm i). The motion is cut into n = ceil(|b - a| / step) equal steps; Abs uses
/// the trapezoid rule on |tau_j| per joint, MechanicalWork sums
/// max(0, V(q_{k+1}) - V(q_k)). O(n * n_arms), thread-safe, no allocation.
/// The points are evaluated a batch of consecutive k at a time (simd::Batch
/// lanes, the batch sincos); agrees with arm_edge_energy_reference to rounding.
double arm_edge_energy(const ArmSide* sides, std::size_t n_arms, const double* a, const double* b,
                       const ArmEnergyParams& p);
/// The same, one point at a time through nao_arm_fk (libm's sin and cos): the
/// scalar reference the batched kernel is tested against.
double arm_edge_energy_reference(const ArmSide* sides, std::size_t n_arms, const double* a,
                                 const double* b, const ArmEnergyParams& p);

}  // namespace carrt::kernels
