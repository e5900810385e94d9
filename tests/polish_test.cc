// The optional polish phase (PlannerSettings::polish) and the path refiner it
// shares with the reference solver: the polished path is valid, its reported
// cost is its exact cost, it is never worse than the tree's best, it is
// deterministic and thread-count independent when iteration-limited, it stops
// at a stop request, and it is refused where it does not apply. Bounded by
// iteration counts and refinement rounds; the one timed test asserts only a
// generous bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "carrt/engine/api.hpp"
#include "carrt/engine/arm_scenario.hpp"
#include "carrt/engine/errors.hpp"
#include "carrt/engine/path_refine.hpp"
#include "carrt/engine/plane_problem.hpp"
#include "test_support.hpp"

namespace carrt {
namespace {

PlannerSettings iteration_limited(std::uint64_t iterations, unsigned threads) {
  PlannerSettings s;
  s.max_iterations = iterations;
  s.time_limit_s = 1000;  // the iteration limit ends growth, the rounds end polish
  s.threads = threads;
  s.seed = 3;
  return s;
}

/// iteration_limited() with a polish share and two refinement rounds.
PlannerSettings polished(std::uint64_t iterations, unsigned threads, double share) {
  PlannerSettings s = iteration_limited(iterations, threads);
  s.polish = share;
  s.polish_rounds = 2;
  return s;
}

/// A solved result whose path checks and whose cost is check_path's.
void expect_exact(const PlaneScenario& s, const PlanResult& r) {
  ASSERT_TRUE(r.solved);
  const PathCheck check = check_path(s, r.path);
  ASSERT_TRUE(check.valid) << check.problem;
  EXPECT_NEAR(r.cost, check.cost, 1e-9 * check.cost);
  // An independent recomputation (1 mm steps, no per-cell logic) agrees too.
  EXPECT_NEAR(r.cost, test::ref_path_cost(s, r.path), 1e-3 * r.cost);
}

class Polish : public ::testing::TestWithParam<CostType> {};

TEST_P(Polish, PolishedPathIsExactAndNoWorseThanTheTreesBest) {
  const PlaneScenario s = test::bumpy_with_obstacles(GetParam());
  for (const PlannerKind kind : {PlannerKind::RrtStar, PlannerKind::CarrtW, PlannerKind::CarrtM}) {
    SCOPED_TRACE(test::test_name(kind));
    PlannerSettings plain = iteration_limited(400, 1);
    PlannerSettings with_polish = plain;
    with_polish.polish = 0.2;
    with_polish.polish_rounds = 3;
    const PlanResult a = plan(s, kind, plain);
    const PlanResult b = plan(s, kind, with_polish);
    ASSERT_TRUE(a.solved);
    expect_exact(s, b);
    // The trees grew the same way (the iteration limit ended growth in both):
    // the polish started from exactly the unpolished solve's answer.
    EXPECT_EQ(b.stats.vertices_te, a.stats.vertices_te);
    EXPECT_EQ(b.stats.unpolished_cost, a.cost);
    EXPECT_LE(b.cost, a.cost);
    EXPECT_LT(b.cost, a.cost * (1 - 1e-3)) << "no gain on a 400-iteration tree";
    EXPECT_GT(b.stats.polish_s, 0.0);
    EXPECT_EQ(b.path.front(), (std::vector<double>{s.start[0], s.start[1]}));
    // The anytime trace never goes up and ends at the reported cost.
    ASSERT_FALSE(b.trace.empty());
    for (std::size_t i = 1; i < b.trace.size(); ++i)
      EXPECT_LE(b.trace[i].cost, b.trace[i - 1].cost);
    EXPECT_EQ(b.trace.back().cost, b.cost);
    // Without polish the stats say it did not run.
    EXPECT_TRUE(std::isinf(a.stats.unpolished_cost));
    EXPECT_EQ(a.stats.polish_s, 0.0);
  }
}

TEST_P(Polish, IterationLimitedPolishIsDeterministic) {
  const PlaneScenario s = test::bumpy_with_obstacles(GetParam());
  const PlannerSettings settings = polished(300, 1, 0.5);
  const PlanResult a = plan(s, PlannerKind::CarrtW, settings);
  const PlanResult b = plan(s, PlannerKind::CarrtW, settings);
  ASSERT_TRUE(a.solved);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.cost, b.cost);
}

TEST_P(Polish, TheProfileHasThePolishPhase) {
  const PlaneScenario s = test::bumpy_with_obstacles(GetParam());
  PlannerSettings settings = polished(400, 1, 0.2);
  settings.profile = true;
  const PlanResult r = plan(s, PlannerKind::CarrtW, settings);
  ASSERT_TRUE(r.solved);
  const PhaseStats& polish = r.profile[Phase::Polish];
  EXPECT_EQ(polish.calls, 1u);
  // Every improvement the polish published is one item, and one trace entry.
  std::uint64_t after_growth = 0;
  for (const TraceEntry& e : r.trace) after_growth += e.cost < r.stats.unpolished_cost ? 1 : 0;
  EXPECT_GE(polish.items, 1u);
  EXPECT_EQ(polish.items, after_growth);
  EXPECT_GT(polish.time_s, 0.0);
  EXPECT_LE(r.profile.total_time_s(), r.stats.time_s);
  // Without polish the phase is empty.
  settings.polish = 0;
  const PlanResult plain = plan(s, PlannerKind::CarrtW, settings);
  EXPECT_EQ(plain.profile[Phase::Polish].calls, 0u);
  EXPECT_EQ(plain.profile[Phase::Polish].time_s, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Costs, Polish,
                         ::testing::Values(CostType::Integral, CostType::MechanicalWork),
                         [](const auto& param_info) {
                           return param_info.param == CostType::Integral ? std::string("Integral")
                                                                         : std::string("Work");
                         });

// Named Parallel* so tools/sanitize.sh runs them under ThreadSanitizer: the
// refiner's sweeps run on the arena's workers.
TEST(ParallelPolish, TwoThreadsGiveTheOneThreadPath) {
  const PlaneScenario s = test::bumpy_with_obstacles(CostType::Integral);
  const PlanResult a = plan(s, PlannerKind::CarrtW, polished(300, 1, 0.2));
  const PlanResult b = plan(s, PlannerKind::CarrtW, polished(300, 2, 0.2));
  ASSERT_TRUE(a.solved);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.cost, b.cost);
}

TEST(ParallelPolish, ReadersAndCheckpointsSeeThePolishedPath) {
  const PlaneScenario s = test::bumpy_with_obstacles(CostType::MechanicalWork);
  PlannerSettings settings = polished(300, 2, 0.3);
  settings.checkpoints_s = {500, 900};  // never reached: both hold the final state
  Solver solver(s, PlannerKind::RrtStar, settings);
  const PlanResult r = solver.solve();
  expect_exact(s, r);
  EXPECT_LT(r.cost, r.stats.unpolished_cost);
  const auto best = solver.best();
  ASSERT_TRUE(best.has_value());
  EXPECT_EQ(best->cost, r.cost);
  EXPECT_EQ(best->path, r.path);
  ASSERT_EQ(r.checkpoints.size(), 2u);
  EXPECT_EQ(r.checkpoints.back().cost, r.cost);
}

TEST(ParallelPolish, TimeLimitedSolveReturnsAValidExactPath) {
  const PlaneScenario s = test::bumpy_with_obstacles(CostType::Integral);
  PlannerSettings settings;
  settings.time_limit_s = 0.2;
  settings.threads = 2;
  settings.polish = 0.3;
  const PlanResult r = plan(s, PlannerKind::RrtStar, settings);
  // Whether it solved depends on the machine's speed (sanitizer builds are slow);
  // what it reports must hold either way.
  if (r.solved) {
    expect_exact(s, r);
  } else {
    EXPECT_TRUE(r.path.empty());
  }
  // Generous: the budget plus what a loaded machine or a sanitizer may add (the
  // overshoot targets are measured in bench/deadline_bench).
  EXPECT_LT(r.stats.time_s, settings.time_limit_s + 2.0);
}

/// A path from the start to the goal of the constant-cost map that zigzags: the
/// refiner straightens it.
std::vector<Point2> zigzag(const IntegralProblem& p) {
  std::vector<Point2> pts{p.start};
  for (int k = 1; k < 8; ++k) {
    const double t = k / 8.0;
    pts.push_back({p.start[0] + t * (p.goal_center[0] - p.start[0]),
                   p.start[1] + t * (p.goal_center[1] - p.start[1]) + (k % 2 ? 2.0 : -2.0)});
  }
  pts.push_back(p.goal_center);
  return pts;
}

TEST(PathRefiner, StopRequestsEndTheWorkWithAValidCheaperPath) {
  const PlaneScenario s =
      test::plane_scenario(test::grid_from(61, 61, -15, 15, [](double, double) { return 1.0; }),
                           {-10, -8}, {10, 6}, 0.5, CostType::Integral);
  const IntegralProblem p = make_integral_problem(s);
  tbb::task_arena arena(1);
  const auto to_path = [](const std::vector<Point2>& pts) {
    std::vector<std::vector<double>> path;
    for (const auto& q : pts) path.push_back({q[0], q[1]});
    return path;
  };
  const double initial = check_path(s, to_path(zigzag(p))).cost;

  // Stopped before anything: the path is the input.
  PathRefiner<IntegralProblem> still(p, zigzag(p), 0.5, arena);
  still.run(5, [] { return true; });
  EXPECT_EQ(still.points(), zigzag(p));

  // Stopped after a number of proposals: valid, cheaper, total() exact, and
  // progress() saw every improvement.
  for (const int budget : {1, 10, 100, 1000}) {
    SCOPED_TRACE(budget);
    PathRefiner<IntegralProblem> r(p, zigzag(p), 0.5, arena);
    int asked = 0, reports = 0;
    double last_reported = initial;
    r.run(
        50, [&] { return ++asked > budget; },
        [&] {
          ++reports;
          EXPECT_LT(r.total(), last_reported);
          last_reported = r.total();
        });
    const PathCheck check = check_path(s, to_path(r.points()));
    ASSERT_TRUE(check.valid) << check.problem;
    EXPECT_EQ(check.cost, r.total());
    EXPECT_LE(r.total(), initial);
    if (reports > 0) {
      EXPECT_EQ(last_reported, r.total());
    }
  }

  // Unstopped, it finds the straight line (cost 1.01 per metre).
  PathRefiner<IntegralProblem> full(p, zigzag(p), 0.5, arena);
  full.run(50);
  const double straight =
      1.01 * (std::hypot(p.goal_center[0] - p.start[0], p.goal_center[1] - p.start[1]) - 0.5);
  EXPECT_LT(full.total(), straight * 1.001);
  EXPECT_GT(full.total(), straight * (1 - 1e-9));
}

TEST(PathRefiner, StartInsideTheGoalIsTheOnePointPath) {
  PlaneScenario s = test::bumpy_with_obstacles(CostType::Integral);
  s.goal_center = {s.start[0] + 0.2, s.start[1]};
  PlannerSettings settings = iteration_limited(50, 1);
  settings.polish = 0.5;
  const PlanResult r = plan(s, PlannerKind::CarrtW, settings);
  ASSERT_TRUE(r.solved);
  EXPECT_EQ(r.path.size(), 1u);
  EXPECT_EQ(r.cost, 0.0);
}

TEST(PolishSettings, AreValidated) {
  const PlaneScenario s = test::bumpy_with_obstacles(CostType::Integral);
  for (const double bad : {-0.1, 1.0, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    PlannerSettings settings = iteration_limited(10, 1);
    settings.polish = bad;
    try {
      plan(s, PlannerKind::RrtStar, settings);
      ADD_FAILURE() << "polish " << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("'polish'"), std::string::npos) << e.what();
    }
  }
  PlannerSettings settings = iteration_limited(10, 1);
  settings.polish = 0.2;
  settings.polish_rounds = 0;
  EXPECT_THROW(plan(s, PlannerKind::RrtStar, settings), InputError);
}

TEST(PolishSettings, ArmsRefuseIt) {
  const Scenario arm = load_any_scenario(std::string(CARRT_SCENARIO_DIR) + "/p3-toy-1arm.json");
  PlannerSettings settings = iteration_limited(10, 1);
  settings.polish = 0.2;
  try {
    plan(arm, PlannerKind::RrtStar, settings);
    ADD_FAILURE() << "polish accepted on an arm scenario";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2-D"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace carrt
