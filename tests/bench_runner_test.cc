// The benchmark runner (tools/bench_runner.hpp): suite parsing and its errors,
// job order, determinism across worker counts and completion orders, journal
// and resume, and the summary statistics on hand-made rows.
#include "bench_runner.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "test_support.hpp"

namespace {

using carrt::test::read_text;

namespace fs = std::filesystem;
using carrt::bench::JobKey;
using carrt::bench::JobOutput;
using carrt::bench::kInf;
using nlohmann::json;

std::size_t count_lines(const fs::path& f) {
  const std::string t = read_text(f);
  return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
}

json tiny_suite() {
  return json{{"name", "tiny"},
              {"scenarios", {std::string(CARRT_SCENARIO_DIR) + "/shared/p1o-s2.json"}},
              {"planners", {"rrt", "rrtstar"}},
              {"seeds", 2},
              {"deadlines", {0.05, 0.1}}};
}

// A deterministic stand-in for a planner: rows derived from the key only, with a
// sleep that makes jobs finish out of key order on several workers.
JobOutput fake_job(const carrt::bench::PreparedScenario& s, const carrt::bench::Suite& suite,
                   const JobKey& key) {
  const double base =
      10.0 + static_cast<double>(key.seed % 7) + (key.planner == "fake-a" ? 0.5 : 0.0);
  std::this_thread::sleep_for(
      std::chrono::milliseconds(static_cast<int>(30 - 3 * (key.seed % 10))));
  JobOutput o;
  o.key = key;
  for (std::size_t i = 0; i < suite.deadlines.size(); ++i) {
    const bool solved = i > 0 || key.seed % 3 != 0;
    o.rows.push_back({suite.deadlines[i], suite.deadlines[i], solved,
                      solved ? base / (1.0 + static_cast<double>(i)) : kInf, 100 * (i + 1),
                      50 * (i + 1), 60 * (i + 1), i, i});
  }
  o.trace = {{0.01 * static_cast<double>(key.seed), 1, base * 2}, {0.2, 50, base}};
  o.solved = true;
  o.cost = base;
  o.path_valid = true;
  o.path_length = 1.5;
  o.iterations = 200;
  o.vertices_te = 120;
  o.time_s = 0.25;
  o.settings = {{"planner", key.planner}, {"scenario", s.name}};
  return o;
}

std::vector<carrt::bench::Backend> fake_backends() { return {{{"fake-a", "fake-b"}, &fake_job}}; }

carrt::bench::Suite fake_suite() {
  json j = tiny_suite();
  j["scenarios"] = {
      {{"file", std::string(CARRT_SCENARIO_DIR) + "/shared/p1o-s2.json"}, {"c_ref", 10.6}},
      {{"file", std::string(CARRT_SCENARIO_DIR) + "/shared/p1-s1.json"}, {"c_ref", 10.5}}};
  j["planners"] = {"fake-b", "fake-a"};
  j["seeds"] = {12, 3, 1, 9, 10, 2};
  j["deadlines"] = {0.1, 1.0, 10.0};
  return carrt::bench::parse_suite(j, ".");
}

// Every output file, by name (the OMPL logs under ompl/).
std::map<std::string, std::string> outputs(const fs::path& dir, bool drop_start_line = false) {
  std::map<std::string, std::string> m;
  for (const char* f : {"rows.csv", "rows.json", "traces.csv", "summary.csv", "summary.md"})
    m[f] = read_text(dir / f);
  for (const auto& e : fs::directory_iterator(dir / "ompl")) {
    std::string t = read_text(e.path());
    if (drop_start_line) {  // the start time of a separate sweep differs
      const auto p = t.find("Starting at ");
      if (p != std::string::npos) t.erase(p, t.find('\n', p) - p);
    }
    m["ompl/" + e.path().filename().string()] = t;
  }
  return m;
}

std::string expect_input_error(const json& j) {
  try {
    carrt::bench::parse_suite(j, ".");
  } catch (const carrt::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << j.dump();
  return "";
}

TEST(BenchSuite, ParsesFieldsAndOverrides) {
  json j = tiny_suite();
  j["seeds"] = {5, 3};
  j["threads_per_job"] = 2;
  j["max_iterations"] = 100;
  j["settings"] = {{"*", {{"range", 2.0}, {"goal_bias", 0.1}}}, {"rrtstar", {{"range", 3.0}}}};
  const auto s = carrt::bench::parse_suite(j, "/base");
  EXPECT_EQ(s.name, "tiny");
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{3, 5}));
  EXPECT_EQ(s.deadlines, (std::vector<double>{0.05, 0.1}));
  EXPECT_EQ(s.threads_per_job, 2u);
  const auto rrt = carrt::bench::planner_settings(s, "rrt");
  const auto star = carrt::bench::planner_settings(s, "rrtstar");
  EXPECT_EQ(rrt.range, 2.0);
  EXPECT_EQ(star.range, 3.0);  // the planner's block wins over "*"
  EXPECT_EQ(star.goal_bias, 0.1);
  EXPECT_EQ(star.time_limit_s, 0.1);  // the largest deadline is the budget
  EXPECT_EQ(star.checkpoints_s, s.deadlines);
  EXPECT_EQ(star.max_iterations, 100u);
  EXPECT_EQ(star.threads, 2u);
  // Round trip: the journal header stores to_json() and a resume compares it.
  EXPECT_EQ(carrt::bench::parse_suite(s.to_json(), "/other").to_json(), s.to_json());
  // A count of seeds means 1..N; relative scenario files resolve against the base.
  j["seeds"] = 3;
  j["scenarios"] = {"a/b.json"};
  const auto t = carrt::bench::parse_suite(j, "/base");
  EXPECT_EQ(t.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(t.scenarios[0].file, fs::path("/base/a/b.json"));
}

TEST(BenchSuite, BadSuitesNameTheField) {
  struct Case {
    const char* field;
    json patch;  // merged into tiny_suite(); null values remove the field
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"scenarios", {{"scenarios", nullptr}}, "'scenarios': missing"},
      {"scenarios", {{"scenarios", json::array()}}, "'scenarios': must be a non-empty array"},
      {"scenarios[0]", {{"scenarios", {42}}}, "'scenarios[0]': must be a file name"},
      {"c_ref",
       {{"scenarios", {{{"file", "x.json"}, {"c_ref", -1}}}}},
       "'scenarios[0].c_ref': must be > 0"},
      {"planners", {{"planners", "rrt"}}, "'planners': must be a non-empty array"},
      {"planners[1]", {{"planners", {"rrt", "rrt"}}}, "'planners[1]': duplicate planner"},
      {"seeds", {{"seeds", 0}}, "'seeds': a count must be in [1, 100000]"},
      {"seeds[1]", {{"seeds", {1, -2}}}, "'seeds[1]': must be a non-negative integer"},
      {"seeds[1]", {{"seeds", {1, 1}}}, "'seeds[1]': duplicate seed"},
      {"deadlines[1]",
       {{"deadlines", {0.5, 0.5}}},
       "'deadlines[1]': deadlines must be strictly increasing"},
      {"deadlines[0]", {{"deadlines", {0.0}}}, "'deadlines[0]': must be > 0 seconds"},
      {"deadlines[0]", {{"deadlines", {"1"}}}, "'deadlines[0]': must be a number"},
      {"unknown", {{"deadline", {1.0}}}, "'deadline': unknown field"},
      {"threads", {{"threads_per_job", 1.5}}, "'threads_per_job': must be a non-negative integer"},
      {"settings",
       {{"settings", {{"rrt", {{"rnage", 1.0}}}}}},
       "'settings.rrt.rnage': unknown planner setting"},
      {"settings",
       {{"settings", {{"*", {{"seed", 3}}}}}},
       "'settings.*.seed': is set by the suite's 'seeds'"},
      {"settings",
       {{"settings", {{"carrt-w", {{"range", 1.0}}}}}},
       "'settings.carrt-w': not a planner of the suite"},
      {"settings",
       {{"settings", {{"rrt", {{"range", -1.0}}}}}},
       "'settings.rrt': planner setting 'range' must be > 0"},
      {"settings", {{"settings", {1, 2}}}, "'settings': must be an object"},
      {"name", {{"name", ""}}, "'name': must be a non-empty string"},
      {"name", {{"name", 7}}, "'name': must be a non-empty string"},
      {"seeds", {{"seeds", "20"}}, "'seeds': must be a count (1..N) or a non-empty array"},
      {"seeds", {{"seeds", json::array()}}, "'seeds': must be a count (1..N) or a non-empty"},
      {"deadlines", {{"deadlines", 1.0}}, "'deadlines': must be a non-empty array of seconds"},
      {"deadlines", {{"deadlines", nullptr}}, "'deadlines': missing"},
  };
  for (const auto& c : cases) {
    json j = tiny_suite();
    j.merge_patch(c.patch);
    const std::string msg = expect_input_error(j);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.field << ": " << msg;
    EXPECT_EQ(msg.rfind("suite field '", 0), 0u) << msg;
  }
}

