// Edge-cost kernels against closed forms and an independent fine-step reference.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "carrt/engine/plane_problem.hpp"
#include "carrt/kernels/rng.hpp"
#include "carrt/kernels/segment_cost.hpp"
#include "test_support.hpp"

namespace carrt {
namespace {

using kernels::Grid2;

Grid2 constant_grid(double c) {
  return test::grid_from(31, 31, -15, 15, [c](double, double) { return c; });
}

Grid2 random_grid(std::uint64_t seed, std::size_t n) {
  Grid2 g;
  g.rows = g.cols = n;
  g.xmin = g.ymin = -3;
  g.xmax = g.ymax = 3;
  kernels::Rng rng(seed);
  for (std::size_t i = 0; i < n * n; ++i) g.values.push_back(rng.uniform(0.05, 1.05));
  return g;
}

TEST(IntegralCost, ConstantMapIsConstantTimesLength) {
  for (double c : {0.7, 2.5}) {
    const Grid2 g = constant_grid(c);
    kernels::Rng rng(11);
    for (int t = 0; t < 200; ++t) {
      const double a[2] = {rng.uniform(-20, 20), rng.uniform(-20, 20)};
      const double b[2] = {rng.uniform(-20, 20), rng.uniform(-20, 20)};
      const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      EXPECT_NEAR(kernels::line_integral_exact(g, a, b), c * len, 1e-12 * (1 + len));
    }
  }
}

TEST(IntegralCost, PolylineOnConstantMapIsCPlusEpsilonTimesLength) {
  auto s = test::plane_scenario(test::grid_from(11, 11, -5, 5, [](double, double) { return 0.3; }),
                                {-4, -4}, {4, 4}, 0.5, CostType::Integral, 0.01);
  const auto p = make_integral_problem(s);
  const std::vector<Point2> pts = {{-4, -4}, {-1, 2}, {0.5, -3}, {4, 4}};
  double length = 0, cost = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    length += std::hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]);
    cost += p.objective.motion_cost(pts[i - 1], pts[i]).value;
  }
  EXPECT_NEAR(cost, (0.3 + 0.01) * length, 1e-12 * length);
}

TEST(IntegralCost, BilinearEqualsGridAtGridPoints) {
  const Grid2 g = random_grid(3, 17);
  for (std::size_t i = 0; i < g.rows; ++i)
    for (std::size_t j = 0; j < g.cols; ++j)
      EXPECT_NEAR(g.sample(g.xmin + static_cast<double>(j) * g.hx(),
                           g.ymin + static_cast<double>(i) * g.hy()),
                  g.at(i, j), 1e-14);
}

TEST(IntegralCost, ExactOnAGlobalBilinearFunction) {
  // f = 1 + 0.2x - 0.3y + 0.05xy is reproduced exactly by bilinear interpolation,
  // so the line integral has a closed form.
  const Grid2 g = test::grid_from(
      13, 13, -3, 3, [](double x, double y) { return 1 + 0.2 * x - 0.3 * y + 0.05 * x * y; });
  const double a[2] = {-2.7, 1.3}, b[2] = {2.2, -2.9};
  const double dx = b[0] - a[0], dy = b[1] - a[1], len = std::hypot(dx, dy);
  // integral over t in [0,1] of f(a + t d) dt, times the length
  const double c0 = 1 + 0.2 * a[0] - 0.3 * a[1] + 0.05 * a[0] * a[1];
  const double c1 = 0.2 * dx - 0.3 * dy + 0.05 * (a[0] * dy + a[1] * dx);
  const double c2 = 0.05 * dx * dy;
  const double exact = len * (c0 + c1 / 2 + c2 / 3);
  EXPECT_NEAR(kernels::line_integral_exact(g, a, b), exact, 1e-12);
}

