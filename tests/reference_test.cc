// The reference solver against problems whose optimum is known in closed form,
// plus validity, determinism and the unreachable case. Small maps (61 x 61 on
// [-15, 15]^2, lattice spacing 0.5) keep the suite fast.
#include "carrt/engine/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "carrt/engine/api.hpp"
#include "carrt/engine/errors.hpp"
#include "test_support.hpp"

namespace carrt {
namespace {

using Path = std::vector<std::vector<double>>;

constexpr std::size_t kCells = 61;
constexpr double kLo = -15, kHi = 15;

PlaneScenario constant_scenario(double c, std::array<double, 2> start, std::array<double, 2> goal,
                                double radius, CostType type = CostType::Integral) {
  return test::plane_scenario(
      test::grid_from(kCells, kCells, kLo, kHi, [c](double, double) { return c; }), start, goal,
      radius, type);
}

double dist(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return std::hypot(b[0] - a[0], b[1] - a[1]);
}

/// The result is a valid path and its reported cost is check_path's.
void expect_consistent(const PlaneScenario& s, const ReferenceResult& r) {
  ASSERT_FALSE(r.path.empty());
  const PathCheck check = check_path(s, r.path);
  ASSERT_TRUE(check.valid) << check.problem;
  EXPECT_NEAR(r.cost, check.cost, 1e-9 * check.cost);
  EXPECT_EQ(r.path.front(), (std::vector<double>{s.start[0], s.start[1]}));
  // Refinement only ever lowers the lattice path's cost.
  EXPECT_LE(r.cost, r.lattice_cost * (1 + 1e-12));
  EXPECT_GT(r.lattice_nodes, 0u);
  EXPECT_GE(r.time_s, 0.0);
}

TEST(Reference, ConstantMapGivesTheStraightLine) {
  const double c = 0.7;
  const std::array<double, 2> start{-12.3, -9.1}, goal{10.7, 8.2};
  const double radius = 0.5;
  const PlaneScenario s = constant_scenario(c, start, goal, radius);
  const double optimum = (c + s.epsilon) * (dist(start, goal) - radius);
  for (const int nb : {8, 16, 32}) {
    ReferenceSettings rs;
    rs.neighbourhood = nb;
    const ReferenceResult r = reference_solve(s, rs);
    expect_consistent(s, r);
    EXPECT_NEAR(r.cost, optimum, 1e-3 * optimum) << nb << " neighbours";
    EXPECT_GE(r.cost, optimum * (1 - 1e-9)) << "below the optimum: the cost is wrong";
  }
}

TEST(Reference, LargerNeighbourhoodsNeverGiveACostlierLatticePath) {
  // The move sets are nested (8 within 16 within 32), so Dijkstra's optimum can only drop.
  const PlaneScenario s = test::plane_scenario(
      test::grid_from(
          kCells, kCells, kLo, kHi,
          [](double x, double y) { return 1.0 + 0.5 * std::sin(0.4 * x) * std::cos(0.3 * y); }),
      {-11, -7}, {9, 12}, 0.5);
  double previous = std::numeric_limits<double>::infinity();
  for (const int nb : {8, 16, 32}) {
    ReferenceSettings rs;
    rs.neighbourhood = nb;
    rs.refine_rounds = 0;
    const ReferenceResult r = reference_solve(s, rs);
    expect_consistent(s, r);
    EXPECT_LE(r.lattice_cost, previous * (1 + 1e-12)) << nb << " neighbours";
    previous = r.lattice_cost;
  }
}

/// A wall x in [-0.25, 0.25] across the plane with a gap for y in (2, 4).
PlaneScenario wall_scenario(bool with_gap) {
  PlaneScenario s = constant_scenario(1.0, {-8, -6}, {8, -6}, 0.5);
  if (with_gap) {
    s.obstacles.boxes.push_back({{-0.25, -16}, {0.25, 2}});
    s.obstacles.boxes.push_back({{-0.25, 4}, {0.25, 16}});
  } else {
    s.obstacles.boxes.push_back({{-0.25, -16}, {0.25, 16}});
  }
  return s;
}

TEST(Reference, WallWithAGapIsPassedAtTheGapCorner) {
  const PlaneScenario s = wall_scenario(true);
  const ReferenceResult r = reference_solve(s, {});
  expect_consistent(s, r);
  // The optimum (an infimum: the wall is closed) runs straight to the gap's lower
  // corner on the near face, along the corner edge across the wall, and straight
  // on to the goal disc.
  const std::array<double, 2> near_corner{-0.25, 2}, far_corner{0.25, 2};
  const double length = dist(s.start, near_corner) + dist(near_corner, far_corner) +
                        dist(far_corner, s.goal_center) - s.goal_radius;
  const double optimum = (1.0 + s.epsilon) * length;
  EXPECT_NEAR(r.cost, optimum, 5e-3 * optimum);
  EXPECT_GE(r.cost, optimum * (1 - 1e-9));
  // Every crossing of the wall's midline is inside the gap.
  int crossings = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const auto &a = r.path[i - 1], &b = r.path[i];
    if ((a[0] < 0) == (b[0] < 0)) continue;
    const double y = a[1] + (0 - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
    EXPECT_GT(y, 2.0);
    EXPECT_LT(y, 4.0);
    ++crossings;
  }
  EXPECT_EQ(crossings, 1);
}

TEST(Reference, UnreachableGoalGivesInfinityAndNoPath) {
  const PlaneScenario s = wall_scenario(false);
  const ReferenceResult r = reference_solve(s, {});
  EXPECT_TRUE(std::isinf(r.cost));
  EXPECT_GT(r.cost, 0);
  EXPECT_TRUE(std::isinf(r.lattice_cost));
  EXPECT_TRUE(r.path.empty());
  EXPECT_GT(r.lattice_nodes, 0u);
}

/// A ridge of cost 41 along x = 0 for y < 6, fading out by y = 9.
PlaneScenario ridge_scenario() {
  const auto cost = [](double x, double y) {
    const double t = std::fmin(std::fmax((y - 6) / 3, 0.0), 1.0);
    const double fade = 1 - t * t * (3 - 2 * t);
    return 1.0 + 40.0 * std::exp(-x * x / 2) * fade;
  };
  return test::plane_scenario(test::grid_from(kCells, kCells, kLo, kHi, cost), {-5, -4}, {5, -4},
                              0.5);
}

TEST(Reference, HighCostRidgeIsGoneAround) {
  const PlaneScenario s = ridge_scenario();
  const ReferenceResult r = reference_solve(s, {});
  expect_consistent(s, r);
  // Around the ridge's end beats straight across it by far, and the reference
  // must be at least as good as a hand-made detour.
  const Path straight{{-5, -4}, {4.6, -4}};
  const Path detour{{-5, -4}, {-3, 10}, {3, 10}, {4.8, -3.7}};
  const PathCheck straight_check = check_path(s, straight), detour_check = check_path(s, detour);
  ASSERT_TRUE(straight_check.valid && detour_check.valid);
  EXPECT_LT(detour_check.cost, 0.6 * straight_check.cost);
  EXPECT_LT(r.cost, detour_check.cost);
  // The path crosses the ridge line once, beyond the ridge's full-height part.
  int crossings = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const auto &a = r.path[i - 1], &b = r.path[i];
    if ((a[0] < 0) == (b[0] < 0)) continue;
    EXPECT_GT(a[1] + (0 - a[0]) / (b[0] - a[0]) * (b[1] - a[1]), 6.0);
    ++crossings;
  }
  EXPECT_EQ(crossings, 1);
}

TEST(Reference, FlatTerrainMechanicalWorkGivesTheStraightLine) {
  // On flat ground every step costs (mu m g + F_drag + epsilon) per metre.
  const std::array<double, 2> start{-10.2, 7.3}, goal{11.4, -6.6};
  const PlaneScenario s = constant_scenario(0.0, start, goal, 0.5, CostType::MechanicalWork);
  const ReferenceResult r = reference_solve(s, {});
  expect_consistent(s, r);
  const auto& w = s.work;
  const double per_metre =
      w.mu * w.mass * kernels::MechanicalWorkParams::kGravity + w.drag_force() + s.epsilon;
  const double optimum = per_metre * (dist(start, goal) - 0.5);
  EXPECT_NEAR(r.cost, optimum, 1e-3 * optimum);
}

TEST(Reference, IsDeterministicWhateverTheThreadCount) {
  for (const PlaneScenario& s : {ridge_scenario(), wall_scenario(true)}) {
    ReferenceSettings one, two;
    one.threads = 1;
    two.threads = 2;
    const ReferenceResult a = reference_solve(s, one), b = reference_solve(s, one),
                          c = reference_solve(s, two);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.path, c.path);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.cost, c.cost);
    EXPECT_EQ(a.lattice_cost, c.lattice_cost);
  }
}

