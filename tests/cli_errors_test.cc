// The carrt CLI on bad input: every problem ends in exit code 2 and a message
// that names it (field path, file, or option); an unsolvable but valid problem
// is not an error. Each test works in its own temporary directory.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "test_support.hpp"

namespace {

using carrt::test::quoted;
using carrt::test::read_text;

namespace fs = std::filesystem;
using nlohmann::json;

struct RunResult {
  int code = -1;
  std::string output;  // stdout and stderr together
};

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << file;
}

// A tiny valid problem: the plane [0, 10]^2 with a flat 3x3 costmap.
json base_scenario() {
  return json{
      {"name", "tiny"},
      {"space", {{"type", "plane"}, {"bounds", {{0.0, 10.0}, {0.0, 10.0}}}}},
      {"start", {1.0, 1.0}},
      {"goal", {{"center", {9.0, 9.0}}, {"radius", 0.5}}},
      {"obstacles", json::array()},
      {"robot", {{"type", "unicycle"}, {"speed", 2.0}, {"dt", 0.01}}},
      {"cost", {{"type", "integral"}, {"epsilon", 0.01}, {"map", {{"file", "cost.csv"}}}}},
  };
}

const char* const flat_csv = "1,1,1\n1,1,1\n1,1,1\n";

class CliErrors : public carrt::test::TempDirTest {
 protected:
  // Runs the CLI with the given (already quoted where needed) argument string.
  RunResult run(const std::string& args) const {
    const fs::path log = dir_ / "log.txt";
    const std::string cmd =
        quoted(CARRT_CLI_PATH) + " " + args + " > " + quoted(log.string()) + " 2>&1";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.output = read_text(log);
    return r;
  }

  // Writes the scenario (and, if given, the CSV as cost.csv) and plans on it.
  RunResult plan(const json& scenario, const char* csv = flat_csv,
                 const std::string& extra = "") const {
    write_text(dir_ / "s.json", scenario.dump(2));
    if (csv) write_text(dir_ / "cost.csv", csv);
    return plan_file(dir_ / "s.json", extra);
  }

  // `extra` may replace the default budget by giving its own --time.
  RunResult plan_file(const fs::path& file, const std::string& extra = "") const {
    const bool own_time = extra.find("--time") != std::string::npos;
    return run("plan " + quoted(file.string()) + (own_time ? "" : " --time 0.2") +
               " --iterations 200 --out " + quoted((dir_ / "r.json").string()) +
               (extra.empty() ? "" : " " + extra));
  }

  static void expect_error(const RunResult& r, std::initializer_list<const char*> needles) {
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
    for (const char* n : needles)
      EXPECT_NE(r.output.find(n), std::string::npos) << "expected '" << n << "' in: " << r.output;
  }

  // Plans on the base scenario after `edit` and expects an error naming `needles`.
  template <class Edit>
  void expect_scenario_error(Edit edit, std::initializer_list<const char*> needles) const {
    json s = base_scenario();
    edit(s);
    expect_error(plan(s), needles);
    EXPECT_FALSE(fs::exists(dir_ / "r.json"));
  }

  void expect_csv_error(const char* csv, std::initializer_list<const char*> needles) const {
    expect_error(plan(base_scenario(), csv), needles);
  }
};

// ---- the baseline is valid, so every failure below is caused by its one edit ----

TEST_F(CliErrors, BaseScenarioPlans) {
  const RunResult r = plan(base_scenario());
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = json::parse(read_text(dir_ / "r.json"));
  EXPECT_TRUE(j.at("solved").is_boolean());
  EXPECT_TRUE(j.at("trace").is_array());
}

// ---- files and JSON syntax ----

TEST_F(CliErrors, MissingScenarioFile) {
  expect_error(plan_file(dir_ / "does-not-exist.json"), {"does-not-exist.json", "cannot be read"});
}

TEST_F(CliErrors, ScenarioPathIsADirectory) {
  fs::create_directories(dir_ / "sub.json");
  expect_error(plan_file(dir_ / "sub.json"), {"sub.json", "cannot be read"});
}

TEST_F(CliErrors, MalformedJson) {
  write_text(dir_ / "s.json", "{ \"start\": [1, 2], \"goal\": ");
  expect_error(plan_file(dir_ / "s.json"), {"s.json", "malformed JSON"});
}

TEST_F(CliErrors, EmptyScenarioFileIsMalformedJson) {
  write_text(dir_ / "s.json", "");
  expect_error(plan_file(dir_ / "s.json"), {"malformed JSON"});
}

TEST_F(CliErrors, TopLevelNotAnObject) {
  write_text(dir_ / "s.json", "[1, 2, 3]");
  expect_error(plan_file(dir_ / "s.json"), {"(top level)", "object"});
}

// ---- missing fields ----