// A range above the default eta binds only the planners that read eta: the
// suite's "*" block with range 8 is fine for RRT, RRT* and a backend's label, and
// an error naming the CARRT* planner's block otherwise.
TEST(BenchSuite, LongRangeIsAnErrorForCarrtOnly) {
  json j = tiny_suite();
  j["planners"] = {"rrt", "rrtstar", "scerrt", "ompl-rrtstar"};
  j["settings"] = {{"*", {{"range", 8.0}}}};
  const auto suite = carrt::bench::parse_suite(j, ".");
  EXPECT_EQ(carrt::bench::planner_settings(suite, "rrtstar").range, 8.0);
  EXPECT_EQ(carrt::bench::planner_settings(suite, "ompl-rrtstar").range, 8.0);
  j["planners"] = {"rrtstar", "carrt-w+polish"};
  const std::string msg = expect_input_error(j);
  EXPECT_NE(msg.find("'settings.carrt-w+polish': planner setting 'ce_threshold'"),
            std::string::npos)
      << msg;
  j["settings"]["carrt-w+polish"] = {{"ce_threshold", 9.0}};
  EXPECT_EQ(carrt::bench::planner_settings(carrt::bench::parse_suite(j, "."), "carrt-w+polish")
                .ce_threshold,
            9.0);
}

