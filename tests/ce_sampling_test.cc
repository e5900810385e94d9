// The cross-entropy samplers of SCERRT* and TCERRT* (ce_sampling.hpp): the
// elite archive, the fitted densities, the uniform share, smoothing, and the
// planners built on them.
#include "carrt/engine/ce_sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "carrt/engine/api.hpp"
#include "carrt/engine/errors.hpp"
#include "test_support.hpp"

namespace carrt {
namespace {

using P2 = std::array<double, 2>;
const double kLo[2] = {-15, -15};
const double kHi[2] = {15, 15};

std::vector<P2> straight(double y, double x0 = -10, double x1 = 10) {
  return {{x0, y}, {0.5 * (x0 + x1), y}, {x1, y}};
}

TEST(ResamplePolyline, EqualArcLengthOnAnLShape) {
  const std::vector<P2> l = {{0, 0}, {3, 0}, {3, 1}};  // length 4
  const auto p = resample_polyline<2>(l, {0.0, 0.25, 0.5, 0.875, 1.0});
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0], (P2{0, 0}));
  EXPECT_NEAR(p[1][0], 1.0, 1e-12);
  EXPECT_NEAR(p[2][0], 2.0, 1e-12);
  EXPECT_NEAR(p[3][0], 3.0, 1e-12);
  EXPECT_NEAR(p[3][1], 0.5, 1e-12);
  EXPECT_NEAR(p[4][1], 1.0, 1e-12);
  const auto single = resample_polyline<2>({{2, 3}}, {0.5});
  EXPECT_EQ(single[0], (P2{2, 3}));
}

TEST(EliteArchive, KeepsDistinctRoutesCheapestFirst) {
  EliteArchive<2> a(3, 1.0);
  EXPECT_TRUE(a.add(straight(0), 10));
  EXPECT_FALSE(a.add(straight(0.2), 11));  // the same route, dearer: ignored
  EXPECT_EQ(a.size(), 1u);
  EXPECT_TRUE(a.add(straight(0.2), 9));  // the same route, cheaper: replaces it
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a.entries()[0].cost, 9);
  EXPECT_TRUE(a.add(straight(5), 8));
  EXPECT_TRUE(a.add(straight(-5), 7));
  EXPECT_TRUE(a.add(straight(10), 6));  // full: the dearest (y = 0.2, cost 9) leaves
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.entries()[0].cost, 6);
  EXPECT_EQ(a.entries()[2].cost, 8);
  EXPECT_EQ(a.elite(0.3).size(), 1u);  // ceil(0.9)
  EXPECT_EQ(a.elite(0.34).size(), 2u);
  EXPECT_EQ(a.elite(1.0).size(), 3u);
  EXPECT_EQ(a.elite(0.3)[0]->cost, 6);
}

PlannerSettings ce_settings(double share = 0.5) {
  PlannerSettings s;
  s.ce_sampling_share = share;
  s.ce_sampling_min_sigma = 0.5;
  s.scerrt_components = 5;
  s.tcerrt_waypoints = 4;
  return s;
}

TEST(StateCeSampler, InactiveBeforeTheFirstSolutionAndLeavesTheStreamAlone) {
  StateCeSampler<2> sc(ce_settings(), kLo, kHi);
  TrajectoryCeSampler<2> tc(ce_settings(), kLo, kHi);
  kernels::Rng rng(3), copy(3);
  P2 x{};
  EXPECT_FALSE(sc.draw(rng, x));
  EXPECT_FALSE(tc.draw(rng, x));
  EXPECT_EQ(rng.next(), copy.next());
}

TEST(StateCeSampler, ComponentsSitOnTheElitePathBins) {
  StateCeSampler<2> sc(ce_settings(), kLo, kHi);
  sc.observe(straight(2.0), 5.0);  // from (-10, 2) to (10, 2): bins of length 4
  ASSERT_TRUE(sc.ready());
  const auto& comps = sc.components();
  ASSERT_EQ(comps.size(), 5u);
  // 4 points at 0.5, 1.5, 2.5, 3.5 within each bin: variance 1.25 along the path.
  for (std::size_t j = 0; j < comps.size(); ++j) {
    EXPECT_NEAR(comps[j].mean[0][0], -10 + 4.0 * static_cast<double>(j) + 2.0, 1e-9) << j;
    EXPECT_NEAR(comps[j].mean[0][1], 2.0, 1e-9);
    EXPECT_NEAR(comps[j].cov[0](0, 0), 1.25 + 0.25, 1e-9);
    EXPECT_NEAR(comps[j].cov[0](1, 1), 0.25, 1e-9);  // the floor only
    EXPECT_NEAR(comps[j].cov[0](0, 1), 0.0, 1e-9);
  }
}