TEST(IntegralCost, ExactAgreesWithFineMidpointOnRandomMaps) {
  const Grid2 g = random_grid(5, 25);
  kernels::Rng rng(7);
  for (int t = 0; t < 100; ++t) {
    // Include segments that leave the map bounds, where values clamp.
    const double a[2] = {rng.uniform(-4, 4), rng.uniform(-4, 4)};
    const double b[2] = {rng.uniform(-4, 4), rng.uniform(-4, 4)};
    const double exact = kernels::line_integral_exact(g, a, b);
    const double fine = kernels::line_integral_midpoint(g, a, b, 200000);
    EXPECT_NEAR(exact, fine, 1e-6 * (1 + std::abs(fine))) << "segment " << t;
  }
}

TEST(IntegralCost, AxisAlignedAndGridLineSegments) {
  const Grid2 g = random_grid(9, 7);
  const double cases[][4] = {{-3, -3, 3, -3}, {-2, -2, -2, 2}, {-3, 0, 3, 0},
                             {1, 1, 1, 1},    {-3, -3, 3, 3},  {3, 3, -3, -3}};
  for (const auto& c : cases) {
    const double a[2] = {c[0], c[1]}, b[2] = {c[2], c[3]};
    EXPECT_NEAR(kernels::line_integral_exact(g, a, b),
                kernels::line_integral_midpoint(g, a, b, 200000), 1e-6);
  }
}

TEST(MechanicalWork, UniformRampUphillMatchesClosedForm) {
  constexpr double k = 0.2;
  const Grid2 g = test::grid_from(21, 21, -10, 10, [](double x, double) { return k * x; });
  kernels::MechanicalWorkParams p;
  const double a[2] = {-5, 1}, b[2] = {5, 1};
  const double mg = p.mass * 9.81, L = 10;
  const double expected =
      L * (mg * k + p.mu * mg + p.drag_force() * std::sqrt(1 + k * k) + p.epsilon);
  EXPECT_NEAR(kernels::mechanical_work_segment(g, p, a, b), expected, 1e-9 * expected);
}

TEST(MechanicalWork, SteepDescentCostsOnlyEpsilonTimesLength) {
  constexpr double k = 0.5;
  const Grid2 g =
      test::grid_from(21, 21, -10, 10, [](double x, double y) { return k * x + 0.0 * y; });
  kernels::MechanicalWorkParams p;
  const double a[2] = {6, -2}, b[2] = {-6, 3};  // downhill in x
  const double len = std::hypot(12.0, 5.0);
  EXPECT_NEAR(kernels::mechanical_work_segment(g, p, a, b), p.epsilon * len, 1e-12);
}

TEST(MechanicalWork, DirectionMatters) {
  const Grid2 g = test::grid_from(21, 21, -10, 10, [](double x, double) { return 0.3 * x; });
  kernels::MechanicalWorkParams p;
  const double a[2] = {-3, 0}, b[2] = {3, 0};
  EXPECT_GT(kernels::mechanical_work_segment(g, p, a, b),
            10 * kernels::mechanical_work_segment(g, p, b, a));
}