// Scenario names key the jobs and name the output files: two scenarios of the
// same name (the same file twice, or two files that say the same "name") are an
// input error before any job runs.
TEST(BenchSuite, TwoScenariosOfOneNameAreRejected) {
  json j = tiny_suite();
  j["scenarios"].push_back(j["scenarios"][0]);
  const auto suite = carrt::bench::parse_suite(j, ".");
  try {
    carrt::bench::prepare_scenarios(suite);
    ADD_FAILURE() << "two scenarios named p1o-s2 accepted";
  } catch (const carrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'scenarios[1]': a second scenario named 'p1o-s2'"),
              std::string::npos)
        << e.what();
  }
}

// --full is the paper's protocol on the shared set: every one of its scenario files
// loads, under a distinct name, and the suite survives the journal's round trip.
TEST(BenchSuite, FullPresetIsThePapersProtocolOnTheSharedSet) {
  const auto full = carrt::bench::full_suite(CARRT_SCENARIO_DIR);
  EXPECT_EQ(full.scenarios.size(), 15u);
  EXPECT_EQ(full.planners.size(), 6u);
  EXPECT_EQ(full.seeds.size(), 20u);
  EXPECT_EQ(full.deadlines.front(), 0.01);
  EXPECT_EQ(full.deadlines.back(), 10.0);
  EXPECT_EQ(carrt::bench::prepare_scenarios(full).size(), 15u);
  EXPECT_EQ(carrt::bench::parse_suite(full.to_json(), "/x").to_json(), full.to_json());
}