TEST(StateCeSampler, SamplesConcentrateNearTheElitePath) {
  StateCeSampler<2> sc(ce_settings(0.99), kLo, kHi);
  sc.observe(straight(2.0), 5.0);
  kernels::Rng rng(11);
  int ce = 0, near = 0;
  double sum_x = 0;
  for (int i = 0; i < 20000; ++i) {
    P2 x{};
    if (!sc.draw(rng, x)) continue;
    ++ce;
    sum_x += x[0];
    near += std::abs(x[1] - 2.0) < 3 * 0.5;  // within three floor std. devs. of the path
    EXPECT_GE(x[0], -15.0);
    EXPECT_LE(x[0], 15.0);
  }
  ASSERT_GT(ce, 19500);
  EXPECT_GT(static_cast<double>(near) / ce, 0.99);
  EXPECT_NEAR(sum_x / ce, 0.0, 0.2);  // components are picked with equal weights
}

// p_ce of all samples come from the density, for both samplers (binomial
// std. dev. 0.0032 at 20 000 draws: the tolerance is about 5 of them).
TEST(CeSamplers, UniformShareIsHonoured) {
  for (const double p : {0.2, 0.5, 0.8}) {
    StateCeSampler<2> sc(ce_settings(p), kLo, kHi);
    TrajectoryCeSampler<2> tc(ce_settings(p), kLo, kHi);
    sc.observe(straight(0), 5.0);
    tc.observe(straight(0), 5.0);
    kernels::Rng rng(5);
    int a = 0, b = 0;
    const int n = 20000;
    P2 x{};
    for (int i = 0; i < n; ++i) {
      a += sc.draw(rng, x);
      b += tc.draw(rng, x);
    }
    EXPECT_NEAR(static_cast<double>(a) / n, p, 0.016) << p;
    EXPECT_NEAR(static_cast<double>(b) / n, p, 0.016) << p;
  }
}

TEST(TrajectoryCeSampler, WaypointsFollowTheElitePathInOrder) {
  auto s = ce_settings(0.5);
  s.ce_sampling_min_sigma = 0.1;
  TrajectoryCeSampler<2> tc(s, kLo, kHi);
  tc.observe(straight(-3.0), 5.0);  // waypoints at x = -6, -2, 2, 6
  const auto& g = tc.distribution();
  ASSERT_EQ(g.mean.size(), 4u);
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_NEAR(g.mean[j][0], -6.0 + 4.0 * static_cast<double>(j), 1e-9);
    EXPECT_NEAR(g.mean[j][1], -3.0, 1e-9);
    EXPECT_NEAR(g.cov[j](0, 0), 0.01, 1e-12);
  }
  kernels::Rng rng(2);
  P2 x{};
  while (!tc.draw(rng, x)) {
  }
  // A trajectory started: its 4 waypoints come next, start to goal, whatever the stream says.
  EXPECT_NEAR(x[0], -6.0, 0.5);
  for (int j = 1; j < 4; ++j) {
    ASSERT_TRUE(tc.draw(rng, x));
    EXPECT_NEAR(x[0], -6.0 + 4.0 * j, 0.5);
    EXPECT_NEAR(x[1], -3.0, 0.5);
  }
}

// mu <- alpha mu_new + (1 - alpha) mu_old (and Sigma likewise) after the first fit.
TEST(CeSamplers, SmoothingBlendsTheNewFitIntoTheOld) {
  auto s = ce_settings();
  s.ce_sampling_smoothing = 0.7;
  s.ce_sampling_elite = 0.1;  // the elite set is the cheapest route alone
  StateCeSampler<2> sc(s, kLo, kHi);
  TrajectoryCeSampler<2> tc(s, kLo, kHi);
  for (CeSampler<2>* c : {static_cast<CeSampler<2>*>(&sc), static_cast<CeSampler<2>*>(&tc)}) {
    c->observe(straight(0.0), 10.0);
    c->observe(straight(5.0), 8.0);  // a distinct, cheaper route
    EXPECT_EQ(c->fits(), 2u);
  }
  for (const auto& comp : sc.components()) {
    EXPECT_NEAR(comp.mean[0][1], 0.7 * 5.0, 1e-9);
    EXPECT_NEAR(comp.cov[0](1, 1), 0.25, 1e-9);
  }
  for (std::size_t j = 0; j < tc.distribution().mean.size(); ++j)
    EXPECT_NEAR(tc.distribution().mean[j][1], 0.7 * 5.0, 1e-9);
  // A dearer copy of a known route changes nothing.
  sc.observe(straight(5.1), 9.0);
  EXPECT_EQ(sc.fits(), 2u);
}

// ---- the planners -----------------------------------------------------------

PlaneScenario bumpy() {
  auto map = test::grid_from(61, 61, -15, 15, [](double x, double y) {
    return 0.55 + 0.5 * std::sin(0.4 * x) * std::cos(0.3 * y);
  });
  auto s = test::plane_scenario(std::move(map), {-11, -9}, {11, 10}, 1.0);
  s.obstacles.boxes.push_back({{-4, -3}, {1, 4}});
  return s;
}