TEST_F(CliErrors, MissingStart) {
  expect_scenario_error([](json& s) { s.erase("start"); }, {"'start'", "missing"});
}
TEST_F(CliErrors, MissingGoal) {
  expect_scenario_error([](json& s) { s.erase("goal"); }, {"'goal'", "missing"});
}
TEST_F(CliErrors, MissingGoalCenter) {
  expect_scenario_error([](json& s) { s["goal"].erase("center"); }, {"'goal.center'", "missing"});
}
TEST_F(CliErrors, MissingGoalRadius) {
  expect_scenario_error([](json& s) { s["goal"].erase("radius"); }, {"'goal.radius'", "missing"});
}
TEST_F(CliErrors, MissingSpace) {
  expect_scenario_error([](json& s) { s.erase("space"); }, {"'space'", "missing"});
}
TEST_F(CliErrors, MissingSpaceType) {
  expect_scenario_error([](json& s) { s["space"].erase("type"); }, {"'space.type'", "missing"});
}
TEST_F(CliErrors, MissingSpaceBounds) {
  expect_scenario_error([](json& s) { s["space"].erase("bounds"); }, {"'space.bounds'", "missing"});
}
TEST_F(CliErrors, MissingCost) {
  expect_scenario_error([](json& s) { s.erase("cost"); }, {"'cost'", "missing"});
}
TEST_F(CliErrors, MissingCostType) {
  expect_scenario_error([](json& s) { s["cost"].erase("type"); }, {"'cost.type'", "missing"});
}
TEST_F(CliErrors, MissingCostMap) {
  expect_scenario_error([](json& s) { s["cost"].erase("map"); }, {"'cost.map'", "missing"});
}
TEST_F(CliErrors, MissingCostMapFile) {
  expect_scenario_error([](json& s) { s["cost"]["map"].erase("file"); },
                        {"'cost.map.file'", "missing"});
}
TEST_F(CliErrors, MissingObstacleType) {
  expect_scenario_error(
      [](json& s) {
        s["obstacles"] = {{{"min", {4, 4}}, {"max", {5, 5}}}};
      },
      {"'obstacles[0].type'", "missing"});
}

// ---- mistyped fields ----

TEST_F(CliErrors, StartAsString) {
  expect_scenario_error([](json& s) { s["start"] = "1,1"; }, {"'start'", "array of 2 numbers"});
}
TEST_F(CliErrors, StartWithStringCoordinate) {
  expect_scenario_error(
      [](json& s) {
        s["start"] = {1.0, "1"};
      },
      {"'start[1]'", "must be a number"});
}
TEST_F(CliErrors, StartWithThreeCoordinates) {
  expect_scenario_error(
      [](json& s) {
        s["start"] = {1.0, 1.0, 0.0};
      },
      {"'start'", "array of 2 numbers"});
}
TEST_F(CliErrors, GoalRadiusAsString) {
  expect_scenario_error([](json& s) { s["goal"]["radius"] = "0.5"; },
                        {"'goal.radius'", "must be a number"});
}
TEST_F(CliErrors, GoalNotAnObject) {
  expect_scenario_error([](json& s) { s["goal"] = {9.0, 9.0}; }, {"'goal'", "must be an object"});
}
TEST_F(CliErrors, BoundsWithThreeEntries) {
  expect_scenario_error(
      [](json& s) {
        s["space"]["bounds"] = {{0.0, 10.0}, {0.0, 10.0}, {0.0, 10.0}};
      },
      {"'space.bounds'", "[[xmin, xmax], [ymin, ymax]]"});
}
TEST_F(CliErrors, BoundsEntryWithThreeNumbers) {
  expect_scenario_error(
      [](json& s) {
        s["space"]["bounds"] = {{0.0, 5.0, 10.0}, {0.0, 10.0}};
      },
      {"'space.bounds[0]'", "array of 2 numbers"});
}
TEST_F(CliErrors, ObstaclesNotAnArray) {
  expect_scenario_error(
      [](json& s) {
        s["obstacles"] = {{"type", "box"}};
      },
      {"'obstacles'", "must be an array"});
}
TEST_F(CliErrors, CostTypeNotAString) {
  expect_scenario_error([](json& s) { s["cost"]["type"] = 1; },
                        {"'cost.type'", "must be a string"});
}
TEST_F(CliErrors, MapFileNotAString) {
  expect_scenario_error([](json& s) { s["cost"]["map"]["file"] = 3; },
                        {"'cost.map.file'", "must be a string"});
}
TEST_F(CliErrors, NameNotAString) {
  expect_scenario_error([](json& s) { s["name"] = 7; }, {"'name'", "must be a string"});
}

// ---- unknown types ----

TEST_F(CliErrors, UnknownSpaceType) {
  expect_scenario_error([](json& s) { s["space"]["type"] = "sphere"; },
                        {"'space.type'", "unknown space type 'sphere'"});
}
TEST_F(CliErrors, UnknownCostType) {
  expect_scenario_error([](json& s) { s["cost"]["type"] = "energy"; },
                        {"'cost.type'", "unknown cost type 'energy'"});
}
TEST_F(CliErrors, UnknownObstacleType) {
  expect_scenario_error(
      [](json& s) {
        s["obstacles"] = {{{"type", "triangle"}}};
      },
      {"'obstacles[0].type'", "unknown obstacle type 'triangle'"});
}
TEST_F(CliErrors, UnknownMapType) {
  expect_scenario_error([](json& s) { s["cost"]["map"]["type"] = "perlin"; },
                        {"'cost.map.type'", "unknown map type 'perlin'"});
}
TEST_F(CliErrors, UnknownRobotType) {
  expect_scenario_error([](json& s) { s["robot"]["type"] = "car"; },
                        {"'robot.type'", "unknown robot type 'car'"});
}

// ---- grid CSV files ----