TEST(BenchSuite, UnknownPlannerIsRejectedBeforeAnyJob) {
  json j = tiny_suite();
  j["planners"] = {"rrt", "ompl-rrtstar"};
  const auto s = carrt::bench::parse_suite(j, ".");
  carrt::bench::RunOptions ro;
  ro.out_dir = fs::temp_directory_path() / ("carrt_bench_unknown_" + std::to_string(::getpid()));
  ro.progress = false;
  try {
    carrt::bench::run_suite(s, ro, {});
    ADD_FAILURE() << "accepted an unknown planner";
  } catch (const carrt::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'planners[1]': unknown planner 'ompl-rrtstar'"), std::string::npos) << m;
    EXPECT_NE(m.find("carrt_ompl"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(ro.out_dir / "journal.jsonl"));
  fs::remove_all(ro.out_dir);
}

TEST(BenchSuite, ShippedSuitesLoadWithTheirScenarios) {
  // bench/suites/*.json: the suite files of docs/results.md and docs/benchmarks.md.
  // OMPL planner names are claimed by a stand-in backend (carrt_ompl serves them).
  const std::vector<carrt::bench::Backend> ompl = {
      {{"ompl-rrtstar", "ompl-informed-rrtstar", "ompl-bitstar", "ompl-trrt"}, &fake_job}};
  std::size_t n = 0;
  for (const auto& e :
       fs::directory_iterator(fs::path(CARRT_SCENARIO_DIR) / ".." / "bench" / "suites")) {
    if (e.path().extension() != ".json") continue;
    SCOPED_TRACE(e.path().string());
    const auto suite = carrt::bench::load_suite(e.path());
    const auto prepared = carrt::bench::prepare_suite(suite, ompl);
    EXPECT_EQ(prepared.scenarios.size(), suite.scenarios.size());
    ++n;
  }
  EXPECT_GE(n, 5u);
}

TEST(BenchJobs, KeyOrderIsScenarioPlannerNumericSeed) {
  json j = tiny_suite();
  j["planners"] = {"rrtstar", "carrt-w", "rrt"};
  j["seeds"] = {10, 9, 1};
  const auto s = carrt::bench::parse_suite(j, ".");
  const auto keys = carrt::bench::suite_jobs(s, {"zeta", "alpha"});
  ASSERT_EQ(keys.size(), 18u);
  EXPECT_EQ(keys.front(), (JobKey{"alpha", "carrt-w", 1}));
  EXPECT_EQ(keys[1], (JobKey{"alpha", "carrt-w", 9}));
  EXPECT_EQ(keys[2], (JobKey{"alpha", "carrt-w", 10}));  // numeric, not "10" < "9"
  EXPECT_EQ(keys[3], (JobKey{"alpha", "rrt", 1}));
  EXPECT_EQ(keys.back(), (JobKey{"zeta", "rrtstar", 10}));
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
}

class BenchRun : public carrt::test::TempDirTest {
 protected:
  carrt::bench::RunOptions options(const std::string& sub, unsigned jobs) {
    carrt::bench::RunOptions o;
    o.out_dir = dir_ / sub;
    o.jobs = jobs;
    o.progress = false;
    return o;
  }
};

TEST_F(BenchRun, OutputsDoNotDependOnWorkersOrCompletionOrder) {
  const auto suite = fake_suite();
  const auto r1 = carrt::bench::run_suite(suite, options("one", 1), fake_backends());
  ASSERT_TRUE(r1.complete);
  EXPECT_EQ(r1.ran, 2u * 2u * 6u);
  // Four workers finish the sleeping jobs in another order; the journal shows it.
  const auto r4 = carrt::bench::run_suite(suite, options("four", 4), fake_backends());
  ASSERT_TRUE(r4.complete);
  const auto a = outputs(dir_ / "one", true), b = outputs(dir_ / "four", true);
  ASSERT_EQ(a.size(), 7u);  // five files and one OMPL log per scenario
  for (const auto& [name, text] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_EQ(text, b.at(name)) << name;
  }
  std::vector<JobKey> order;
  for (const auto& jo : carrt::bench::read_journal(dir_ / "four" / "journal.jsonl").jobs)
    order.push_back(jo.key);
  EXPECT_FALSE(std::is_sorted(order.begin(), order.end()))
      << "the sleeps should have shuffled the completion order";
  // The rows hold one line per (job, deadline), sorted by key then deadline.
  EXPECT_EQ(count_lines(dir_ / "one" / "rows.csv"), 1u + 24u * 3u);
  const std::string csv = a.at("rows.csv");
  EXPECT_LT(csv.find("p1-s1,fake-a,1,0.1,"), csv.find("p1-s1,fake-a,2,0.1,"));
  EXPECT_LT(csv.find("p1-s1,fake-a,9,"), csv.find("p1-s1,fake-a,10,"));
  EXPECT_LT(csv.find("p1-s1,fake-b,12,"), csv.find("p1o-s2,fake-a,1,"));
}

TEST_F(BenchRun, ResumeRunsOnlyTheMissingJobs) {
  const auto suite = fake_suite();
  const auto full = carrt::bench::run_suite(suite, options("full", 2), fake_backends());
  ASSERT_TRUE(full.complete);
  auto o = options("cut", 2);
  o.stop_after = 5;
  const auto first = carrt::bench::run_suite(suite, o, fake_backends());
  EXPECT_FALSE(first.complete);
  EXPECT_EQ(first.ran, 5u);
  EXPECT_FALSE(fs::exists(o.out_dir / "rows.csv"));
  EXPECT_EQ(count_lines(o.out_dir / "journal.jsonl"), 1u + 5u);
  // Without --resume an existing journal is an error, not overwritten.
  o.stop_after = 0;
  EXPECT_THROW(carrt::bench::run_suite(suite, o, fake_backends()), carrt::InputError);
  // A job killed while writing leaves a torn last line: resume cuts it and reruns the job.
  {
    std::ofstream torn(o.out_dir / "journal.jsonl", std::ios::app | std::ios::binary);
    torn << R"({"key": {"scenario": "p1-s1", "planner": "fake-a", "se)";
  }
  o.resume = true;
  const auto second = carrt::bench::run_suite(suite, o, fake_backends());
  ASSERT_TRUE(second.complete);
  EXPECT_EQ(second.skipped, 5u);
  EXPECT_EQ(second.ran, 24u - 5u);
  const auto jobs = carrt::bench::read_journal(o.out_dir / "journal.jsonl");
  EXPECT_EQ(jobs.jobs.size(), 24u);
  EXPECT_EQ(count_lines(o.out_dir / "journal.jsonl"), 1u + 24u);  // no duplicate, no torn line left
  const auto a = outputs(dir_ / "full", true), b = outputs(o.out_dir, true);
  for (const auto& [name, text] : a) EXPECT_EQ(text, b.at(name)) << name;
  // A resume of a complete sweep runs nothing and rewrites the same files.
  const auto before = outputs(o.out_dir);
  fs::remove(o.out_dir / "rows.csv");
  const auto third = carrt::bench::run_suite(suite, o, fake_backends());
  EXPECT_EQ(third.ran, 0u);
  EXPECT_EQ(outputs(o.out_dir), before);
  // Resuming with another suite is refused.
  auto other = suite;
  other.deadlines = {0.1, 2.0};
  EXPECT_THROW(carrt::bench::run_suite(other, o, fake_backends()), carrt::InputError);
}

TEST_F(BenchRun, RealPlannersIterationBoundedAgreeAcrossWorkers) {
  // Iteration-bounded solves are reproducible; only the wall-clock columns vary.
  json j = tiny_suite();
  j["planners"] = {"rrtstar", "carrt-w"};
  j["deadlines"] = {1000.0, 2000.0};  // never reached: every checkpoint holds the final state
  j["max_iterations"] = 400;
  const auto suite = carrt::bench::parse_suite(j, ".");
  ASSERT_TRUE(carrt::bench::run_suite(suite, options("one", 1), {}).complete);
  ASSERT_TRUE(carrt::bench::run_suite(suite, options("two", 2), {}).complete);
  auto strip_times = [](const std::string& csv) {  // drop the "time" column (the 5th)
    std::istringstream in(csv);
    std::string line, out;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ls(line);
      std::string c;
      while (std::getline(ls, c, ',')) cells.push_back(c);
      cells.erase(cells.begin() + 4);
      for (const auto& x : cells) out += x + ",";
      out += "\n";
    }
    return out;
  };
  const std::string a = read_text(dir_ / "one" / "rows.csv"),
                    b = read_text(dir_ / "two" / "rows.csv");
  EXPECT_EQ(strip_times(a), strip_times(b));
  EXPECT_EQ(count_lines(dir_ / "one" / "rows.csv"), 1u + 2u * 2u * 2u);
  const auto journal = carrt::bench::read_journal(dir_ / "one" / "journal.jsonl");
  for (const auto& jo : journal.jobs) {
    EXPECT_EQ(jo.iterations, 400u) << jo.key.str();
    EXPECT_TRUE(jo.solved) << jo.key.str();
    EXPECT_TRUE(jo.path_valid) << jo.key.str();
    EXPECT_EQ(jo.rows.back().cost, jo.cost) << jo.key.str();
    ASSERT_FALSE(jo.trace.empty());
    EXPECT_EQ(jo.trace.back().cost, jo.cost) << jo.key.str();
  }
  // c_ref was computed once with the reference solver and cached.
  const json cache = json::parse(read_text(dir_ / "one" / "c_ref.json"));
  EXPECT_EQ(cache["p1o-s2"]["source"], "reference");
  EXPECT_GT(cache["p1o-s2"]["c_ref"].get<double>(), 10.0);
}

