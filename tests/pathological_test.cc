// `carrt plan` on pathological scenarios ends by its budget or iteration limit with a
// clear outcome: exit code 0 and a valid result JSON, either unsolved (cost null, empty
// path) or solved with a valid path whose cost an independent recomputation confirms
// (carrt::check_path in-process and tools/check_result.py). Iteration-bounded where the
// outcome is the point; where the time budget is the point only a generous bound on the
// solve time (budget + 2 s) is asserted.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "carrt/engine/api.hpp"
#include "test_support.hpp"

namespace {

using carrt::test::quoted;
using carrt::test::read_text;

namespace fs = std::filesystem;
using nlohmann::json;

// A scenario on [0, size]^2 whose cost map is the CSV "map.csv" written next to it.
json scenario(double size, std::vector<double> start, std::vector<double> goal, double goal_radius,
              const json& obstacles = json::array()) {
  return json{{"name", "pathological"},
              {"space", {{"type", "plane"}, {"bounds", {{0.0, size}, {0.0, size}}}}},
              {"start", start},
              {"goal", {{"center", goal}, {"radius", goal_radius}}},
              {"obstacles", obstacles},
              {"cost", {{"type", "integral"}, {"epsilon", 0.01}, {"map", {{"file", "map.csv"}}}}}};
}

// A rows x cols CSV with value f(row, col).
template <class F>
std::string csv(std::size_t rows, std::size_t cols, F f) {
  std::string out;
  out.reserve(rows * cols * 8);
  char buf[32];
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < cols; ++j) {
      std::snprintf(buf, sizeof buf, j ? ",%.6g" : "%.6g", f(i, j));
      out += buf;
    }
    out += '\n';
  }
  return out;
}

json box(double x0, double y0, double x1, double y1) {
  return {{"type", "box"}, {"min", {x0, y0}}, {"max", {x1, y1}}};
}

struct Outcome {
  int code = -1;
  std::string output;
  json result;
  double wall_s = 0;
};

class Pathological : public carrt::test::TempDirTest {
 protected:
  void write(const std::string& name, const std::string& text) const {
    std::ofstream out(dir_ / name, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good()) << name;
  }

  Outcome plan(const json& s, const std::string& map_csv, const std::string& args) const {
    write("s.json", s.dump(1));
    write("map.csv", map_csv);
    fs::remove(dir_ / "r.json");
    const fs::path log = dir_ / "log.txt";
    const std::string cmd = quoted(CARRT_CLI_PATH) + " plan " + quoted((dir_ / "s.json").string()) +
                            " --quiet --seed 1 --out " + quoted((dir_ / "r.json").string()) + " " +
                            args + " > " + quoted(log.string()) + " 2>&1";
    Outcome o;
    const auto t0 = std::chrono::steady_clock::now();
    const int status = std::system(cmd.c_str());
    o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.output = read_text(log);
    if (o.code == 0) o.result = json::parse(read_text(dir_ / "r.json"));
    return o;
  }

  // The outcome is clear and honest: a boolean verdict; unsolved means no cost and no
  // path; solved means a valid path whose reported cost is finite and recomputed
  // independently within 1 %.
  void expect_clear_outcome(const Outcome& o) const {
    ASSERT_EQ(o.code, 0) << o.output;
    const json& r = o.result;
    ASSERT_TRUE(r.at("solved").is_boolean());
    if (!r.at("solved").get<bool>()) {
      EXPECT_TRUE(r.at("cost").is_null());
      EXPECT_TRUE(r.at("path").empty());
      return;
    }
    ASSERT_TRUE(r.at("cost").is_number());
    const double cost = r.at("cost").get<double>();
    ASSERT_TRUE(std::isfinite(cost)) << cost;
    const carrt::PlaneScenario s = carrt::load_scenario(dir_ / "s.json");
    const auto check = carrt::check_path(s, r.at("path").get<std::vector<std::vector<double>>>());
    ASSERT_TRUE(check.valid) << check.problem;
    EXPECT_NEAR(check.cost, cost, 1e-9 * std::fabs(cost));
    for (const auto& t : r.at("trace")) EXPECT_TRUE(std::isfinite(t.at("cost").get<double>()));
    const std::string python = CARRT_PYTHON;
    if (python.empty()) return;  // no Python found at configure time
    const std::string cmd = quoted(python) + " " + quoted(CARRT_CHECKER) + " " +
                            quoted((dir_ / "s.json").string()) + " " +
                            quoted((dir_ / "r.json").string()) + " > " +
                            quoted((dir_ / "check.txt").string()) + " 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(dir_ / "check.txt");
  }