TEST_F(CliErrors, MissingCsvFile) {
  json s = base_scenario();
  s["cost"]["map"]["file"] = "nowhere.csv";
  expect_error(plan(s, nullptr), {"nowhere.csv", "cannot be read"});
}
TEST_F(CliErrors, CsvPathIsADirectory) {
  fs::create_directories(dir_ / "maps");
  json s = base_scenario();
  s["cost"]["map"]["file"] = "maps";
  expect_error(plan(s, nullptr), {"maps", "cannot be read"});
}
TEST_F(CliErrors, RaggedCsv) {
  expect_csv_error("1,1,1\n1,1\n1,1,1\n", {"cost.csv", "ragged", "row 2"});
}
TEST_F(CliErrors, EmptyCsv) { expect_csv_error("", {"cost.csv", "empty"}); }
TEST_F(CliErrors, BlankLinesOnlyCsv) { expect_csv_error("\n  \n\n", {"cost.csv", "empty"}); }
TEST_F(CliErrors, SingleRowCsv) { expect_csv_error("1,1,1\n", {"cost.csv", "at least 2 rows"}); }
TEST_F(CliErrors, NonNumericCsvCell) {
  expect_csv_error("1,1,1\n1,abc,1\n1,1,1\n", {"cost.csv", "row 2, column 2", "not a number"});
}
TEST_F(CliErrors, EmptyCsvCell) {
  expect_csv_error("1,1,1\n1,,1\n1,1,1\n", {"row 2, column 2", "not a number"});
}
TEST_F(CliErrors, TrailingGarbageInCsvCell) {
  expect_csv_error("1,1,1\n1,1x,1\n1,1,1\n", {"row 2, column 2", "unexpected character"});
}
TEST_F(CliErrors, NanInCsv) {
  expect_csv_error("1,1,1\n1,1,1\n1,1,nan\n", {"row 3, column 3", "NaN"});
}
TEST_F(CliErrors, InfInCsv) {
  expect_csv_error("1,1,1\ninf,1,1\n1,1,1\n", {"row 2, column 1", "infinite"});
}
TEST_F(CliErrors, NegativeInfInCsv) {
  expect_csv_error("1,1,1\n1,1,1\n1,-inf,1\n", {"row 3, column 2", "infinite"});
}
TEST_F(CliErrors, OverflowingNumberInCsv) {
  expect_csv_error("1,1,1\n1,1e999,1\n1,1,1\n", {"row 2, column 2", "infinite"});
}
TEST_F(CliErrors, NegativeValueInIntegralCostmap) {
  expect_csv_error("1,1,1\n1,-0.5,1\n1,1,1\n", {"'cost.map'", "negative"});
}

TEST_F(CliErrors, NegativeHeightsInMechanicalWorkMapAreAllowed) {
  json s = base_scenario();
  s["cost"] = {{"type", "mechanical_work"}, {"epsilon", 0.01}, {"map", {{"file", "cost.csv"}}}};
  const RunResult r = plan(s, "-1,-2,-3\n-0.5,0,0.5\n-3,-2,-1\n");
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = json::parse(read_text(dir_ / "r.json"));
  EXPECT_TRUE(j.at("solved").is_boolean());
}

// ---- bounds, start and goal ----

TEST_F(CliErrors, SpaceBoundsMinEqualsMax) {
  expect_scenario_error(
      [](json& s) {
        s["space"]["bounds"] = {{5.0, 5.0}, {0.0, 10.0}};
      },
      {"'space.bounds[0]'", "min must be < max"});
}
TEST_F(CliErrors, SpaceBoundsMinAboveMax) {
  expect_scenario_error(
      [](json& s) {
        s["space"]["bounds"] = {{0.0, 10.0}, {10.0, 0.0}};
      },
      {"'space.bounds[1]'", "min must be < max"});
}
TEST_F(CliErrors, MapBoundsMinEqualsMax) {
  expect_scenario_error(
      [](json& s) {
        s["cost"]["map"]["bounds"] = {{0.0, 0.0}, {0.0, 10.0}};
      },
      {"'cost.map.bounds[0]'", "min must be < max"});
}
TEST_F(CliErrors, MapBoundsMinAboveMax) {
  expect_scenario_error(
      [](json& s) {
        s["cost"]["map"]["bounds"] = {{0.0, 10.0}, {10.0, -1.0}};
      },
      {"'cost.map.bounds[1]'", "min must be < max"});
}
TEST_F(CliErrors, StartOutOfBounds) {
  expect_scenario_error(
      [](json& s) {
        s["start"] = {11.0, 1.0};
      },
      {"'start'", "outside space.bounds"});
}
TEST_F(CliErrors, StartInsideBox) {
  expect_scenario_error(
      [](json& s) {
        s["obstacles"] = {{{"type", "box"}, {"min", {0.5, 0.5}}, {"max", {2.0, 2.0}}}};
      },
      {"'start'", "inside an obstacle"});
}
TEST_F(CliErrors, StartInsideCircle) {
  expect_scenario_error(
      [](json& s) {
        s["obstacles"] = {{{"type", "circle"}, {"center", {1.2, 1.2}}, {"radius", 0.5}}};
      },
      {"'start'", "inside an obstacle"});
}
TEST_F(CliErrors, GoalCenterOutOfBounds) {
  expect_scenario_error(
      [](json& s) {
        s["goal"]["center"] = {9.0, -0.5};
      },
      {"'goal.center'", "outside space.bounds"});
}
TEST_F(CliErrors, GoalCenterInsideBox) {
  expect_scenario_error(
      [](json& s) {
        s["obstacles"] = {{{"type", "box"}, {"min", {8.0, 8.0}}, {"max", {9.5, 9.5}}}};
      },
      {"'goal.center'", "inside an obstacle"});
}
TEST_F(CliErrors, GoalCenterInsideCircle) {
  expect_scenario_error(
      [](json& s) {
        s["obstacles"] = {{{"type", "circle"}, {"center", {9.0, 8.8}}, {"radius", 0.3}}};
      },
      {"'goal.center'", "inside an obstacle"});
}
TEST_F(CliErrors, GoalRadiusZero) {
  expect_scenario_error([](json& s) { s["goal"]["radius"] = 0.0; },
                        {"'goal.radius'", "must be > 0"});
}
TEST_F(CliErrors, GoalRadiusNegative) {
  expect_scenario_error([](json& s) { s["goal"]["radius"] = -1.0; },
                        {"'goal.radius'", "must be > 0"});
}
TEST_F(CliErrors, BoxWithMinAboveMax) {
  expect_scenario_error(
      [](json& s) {
        s["obstacles"] = {{{"type", "box"}, {"min", {5.0, 5.0}}, {"max", {4.0, 6.0}}}};
      },
      {"'obstacles[0]'", "min must be < max"});
}
TEST_F(CliErrors, CircleWithZeroRadius) {
  expect_scenario_error(
      [](json& s) {
        s["obstacles"] = {{{"type", "circle"}, {"center", {5.0, 5.0}}, {"radius", 0.0}}};
      },
      {"'obstacles[0].radius'", "must be > 0"});
}