TEST_F(BenchRun, PolishLabelsRunOneSolvePerDeadline) {
  json j = tiny_suite();
  j["planners"] = {"rrtstar", "rrtstar+polish"};
  j["seeds"] = 1;
  j["deadlines"] = {1000.0, 2000.0};  // never reached: the iteration limit ends growth
  j["max_iterations"] = 300;
  j["settings"] = {{"rrtstar+polish", {{"polish_rounds", 2}}}};
  const auto suite = carrt::bench::parse_suite(j, ".");
  EXPECT_EQ(carrt::bench::planner_settings(suite, "rrtstar+polish").polish,
            carrt::bench::kDefaultPolishShare);
  EXPECT_EQ(carrt::bench::planner_settings(suite, "rrtstar").polish, 0.0);
  ASSERT_TRUE(carrt::bench::run_suite(suite, options("p", 1), {}).complete);
  const auto journal = carrt::bench::read_journal(dir_ / "p" / "journal.jsonl");
  ASSERT_EQ(journal.jobs.size(), 2u);
  const JobOutput& plain =
      journal.jobs[0].key.planner == "rrtstar" ? journal.jobs[0] : journal.jobs[1];
  const JobOutput& polished = &plain == &journal.jobs[0] ? journal.jobs[1] : journal.jobs[0];
  ASSERT_EQ(polished.key.planner, "rrtstar+polish");
  EXPECT_EQ(polished.settings.at("polish"), "0.2");
  ASSERT_EQ(polished.rows.size(), 2u);
  for (const auto& row : polished.rows) {
    // Each deadline's own solve: the same 300 iterations, polished below the tree's best.
    EXPECT_EQ(row.iterations, 300u);
    EXPECT_TRUE(row.solved);
    EXPECT_LT(row.cost, plain.rows.back().cost);
  }
  EXPECT_EQ(polished.rows[0].cost, polished.rows[1].cost);  // iteration-limited: reproducible
  EXPECT_TRUE(polished.path_valid);
  EXPECT_EQ(polished.cost, polished.rows.back().cost);
}