TEST(MechanicalWork, CentimetreStepsAreConvergedWithinOnePercent) {
  const Grid2 g = random_grid(13, 31);
  kernels::MechanicalWorkParams p;  // max_step 0.01
  kernels::Rng rng(2);
  for (int t = 0; t < 50; ++t) {
    const double a[2] = {rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const double b[2] = {rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const double exact = kernels::mechanical_work_segment(g, p, a, b);
    EXPECT_NEAR(kernels::mechanical_work_segment_sampled(g, p, a, b), exact, 0.01 * exact);
  }
}

// The exact kernel is the limit of the stepped reference: finer steps approach
// it from below (the positive part does not add over coarse steps), and 0.1 mm
// steps agree to ~1e-6. On a non-square map, with segments that leave the map,
// run along grid lines, pass through grid nodes, or are shorter than one step;
// with the default parameters (the energy rate changes sign at slope ~-0.001),
// more friction, a drag above m g (it never changes sign) and a drag just
// below it (the sign changes at a slope the map has).
TEST(MechanicalWork, ExactKernelIsTheLimitOfFinerSteps) {
  Grid2 g;
  g.rows = 23;
  g.cols = 37;
  g.xmin = -3;
  g.xmax = 4.2;
  g.ymin = -2;
  g.ymax = 2.4;
  kernels::Rng rng(41);
  for (std::size_t i = 0; i < g.rows * g.cols; ++i) g.values.push_back(rng.uniform(-0.4, 0.6));
  std::vector<std::array<double, 4>> segs;
  for (int t = 0; t < 60; ++t)
    segs.push_back(
        {rng.uniform(-4, 5), rng.uniform(-3, 3.5), rng.uniform(-4, 5), rng.uniform(-3, 3.5)});
  const double hx = g.hx(), hy = g.hy();
  segs.push_back({-3, -2 + 5 * hy, 4.2, -2 + 5 * hy});   // along a grid line
  segs.push_back({-3 + 7 * hx, -2, -3 + 7 * hx, 2.4});   // along a grid line
  segs.push_back({-3, -2, -3 + 20 * hx, -2 + 20 * hy});  // through grid nodes
  segs.push_back({0.1, 0.2, 0.1 + 3e-3, 0.2 - 2e-3});    // shorter than a step
  segs.push_back({0.1, 0.2, 0.1, 0.2});                  // empty
  segs.push_back({-9, -9, 9, 9});                        // mostly off the map
  std::vector<kernels::MechanicalWorkParams> params(4);
  params[1].mu = 0.05;
  params[2].mass = 0.01;  // m g = 0.098 N against a drag of 0.53 N: always climbing
  params[2].cd = 2.5;
  params[3].mass = 0.06;  // m g = 0.59 N, drag 0.53 N, no friction: q = 0 at slope -2.08
  params[3].cd = 2.5;
  params[3].mu = 0.0;
  for (const auto& p : params) {
    for (const auto& s4 : segs) {
      const double a[2] = {s4[0], s4[1]}, b[2] = {s4[2], s4[3]};
      const double exact = kernels::mechanical_work_segment(g, p, a, b);
      double previous = 0.0;
      for (const double step : {1e-2, 1e-3, 1e-4}) {
        kernels::MechanicalWorkParams q = p;
        q.max_step = step;
        const double stepped = kernels::mechanical_work_segment_sampled(g, q, a, b);
        EXPECT_LE(stepped, exact * (1 + 1e-9) + 1e-15) << step;
        EXPECT_GE(stepped, previous * (1 - 1e-9) - 1e-15) << step;  // finer is closer
        previous = stepped;
      }
      EXPECT_NEAR(previous, exact, 1e-6 * exact + 1e-12)
          << a[0] << "," << a[1] << " -> " << b[0] << "," << b[1];
    }
  }
}

// Heights alternating +-1e15 between neighbouring nodes: 1 cm steps
// underestimated the climb here by several per cent (docs/hardening.md); the
// exact kernel agrees with 1 um steps.
TEST(MechanicalWork, ExactOnExtremeAlternatingTerrain) {
  const Grid2 g = test::grid_from(11, 11, -1, 1, [](double x, double y) {
    const long k = std::lround((x + 1) * 5) + std::lround((y + 1) * 5);
    return k % 2 == 0 ? 1e15 : -1e15;
  });
  kernels::MechanicalWorkParams p, fine;
  fine.max_step = 1e-6;
  kernels::Rng rng(7);
  for (int t = 0; t < 5; ++t) {
    const double a[2] = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double b[2] = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double exact = kernels::mechanical_work_segment(g, p, a, b);
    EXPECT_NEAR(kernels::mechanical_work_segment_sampled(g, fine, a, b), exact, 1e-6 * exact);
  }
}

// MechanicalWorkObjective::edge_bound prunes Choose_Parent and rewiring, so it
// must never exceed the exact edge: on random and extreme terrains, with the
// parameter sets of the test above, edges along grid lines, through nodes, off
// the map and empty. Where every slope is gentler than friction and drag repay
// (the rate never changes sign) it is the work itself up to the secant.
TEST(MechanicalWork, EdgeBoundIsALowerBoundAndTightOnGentleSlopes) {
  const auto p_of = [](Grid2 g, const kernels::MechanicalWorkParams& params) {
    auto s =
        test::plane_scenario(std::move(g), {-1.5, -1.5}, {1.5, 1.5}, 0.5, CostType::MechanicalWork);
    auto problem = make_work_problem(s);
    problem.objective.params = params;
    return problem.objective;
  };
  std::vector<kernels::MechanicalWorkParams> params(4);
  params[1].mu = 0.05;
  params[2].mass = 0.01;  // drag above m g: always climbing
  params[2].cd = 2.5;
  params[3].mass = 0.06;  // no friction, the rate changes sign at slope -2.08
  params[3].cd = 2.5;
  params[3].mu = 0.0;
  std::vector<Grid2> maps = {random_grid(5, 31), random_grid(6, 7)};
  maps.push_back(test::grid_from(11, 11, -3, 3, [](double x, double y) {
    const long k = std::lround((x + 3) * 5 / 3) + std::lround((y + 3) * 5 / 3);
    return k % 2 == 0 ? 1e15 : -1e15;
  }));
  maps.push_back(test::grid_from(31, 31, -3, 3, [](double x, double y) {
    return 1e12 + 2e-4 * x - 1e-4 * y;  // a huge offset: rounding of the two lookups
  }));
  kernels::Rng rng(23);
  std::vector<std::array<double, 4>> segs;
  for (int t = 0; t < 200; ++t)
    segs.push_back(
        {rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-4, 4)});
  segs.push_back({-3, -1.2, 3, -1.2});          // along a grid line
  segs.push_back({-3, -3, 3, 3});               // through grid nodes
  segs.push_back({0.1, 0.2, 0.1 + 3e-3, 0.2});  // shorter than a cell
  segs.push_back({0.1, 0.2, 0.1, 0.2});         // empty
  segs.push_back({-9, -8, 9, 9});               // mostly off the map
  for (const auto& g : maps) {
    for (const auto& params_k : params) {
      const auto o = p_of(g, params_k);
      for (const auto& s4 : segs) {
        const Point2 a{s4[0], s4[1]}, b{s4[2], s4[3]};
        const double exact = o.motion_cost(a, b).value, bound = o.edge_bound(a, b).value;
        EXPECT_LE(bound, exact) << a[0] << "," << a[1] << " -> " << b[0] << "," << b[1];
        EXPECT_GE(bound, o.heuristic(a, b).value);
      }
    }
  }
  // Slopes of at most 0.3 mm per metre on a plane, default parameters (the rate
  // changes sign at slope -0.0011): the bound is the work within 1e-7.
  const auto o = p_of(
      test::grid_from(31, 31, -3, 3, [](double x, double y) { return 0.2 + 2e-4 * x - 1e-4 * y; }),
      kernels::MechanicalWorkParams{});
  for (const auto& s4 : segs) {
    const Point2 a{s4[0], s4[1]}, b{s4[2], s4[3]};
    const double exact = o.motion_cost(a, b).value;
    EXPECT_NEAR(o.edge_bound(a, b).value, exact, 1e-7 * exact);
  }
}

TEST(MechanicalWork, MatchesIndependentReference) {
  auto s =
      test::plane_scenario(random_grid(17, 31), {-2, -2}, {2, 2}, 0.5, CostType::MechanicalWork);
  const auto p = make_work_problem(s);
  const std::vector<std::vector<double>> path = {{-2, -2}, {0.3, -1.7}, {1.1, 0.4}, {2, 2}};
  double cost = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    cost +=
        p.objective.motion_cost({path[i - 1][0], path[i - 1][1]}, {path[i][0], path[i][1]}).value;
  EXPECT_NEAR(cost, test::ref_path_cost(s, path, 1e-3), 0.01 * cost);
}

}  // namespace
}  // namespace carrt