// ---- command-line options ----

TEST_F(CliErrors, ZeroTimeBudget) {
  expect_error(plan(base_scenario(), flat_csv, "--time 0"), {"--time", "> 0"});
}
TEST_F(CliErrors, NegativeTimeBudget) {
  expect_error(plan(base_scenario(), flat_csv, "--time -1"), {"--time", "> 0"});
}
TEST_F(CliErrors, InfiniteTimeBudget) {
  expect_error(plan(base_scenario(), flat_csv, "--time inf"), {"--time"});
}
TEST_F(CliErrors, NanTimeBudget) {
  expect_error(plan(base_scenario(), flat_csv, "--time nan"), {"--time"});
}
TEST_F(CliErrors, NonNumericTimeBudget) {
  expect_error(plan(base_scenario(), flat_csv, "--time soon"), {"--time"});
}
TEST_F(CliErrors, UnknownPlanner) {
  expect_error(plan(base_scenario(), flat_csv, "--planner foo"),
               {"unknown planner 'foo'", "scerrt", "tcerrt"});
}
TEST_F(CliErrors, ZeroRange) {
  expect_error(plan(base_scenario(), flat_csv, "--range 0"), {"'range'", "must be > 0"});
}
TEST_F(CliErrors, CeSamplingShareOfOne) {
  expect_error(plan(base_scenario(), flat_csv, "--planner scerrt --ce-sampling-share 1"),
               {"'ce_sampling_share'"});
}
TEST_F(CliErrors, ZeroTcerrtWaypoints) {
  expect_error(plan(base_scenario(), flat_csv, "--planner tcerrt --tcerrt-waypoints 0"),
               {"'tcerrt_waypoints'"});
}
TEST_F(CliErrors, DecreasingCheckpoints) {
  expect_error(plan(base_scenario(), flat_csv, "--checkpoints 0.5,0.1"), {"'checkpoints_s'"});
}
TEST_F(CliErrors, TooFewCeSamples) {
  expect_error(plan(base_scenario(), flat_csv, "--ce-samples 1"), {"'ce_samples'"});
}
TEST_F(CliErrors, CeThresholdNotAboveRange) {
  expect_error(plan(base_scenario(), flat_csv, "--range 2 --ce-threshold 1"), {"'ce_threshold'"});
  // The default eta (6) against a longer range: an error for CARRT*, which reads
  // eta, none for the planners that never do.
  for (const char* p : {"carrt-w", "carrt-m"})
    expect_error(plan(base_scenario(), flat_csv, std::string("--planner ") + p + " --range 8"),
                 {"'ce_threshold'", "CARRT*", "--ce-threshold"});
  for (const char* p : {"rrt", "rrtstar", "scerrt", "tcerrt"})
    EXPECT_EQ(plan(base_scenario(), flat_csv, std::string("--planner ") + p + " --range 8").code, 0)
        << p;
  expect_error(plan(base_scenario(), flat_csv, "--planner rrtstar --ce-threshold nan"),
               {"'ce_threshold'"});
}
TEST_F(CliErrors, PolishShareOfOne) {
  expect_error(plan(base_scenario(), flat_csv, "--polish 1"), {"'polish'", "[0, 1)"});
}
TEST_F(CliErrors, PolishOnAnArmScenario) {
  const RunResult r = run("plan " + quoted(std::string(CARRT_SCENARIO_DIR) + "/p3-toy-1arm.json") +
                          " --iterations 10 --polish 0.2");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("'polish' needs a 2-D scenario"), std::string::npos) << r.output;
}
// oneTBB 2021.8 crashed (SIGSEGV) tearing down an arena of 100 000 slots: every
// thread count a user can give is capped at carrt::kMaxThreads with a message.
TEST_F(CliErrors, TooManyThreads) {
  expect_error(plan(base_scenario(), flat_csv, "--threads 100000"), {"--threads", "<= 1024"});
  expect_error(plan(base_scenario(), flat_csv, "--threads 1025"), {"--threads", "<= 1024"});
}
TEST_F(CliErrors, ManyThreadsOversubscribe) {
  // Up to the cap a request is valid; oneTBB runs at most its own limit at once.
  const RunResult r = plan(base_scenario(), flat_csv, "--threads 1024");
  EXPECT_EQ(r.code, 0) << r.output;
}
TEST_F(CliErrors, BenchTooManyJobsOrThreads) {
  const std::string scenario = quoted(std::string(CARRT_SCENARIO_DIR) + "/p1o-s2.json");
  const std::string bench = "bench --scenarios " + scenario +
                            " --planners rrt --seeds 1 --deadlines 0.01 --no-progress --out " +
                            quoted((dir_ / "b").string());
  expect_error(run(bench + " --jobs 100000"), {"--jobs", "<= 1024"});
  expect_error(run(bench + " --threads-per-job 100000"), {"--threads-per-job", "<= 1024"});
  EXPECT_FALSE(fs::exists(dir_ / "b" / "journal.jsonl"));
}
TEST_F(CliErrors, GoalBiasOne) {
  expect_error(plan(base_scenario(), flat_csv, "--goal-bias 1"), {"'goal_bias'"});
}
TEST_F(CliErrors, GoalShellOutsideZeroOne) {
  expect_error(plan(base_scenario(), flat_csv, "--goal-shell 1.5"), {"'goal_shell'", "[0, 1]"});
  expect_error(plan(base_scenario(), flat_csv, "--goal-shell -0.1"), {"'goal_shell'"});
}
TEST_F(CliErrors, UnknownOption) {
  expect_error(plan(base_scenario(), flat_csv, "--bogus 3"), {"--bogus"});
}
TEST_F(CliErrors, MissingScenarioArgument) { EXPECT_EQ(run("plan").code, 2); }
TEST_F(CliErrors, NoSubcommand) { EXPECT_EQ(run("").code, 2); }
TEST_F(CliErrors, UnwritableOutput) {
  write_text(dir_ / "s.json", base_scenario().dump());
  write_text(dir_ / "cost.csv", flat_csv);
  const RunResult r =
      run("plan " + quoted((dir_ / "s.json").string()) + " --time 0.2 --iterations 50 --out " +
          quoted((dir_ / "no-such-dir" / "r.json").string()));
  expect_error(r, {"--out", "cannot write"});
}

