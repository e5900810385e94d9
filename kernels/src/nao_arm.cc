#include "carrt/kernels/nao_arm.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "carrt/kernels/simd.hpp"

namespace carrt::kernels {
namespace {

// The right arm from the Nao H25 V5 URDF (issue 5): joint origins in the parent
// frame, axes (0 = x, 1 = y, 2 = z), hand tip in the wrist frame, link masses and
// centres of mass in each link's own frame.
constexpr double kOrigin[kArmJoints][3] = {{0.0, -0.098, 0.100},
                                           {0.0, 0.0, 0.0},
                                           {0.105, -0.015, 0.0},
                                           {0.0, 0.0, 0.0},
                                           {0.05595, 0.0, 0.0}};
constexpr int kAxis[kArmJoints] = {1, 2, 0, 2, 0};
constexpr double kHand[3] = {0.05775, 0.0, -0.01213};
constexpr double kMass[kArmJoints] = {0.09304, 0.15777, 0.06483, 0.07761, 0.18533};
constexpr double kCom[kArmJoints][3] = {{-0.00165, 0.02663, 0.00014},
                                        {0.02455, -0.00563, 0.0033},
                                        {-0.02744, 0.0, -0.00014},
                                        {0.02556, -0.00281, 0.00076},
                                        {0.03434, 0.00088, 0.00308}};

// R <- R * Rot(axis, q): a rotation about a frame axis only mixes the other two
// columns, which is about a third of the flops of a full 3x3 product.
void rotate(Eigen::Vector3d col[3], int axis, double q) {
  const double c = std::cos(q), s = std::sin(q);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // Rot(axis) maps e_u -> c e_u + s e_v
  const Eigen::Vector3d cu = col[u], cv = col[v];
  col[u] = c * cu + s * cv;
  col[v] = c * cv - s * cu;
}

Eigen::Vector3d apply(const Eigen::Vector3d col[3], const double v[3], double ysign) {
  return col[0] * v[0] + col[1] * (ysign * v[1]) + col[2] * v[2];
}

/// A straight motion a -> b of n_arms arms cut into n = ceil(len / step) equal
/// steps (at least one), as both energy kernels cut it.
struct EdgeSteps {
  double len;
  std::size_t n;
  double inv_n;
};
EdgeSteps edge_steps(std::size_t n_arms, const double* a, const double* b, double step) {
  double len2 = 0;
  for (std::size_t k = 0; k < n_arms * kArmJoints; ++k) len2 += (b[k] - a[k]) * (b[k] - a[k]);
  const double len = std::sqrt(len2);
  const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(len / step)));
  return {len, n, 1.0 / static_cast<double>(n)};
}

/// to = p + col * (v[0], ys v[1], v[2]) in the rows [R0, R1), col[c][r] being
/// row r of column c of the rotation (nao_arm_fk's Eigen columns). to may be p.
template <int R0, int R1, class T>
void offset(const T* p, const T (*col)[3], const double* v, double ys, T* to) {
  const T v0(v[0]), v1(ys * v[1]), v2(v[2]);
  for (int r = R0; r < R1; ++r) to[r] = p[r] + (col[0][r] * v0 + col[1][r] * v1 + col[2][r] * v2);
}