PlannerSettings iterations(std::uint64_t n, std::uint64_t seed) {
  PlannerSettings s;
  s.time_limit_s = 1e6;
  s.max_iterations = n;
  s.seed = seed;
  s.threads = 1;
  return s;
}

// Until the first solution the CE planners are RRT*, sample for sample; after
// it, their sampling (and so their trees) differ. The rewire factor is set for
// all three: by default RRT* rewires over a larger radius in the plane.
TEST(CePlanners, AreRrtStarUntilTheFirstSolution) {
  const auto s = bumpy();
  for (const std::uint64_t seed : {1, 2}) {
    auto settings = iterations(3000, seed);
    settings.rewire_factor = kRewireFactorOther;
    const auto ref = plan(s, PlannerKind::RrtStar, settings);
    ASSERT_TRUE(ref.solved);
    for (const auto kind : {PlannerKind::Scerrt, PlannerKind::Tcerrt}) {
      SCOPED_TRACE(std::string(planner_name(kind)));
      const auto r = plan(s, kind, settings);
      ASSERT_TRUE(r.solved);
      EXPECT_EQ(r.trace.front().iterations, ref.trace.front().iterations);
      EXPECT_EQ(r.trace.front().cost, ref.trace.front().cost);
      EXPECT_NE(r.path, ref.path);
    }
  }
}

// With every sample drawn near the best path (p_ce close to 1), the tree grows
// around it: most vertices added after the first solution lie within a few
// floor std. devs. of that path, unlike RRT*'s.
TEST(CePlanners, ConcentrateTheTreeAroundTheBestPath) {
  const auto s = bumpy();
  auto near_share = [&](PlannerKind kind) {
    auto settings = iterations(4000, 3);
    settings.ce_sampling_share = 0.95;
    settings.record_tree = true;
    const auto r = plan(s, kind, settings);
    EXPECT_TRUE(r.solved);
    std::vector<P2> best;
    for (const auto& p : r.path) best.push_back({p[0], p[1]});
    const auto dense = resample_polyline<2>(best, [] {
      std::vector<double> f;
      for (int i = 0; i <= 400; ++i) f.push_back(i / 400.0);
      return f;
    }());
    std::size_t near = 0, n = 0;
    const std::size_t first = r.tree.parent.size() / 2;  // the second half of the vertices
    for (std::size_t v = first; v < r.tree.parent.size(); ++v, ++n) {
      double d = 1e300;
      for (const auto& q : dense)
        d = std::min(
            d, std::hypot(r.tree.positions[2 * v] - q[0], r.tree.positions[2 * v + 1] - q[1]));
      near += d < 3.0;
    }
    return static_cast<double>(near) / static_cast<double>(n);
  };
  const double rrtstar = near_share(PlannerKind::RrtStar);
  EXPECT_GT(near_share(PlannerKind::Scerrt), rrtstar + 0.3) << "rrtstar " << rrtstar;
  EXPECT_GT(near_share(PlannerKind::Tcerrt), rrtstar + 0.3) << "rrtstar " << rrtstar;
}

TEST(CePlanners, BadSettingsAreInputErrors) {
  const auto s = bumpy();
  auto expect_bad = [&](auto&& mutate, const char* name) {
    auto settings = iterations(10, 1);
    mutate(settings);
    try {
      plan(s, PlannerKind::Scerrt, settings);
      ADD_FAILURE() << name << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  expect_bad([](PlannerSettings& p) { p.ce_sampling_share = 1.0; }, "ce_sampling_share");
  expect_bad([](PlannerSettings& p) { p.ce_sampling_share = -0.1; }, "ce_sampling_share");
  expect_bad([](PlannerSettings& p) { p.ce_sampling_elite = 0; }, "ce_sampling_elite");
  expect_bad([](PlannerSettings& p) { p.ce_sampling_elite = 1.5; }, "ce_sampling_elite");
  expect_bad([](PlannerSettings& p) { p.ce_sampling_smoothing = 0; }, "ce_sampling_smoothing");
  expect_bad([](PlannerSettings& p) { p.ce_sampling_min_sigma = 0; }, "ce_sampling_min_sigma");
  expect_bad([](PlannerSettings& p) { p.ce_sampling_min_sigma = NAN; }, "ce_sampling_min_sigma");
  expect_bad([](PlannerSettings& p) { p.ce_sampling_archive = 0; }, "ce_sampling_archive");
  expect_bad([](PlannerSettings& p) { p.scerrt_components = 0; }, "scerrt_components");
  expect_bad([](PlannerSettings& p) { p.tcerrt_waypoints = 0; }, "tcerrt_waypoints");
}

}  // namespace
}  // namespace carrt