// ---- no path is not an error ----

TEST_F(CliErrors, UnreachableGoalIsNotAnError) {
  json s = base_scenario();
  // A closed ring of four boxes around the goal disk (centre (7, 7), radius 0.5):
  // the centre and the whole disk are free, but nothing outside the ring reaches them.
  s["goal"] = {{"center", {7.0, 7.0}}, {"radius", 0.5}};
  s["obstacles"] = {
      {{"type", "box"}, {"min", {5.5, 5.5}}, {"max", {8.5, 6.0}}},
      {{"type", "box"}, {"min", {5.5, 8.0}}, {"max", {8.5, 8.5}}},
      {{"type", "box"}, {"min", {5.5, 5.5}}, {"max", {6.0, 8.5}}},
      {{"type", "box"}, {"min", {8.0, 5.5}}, {"max", {8.5, 8.5}}},
  };
  for (const char* planner : {"rrt", "rrtstar", "carrt-w", "carrt-m", "scerrt", "tcerrt"}) {
    SCOPED_TRACE(planner);
    fs::remove(dir_ / "r.json");
    const RunResult r = plan(s, flat_csv, std::string("--planner ") + planner);
    ASSERT_EQ(r.code, 0) << r.output;
    const json j = json::parse(read_text(dir_ / "r.json"));
    EXPECT_EQ(j.at("solved"), false);
    EXPECT_TRUE(j.at("cost").is_null());
    ASSERT_TRUE(j.at("trace").is_array());
    EXPECT_TRUE(j.at("trace").empty());
  }
}

TEST_F(CliErrors, CheckpointsLandInTheResult) {
  const RunResult r =
      plan(base_scenario(), flat_csv, "--planner tcerrt --time 100 --checkpoints 1e-9,1000");
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = json::parse(read_text(dir_ / "r.json"));
  ASSERT_EQ(j.at("checkpoints").size(), 2u);
  EXPECT_EQ(j.at("checkpoints")[1].at("at"), 1000.0);
  EXPECT_EQ(j.at("checkpoints")[1].at("iterations"), 200);  // not reached: the final state
  EXPECT_EQ(j.at("planner"), "tcerrt");
}

// ---- help, version, gen ----

TEST_F(CliErrors, HelpExitsZero) {
  for (const char* args : {"--help", "plan --help", "gen --help"}) {
    SCOPED_TRACE(args);
    const RunResult r = run(args);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << r.output;
  }
}

TEST_F(CliErrors, VersionExitsZeroAndPrintsVersion) {
  const RunResult r = run("--version");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(carrt \d+\.\d+\.\d+)"))) << r.output;
}