/// nao_arm_fk's chain, generic over T = double or simd::Batch (one
/// configuration per lane), for the rows [R0, R1) of every vector only: a
/// rotation about a frame axis mixes two columns within each row, so the rows
/// are independent. Calls at_joint(j, p, col, ys) after joint j's translation
/// and rotation (p its origin). Same products as nao_arm_fk, so it agrees to
/// rounding.
template <int R0, int R1, class T, class AtJoint>
void walk_chain(ArmSide side, const T* q, AtJoint&& at_joint) {
  const double ys = side == ArmSide::Right ? 1.0 : -1.0;
  T col[3][3] = {{T(1.0), T(0.0), T(0.0)}, {T(0.0), T(1.0), T(0.0)}, {T(0.0), T(0.0), T(1.0)}};
  T p[3] = {T(0.0), T(0.0), T(0.0)};
  // Unrolled, the axes are constants, so col and p stay in registers; rolled,
  // col[u] with u read from kAxis went through the stack.
#pragma GCC unroll 5
  for (int j = 0; j < kArmJoints; ++j) {
    offset<R0, R1>(p, col, kOrigin[j], ys, p);
    T s(0.0), c(0.0);
    simd::sincos(q[j], s, c);
    const int u = (kAxis[j] + 1) % 3, v = (kAxis[j] + 2) % 3;
    for (int r = R0; r < R1; ++r) {
      const T cu = col[u][r], cv = col[v][r];
      col[u][r] = c * cu + s * cv;
      col[v][r] = c * cv - s * cu;
    }
    at_joint(j, static_cast<const T*>(p), static_cast<const T(*)[3]>(col), ys);
  }
}

}  // namespace

ArmLimits nao_arm_limits(ArmSide side) {
  if (side == ArmSide::Right)
    return {{-2.08567, -1.32645, -2.08567, 0.0349066, -1.82387},
            {2.08567, 0.314159, 2.08567, 1.54462, 1.82387}};
  return {{-2.08567, -0.314159, -2.08567, -1.54462, -1.82387},
          {2.08567, 1.32645, 2.08567, -0.0349066, 1.82387}};
}

double nao_arm_mass() {
  double m = 0;
  for (double v : kMass) m += v;
  return m;
}

ArmFrames nao_arm_fk(ArmSide side, const double* q) {
  const double ys = side == ArmSide::Right ? 1.0 : -1.0;
  ArmFrames f;
  Eigen::Vector3d col[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                            Eigen::Vector3d::UnitZ()};
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int j = 0; j < kArmJoints; ++j) {
    p += apply(col, kOrigin[j], ys);
    rotate(col, kAxis[j], q[j]);
    f.origin[j] = p;
    f.axis[j] = col[kAxis[j]];
    f.com[j] = p + apply(col, kCom[j], ys);
  }
  f.tip = p + apply(col, kHand, ys);
  return f;
}

template <class T>
ArmPoints<T> nao_arm_points(ArmSide side, const T* q) {
  ArmPoints<T> out;
  walk_chain<0, 3>(side, q, [&](int j, const T* p, const T(*col)[3], double ys) {
    if (j == 0) std::copy(p, p + 3, out.shoulder);
    if (j == 2) std::copy(p, p + 3, out.elbow);
    if (j == kArmJoints - 1) offset<0, 3>(p, col, kHand, ys, out.tip);
  });
  return out;
}

template ArmPoints<double> nao_arm_points(ArmSide, const double*);
template ArmPoints<simd::Batch> nao_arm_points(ArmSide, const simd::Batch*);

Eigen::Matrix<double, kArmJoints, 1> nao_arm_torques(const ArmFrames& f) {
  // tau_j = g * z . (a_j x sum_{i>=j} m_i (c_i - o_j)), with suffix sums of m_i and m_i c_i.
  Eigen::Matrix<double, kArmJoints, 1> tau;
  double mass = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int j = kArmJoints - 1; j >= 0; --j) {
    mass += kMass[j];
    moment += kMass[j] * f.com[j];
    const Eigen::Vector3d r = moment - mass * f.origin[j];
    tau[j] = kArmGravity * (f.axis[j].x() * r.y() - f.axis[j].y() * r.x());
  }
  return tau;
}

Eigen::Matrix<double, kArmJoints, 1> nao_arm_torques(ArmSide side, const double* q) {
  return nao_arm_torques(nao_arm_fk(side, q));
}

double nao_arm_potential(ArmSide side, const double* q) {
  const ArmFrames f = nao_arm_fk(side, q);
  double v = 0;
  for (int j = 0; j < kArmJoints; ++j) v += kMass[j] * kArmGravity * f.com[j].z();
  return v;
}