TEST(BenchSuite, PolishNeedsAPolishLabel) {
  json j = tiny_suite();
  j["settings"] = {{"rrtstar", {{"polish", 0.3}}}};
  const std::string m = expect_input_error(j);
  EXPECT_NE(m.find("settings.rrtstar.polish"), std::string::npos) << m;
  EXPECT_NE(m.find("+polish"), std::string::npos) << m;
  EXPECT_THROW(carrt::bench::parse_carrt_label("foo+polish"), carrt::InputError);
  EXPECT_THROW(carrt::bench::parse_carrt_label("+polish"), carrt::InputError);
  EXPECT_TRUE(carrt::bench::parse_carrt_label("carrt-m+polish").polish);
  EXPECT_EQ(carrt::bench::parse_carrt_label("carrt-m+polish").kind, carrt::PlannerKind::CarrtM);
  EXPECT_FALSE(carrt::bench::parse_carrt_label("carrt-m").polish);
  // A backend's polish label (carrt_ompl's) takes its share from its own block.
  json k = tiny_suite();
  k["planners"] = {"rrt", "ompl-rrtstar+polish"};
  k["settings"] = {{"ompl-rrtstar+polish", {{"polish", 0.3}}}};
  const auto suite = carrt::bench::parse_suite(k, ".");
  EXPECT_TRUE(carrt::bench::is_polish_label("ompl-rrtstar+polish"));
  EXPECT_FALSE(carrt::bench::is_polish_label("ompl-rrtstar"));
  EXPECT_EQ(carrt::bench::planner_settings(suite, "ompl-rrtstar+polish").polish, 0.3);
}

