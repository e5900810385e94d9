// The built-in profile and trace of a fixed-seed solve are internally consistent.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "carrt/engine/api.hpp"
#include "test_support.hpp"

namespace carrt {
namespace {

PlaneScenario scene() {
  auto map = test::grid_from(61, 61, -15, 15, [](double x, double y) {
    return 0.55 + 0.5 * std::sin(0.4 * x) * std::cos(0.3 * y);
  });
  auto s = test::plane_scenario(std::move(map), {-11, -9}, {11, 10}, 1.0);
  s.obstacles.boxes.push_back({{-4, -3}, {1, 4}});
  s.obstacles.circles.push_back({{5, -4}, 2.0});
  return s;
}

PlannerSettings settings(PlannerKind, std::uint64_t iterations) {
  PlannerSettings s;
  s.time_limit_s = 1e6;
  s.max_iterations = iterations;
  s.seed = 4;
  s.threads = 2;
  s.profile = true;
  return s;
}

const PhaseStats& at(const Profile& p, Phase ph) { return p[ph]; }

class ProfileConsistency : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(ProfileConsistency, CountsMatchStatsAndTimesFitTheWallTime) {
  auto st = settings(GetParam(), 2000);
  st.profile_every = 500;
  const PlanResult r = plan(scene(), GetParam(), st);
  const Profile& p = r.profile;
  if (!kProfilingCompiledIn) GTEST_SKIP() << "built with -DCARRT_PROFILING=OFF";
  ASSERT_TRUE(p.enabled);
  EXPECT_EQ(at(p, Phase::Sample).calls, r.stats.iterations);
  EXPECT_EQ(at(p, Phase::Nearest).calls, r.stats.iterations);
  EXPECT_EQ(at(p, Phase::CeExtend).calls, r.stats.ce_extensions);
  EXPECT_GE(at(p, Phase::EdgeCost).items, at(p, Phase::ChooseParent).calls);
  if (GetParam() != PlannerKind::Rrt) {
    EXPECT_EQ(at(p, Phase::Near).calls, at(p, Phase::ChooseParent).calls);
    // Choose_Parent and rewiring cost each edge from x_nearest or a near vertex at
    // most once, and on this costmap the edge bound rules out most of them.
    EXPECT_LE(at(p, Phase::EdgeCost).items,
              at(p, Phase::Near).items + at(p, Phase::ChooseParent).calls);
    EXPECT_LT(at(p, Phase::EdgeCost).items, at(p, Phase::Near).items / 3);
  }
  // Each CE iteration samples, evaluates and selects once.
  EXPECT_EQ(at(p, Phase::CeSample).calls, at(p, Phase::CeEvaluate).calls);
  EXPECT_EQ(at(p, Phase::CeSample).calls, at(p, Phase::CeSelect).calls);
  EXPECT_LE(at(p, Phase::CeSample).calls,
            r.stats.ce_extensions * ce_iterations_for(st, GetParam()));
  double sum = 0;
  for (const auto& ph : p.phases) {
    EXPECT_GE(ph.time_s, 0.0);
    sum += ph.time_s;
  }
  // Parallel growth sums the exclusive times of the workers: at most threads x wall time.
  EXPECT_LE(sum, r.stats.time_s * st.threads);
  // Snapshots every 500 iterations, cumulative and growing.
  ASSERT_EQ(r.profile_samples.size(), 4u);
  for (std::size_t i = 0; i < r.profile_samples.size(); ++i) {
    EXPECT_EQ(r.profile_samples[i].iterations, 500 * (i + 1));
    if (i > 0) {
      EXPECT_GE(r.profile_samples[i].vertices_te, r.profile_samples[i - 1].vertices_te);
      EXPECT_GE(r.profile_samples[i].profile[Phase::Nearest].calls,
                r.profile_samples[i - 1].profile[Phase::Nearest].calls);
    }
  }
  EXPECT_EQ(r.profile_samples.back().profile[Phase::Nearest].calls, 2000u);
}

INSTANTIATE_TEST_SUITE_P(Planners, ProfileConsistency,
                         ::testing::Values(PlannerKind::Rrt, PlannerKind::RrtStar,
                                           PlannerKind::CarrtW, PlannerKind::CarrtM),
                         [](const auto& param_info) { return test::test_name(param_info.param); });

TEST(Profile, CanBeSwitchedOffWithoutChangingTheResult) {
  auto on = settings(PlannerKind::CarrtW, 800);
  auto off = on;
  off.profile = false;
  const auto a = plan(scene(), PlannerKind::CarrtW, on);
  const auto b = plan(scene(), PlannerKind::CarrtW, off);
  if (!kProfilingCompiledIn) GTEST_SKIP() << "built with -DCARRT_PROFILING=OFF";
  EXPECT_FALSE(b.profile.enabled);
  EXPECT_EQ(b.profile.total_time_s(), 0.0);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.cost, b.cost);
  const auto j = result_to_json(a, "s", PlannerKind::CarrtW, on);
  ASSERT_TRUE(j.contains("profile"));
  EXPECT_EQ(j["profile"]["ce_extend"]["calls"].get<std::uint64_t>(), a.stats.ce_extensions);
  EXPECT_FALSE(result_to_json(b, "s", PlannerKind::CarrtW, off).contains("profile"));
  EXPECT_FALSE(result_to_json(b, "s", PlannerKind::CarrtW, off).contains("profile_discarded_s"));
}

TEST(Profile, DiscardedWorkIsReportedBesideThePhases) {
  // Two workers: replayed speculations (and discarded look-aheads) were computed
  // and thrown away; their time leaves the phase totals for profile.discarded_s.
  if (!kProfilingCompiledIn) GTEST_SKIP() << "built with -DCARRT_PROFILING=OFF";
  const auto st = settings(PlannerKind::CarrtW, 800);
  const auto r = plan(scene(), PlannerKind::CarrtW, st);
  ASSERT_GT(r.stats.speculations_replayed, 0u);
  EXPECT_GT(r.profile.discarded_s, 0.0);
  const auto j = result_to_json(r, "s", PlannerKind::CarrtW, st);
  EXPECT_EQ(j["profile_discarded_s"].get<double>(), r.profile.discarded_s);
  EXPECT_EQ(j["profile"].size(), r.profile.phases.size());  // phases only
  auto one = st;
  one.threads = 1;
  EXPECT_EQ(plan(scene(), PlannerKind::CarrtW, one).profile.discarded_s, 0.0);
}

TEST(Trace, IsValidTraceEventJsonWithNestedBeginEndPairs) {
  if (!kProfilingCompiledIn) GTEST_SKIP() << "built with -DCARRT_PROFILING=OFF";
  auto st = settings(PlannerKind::CarrtM, 1500);
  st.trace = true;
  st.trace_full_iterations = 100;
  const auto r = plan(scene(), PlannerKind::CarrtM, st);
  // The trace survives a round trip through text as JSON.
  const auto j = nlohmann::json::parse(trace_to_json(r.phase_trace).dump());
  ASSERT_TRUE(j.contains("traceEvents"));
  const auto& events = j["traceEvents"];
  ASSERT_GT(events.size(), 100u);
  std::map<long long, std::vector<std::string>> open;  // per tid, the stack of open phases
  std::map<long long, double> last_ts;
  std::size_t begins = 0, workers = 0;
  for (const auto& e : events) {
    for (const char* key : {"name", "ph", "ts", "pid", "tid"})
      ASSERT_TRUE(e.contains(key)) << e.dump();
    const std::string ph = e["ph"];
    const long long tid = e["tid"];
    if (ph == "M") continue;
    const double ts = e["ts"];
    EXPECT_GE(ts, last_ts[tid]);
    last_ts[tid] = ts;
    if (tid > 0) ++workers;
    if (ph == "B") {
      ++begins;
      open[tid].push_back(e["name"]);
    } else {
      ASSERT_EQ(ph, "E");
      ASSERT_FALSE(open[tid].empty());
      EXPECT_EQ(open[tid].back(), e["name"].get<std::string>());
      open[tid].pop_back();
    }
  }
  for (const auto& [tid, stack] : open) EXPECT_TRUE(stack.empty()) << "tid " << tid;
  EXPECT_GT(begins, 100u);
  EXPECT_GT(workers, 0u);  // CE evaluation blocks appear on worker tracks
  // Bounded: 100 iterations in full, then doubling strides.
  EXPECT_LT(r.phase_trace.recorded_iterations, 500u);
  EXPECT_GE(r.phase_trace.recorded_iterations, 100u);
}

}  // namespace
}  // namespace carrt