double arm_edge_energy_reference(const ArmSide* sides, std::size_t n_arms, const double* a,
                                 const double* b, const ArmEnergyParams& p) {
  const EdgeSteps steps = edge_steps(n_arms, a, b, p.step);
  if (steps.len == 0) return 0.0;
  const double len = steps.len, inv_n = steps.inv_n;
  const std::size_t n = steps.n;
  double energy = 0;
  double q[kArmJoints];
  for (std::size_t arm = 0; arm < n_arms; ++arm) {
    const double* qa = a + arm * kArmJoints;
    const double* qb = b + arm * kArmJoints;
    auto at = [&](std::size_t k) {
      const double t = static_cast<double>(k) * inv_n;
      for (int j = 0; j < kArmJoints; ++j) q[j] = qa[j] + t * (qb[j] - qa[j]);
      return q;
    };
    if (p.model == ArmEnergyModel::Abs) {
      double dq[kArmJoints];
      for (int j = 0; j < kArmJoints; ++j) dq[j] = std::abs(qb[j] - qa[j]) * inv_n;
      // Trapezoid rule on |tau_j|: end points weigh half.
      Eigen::Matrix<double, kArmJoints, 1> sum = Eigen::Matrix<double, kArmJoints, 1>::Zero();
      for (std::size_t k = 0; k <= n; ++k) {
        const Eigen::Matrix<double, kArmJoints, 1> tau =
            nao_arm_torques(sides[arm], at(k)).cwiseAbs();
        sum += (k == 0 || k == n) ? Eigen::Matrix<double, kArmJoints, 1>(0.5 * tau) : tau;
      }
      for (int j = 0; j < kArmJoints; ++j) energy += sum[j] * dq[j];
    }
  }
  if (p.model == ArmEnergyModel::MechanicalWork) {
    // The positive part applies to the robot's total potential energy per step.
    double prev = 0;
    for (std::size_t k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) * inv_n;
      double v = 0;
      for (std::size_t arm = 0; arm < n_arms; ++arm) {
        for (int j = 0; j < kArmJoints; ++j) {
          const std::size_t i = arm * kArmJoints + static_cast<std::size_t>(j);
          q[j] = a[i] + t * (b[i] - a[i]);
        }
        v += nao_arm_potential(sides[arm], q);
      }
      if (k > 0) energy += std::max(0.0, v - prev);
      prev = v;
    }
  }
  return energy + p.epsilon * len;
}

namespace {

/// What the gravity terms read of the chain (walk_chain), in the rows [R0, R1)
/// only: the torques need x and y (rows 0, 1), the potential z (row 2).
template <class T>
struct GravityChain {
  T origin[kArmJoints][3], axis[kArmJoints][3], com[kArmJoints][3];
};

template <int R0, int R1, class T>
[[gnu::flatten]] void gravity_chain(ArmSide side, const T* q, GravityChain<T>& f) {
  walk_chain<R0, R1>(side, q, [&](int j, const T* p, const T(*col)[3], double ys) {
    for (int r = R0; r < R1; ++r) {
      f.origin[j][r] = p[r];
      f.axis[j][r] = col[kAxis[j]][r];
    }
    offset<R0, R1>(p, col, kCom[j], ys, f.com[j]);
  });
}

/// nao_arm_torques(const ArmFrames&) on a chain of rows 0 and 1.
template <class T>
void gravity_torques(const GravityChain<T>& f, T* tau) {
  T mass(0.0), mx(0.0), my(0.0);
  for (int j = kArmJoints - 1; j >= 0; --j) {
    mass = mass + T(kMass[j]);
    mx = mx + T(kMass[j]) * f.com[j][0];
    my = my + T(kMass[j]) * f.com[j][1];
    const T rx = mx - mass * f.origin[j][0], ry = my - mass * f.origin[j][1];
    tau[j] = T(kArmGravity) * (f.axis[j][0] * ry - f.axis[j][1] * rx);
  }
}

/// nao_arm_potential on a chain of row 2.
template <class T>
T gravity_potential(const GravityChain<T>& f) {
  T v(0.0);
  for (int j = 0; j < kArmJoints; ++j) v = v + T(kMass[j] * kArmGravity) * f.com[j][2];
  return v;
}

}  // namespace

