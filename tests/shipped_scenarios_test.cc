// Every shipped scenario (scenarios/*.json) with every planner: the planner
// must solve it within a fixed iteration budget, the path must be valid, the
// reported cost must be the exact cost of the path (carrt::check_path) and agree
// with an independent fine-step recomputation (test::ref_path_cost), and the
// same seed must reproduce the same path and cost.
//
// Iteration limits (never the clock) end every solve, so the outcome does not
// depend on the machine's speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "carrt/engine/api.hpp"
#include "carrt/kernels/nao_arm.hpp"
#include "test_support.hpp"

namespace carrt {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kSeed = 7;
// Small enough that the whole binary stays well under a minute on two cores in a
// Release build, large enough that every planner solves every shipped scenario.
constexpr std::uint64_t kIterations = 1500;
constexpr double kTimeLimitS = 1000.0;  // never reached: the iteration limit ends the solve

struct ShippedCase {
  fs::path scenario_file;
  std::string planner;
};

// Readable parameter values in gtest output and in the CTest names that
// gtest_discover_tests derives from them.
void PrintTo(const ShippedCase& c, std::ostream* os) {
  *os << c.scenario_file.filename().string() << " " << c.planner;
}

// Arm scenarios ("space": {"type": "nao_arms"}) have their own block at the end.
bool is_arm_file(const fs::path& file) {
  return std::holds_alternative<ArmScenario>(load_any_scenario(file));
}

std::vector<fs::path> all_json_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(CARRT_SCENARIO_DIR))
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<fs::path> shipped_scenario_files() {
  std::vector<fs::path> files;
  for (const auto& f : all_json_files())
    if (f.filename().string().rfind("p3-", 0) != 0 || !is_arm_file(f)) files.push_back(f);
  return files;
}

std::vector<ShippedCase> all_cases(const std::vector<std::string>& planners) {
  std::vector<ShippedCase> cases;
  for (const auto& file : shipped_scenario_files())
    for (const auto& planner : planners) cases.push_back({file, planner});
  return cases;
}

// "p1o-s2.json" + "carrt-w" -> "p1o_s2_carrt_w" (test names allow [A-Za-z0-9_] only).
std::string case_name(const testing::TestParamInfo<ShippedCase>& info) {
  std::string name = info.param.scenario_file.stem().string() + "_" + info.param.planner;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

// Scenarios are loaded once per process (the grids are 301 x 301 CSV files).
const PlaneScenario& scenario_at(const fs::path& file) {
  static std::map<fs::path, PlaneScenario> cache;
  auto it = cache.find(file);
  if (it == cache.end()) it = cache.emplace(file, load_scenario(file)).first;
  return it->second;
}

PlanResult plan_with(const ShippedCase& c, unsigned threads) {
  PlannerSettings settings;
  settings.seed = kSeed;
  settings.time_limit_s = kTimeLimitS;
  settings.max_iterations = kIterations;
  settings.threads = threads;
  return plan(scenario_at(c.scenario_file), parse_planner_kind(c.planner), settings);
}

double rel_diff(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300});
}

// The independent cost by fine steps: both costs are limits of ever finer steps
// (for mechanical work the positive part does not add, so coarse steps fall short);
// 1 mm is plenty on the shipped maps.
double reference_cost(const PlaneScenario& s, const std::vector<std::vector<double>>& path) {
  return test::ref_path_cost(s, path, 1e-3);
}

void expect_valid_solution(const ShippedCase& c, const PlanResult& r) {
  const PlaneScenario& s = scenario_at(c.scenario_file);
  ASSERT_TRUE(r.solved) << "no solution after " << r.stats.iterations << " iterations";
  ASSERT_FALSE(r.path.empty());
  const PathCheck check = check_path(s, r.path);
  ASSERT_TRUE(check.valid) << check.problem << " (" << r.path.size() << " points)";
  EXPECT_LE(rel_diff(r.cost, check.cost), 1e-9)
      << "reported " << r.cost << ", check_path " << check.cost;
  const double ref = reference_cost(s, r.path);
  EXPECT_LE(rel_diff(r.cost, ref), 0.01) << "reported " << r.cost << ", reference " << ref;
  ASSERT_FALSE(r.trace.empty());
  EXPECT_EQ(r.trace.back().cost, r.cost);
  for (std::size_t i = 1; i < r.trace.size(); ++i) {
    EXPECT_LE(r.trace[i].cost, r.trace[i - 1].cost) << "trace entry " << i;
    EXPECT_GE(r.trace[i].iterations, r.trace[i - 1].iterations) << "trace entry " << i;
  }
}

void expect_same_result(const PlanResult& a, const PlanResult& b) {
  EXPECT_EQ(a.solved, b.solved);
  EXPECT_EQ(a.cost, b.cost);  // bit-identical, not merely close
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.vertices_te, b.stats.vertices_te);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    EXPECT_EQ(a.trace[i].iterations, b.trace[i].iterations) << "trace entry " << i;
    EXPECT_EQ(a.trace[i].cost, b.trace[i].cost) << "trace entry " << i;
  }
}