  // The solve itself (scenario loading excluded) ends by the budget, generously.
  static void expect_within_budget(const Outcome& o, double budget_s) {
    ASSERT_EQ(o.code, 0) << o.output;
    EXPECT_LE(o.result.at("stats").at("time_s").get<double>(), budget_s + 2.0);
  }
};

const std::string flat_11 = csv(11, 11, [](std::size_t, std::size_t) { return 1.0; });

// (a) The goal disc lies inside a closed ring of boxes: nothing can reach it. With no
// iteration limit every planner runs until its budget and reports "no solution".
TEST_F(Pathological, GoalEnclosedByObstaclesEndsByTheBudgetUnsolved) {
  const json ring = {box(5.5, 5.5, 8.5, 6.0), box(5.5, 8.0, 8.5, 8.5), box(5.5, 5.5, 6.0, 8.5),
                     box(8.0, 5.5, 8.5, 8.5)};
  const json s = scenario(10, {1, 1}, {7, 7}, 0.5, ring);
  for (const char* planner : {"rrt", "rrtstar", "carrt-w", "carrt-m"}) {
    SCOPED_TRACE(planner);
    const Outcome o = plan(s, flat_11, std::string("--planner ") + planner + " --time 0.5");
    expect_clear_outcome(o);
    EXPECT_FALSE(o.result.at("solved").get<bool>());
    EXPECT_TRUE(o.result.at("trace").empty());
    expect_within_budget(o, 0.5);
  }
}

// (b) A costmap of one huge value: costs are about 1e12 per metre, and at the loader's
// magnitude limit 1e15 per metre; they stay finite and exact. Above the limit the map
// is refused with a message naming it.
TEST_F(Pathological, HugeUniformCostmapGivesFiniteExactCosts) {
  const json s = scenario(10, {1, 1}, {9, 9}, 0.5);
  for (double value : {1e12, 1e15}) {
    for (const char* planner : {"rrtstar", "carrt-w", "carrt-m"}) {
      SCOPED_TRACE(std::string(planner) + " at " + std::to_string(value));
      const Outcome o = plan(s, csv(11, 11, [&](std::size_t, std::size_t) { return value; }),
                             std::string("--planner ") + planner + " --iterations 1500 --time 60");
      expect_clear_outcome(o);
      ASSERT_TRUE(o.result.at("solved").get<bool>());
      // At least the straight line to the goal disc (8 sqrt 2 - 0.5 m) at `value` per metre.
      EXPECT_GE(o.result.at("cost").get<double>(), value * (8 * std::sqrt(2.0) - 0.5));
    }
  }
  const Outcome refused =
      plan(s, csv(11, 11, [](std::size_t, std::size_t) { return 1e16; }), "--iterations 100");
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("magnitude above the limit of 1e15"), std::string::npos)
      << refused.output;
}

// (c) The only way from the left half to the right half is a corridor one map cell
// (0.1 m) wide and 1 m long through a wall; the corridor is also the cheap band of
// the map. Solved or not within the iteration limit, the outcome must be honest.
TEST_F(Pathological, OneCellWideCorridorEndsWithAClearOutcome) {
  const json wall = {box(4.5, 0.0, 5.5, 4.95), box(4.5, 5.05, 5.5, 10.0)};
  const json s = scenario(10, {1, 5}, {9, 5}, 0.5, wall);
  const std::string map =
      csv(101, 101, [](std::size_t i, std::size_t) { return i == 50 ? 0.05 : 1.0; });
  for (const char* planner : {"rrt", "rrtstar", "carrt-w", "carrt-m"}) {
    SCOPED_TRACE(planner);
    const Outcome o =
        plan(s, map, std::string("--planner ") + planner + " --iterations 4000 --time 20");
    expect_clear_outcome(o);
    expect_within_budget(o, 20);
    if (o.result.at("solved").get<bool>()) {
      // Any path crosses the wall through the corridor, so it passes x = 5 at |y - 5| < 0.05.
      EXPECT_GE(o.result.at("cost").get<double>(), 8.0 * 0.05);
    }
  }
}

// (d) A 1001 x 1001 costmap (10^6 cells, generated here, not committed): the solve
// ends by its budget and the answer is exact on the fine map.
TEST_F(Pathological, MillionCellMapEndsByTheBudget) {
  const std::string map = csv(1001, 1001, [](std::size_t i, std::size_t j) {
    return 0.55 + 0.5 * std::sin(0.013 * static_cast<double>(i)) *
                      std::cos(0.021 * static_cast<double>(j));
  });
  const json s = scenario(100, {5, 5}, {95, 90}, 2.0);
  for (const char* planner : {"rrtstar", "carrt-w"}) {
    SCOPED_TRACE(planner);
    const Outcome o = plan(s, map, std::string("--planner ") + planner + " --time 1");
    expect_clear_outcome(o);
    expect_within_budget(o, 1.0);
  }
}

}  // namespace