TEST_F(CliErrors, GenWritesALoadableScenario) {
  const RunResult g = run("gen --seed 5 --name g --out-dir " + quoted(dir_.string()));
  ASSERT_EQ(g.code, 0) << g.output;
  ASSERT_TRUE(fs::exists(dir_ / "g.json"));
  ASSERT_TRUE(fs::exists(dir_ / "g-cost.csv"));
  const RunResult p = run("plan " + quoted((dir_ / "g.json").string()) +
                          " --iterations 300 --out " + quoted((dir_ / "r.json").string()));
  ASSERT_EQ(p.code, 0) << p.output;
  const json j = json::parse(read_text(dir_ / "r.json"));
  EXPECT_EQ(j.at("scenario"), "g");
  EXPECT_EQ(j.at("max_iterations"), 300);
}

TEST_F(CliErrors, GpMapTooFineAlongOneAxis) {
  // Few cells in total, but 1e6 points along x: must be refused, not allocated.
  expect_scenario_error(
      [](json& s) {
        s["cost"]["map"] = {{"type", "gp"},
                            {"seed", 1},
                            {"resolution", 0.001},
                            {"bounds", {{0.0, 1000.0}, {0.0, 0.001}}}};
      },
      {"'cost.map.resolution'", "too fine"});
}