class ShippedScenario : public testing::TestWithParam<ShippedCase> {};

// One thread: valid, exact cost, and the same seed reproduces the solve.
TEST_P(ShippedScenario, solves_validly_and_reproducibly) {
  const PlanResult first = plan_with(GetParam(), 1);
  expect_valid_solution(GetParam(), first);
  const PlanResult second = plan_with(GetParam(), 1);
  expect_same_result(first, second);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, ShippedScenario,
                         testing::ValuesIn(all_cases({"rrt", "rrtstar", "carrt-w", "carrt-m",
                                                      "scerrt", "tcerrt"})),
                         case_name);

// Two threads evaluate the CE samples in parallel; the result must still be a
// function of the seed (and the thread count) alone.
class ShippedScenarioTwoThreads : public testing::TestWithParam<ShippedCase> {};

TEST_P(ShippedScenarioTwoThreads, solves_validly_and_reproducibly) {
  const PlanResult first = plan_with(GetParam(), 2);
  expect_valid_solution(GetParam(), first);
  const PlanResult second = plan_with(GetParam(), 2);
  expect_same_result(first, second);
}

INSTANTIATE_TEST_SUITE_P(CarrtW, ShippedScenarioTwoThreads,
                         testing::ValuesIn(all_cases({"carrt-w"})), case_name);

// Guards against a silently empty parameter list (a wrong CARRT_SCENARIO_DIR).
TEST(ShippedScenarios, directory_holds_scenarios) {
  EXPECT_FALSE(shipped_scenario_files().empty()) << "no *.json in " << CARRT_SCENARIO_DIR;
}

// ---- Arm scenarios (P3): every shipped p3-*.json with rrt, rrtstar, carrt-w, CE baselines ----
// Valid (limits, collisions at the checking resolution), the exact cost of the path
// (check_path) and close to a recomputation with ten times finer energy steps,
// reproducible. tests/check_result.cmake holds CLI results against the independent
// Python model as well. carrt-w runs with ce_threshold 3
// (the settings of docs/results.md), so that its CE extensions fire in joint space;
// carrt-w uses half the CE samples and iterations here to keep the test short.
constexpr std::uint64_t kArmIterations = 2000;

std::vector<ShippedCase> arm_cases() {
  std::vector<ShippedCase> cases;
  for (const auto& f : all_json_files())
    if (f.filename().string().rfind("p3-", 0) == 0 && is_arm_file(f))
      for (const char* planner : {"rrt", "rrtstar", "carrt-w", "scerrt", "tcerrt"})
        cases.push_back({f, planner});
  return cases;
}

PlanResult plan_arm(const ArmScenario& s, const std::string& planner) {
  PlannerSettings settings;
  settings.seed = kSeed;
  settings.time_limit_s = kTimeLimitS;
  settings.max_iterations = kArmIterations;
  settings.threads = 1;
  settings.range = 1.0;
  settings.ce_threshold = 3.0;
  settings.ce_samples = 50;
  settings.ce_iterations = 5;
  return plan(s, parse_planner_kind(planner), settings);
}

class ShippedArmScenario : public testing::TestWithParam<ShippedCase> {};

TEST_P(ShippedArmScenario, solves_validly_and_reproducibly) {
  const ArmScenario s = std::get<ArmScenario>(load_any_scenario(GetParam().scenario_file));
  const PlanResult r = plan_arm(s, GetParam().planner);
  ASSERT_TRUE(r.solved) << "no solution after " << r.stats.iterations << " iterations";
  for (const auto& q : r.path) ASSERT_EQ(q.size(), s.dim());
  const PathCheck check = check_path(s, r.path);
  ASSERT_TRUE(check.valid) << check.problem;
  EXPECT_LE(rel_diff(r.cost, check.cost), 1e-9)
      << "reported " << r.cost << ", check_path " << check.cost;
  ArmScenario fine = s;
  fine.energy.step = s.energy.step / 10;
  const PathCheck fine_check = check_path(fine, r.path);
  ASSERT_TRUE(fine_check.valid);
  EXPECT_LE(rel_diff(r.cost, fine_check.cost), 0.01)
      << "reported " << r.cost << ", fine steps " << fine_check.cost;
  ASSERT_FALSE(r.trace.empty());
  EXPECT_EQ(r.trace.back().cost, r.cost);
  expect_same_result(r, plan_arm(s, GetParam().planner));
}

INSTANTIATE_TEST_SUITE_P(ArmPlanners, ShippedArmScenario, testing::ValuesIn(arm_cases()),
                         case_name);

TEST(ShippedScenarios, directory_holds_every_arm_scenario) {
  EXPECT_EQ(arm_cases().size(), 6u * 5u) << "expected toy, s1 and s2, each with 1 and 2 arms";
}

}  // namespace
}  // namespace carrt