TEST(Reference, GoalDiscSmallerThanTheLatticeIsStillReached) {
  // No lattice node (spacing 0.5, anchored at the start) lies in this disc.
  const PlaneScenario s = constant_scenario(1.0, {-5, -5}, {5.25, 5.25}, 0.1);
  const ReferenceResult r = reference_solve(s, {});
  expect_consistent(s, r);
  const double optimum = (1.0 + s.epsilon) * (dist(s.start, s.goal_center) - 0.1);
  EXPECT_NEAR(r.cost, optimum, 1e-3 * optimum);
}

TEST(Reference, StartInsideTheGoalIsTheOnePointPath) {
  const PlaneScenario s = constant_scenario(1.0, {1, 1}, {1.2, 1.1}, 0.5);
  const ReferenceResult r = reference_solve(s, {});
  EXPECT_EQ(r.path, (Path{{1, 1}}));
  EXPECT_EQ(r.cost, 0.0);
  EXPECT_EQ(r.lattice_cost, 0.0);
}

TEST(Reference, RejectsInvalidSettings) {
  const PlaneScenario s = constant_scenario(1.0, {-5, -5}, {5, 5}, 0.5);
  ReferenceSettings bad_nb;
  bad_nb.neighbourhood = 12;
  EXPECT_THROW(reference_solve(s, bad_nb), InputError);
  ReferenceSettings bad_spacing;
  bad_spacing.spacing = -0.1;
  EXPECT_THROW(reference_solve(s, bad_spacing), InputError);
  bad_spacing.spacing = 1e-5;  // 9e12 lattice points
  EXPECT_THROW(reference_solve(s, bad_spacing), InputError);
  ReferenceSettings bad_rounds;
  bad_rounds.refine_rounds = -1;
  EXPECT_THROW(reference_solve(s, bad_rounds), InputError);
}

}  // namespace
}  // namespace carrt