TEST_F(BenchRun, ArmScenariosRunWithAnUnknownReference) {
  // P3 (Fig. 14): joint-space scenarios run like plane ones; without a suite c_ref
  // the gap columns stay empty, with one they are filled.
  json j = tiny_suite();
  j["scenarios"] = {
      std::string(CARRT_SCENARIO_DIR) + "/p3-toy-1arm.json",
      {{"file", std::string(CARRT_SCENARIO_DIR) + "/p3-toy-2arm.json"}, {"c_ref", 5.0}}};
  j["planners"] = {"rrtstar", "carrt-w"};
  j["seeds"] = 1;
  j["deadlines"] = {1000.0, 2000.0};
  j["max_iterations"] = 300;
  j["settings"] = {{"*", {{"range", 1.0}}}, {"carrt-w", {{"ce_threshold", 3.0}}}};
  const auto suite = carrt::bench::parse_suite(j, ".");
  ASSERT_TRUE(carrt::bench::run_suite(suite, options("arm", 2), {}).complete);
  const auto journal = carrt::bench::read_journal(dir_ / "arm" / "journal.jsonl");
  ASSERT_EQ(journal.jobs.size(), 4u);
  for (const auto& jo : journal.jobs) {
    EXPECT_EQ(jo.iterations, 300u) << jo.key.str();
    ASSERT_EQ(jo.rows.size(), 2u);
    if (jo.solved) {
      EXPECT_TRUE(jo.path_valid) << jo.key.str();
      EXPECT_GT(jo.path_length, 0.0) << jo.key.str();  // radians in joint space
      EXPECT_EQ(jo.rows.back().cost, jo.cost) << jo.key.str();
    }
  }
  const json rows = json::parse(read_text(dir_ / "arm" / "rows.json"))["rows"];
  ASSERT_EQ(rows.size(), 8u);
  for (const auto& r : rows) {
    if (r["scenario"] == "p3-toy-1arm") {
      EXPECT_TRUE(r["c_ref"].is_null()) << r.dump();
      EXPECT_TRUE(r["gap"].is_null()) << r.dump();
    } else {
      EXPECT_EQ(r["c_ref"].get<double>(), 5.0) << r.dump();
      if (r["solved"].get<bool>()) {
        EXPECT_TRUE(r["gap"].is_number()) << r.dump();
      }
    }
  }
  const std::string md = read_text(dir_ / "arm" / "summary.md");
  EXPECT_NE(md.find("p3-toy-1arm (c_ref unknown"), std::string::npos);
  // Its gaps are "n/a", not "unsolved"; the scenario with a c_ref has gaps.
  const auto toy1_at = md.find("## p3-toy-1arm"), toy2_at = md.find("## p3-toy-2arm");
  ASSERT_NE(toy1_at, std::string::npos);
  ASSERT_NE(toy2_at, std::string::npos);
  const std::string toy1 = md.substr(toy1_at, toy2_at - toy1_at);
  EXPECT_EQ(toy1.find("unsolved"), std::string::npos) << toy1;
  EXPECT_NE(toy1.find("| n/a |"), std::string::npos) << toy1;
  EXPECT_NE(md.find("p3-toy-2arm (c_ref 5)"), std::string::npos) << md;
}