double arm_edge_energy(const ArmSide* sides, std::size_t n_arms, const double* a, const double* b,
                       const ArmEnergyParams& p) {
  using simd::Batch;
  constexpr std::size_t kLanes = simd::kLanes;
  const EdgeSteps steps = edge_steps(n_arms, a, b, p.step);
  if (steps.len == 0) return 0.0;
  const double len = steps.len, inv_n = steps.inv_n;
  const std::size_t n = steps.n;
  // Points k = 0..n of the motion, a batch of consecutive k at a time; lanes
  // past n run on beyond b (finite angles) and are weighed by zero or not read.
  alignas(64) std::array<double, kLanes> lane_k;
  for (std::size_t l = 0; l < kLanes; ++l) lane_k[l] = static_cast<double>(l);
  const Batch lanes = Batch::load_aligned(lane_k.data());
  const Batch last(static_cast<double>(n));
  auto points = [&](const Batch& k, const double* qa, const double* qb, Batch* q) {
    const Batch t = k * Batch(inv_n);
    for (int j = 0; j < kArmJoints; ++j) q[j] = Batch(qa[j]) + t * Batch(qb[j] - qa[j]);
  };
  double energy = 0;
  Batch q[kArmJoints];
  GravityChain<Batch> f;
  if (p.model == ArmEnergyModel::Abs) {
    for (std::size_t arm = 0; arm < n_arms; ++arm) {
      const double* qa = a + arm * kArmJoints;
      const double* qb = b + arm * kArmJoints;
      // Trapezoid rule on |tau_j|: end points weigh half.
      Batch sum[kArmJoints];
      for (auto& x : sum) x = Batch(0.0);
      for (std::size_t k0 = 0; k0 <= n; k0 += kLanes) {
        const Batch k = lanes + Batch(static_cast<double>(k0));
        const Batch w =
            simd::select(k > last, Batch(0.0),
                         simd::select((k == Batch(0.0)) || (k == last), Batch(0.5), Batch(1.0)));
        points(k, qa, qb, q);
        gravity_chain<0, 2>(sides[arm], q, f);
        Batch tau[kArmJoints];
        gravity_torques(f, tau);
        for (int j = 0; j < kArmJoints; ++j) sum[j] = sum[j] + w * xsimd::abs(tau[j]);
      }
      for (int j = 0; j < kArmJoints; ++j)
        energy += xsimd::hadd(sum[j]) * (std::abs(qb[j] - qa[j]) * inv_n);
    }
  } else {
    // The positive part applies to the robot's total potential energy per step.
    double prev = 0;
    alignas(64) std::array<double, kLanes> v;
    for (std::size_t k0 = 0; k0 <= n; k0 += kLanes) {
      const Batch k = lanes + Batch(static_cast<double>(k0));
      Batch total(0.0);
      for (std::size_t arm = 0; arm < n_arms; ++arm) {
        points(k, a + arm * kArmJoints, b + arm * kArmJoints, q);
        gravity_chain<2, 3>(sides[arm], q, f);
        total = total + gravity_potential(f);
      }
      total.store_aligned(v.data());
      for (std::size_t l = 0; l < kLanes && k0 + l <= n; ++l) {
        if (k0 + l > 0) energy += std::max(0.0, v[l] - prev);
        prev = v[l];
      }
    }
  }
  return energy + p.epsilon * len;
}

}  // namespace carrt::kernels
