// The Nao arm problems (P3, docs/arm.md): kinematics, torques, energy, 3-D
// collision primitives, the ArmProblem and the arm scenario loader.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "carrt/engine/api.hpp"
#include "carrt/engine/arm_problem.hpp"
#include "carrt/kernels/nao_arm.hpp"
#include "carrt/kernels/rng.hpp"
#include "carrt/kernels/simd.hpp"
#include "carrt/spatial/collision3d.hpp"
#include "test_support.hpp"

namespace carrt {
namespace {

using Eigen::Vector3d;
using kernels::ArmEnergyModel;
using kernels::ArmSide;
using Q = std::array<double, 5>;

void expect_near3(const Vector3d& got, const Vector3d& want, double tol = 1e-12) {
  EXPECT_NEAR(got.x(), want.x(), tol);
  EXPECT_NEAR(got.y(), want.y(), tol);
  EXPECT_NEAR(got.z(), want.z(), tol);
}

Q mirror(const Q& q) { return {q[0], -q[1], -q[2], -q[3], -q[4]}; }

Q random_q(kernels::Rng& rng, ArmSide side) {
  const auto lim = kernels::nao_arm_limits(side);
  Q q;
  for (std::size_t j = 0; j < 5; ++j) q[j] = rng.uniform(lim.lo[j], lim.hi[j]);
  return q;
}

// ---- Forward kinematics, hand-computed from the chain table -------------------------------------

TEST(NaoArmFk, ZeroConfigurationIsTheSumOfTheOffsets) {
  const Q q{};
  const auto f = kernels::nao_arm_fk(ArmSide::Right, q.data());
  expect_near3(f.origin[0], {0, -0.098, 0.1});
  expect_near3(f.origin[2], {0.105, -0.113, 0.1});  // elbow
  expect_near3(f.origin[4], {0.16095, -0.113, 0.1});
  expect_near3(f.tip, {0.2187, -0.113, 0.08787});
  const auto l = kernels::nao_arm_fk(ArmSide::Left, q.data());
  expect_near3(l.tip, {0.2187, 0.113, 0.08787});
}

TEST(NaoArmFk, HandComputedConfigurations) {
  // Pitch +pi/2: the arm hangs down (local x -> world -z, local z -> world x).
  Q q{std::numbers::pi / 2, 0, 0, 0, 0};
  expect_near3(kernels::nao_arm_fk(ArmSide::Right, q.data()).tip, {-0.01213, -0.113, 0.1 - 0.2187});
  // Roll -pi/2: the arm points out to the right (local x -> world -y, local y -> world x).
  q = {0, -std::numbers::pi / 2, 0, 0, 0};
  expect_near3(kernels::nao_arm_fk(ArmSide::Right, q.data()).tip,
               {-0.015, -0.098 - 0.2187, 0.08787});
  // Elbow roll +pi/2: the forearm turns to point left (+y) from the elbow.
  q = {0, 0, 0, std::numbers::pi / 2, 0};
  expect_near3(kernels::nao_arm_fk(ArmSide::Right, q.data()).tip,
               {0.105, -0.113 + 0.1137, 0.08787});
}

TEST(NaoArmFk, LeftArmMirrorsTheRightOne) {
  kernels::Rng rng(3);
  for (int i = 0; i < 50; ++i) {
    const Q q = random_q(rng, ArmSide::Right);
    const Q ql = mirror(q);
    const auto r = kernels::nao_arm_fk(ArmSide::Right, q.data());
    const auto l = kernels::nao_arm_fk(ArmSide::Left, ql.data());
    expect_near3(l.tip, {r.tip.x(), -r.tip.y(), r.tip.z()});
    const auto tr = kernels::nao_arm_torques(ArmSide::Right, q.data());
    const auto tl = kernels::nao_arm_torques(ArmSide::Left, ql.data());
    EXPECT_NEAR(tl[0], tr[0], 1e-12);
    for (int j = 1; j < 5; ++j) EXPECT_NEAR(tl[j], -tr[j], 1e-12);
  }
}

TEST(NaoArmLimits, TableValuesAndMirroredLeftArm) {
  const auto r = kernels::nao_arm_limits(ArmSide::Right),
             l = kernels::nao_arm_limits(ArmSide::Left);
  EXPECT_DOUBLE_EQ(r.lo[1], -1.32645);
  EXPECT_DOUBLE_EQ(r.hi[1], 0.314159);
  EXPECT_DOUBLE_EQ(r.lo[3], 0.0349066);
  EXPECT_DOUBLE_EQ(r.hi[3], 1.54462);
  EXPECT_DOUBLE_EQ(l.lo[1], -0.314159);
  EXPECT_DOUBLE_EQ(l.hi[1], 1.32645);
  EXPECT_DOUBLE_EQ(l.lo[3], -1.54462);
  EXPECT_DOUBLE_EQ(l.hi[3], -0.0349066);
  for (std::size_t j : {0u, 2u, 4u}) {
    EXPECT_DOUBLE_EQ(l.lo[j], r.lo[j]);
    EXPECT_DOUBLE_EQ(l.hi[j], r.hi[j]);
  }
}

// ---- Torques --------------------------------------------------------------------------------

TEST(NaoArmTorques, ReferenceValues) {
  const Q zero{};
  const auto t0 = kernels::nao_arm_torques(ArmSide::Right, zero.data());
  const double want0[5] = {-0.54027, 0, -0.00054, 0, 0.0016};
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(t0[j], want0[j], 1e-5) << "joint " << j;
  const Q q{0.5, -0.3, 1.0, 0.8, 0.2};
  const auto t = kernels::nao_arm_torques(ArmSide::Right, q.data());
  const double want[5] = {-0.46618, -0.06524, 0.0733, 0.14527, -0.00431};
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(t[j], want[j], 1e-5) << "joint " << j;
}

TEST(NaoArmTorques, EqualTheGradientOfThePotential) {
  kernels::Rng rng(17);
  for (const ArmSide side : {ArmSide::Right, ArmSide::Left})
    for (int i = 0; i < 100; ++i) {
      const Q q = random_q(rng, side);
      const auto tau = kernels::nao_arm_torques(side, q.data());
      for (std::size_t j = 0; j < 5; ++j) {
        const double h = 1e-6;
        Q p = q, m = q;
        p[j] += h;
        m[j] -= h;
        const double fd = (kernels::nao_arm_potential(side, p.data()) -
                           kernels::nao_arm_potential(side, m.data())) /
                          (2 * h);
        EXPECT_NEAR(tau[static_cast<Eigen::Index>(j)], fd, 1e-7)
            << "config " << i << ", joint " << j;
      }
    }
}

// ---- Energy ---------------------------------------------------------------------------------

// ShoulderPitch alone, the other joints at 0: from the table, with (x_i, z_i) the link
// centres of mass in the pitch frame, V(q) = g (M * 0.1 - Sx sin q + Sz cos q).
struct PitchOnly {
  double sx = 0, sz = 0, m = 0;
  PitchOnly() {
    const double mass[5] = {0.09304, 0.15777, 0.06483, 0.07761, 0.18533};
    const double x[5] = {-0.00165, 0.02455, 0.105 - 0.02744, 0.105 + 0.02556,
                         0.105 + 0.05595 + 0.03434};
    const double z[5] = {0.00014, 0.0033, -0.00014, 0.00076, 0.00308};
    for (int i = 0; i < 5; ++i) {
      sx += mass[i] * x[i];
      sz += mass[i] * z[i];
      m += mass[i];
    }
  }
  double v(double q) const { return 9.81 * (m * 0.1 - sx * std::sin(q) + sz * std::cos(q)); }
  double stationary() const { return std::atan(-sx / sz); }  // dV/dq = 0, near -pi/2
};

double edge(ArmEnergyModel model, const Q& a, const Q& b, double eps = 0.01, double step = 0.02) {
  const ArmSide side = ArmSide::Right;
  kernels::ArmEnergyParams p;
  p.model = model;
  p.epsilon = eps;
  p.step = step;
  return kernels::arm_edge_energy(&side, 1, a.data(), b.data(), p);
}

TEST(ArmEnergy, SingleJointMotionMatchesTheAnalyticIntegral) {
  const PitchOnly po;
  const double qa = -2.0, qb = -1.0, qs = po.stationary();
  ASSERT_GT(qs, qa);
  ASSERT_LT(qs, qb);  // the torque changes sign on the way: |tau| is not tau
  EXPECT_NEAR(po.v(0.0), kernels::nao_arm_potential(ArmSide::Right, Q{}.data()), 1e-12);
  const Q a{qa, 0, 0, 0.0, 0}, b{qb, 0, 0, 0.0, 0};
  const double up = po.v(qs) - po.v(qa), down = po.v(qb) - po.v(qs);
  ASSERT_GT(up, 0.01);
  ASSERT_LT(down, -0.01);
  const double abs_exact = std::abs(up) + std::abs(down) + 0.01 * 1.0;
  const double mw_forward = up + 0.01, mw_backward = -down + 0.01;
  EXPECT_NEAR(edge(ArmEnergyModel::Abs, a, b), abs_exact, 1e-3 * abs_exact);
  EXPECT_NEAR(edge(ArmEnergyModel::Abs, b, a), abs_exact, 1e-3 * abs_exact);
  EXPECT_NEAR(edge(ArmEnergyModel::MechanicalWork, a, b), mw_forward, 1e-3 * mw_forward);
  EXPECT_NEAR(edge(ArmEnergyModel::MechanicalWork, b, a), mw_backward, 1e-3 * mw_backward);
  // A motion of a joint without torque (ElbowYaw at q = 0 carries almost none) costs about
  // epsilon * length.
  const Q c{0, 0, -0.5, 0.0, 0}, d{0, 0, 0.5, 0.0, 0};
  EXPECT_LT(edge(ArmEnergyModel::Abs, c, d) - 0.01, 2e-3);
}

TEST(ArmEnergy, ConvergesWithTheIntegrationStep) {
  kernels::Rng rng(23);
  double worst[4] = {0, 0, 0, 0};
  const double steps[4] = {0.08, 0.04, 0.02, 0.01};
  for (const ArmEnergyModel model : {ArmEnergyModel::Abs, ArmEnergyModel::MechanicalWork}) {
    for (auto& w : worst) w = 0;
    for (int i = 0; i < 40; ++i) {
      const Q a = random_q(rng, ArmSide::Right);
      Q b = random_q(rng, ArmSide::Right);
      double len = 0;
      for (std::size_t j = 0; j < 5; ++j) len += (b[j] - a[j]) * (b[j] - a[j]);
      for (std::size_t j = 0; j < 5; ++j)
        b[j] = a[j] + (b[j] - a[j]) / std::sqrt(len);  // 1 rad edges
      const double ref = edge(model, a, b, 0.01, 1e-4);
      for (int s = 0; s < 4; ++s)
        worst[s] = std::max(worst[s], std::abs(edge(model, a, b, 0.01, steps[s]) - ref) / ref);
    }
    SCOPED_TRACE(model == ArmEnergyModel::Abs ? "abs" : "mw");
    std::printf(
        "%s: worst relative error at steps 0.08 / 0.04 / 0.02 / 0.01 rad: %.2e / %.2e / %.2e / "
        "%.2e\n",
        model == ArmEnergyModel::Abs ? "abs" : "mw", worst[0], worst[1], worst[2], worst[3]);
    for (int s = 1; s < 4; ++s) EXPECT_LT(worst[s], worst[s - 1]) << "step " << steps[s];
    EXPECT_LT(worst[2], 2e-3);  // the default step, 0.02 rad: within 0.2 % of the fine limit
  }
}

// The batched kernel (a batch of consecutive integration points per call, the
// batch sincos) against the scalar reference (one point at a time through
// nao_arm_fk): both models, one and two arms, edges of 2 to 292 points, whose
// counts leave every remainder modulo 8 lanes (and 4, and 2) for the last batch.
TEST(ArmEnergy, BatchedKernelMatchesTheScalarReference) {
  kernels::Rng rng(31);
  const ArmSide sides[2] = {ArmSide::Right, ArmSide::Left};
  int compared = 0;
  for (const ArmEnergyModel model : {ArmEnergyModel::Abs, ArmEnergyModel::MechanicalWork}) {
    for (const std::size_t arms : {std::size_t{1}, std::size_t{2}}) {
      for (int i = 0; i < 150; ++i) {
        std::array<double, 10> a{}, b{};
        for (std::size_t arm = 0; arm < arms; ++arm) {
          const Q qa = random_q(rng, sides[arm]), qb = random_q(rng, sides[arm]);
          std::copy(qa.begin(), qa.end(), a.begin() + 5 * static_cast<std::ptrdiff_t>(arm));
          std::copy(qb.begin(), qb.end(), b.begin() + 5 * static_cast<std::ptrdiff_t>(arm));
        }
        // Shrink towards a (the limits are a box, so b stays inside): lengths
        // from a few hundredths of a step to the whole span.
        const double shrink = i % 3 == 0 ? rng.uniform(0.0, 0.05) : rng.uniform(0.0, 1.0);
        for (std::size_t k = 0; k < 5 * arms; ++k) b[k] = a[k] + shrink * (b[k] - a[k]);
        kernels::ArmEnergyParams p;
        p.model = model;
        p.step = i % 2 == 0 ? 0.02 : 0.05;
        const double batched = kernels::arm_edge_energy(sides, arms, a.data(), b.data(), p);
        const double reference =
            kernels::arm_edge_energy_reference(sides, arms, a.data(), b.data(), p);
        ASSERT_NEAR(batched, reference, 1e-12 * (1.0 + reference))
            << "edge " << i << ", " << arms << " arm(s), step " << p.step;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 600);
  const std::array<double, 10> same{};
  kernels::ArmEnergyParams p;
  EXPECT_EQ(kernels::arm_edge_energy(sides, 2, same.data(), same.data(), p), 0.0);
}

// ---- 3-D collision primitives against brute-force sampling ----------------------------------

double point_box_distance(const Vector3d& p, const spatial::Box3& b) {
  return (p - p.cwiseMax(b.min).cwiseMin(b.max)).norm();
}

Vector3d rand3(kernels::Rng& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

TEST(Collision3d, SegmentBoxDistanceMatchesSampling) {
  kernels::Rng rng(42);
  int touching = 0;
  for (int t = 0; t < 2000; ++t) {
    const Vector3d c = rand3(rng, -0.3, 0.3), h = rand3(rng, 0.01, 0.2);
    const spatial::Box3 box{c - h, c + h};
    const Vector3d a = rand3(rng, -0.6, 0.6), b = t % 50 == 0 ? a : rand3(rng, -0.6, 0.6);
    const double exact = spatial::segment_box_distance(a, b, box);
    constexpr int n = 4000;
    double sampled = 1e300;
    for (int k = 0; k <= n; ++k)
      sampled = std::min(sampled, point_box_distance(a + (b - a) * (k / double(n)), box));
    EXPECT_LE(exact, sampled + 1e-12) << "case " << t;
    EXPECT_LE(sampled - exact, (b - a).norm() / n + 1e-12) << "case " << t;
    touching += exact == 0.0;
  }
  EXPECT_GT(touching, 100);  // the sample covers crossing segments too
}

TEST(Collision3d, PointAndSegmentSegmentDistancesMatchSampling) {
  kernels::Rng rng(43);
  for (int t = 0; t < 1000; ++t) {
    const Vector3d p1 = rand3(rng, -1, 1), q1 = t % 40 == 0 ? p1 : rand3(rng, -1, 1);
    Vector3d p2 = rand3(rng, -1, 1), q2 = rand3(rng, -1, 1);
    if (t % 25 == 1) q2 = p2 + (q1 - p1) * 0.7;  // parallel segments
    constexpr int n = 3000;
    double pt = 1e300, seg = 1e300;
    for (int k = 0; k <= n; ++k) {
      const Vector3d s = p2 + (q2 - p2) * (k / double(n));
      pt = std::min(pt, (s - p1).norm());
      seg = std::min(seg, spatial::point_segment_distance(s, p1, q1));
    }
    const double exact_pt = spatial::point_segment_distance(p1, p2, q2);
    EXPECT_LE(exact_pt, pt + 1e-12);
    EXPECT_LE(pt - exact_pt, (q2 - p2).norm() / n + 1e-12);
    const double exact = spatial::segment_segment_distance(p1, q1, p2, q2);
    EXPECT_LE(exact, seg + 1e-12) << "case " << t;
    EXPECT_LE(seg - exact, (q2 - p2).norm() / n + 1e-12) << "case " << t;
  }
}

TEST(Collision3d, CapsuleTestsAgreeWithSampledDistances) {
  kernels::Rng rng(44);
  int hits[3] = {0, 0, 0}, misses[3] = {0, 0, 0};
  for (int t = 0; t < 1500; ++t) {
    const spatial::Capsule3 c{rand3(rng, -0.3, 0.3), rand3(rng, -0.3, 0.3),
                              rng.uniform(0.01, 0.05)};
    const Vector3d bc = rand3(rng, -0.3, 0.3), bh = rand3(rng, 0.01, 0.1);
    const spatial::Box3 box{bc - bh, bc + bh};
    const spatial::Sphere3 sph{rand3(rng, -0.3, 0.3), rng.uniform(0.01, 0.1)};
    const spatial::Capsule3 d{rand3(rng, -0.3, 0.3), rand3(rng, -0.3, 0.3),
                              rng.uniform(0.01, 0.05)};
    constexpr int n = 2000;
    double db = 1e300, ds = 1e300, dd = 1e300;
    for (int k = 0; k <= n; ++k) {
      const Vector3d p = c.a + (c.b - c.a) * (k / double(n));
      db = std::min(db, point_box_distance(p, box));
      ds = std::min(ds, (p - sph.center).norm());
      dd = std::min(dd, spatial::point_segment_distance(p, d.a, d.b));
    }
    const double tol =
        (c.b - c.a).norm() / n + 1e-12;  // sampling can only overestimate, by this much
    auto check = [&](int kind, bool exact_hit, double sampled, double reach) {
      if (sampled <= reach) {
        EXPECT_TRUE(exact_hit) << "kind " << kind << " case " << t;
      }
      if (sampled > reach + tol) {
        EXPECT_FALSE(exact_hit) << "kind " << kind << " case " << t;
      }
      (exact_hit ? hits : misses)[kind]++;
    };
    check(0, spatial::capsule_hits_box(c, box), db, c.radius);
    check(1, spatial::capsule_hits_sphere(c, sph), ds, c.radius + sph.radius);
    check(2, spatial::capsule_hits_capsule(c, d), dd, c.radius + d.radius);
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(hits[k], 50) << "kind " << k;
    EXPECT_GT(misses[k], 100) << "kind " << k;
  }
}

// ---- The problem and the scenario loader ----------------------------------------------------

nlohmann::json toy_json() {
  return {{"name", "toy"},
          {"space", {{"type", "nao_arms"}, {"arms", {"right"}}}},
          {"start", {-1.3, -1.1, 0.0, 0.4, 0.0}},
          {"goal", {{"center", {0.9, -0.15, 0.0, 0.4, 0.0}}, {"radius", 0.1}}},
          {"obstacles", nlohmann::json::array()},
          {"cost", {{"type", "arm_energy"}, {"model", "abs"}, {"epsilon", 0.01}}}};
}

std::string load_error(const nlohmann::json& j) {
  try {
    arm_scenario_from_json(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ArmScenarioLoader, RejectsBadFieldsNamingThem) {
  auto j = toy_json();
  j["start"][3] = 2.0;  // RElbowRoll max 1.54462
  EXPECT_NE(load_error(j).find("'start[3]'"), std::string::npos) << load_error(j);
  EXPECT_NE(load_error(j).find("RElbowRoll"), std::string::npos);
  j = toy_json();
  j["goal"]["center"] = {1.0, 0.0, 0.0, 0.03, 0.0};  // ElbowRoll below its limit
  EXPECT_NE(load_error(j).find("'goal.center[3]'"), std::string::npos) << load_error(j);
  j = toy_json();
  j["start"] = {1.5, 0.0, 0.0, 0.04, 0.0};  // the hand hangs into the legs
  EXPECT_NE(load_error(j).find("'start': in collision"), std::string::npos) << load_error(j);
  j = toy_json();
  j["obstacles"].push_back(
      {{"type", "box"}, {"min", {0.05, -0.3, -0.2}}, {"max", {0.3, 0.0, -0.02}}});
  EXPECT_NE(load_error(j).find("'goal.center': in collision (right forearm meets the obstacle 0)"),
            std::string::npos)
      << load_error(j);
  j = toy_json();
  j["start"] = {0.0, 0.0, 0.0, 0.1};
  EXPECT_NE(load_error(j).find("'start': must be an array of 5 numbers"), std::string::npos);
  j = toy_json();
  j["cost"]["model"] = "joules";
  EXPECT_NE(load_error(j).find("'cost.model'"), std::string::npos);
  j = toy_json();
  j["space"]["arms"] = {"right", "right"};
  EXPECT_NE(load_error(j).find("'space.arms'"), std::string::npos);
  j = toy_json();
  j["space"]["arms"] = {"middle"};
  EXPECT_NE(load_error(j).find("unknown arm 'middle'"), std::string::npos);
  j = toy_json();
  j["space"]["fixed_arms"] = {{{"arm", "right"}, {"q", {0, 0, 0, 0.5, 0}}}};
  EXPECT_NE(load_error(j).find("already a moving arm"), std::string::npos);
  j = toy_json();
  j["goal"]["radius"] = 0;
  EXPECT_NE(load_error(j).find("'goal.radius': must be > 0"), std::string::npos);
  j = toy_json();
  j["obstacles"].push_back({{"type", "box"}, {"min", {0, 0, 0}}, {"max", {0.1, 0.1, 0}}});
  EXPECT_NE(load_error(j).find("box min must be < max"), std::string::npos);
  j = toy_json();
  j["cost"]["speed"] = 1;
  EXPECT_NE(load_error(j).find("'cost.speed': unknown field"), std::string::npos);
  // The plane loader's limits hold here too (one set of field readers).
  j = toy_json();
  j["obstacles"].push_back({{"type", "box"}, {"min", {2e15, 0, 0}}, {"max", {3e15, 1, 1}}});
  EXPECT_NE(load_error(j).find("'obstacles[0].min[0]': magnitude above the limit of 1e15"),
            std::string::npos)
      << load_error(j);
  j = toy_json();
  j["cost"]["epsilon"] = 1e300;
  EXPECT_NE(load_error(j).find("'cost.epsilon': magnitude above the limit of 1e15"),
            std::string::npos)
      << load_error(j);
  j = toy_json();
  j["cost"] = 3;
  EXPECT_NE(load_error(j).find("'cost': must be an object"), std::string::npos) << load_error(j);
  EXPECT_EQ(load_error(toy_json()), "(accepted)");
}

TEST(ArmProblemTest, LimitsCollisionsGoalAndHeuristic) {
  const ArmScenario s = arm_scenario_from_json(toy_json());
  const auto p = make_arm_problem<5, ArmEnergyModel::Abs>(s);
  static_assert(decltype(p)::Objective::kSymmetric);
  static_assert(!ArmEnergyObjective<10, ArmEnergyModel::MechanicalWork>::kSymmetric);
  Q q = p.start;
  EXPECT_TRUE(p.valid(q));
  q[1] = 0.4;  // beyond RShoulderRoll's 0.314159
  EXPECT_FALSE(p.valid(q));
  EXPECT_FALSE(p.segment_valid(p.start, q));
  // Straight down through the legs: both ends free, the middle is not.
  const Q down1{1.2, -0.35, 0.0, 0.2, 0.0}, down2{1.2, 0.3, 0.0, 0.2, 0.0};
  EXPECT_TRUE(p.valid(down1));
  EXPECT_FALSE(p.valid(Q{1.2, 0.0, 0.0, 0.2, 0.0}));
  EXPECT_FALSE(p.segment_valid(down1, down2));
  EXPECT_TRUE(p.in_goal(p.goal_center));
  Q g = p.goal_center;
  g[0] += 0.11;
  EXPECT_FALSE(p.in_goal(g));
  EXPECT_GT(p.free_volume(), 0.0);
  kernels::Rng rng(9);
  const auto pm = make_arm_problem<5, ArmEnergyModel::MechanicalWork>([&] {
    auto t = s;
    t.energy.model = ArmEnergyModel::MechanicalWork;
    return t;
  }());
  for (int i = 0; i < 200; ++i) {
    const Q a = random_q(rng, ArmSide::Right), b = random_q(rng, ArmSide::Right);
    EXPECT_LE(p.objective.heuristic(a, b).value, p.objective.motion_cost(a, b).value);
    EXPECT_LE(pm.objective.heuristic(a, b).value, pm.objective.motion_cost(a, b).value);
    EXPECT_NEAR(p.objective.motion_cost(a, b).value, p.objective.motion_cost(b, a).value, 1e-12);
  }
}

TEST(NaoArmPoints, ScalarAndLanesAgreeWithTheForwardKinematics) {
  kernels::Rng rng(31);
  constexpr std::size_t L = kernels::simd::kLanes;
  for (const ArmSide side : {ArmSide::Right, ArmSide::Left})
    for (int rep = 0; rep < 50; ++rep) {
      std::array<Q, L> qs;
      for (auto& q : qs) q = random_q(rng, side);
      kernels::simd::Batch lanes[5];
      for (std::size_t j = 0; j < 5; ++j) {
        alignas(64) double v[L];
        for (std::size_t l = 0; l < L; ++l) v[l] = qs[l][j];
        lanes[j] = kernels::simd::Batch::load_aligned(v);
      }
      const auto batch = kernels::nao_arm_points(side, lanes);
      for (std::size_t l = 0; l < L; ++l) {
        const kernels::ArmFrames f = kernels::nao_arm_fk(side, qs[l].data());
        const auto one = kernels::nao_arm_points(side, qs[l].data());
        for (int r = 0; r < 3; ++r) {
          EXPECT_NEAR(one.shoulder[r], f.origin[0][r], 1e-14);
          EXPECT_NEAR(one.elbow[r], f.origin[2][r], 1e-14);
          EXPECT_NEAR(one.tip[r], f.tip[r], 1e-14);
          EXPECT_NEAR(batch.elbow[r].get(l), f.origin[2][r], 1e-12);
          EXPECT_NEAR(batch.tip[r].get(l), f.tip[r], 1e-12);
        }
      }
    }
}

TEST(ArmProblemTest, BatchedEdgeCheckEqualsTheScalarOne) {
  // Every shipped arm scenario: random edges through its joint box, short and long
  // (1 to 150 steps), the batched check against the scalar reference.
  for (const char* name :
       {"p3-toy-1arm", "p3-toy-2arm", "p3-s1-1arm", "p3-s1-2arm", "p3-s2-1arm", "p3-s2-2arm"}) {
    SCOPED_TRACE(name);
    const auto any = load_any_scenario(std::string(CARRT_SCENARIO_DIR) + "/" + name + ".json");
    const ArmScenario& s = std::get<ArmScenario>(any);
    const ArmCollisionModel model(s.arms, s.obstacles, s.fixed_arms);
    const std::size_t dim = s.dim();
    kernels::Rng rng(77);
    int free = 0, blocked = 0;
    for (int i = 0; i < 1500; ++i) {
      std::vector<double> a(dim), b(dim);
      for (std::size_t arm = 0; arm < s.arms.size(); ++arm) {
        const auto lim = kernels::nao_arm_limits(s.arms[arm]);
        for (std::size_t j = 0; j < 5; ++j) {
          a[arm * 5 + j] = rng.uniform(lim.lo[j], lim.hi[j]);
          // Mostly short edges near a, as the planners make, some across the box.
          const double span = i % 4 == 0 ? 1.0 : 0.1;
          b[arm * 5 + j] =
              std::clamp(a[arm * 5 + j] + span * rng.uniform(-1.0, 1.0) * (lim.hi[j] - lim.lo[j]),
                         lim.lo[j], lim.hi[j]);
        }
      }
      const std::size_t n = 1 + static_cast<std::size_t>(rng.uniform(0.0, 150.0));
      const bool want = model.motion_free_scalar(a.data(), b.data(), n);
      ASSERT_EQ(model.motion_free(a.data(), b.data(), n), want) << "edge " << i << ", n = " << n;
      (want ? free : blocked)++;
    }
    EXPECT_GT(free, 100);
    EXPECT_GT(blocked, 100);
  }
}

// One thread, 300 iterations: what the toy arm solves below are bounded by.
PlannerSettings toy_settings() {
  PlannerSettings settings;
  settings.max_iterations = 300;
  settings.time_limit_s = 1000;
  settings.threads = 1;
  return settings;
}

TEST(ArmProblemTest, CarrtMIsRejectedAndRrtStarSolvesReproducibly) {
  const ArmScenario s = arm_scenario_from_json(toy_json());
  PlannerSettings settings = toy_settings();
  try {
    plan(s, PlannerKind::CarrtM, settings);
    ADD_FAILURE() << "carrt-m accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("carrt-m"), std::string::npos);
  }
  const PlanResult a = plan(s, PlannerKind::RrtStar, settings),
                   b = plan(s, PlannerKind::RrtStar, settings);
  ASSERT_TRUE(a.solved);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.cost, b.cost);
  const PathCheck c = check_path(s, a.path);
  ASSERT_TRUE(c.valid) << c.problem;
  EXPECT_NEAR(c.cost, a.cost, 1e-9 * a.cost);
  auto wrong = a.path;
  wrong[1].push_back(0.0);
  EXPECT_FALSE(check_path(s, wrong).valid);
}

TEST(ArmProblemTest, RewireFactorZeroIsTheSpreadOneForOneAndTwoArms) {
  // One arm (5-D): 1.5, as in the plane (1.5^5 = 7.6x OMPL's Near candidates).
  const ArmScenario s = arm_scenario_from_json(toy_json());
  PlannerSettings settings = toy_settings();
  const PlanResult own = plan(s, PlannerKind::RrtStar, settings);
  settings.rewire_factor = kRewireFactorSpread;
  const PlanResult same = plan(s, PlannerKind::RrtStar, settings);
  settings.rewire_factor = kRewireFactorOther;
  const PlanResult other = plan(s, PlannerKind::RrtStar, settings);
  ASSERT_TRUE(own.solved);
  EXPECT_EQ(own.settings.rewire_factor, kRewireFactorSpread);
  EXPECT_EQ(own.path, same.path);
  EXPECT_EQ(own.cost, same.cost);
  EXPECT_NE(own.path, other.path);
  // Two arms (10-D): 1.5 too (58x the candidates, lower medians at 3-10 s on
  // held-out two-arm scenarios, docs/results.md).
  const auto two = load_any_scenario(std::string(CARRT_SCENARIO_DIR) + "/p3-toy-2arm.json");
  settings = toy_settings();
  const PlanResult own2 = plan(two, PlannerKind::RrtStar, settings);
  settings.rewire_factor = kRewireFactorSpread;
  const PlanResult same2 = plan(two, PlannerKind::RrtStar, settings);
  settings.rewire_factor = kRewireFactorOther;
  const PlanResult other2 = plan(two, PlannerKind::RrtStar, settings);
  ASSERT_TRUE(own2.solved);
  EXPECT_EQ(own2.settings.rewire_factor, kRewireFactorSpread);
  EXPECT_EQ(own2.path, same2.path);
  EXPECT_EQ(own2.cost, same2.cost);
  EXPECT_EQ(own2.stats.vertices_te, same2.stats.vertices_te);
  EXPECT_NE(own2.path, other2.path);
  settings = toy_settings();
  settings.max_iterations = 1;
  EXPECT_EQ(plan(two, PlannerKind::CarrtW, settings).settings.rewire_factor, kRewireFactorSpread);
}

// Arm scenarios an embedder builds in memory go through the same contract as files:
// plan() validates them, and each broken field is named.
TEST(ArmScenarioValidate, NamesEachBrokenFieldOfAnInMemoryScenario) {
  const ArmScenario good = arm_scenario_from_json(toy_json());
  EXPECT_NO_THROW(good.validate());
  auto error_of = [](const ArmScenario& s) {
    try {
      s.validate();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  auto s = good;
  s.arms.clear();
  EXPECT_NE(error_of(s).find("'space.arms': must name 1 or 2 arms"), std::string::npos);
  s = good;
  s.arms = {ArmSide::Right, ArmSide::Right};
  EXPECT_NE(error_of(s).find("'space.arms': names the same arm twice"), std::string::npos);
  s = good;
  s.fixed_arms = {FixedArm{ArmSide::Left, {}}, FixedArm{ArmSide::Left, {}}};
  EXPECT_NE(error_of(s).find("'space.fixed_arms[1]': names the same arm twice"), std::string::npos)
      << error_of(s);
  s = good;
  s.start.pop_back();
  EXPECT_NE(error_of(s).find("'start': must be an array of 5 numbers"), std::string::npos);
  s = good;
  s.goal_center.push_back(0.0);
  EXPECT_NE(error_of(s).find("'goal.center': must be an array of 5 numbers"), std::string::npos);
  s = good;
  s.energy.epsilon = -0.01;
  EXPECT_NE(error_of(s).find("'cost.epsilon': must be >= 0"), std::string::npos);
  s = good;
  s.energy.step = 0;
  EXPECT_NE(error_of(s).find("'cost.step': must be > 0"), std::string::npos);
  s = good;
  s.collision_step = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of(s).find("'collision_step': must be > 0"), std::string::npos);
  s = good;
  s.obstacles.push_back({Vector3d(0.1, 0.1, 0.1), Vector3d(0.2, 0.1, 0.2)});
  EXPECT_NE(error_of(s).find("'obstacles[0]': box min must be < max"), std::string::npos)
      << error_of(s);
  try {
    plan(s, PlannerKind::RrtStar, PlannerSettings{});
    ADD_FAILURE() << "an invalid in-memory arm scenario was planned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("box min must be < max"), std::string::npos);
  }
}

TEST(ArmScenarioLoader, RejectsUnknownKindsNamingThem) {
  auto j = toy_json();
  j["space"]["type"] = "humanoid";
  EXPECT_NE(load_error(j).find("'space.type': unknown space type 'humanoid'"), std::string::npos)
      << load_error(j);
  for (const auto& arms : {nlohmann::json::array(), nlohmann::json{"right", "left", "right"},
                           nlohmann::json("right")}) {
    j = toy_json();
    j["space"]["arms"] = arms;
    EXPECT_NE(load_error(j).find("'space.arms': must be [\"right\"], [\"left\"] or"),
              std::string::npos)
        << load_error(j);
  }
  j = toy_json();
  j["obstacles"].push_back(
      {{"type", "sphere"}, {"min", {0.1, 0.1, 0.1}}, {"max", {0.2, 0.2, 0.2}}});
  EXPECT_NE(load_error(j).find("unknown obstacle type 'sphere'"), std::string::npos)
      << load_error(j);
  j = toy_json();
  j["cost"]["type"] = "integral";
  EXPECT_NE(load_error(j).find("'cost.type': unknown cost type 'integral'"), std::string::npos)
      << load_error(j);
  j = toy_json();
  j["cost"]["model"] = "mw";
  EXPECT_EQ(arm_scenario_from_json(j).energy.model, ArmEnergyModel::MechanicalWork);
}

// check_path on arms: each way a joint-space path can be wrong is named.
TEST(ArmCheckPath, NamesWhatIsWrongWithAPath) {
  const ArmScenario s = arm_scenario_from_json(toy_json());
  const auto p = make_arm_problem<5, ArmEnergyModel::Abs>(s);
  auto problem = [&](const std::vector<std::vector<double>>& path) {
    const PathCheck c = check_path(s, path);
    EXPECT_FALSE(c.valid);
    return c.problem;
  };
  const std::vector<double> start = s.start, goal = s.goal_center;
  EXPECT_EQ(problem({}), "empty path");
  EXPECT_NE(problem({start, {0.0, 0.0, 0.0, 0.4, 0.0, 0.0}, goal}).find("point 1 has 6"),
            std::string::npos);
  auto moved = start;
  moved[0] += 1e-6;
  EXPECT_EQ(problem({moved, goal}), "path does not start at the start");
  EXPECT_EQ(problem({start, start}), "path does not end inside the goal region");
  std::vector<double> beyond = start;
  beyond[1] = 0.4;  // beyond RShoulderRoll's 0.314159
  EXPECT_EQ(problem({start, beyond, goal}), "point 1 is outside the joint limits");
  // Straight down through the legs between two free configurations.
  const std::vector<double> down1{1.2, -0.35, 0.0, 0.2, 0.0}, down2{1.2, 0.3, 0.0, 0.2, 0.0};
  const Q q0{start[0], start[1], start[2], start[3], start[4]};
  const bool first_free = p.segment_valid(q0, Q{1.2, -0.35, 0.0, 0.2, 0.0});
  EXPECT_EQ(problem({start, down1, down2, goal}), "segment " + std::to_string(first_free ? 1 : 0) +
                                                      " collides at the checking resolution");
}

// The direction-dependent model ("mw": positive increments of the potential energy)
// plans end to end on one and two arms with costs that are the exact energies of the
// reported paths, the same for one and two threads, and never above the "abs" model's
// energy of the same path (max(0, dV) <= |dV| <= sum_j |tau_j dq_j|).
TEST(ArmProblemTest, MechanicalWorkModelPlansWithExactCosts) {
  for (const char* file : {"p3-toy-1arm.json", "p3-toy-2arm.json"}) {
    SCOPED_TRACE(file);
    std::ifstream in(std::string(CARRT_SCENARIO_DIR) + "/" + file);
    nlohmann::json j = nlohmann::json::parse(in);
    const ArmScenario abs = arm_scenario_from_json(j);
    j["cost"]["model"] = "mw";
    const ArmScenario mw = arm_scenario_from_json(j);
    ASSERT_EQ(mw.energy.model, ArmEnergyModel::MechanicalWork);
    for (const PlannerKind kind : {PlannerKind::RrtStar, PlannerKind::CarrtW}) {
      SCOPED_TRACE(planner_name(kind));
      PlannerSettings settings = toy_settings();
      const PlanResult one = plan(mw, kind, settings);
      settings.threads = 2;
      const PlanResult two = plan(mw, kind, settings);
      ASSERT_TRUE(one.solved);
      EXPECT_EQ(one.path, two.path);
      EXPECT_EQ(one.cost, two.cost);
      const PathCheck c = check_path(mw, one.path);
      ASSERT_TRUE(c.valid) << c.problem;
      EXPECT_NEAR(c.cost, one.cost, 1e-9 * one.cost);
      const PathCheck a = check_path(abs, one.path);
      ASSERT_TRUE(a.valid) << a.problem;
      EXPECT_LT(c.cost, a.cost);  // strictly: these paths move the arm down as well as up
      EXPECT_GT(c.cost, 0.0);
    }
  }
}

class ArmCli : public test::TempDirTest {};

TEST_F(ArmCli, CarrtMOnAnArmScenarioExitsWithCode2) {
  const std::string scenario = std::string(CARRT_SCENARIO_DIR) + "/p3-toy-1arm.json";
  const std::string err = (dir_ / "err.txt").string();
  const int rc = std::system((std::string(CARRT_CLI_PATH) + " plan '" + scenario +
                              "' --planner carrt-m --iterations 10 --quiet 2> '" + err + "'")
                                 .c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("carrt-m"), std::string::npos) << text;
}

}  // namespace
}  // namespace carrt