TEST_F(CliErrors, GpMapWithTinyLengthScalePlans) {
  json s = base_scenario();
  s["cost"]["map"] = {{"type", "gp"}, {"seed", 1}, {"resolution", 1.0}, {"length_scale", 1e-200}};
  const RunResult r = plan(s, nullptr);
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST_F(CliErrors, GenWithTinyLengthScaleWritesALoadableScenario) {
  const RunResult r =
      run("gen --seed 2 --name t --half-size 3 --resolution 0.5 --length-scale 1e-200 --out-dir " +
          quoted(dir_.string()));
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST_F(CliErrors, GenRejectsBadOptions) {
  // Start and goal could never be placed (this used to loop forever).
  expect_error(run("gen --seed 5 --name g --half-size 1.2 --out-dir " + quoted(dir_.string())),
               {"--half-size"});
  expect_error(run("gen --seed 5 --name g --half-size 0 --out-dir " + quoted(dir_.string())),
               {"--half-size"});
  // 2e6 grid points per axis (this used to end in std::bad_alloc).
  expect_error(run("gen --seed 5 --name g --half-size 1e5 --out-dir " + quoted(dir_.string())),
               {"--resolution", "too fine"});
  expect_error(run("gen --seed 5 --name g --type rough --out-dir " + quoted(dir_.string())),
               {"--type"});
  expect_error(run("gen --seed 5 --name g --resolution 0 --out-dir " + quoted(dir_.string())),
               {"--resolution"});
  expect_error(run("gen --seed 5 --name g --obstacles -1 --out-dir " + quoted(dir_.string())),
               {"--obstacles"});
  expect_error(run("gen --seed 5 --name g --half-size inf --out-dir " + quoted(dir_.string())),
               {"--half-size"});
  expect_error(run("gen --seed 5 --name g --length-scale inf --out-dir " + quoted(dir_.string())),
               {"--length-scale"});
  expect_error(run("gen --seed 5 --name g --type mechanical_work --height 0 --out-dir " +
                   quoted(dir_.string())),
               {"--height"});
  expect_error(run("gen --seed -1 --name g --out-dir " + quoted(dir_.string())),
               {"--seed", "non-negative integer"});
}

// Found by trying options by hand (2026-12-21): each of these ended in
// "internal error" (exit code 1), wrote outside --out-dir, or ran forever.
TEST_F(CliErrors, GenNameIsAFileNameInsideOutDir) {
  for (const char* name : {"../escape", "sub/g", ".", ".."})
    expect_error(run(std::string("gen --seed 5 --name ") + quoted(name) + " --out-dir " +
                     quoted((dir_ / "out").string())),
                 {"--name", "file name"});
  EXPECT_FALSE(fs::exists(dir_ / "escape.json"));
  EXPECT_FALSE(fs::exists(dir_ / "escape-cost.csv"));
}
TEST_F(CliErrors, GenOutDirThatIsAFile) {
  write_text(dir_ / "file", "x");
  expect_error(run("gen --seed 5 --name g --out-dir " + quoted((dir_ / "file").string())),
               {"cannot create directories", "file"});
}
TEST_F(CliErrors, BenchEmptyScenarioPathOrOutUnderAFile) {
  expect_error(run("bench --scenarios '' --planners rrt --seeds 1 --deadlines 0.01 --no-progress "
                   "--out " +
                   quoted((dir_ / "b").string())),
               {"--scenarios", "empty"});
  // A directory given where the bench writes a file: a filesystem error, exit code 2.
  write_text(dir_ / "plain", "x");
  expect_error(run("bench --scenarios " + quoted(std::string(CARRT_SCENARIO_DIR) + "/p1o-s2.json") +
                   " --planners rrt --seeds 1 --deadlines 0.01 --no-progress --out " +
                   quoted((dir_ / "plain" / "b").string())),
               {"plain"});
}
TEST_F(CliErrors, BenchSeedsZero) {
  // 0 used to mean "the suite's seeds" without a word.
  expect_error(run("bench --scenarios " + quoted(std::string(CARRT_SCENARIO_DIR) + "/p1o-s2.json") +
                   " --planners rrt --seeds 0 --deadlines 0.01 --no-progress --out " +
                   quoted((dir_ / "b").string())),
               {"--seeds"});
}
TEST_F(CliErrors, NegativeOrEmptyUnsignedOptions) {
  // CLI11 turned "-1" into 2^64 - 1 (seed 18446744073709551615, no iteration limit).
  expect_error(plan(base_scenario(), flat_csv, "--seed -1"), {"--seed", "non-negative integer"});
  expect_error(plan(base_scenario(), flat_csv, "--seed ''"), {"--seed", "empty"});
  expect_error(plan(base_scenario(), flat_csv, "--max-vertices -1"), {"--max-vertices"});
  expect_error(plan(base_scenario(), flat_csv, "--profile-every -1"), {"--profile-every"});
  expect_error(run("plan " + quoted((dir_ / "s.json").string()) + " --time 0.2 --iterations -1"),
               {"--iterations", "non-negative integer"});
  // The largest seed is still a seed.
  EXPECT_EQ(plan(base_scenario(), flat_csv, "--seed 18446744073709551615").code, 0);
}
TEST_F(CliErrors, TinyRangeForCarrtIsAnError) {
  // Fragment made ~10^9 points at once: the 0.2 s solve ran until killed.
  expect_error(plan(base_scenario(), flat_csv, "--range 1e-8"), {"'range'", "diagonal"});
  expect_error(plan(base_scenario(), flat_csv, "--planner carrt-m --range 1e-10"), {"'range'"});
  // RRT* has no Fragment: a tiny step is slow progress, not an error.
  EXPECT_EQ(plan(base_scenario(), flat_csv, "--planner rrtstar --range 1e-10").code, 0);
}
TEST_F(CliErrors, UnicycleRolloutsTooLongForTheMap) {
  // A 10^7 m map at 2 m/s and dt = 0.01 s: one CARRT*(M) rollout ran ~10^9 steps
  // with no deadline check inside (a 10^12 m map never returned).
  json s = base_scenario();
  s["space"]["bounds"] = {{0.0, 1e7}, {0.0, 1e7}};
  s["start"] = {1e6, 1e6};
  s["goal"] = {{"center", {9e6, 9e6}}, {"radius", 1e5}};
  s["cost"]["map"] = {{"file", "cost.csv"}, {"bounds", {{0.0, 1e7}, {0.0, 1e7}}}};
  expect_error(plan(s, flat_csv, "--planner carrt-m --range 1e5 --ce-threshold 6e5"),
               {"carrt-m", "robot.dt"});
  EXPECT_EQ(plan(s, flat_csv, "--planner carrt-w --range 1e5 --ce-threshold 6e5").code, 0);
  s["robot"]["dt"] = 1000.0;  // coarse steps make it plannable
  EXPECT_EQ(plan(s, flat_csv, "--planner carrt-m --range 1e5 --ce-threshold 6e5").code, 0);
}
TEST_F(CliErrors, MapCellsTooSmallForTheSpace) {
  // Map bounds of 1e-9 in the 10 m space: carrt-w's exact polyline costs walked
  // ~10^10 clamped cells and never returned.
  expect_scenario_error(
      [](json& s) {
        s["cost"]["map"]["bounds"] = {{0.0, 1e-9}, {0.0, 1e-9}};
      },
      {"'cost.map'", "cells too small"});
  // 10^4 cells across is fine.
  json s = base_scenario();
  s["cost"]["map"]["bounds"] = {{0.0, 2e-3}, {0.0, 2e-3}};
  EXPECT_EQ(plan(s).code, 0);
}
TEST_F(CliErrors, LengthsThatSquareToZeroAreErrors) {
  // A 1e-200 m space: squared distances underflowed to 0, so the start was "in"
  // the goal and the planner reported an empty path as solved.
  expect_scenario_error(
      [](json& s) {
        s["space"]["bounds"] = {{0.0, 1e-200}, {0.0, 1e-200}};
        s["cost"]["map"]["bounds"] = {{0.0, 1e-200}, {0.0, 1e-200}};
        s["start"] = {1e-201, 1e-201};
        s["goal"] = {{"center", {9e-201, 9e-201}}, {"radius", 5e-202}};
      },
      {"'space.bounds'", "1e-100"});
  expect_scenario_error([](json& s) { s["goal"]["radius"] = 1e-101; }, {"'goal.radius'", "1e-100"});
  // A space of 1e-50 m (a unit choice, however odd) still plans.
  json s = base_scenario();
  s["space"]["bounds"] = {{0.0, 1e-50}, {0.0, 1e-50}};
  s["cost"]["map"]["bounds"] = {{0.0, 1e-50}, {0.0, 1e-50}};
  s["start"] = {1e-51, 1e-51};
  s["goal"] = {{"center", {9e-51, 9e-51}}, {"radius", 5e-52}};
  EXPECT_EQ(plan(s).code, 0);
}
TEST_F(CliErrors, HugeCeSizesAreErrors) {
  // Each of these ran until killed or ended in std::bad_alloc.
  expect_error(plan(base_scenario(), flat_csv, "--ce-samples 100000000"), {"'ce_samples'"});
  expect_error(plan(base_scenario(), flat_csv, "--ce-samples 4294967295"), {"'ce_samples'"});
  expect_error(plan(base_scenario(), flat_csv, "--ce-primitives 4294967295"), {"'ce_primitives'"});
  expect_error(plan(base_scenario(), flat_csv, "--ce-samples 2000 --ce-primitives 1000"),
               {"'ce_samples'", "'ce_primitives'"});
  expect_error(plan(base_scenario(), flat_csv, "--planner scerrt --scerrt-components 4294967295"),
               {"'scerrt_components'"});
  expect_error(plan(base_scenario(), flat_csv, "--planner tcerrt --tcerrt-waypoints 4294967295"),
               {"'tcerrt_waypoints'"});
}
TEST_F(CliErrors, WriteErrorsAreReported) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // The result went nowhere and the CLI said "result: /dev/full", exit code 0.
  ASSERT_EQ(plan(base_scenario()).code, 0);  // writes s.json and cost.csv
  expect_error(run("plan " + quoted((dir_ / "s.json").string()) +
                   " --time 0.2 --iterations 50 --out /dev/full"),
               {"--out", "/dev/full"});
  expect_error(run("plan " + quoted((dir_ / "s.json").string()) +
                   " --time 0.2 --iterations 50 --trace /dev/full"),
               {"--trace", "/dev/full"});
  expect_error(run("reference " + quoted(std::string(CARRT_SCENARIO_DIR) + "/p1o-s2.json") +
                   " --out /dev/full"),
               {"--out", "/dev/full"});
}
TEST_F(CliErrors, RenderTitleTooLong) {
  write_text(dir_ / "r.json", "{}");
  expect_error(run("render " + quoted(std::string(CARRT_SCENARIO_DIR) + "/p1o-s2.json") + " " +
                   quoted((dir_ / "r.json").string()) + " --out " +
                   quoted((dir_ / "x.png").string()) + " --title " + std::string(501, 'x')),
               {"--title", "500"});
}

}  // namespace