TEST_F(BenchRun, CliBadSuiteExitsTwoNamingTheField) {
  json j = tiny_suite();
  j["deadlines"] = {1.0, 0.5};
  {
    std::ofstream f(dir_ / "bad.json");
    f << j.dump();
  }
  const std::string cmd = std::string(CARRT_CLI_PATH) + " bench " + (dir_ / "bad.json").string() +
                          " --out " + (dir_ / "o").string() + " > " + (dir_ / "log").string() +
                          " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string log = read_text(dir_ / "log");
  EXPECT_NE(log.find("suite field 'deadlines[1]': deadlines must be strictly increasing"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("bad.json"), std::string::npos) << log;
  // A suite file that is JSON but not an object, and a bench with no scenarios at all.
  {
    std::ofstream f(dir_ / "array.json");
    f << "[1, 2]";
  }
  auto run_bench = [&](const std::string& args) {
    const int rc = std::system((std::string(CARRT_CLI_PATH) + " bench " + args + " --out " +
                                (dir_ / "o2").string() + " > " + (dir_ / "log2").string() + " 2>&1")
                                   .c_str());
    EXPECT_TRUE(WIFEXITED(rc));
    return std::make_pair(WEXITSTATUS(rc), read_text(dir_ / "log2"));
  };
  auto [rc_array, log_array] = run_bench((dir_ / "array.json").string());
  EXPECT_EQ(rc_array, 2);
  EXPECT_NE(log_array.find("suite field '(top level)': must be a JSON object"), std::string::npos)
      << log_array;
  auto [rc_none, log_none] = run_bench("--planners rrt --seeds 1");
  EXPECT_EQ(rc_none, 2);
  EXPECT_NE(log_none.find("bench: no scenarios"), std::string::npos) << log_none;
  // --stop-after ends with code 3 and --resume completes the sweep (exit 0).
  j["deadlines"] = {1000.0};
  j["max_iterations"] = 50;
  {
    std::ofstream f(dir_ / "good.json");
    f << j.dump();
  }
  const std::string base = std::string(CARRT_CLI_PATH) + " bench " + (dir_ / "good.json").string() +
                           " --no-progress --out " + (dir_ / "o").string() + " >> " +
                           (dir_ / "log").string() + " 2>&1";
  int st = std::system((base + " --stop-after 1").c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 3);
  st = std::system((base + " --resume").c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0) << read_text(dir_ / "log");
  EXPECT_EQ(count_lines(dir_ / "o" / "journal.jsonl"), 1u + 4u);
}

TEST(BenchStats, QuantilesFollowLinearInterpolation) {
  EXPECT_DOUBLE_EQ(carrt::bench::quantile({4, 1, 3, 2}, 0.25),
                   1.75);  // numpy.quantile([1,2,3,4], .25)
  EXPECT_DOUBLE_EQ(carrt::bench::quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(carrt::bench::quantile({4, 1, 3, 2}, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(carrt::bench::quantile({7}, 0.75), 7);
  EXPECT_EQ(carrt::bench::quantile({1, kInf}, 0.5), kInf);  // half unsolved: no median cost
  EXPECT_DOUBLE_EQ(carrt::bench::quantile({1, 2, kInf}, 0.5), 2);
  EXPECT_TRUE(std::isnan(carrt::bench::quantile({}, 0.5)));
}

TEST(BenchStats, SummaryOfHandMadeRows) {
  // Five runs at one deadline: costs 11, 12, 13, 14 and one unsolved; c_ref 10.
  std::vector<JobOutput> jobs;
  const double costs[] = {13, 11, kInf, 14, 12};
  for (int i = 0; i < 5; ++i) {
    JobOutput o;
    o.key = {"s", "p", static_cast<std::uint64_t>(i + 1)};
    o.rows = {{1.0, 1.0, std::isfinite(costs[i]), costs[i], 10, 5, 5, 0, 0}};
    o.solved = std::isfinite(costs[i]);
    jobs.push_back(o);
  }
  // Traces: 5 % of c_ref is 10.5, 1 % is 10.1.
  jobs[0].trace = {
      {0.2, 1, 30}, {0.4, 9, 10.4}, {0.9, 20, 10.05}};  // first 0.2, 5 % at 0.4, 1 % at 0.9
  jobs[1].trace = {{0.1, 1, 10.5}, {0.3, 5, 10.1}};     // 0.1, 0.1, 0.3
  jobs[2].trace = {};                                   // never solved
  jobs[3].trace = {{0.5, 3, 12}};                       // 0.5, never, never
  jobs[4].trace = {{0.3, 2, 11}, {0.6, 4, 10.2}};       // 0.3, 0.6, never
  const auto rows = carrt::bench::summarize(jobs, {{"s", 10.0}});
  ASSERT_EQ(rows.size(), 1u);
  const auto& r = rows[0];
  EXPECT_EQ(r.runs, 5u);
  EXPECT_EQ(r.solved, 4u);
  EXPECT_DOUBLE_EQ(r.cost_median, 13);  // sorted 11 12 13 14 inf
  EXPECT_DOUBLE_EQ(r.cost_q1, 12);
  EXPECT_DOUBLE_EQ(r.cost_q3, 14);
  EXPECT_DOUBLE_EQ(r.gap_median, 0.3);
  EXPECT_DOUBLE_EQ(r.gap_q1, 0.2);
  EXPECT_DOUBLE_EQ(r.cost_mean, 12.5);
  EXPECT_DOUBLE_EQ(r.cost_std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(r.t_first, 0.3);  // 0.1 0.2 0.3 0.5 inf
  EXPECT_EQ(r.n_first, 4u);
  EXPECT_DOUBLE_EQ(r.t_5pct, 0.6);  // 0.1 0.4 0.6 inf inf
  EXPECT_EQ(r.n_5pct, 3u);
  EXPECT_EQ(r.t_1pct, kInf);  // 0.3 0.9 inf inf inf
  EXPECT_EQ(r.n_1pct, 2u);
}

TEST(BenchJournal, RecordsRoundTrip) {
  JobOutput o;
  o.key = {"s", "carrt-w", 7};
  o.rows = {{0.1, 0.11, false, kInf, 3, 4, 5, 1, 0}, {1.0, 1.0, true, 12.25, 30, 40, 50, 6, 5}};
  o.trace = {{0.5, 17, 12.25}};
  o.solved = true;
  o.cost = 12.25;
  o.path_valid = true;
  o.path_length = 3.5;
  o.iterations = 31;
  o.vertices_te = 51;
  o.time_s = 1.01;
  o.settings = {{"range", "1"}};
  const JobOutput back = JobOutput::from_json(json::parse(o.to_json().dump()));
  EXPECT_EQ(back.to_json(), o.to_json());
  EXPECT_EQ(back.rows[0].cost, kInf);
  EXPECT_THROW(JobOutput::from_json(json{{"key", 3}}), carrt::InputError);
}

}  // namespace