// ---- unknown (e.g. misspelt) fields are errors, not silent defaults ----

TEST_F(CliErrors, MisspeltCostFieldIsRejected) {
  expect_scenario_error([](json& s) { s["cost"]["epsilion"] = 0.5; },
                        {"'cost.epsilion'", "unknown field"});
}
TEST_F(CliErrors, UnknownTopLevelFieldIsRejected) {
  expect_scenario_error([](json& s) { s["obstacle"] = json::array(); },
                        {"'obstacle'", "unknown field"});
}
TEST_F(CliErrors, UnknownObstacleFieldIsRejected) {
  expect_scenario_error(
      [](json& s) {
        s["obstacles"] = json::array(
            {json{{"type", "circle"}, {"center", {5.0, 5.0}}, {"radius", 1.0}, {"radious", 2.0}}});
      },
      {"'obstacles[0].radious'", "unknown field"});
}
TEST_F(CliErrors, UnknownMapFieldIsRejected) {
  expect_scenario_error([](json& s) { s["cost"]["map"]["fiel"] = "x.csv"; },
                        {"'cost.map.fiel'", "unknown field"});
}

// ---- carrt reference ----

TEST_F(CliErrors, ReferenceWritesAResultThatBeatsOrMatchesPlanning) {
  const std::string scenario = quoted(std::string(CARRT_SCENARIO_DIR) + "/p1o-s2.json");
  const RunResult r =
      run("reference " + scenario + " --out " + quoted((dir_ / "ref.json").string()));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("c_ref"), std::string::npos);
  const json ref = json::parse(read_text(dir_ / "ref.json"));
  ASSERT_TRUE(ref.at("solved").get<bool>());
  const RunResult p = run("plan " + scenario + " --planner rrtstar --iterations 3000 --out " +
                          quoted((dir_ / "r.json").string()));
  ASSERT_EQ(p.code, 0) << p.output;
  const json plan = json::parse(read_text(dir_ / "r.json"));
  // c_ref is near-optimal: a short planning run does not beat it.
  EXPECT_LE(ref.at("cost").get<double>(), plan.at("cost").get<double>());
  EXPECT_GT(ref.at("path").size(), 1u);
}

TEST_F(CliErrors, ReferenceRejectsBadSettings) {
  const std::string scenario = quoted(std::string(CARRT_SCENARIO_DIR) + "/p1o-s2.json");
  expect_error(run("reference " + scenario + " --neighbourhood 7"), {"neighbourhood"});
  expect_error(run("reference " + scenario + " --spacing -1"), {"spacing"});
  expect_error(run("reference " + scenario + " --threads 100000"), {"'threads'", "<= 1024"});
  // A lattice of one node: the refinement overflowed near the largest double (a hang).
  expect_error(run("reference " + scenario + " --spacing 1e308"), {"spacing", "at least 3"});
  expect_error(run("reference " + scenario + " --spacing 100"), {"spacing", "at least 3"});
  expect_error(run("reference " + quoted(std::string(CARRT_SCENARIO_DIR) + "/p3-toy-1arm.json")),
               {"arm scenario", "2-D plane scenarios only"});
  expect_error(run("reference " + quoted((dir_ / "missing.json").string())), {"cannot be read"});
}

// ---- fuzzer findings (tests/fuzz, docs/hardening.md) ----

// nlohmann-json throws out_of_range (not parse_error) for a number beyond a double:
// this ended as "internal error", exit code 1.
TEST_F(CliErrors, NumberOverflowingADoubleIsAnInputError) {
  write_text(dir_ / "cost.csv", flat_csv);
  std::string text = base_scenario().dump();
  text.replace(text.find("[1.0,1.0]"), 9, "[1e99999,1.0]");
  write_text(dir_ / "s.json", text);
  expect_error(plan_file(dir_ / "s.json"), {"s.json", "malformed JSON", "number overflow"});
}
