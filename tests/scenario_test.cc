// In-process tests of the scenario loader: CSV grids (values, layout, CRLF,
// errors), the bilinear map (exact at grid points, clamped outside), the "gp"
// map (reproducible, rescaled to its range), and the shipped scenarios.
#include "carrt/engine/scenario.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <streambuf>
#include <string>
#include <variant>
#include <vector>

#include "carrt/engine/arm_scenario.hpp"
#include "carrt/engine/errors.hpp"
#include "carrt/engine/plane_problem.hpp"
#include "test_support.hpp"

namespace carrt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class ScenarioTest : public carrt::test::TempDirTest {
 protected:
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream out(p, std::ios::binary);
    out << text;
    return p;
  }

  // The message of the InputError that `f` throws ("" when it does not throw).
  template <class F>
  static std::string error_of(F f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

const double unit_bounds[2][2] = {{0.0, 1.0}, {0.0, 1.0}};

json plane_json(const json& map, const char* cost_type = "integral") {
  return json{
      {"name", "t"},
      {"space", {{"type", "plane"}, {"bounds", {{0.0, 10.0}, {-2.0, 4.0}}}}},
      {"start", {1.0, 0.0}},
      {"goal", {{"center", {9.0, 3.0}}, {"radius", 0.5}}},
      {"cost", {{"type", cost_type}, {"map", map}}},
  };
}

// ---- read_grid_csv ----

TEST_F(ScenarioTest, CsvLayoutRowZeroIsYmin) {
  const double b[2][2] = {{-1.0, 3.0}, {2.0, 6.0}};
  const auto g = read_grid_csv(write("g.csv", "1,2,3\n4,5,6\n"), b);
  ASSERT_EQ(g.rows, 2u);
  ASSERT_EQ(g.cols, 3u);
  EXPECT_EQ(g.values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_DOUBLE_EQ(g.xmin, -1.0);
  EXPECT_DOUBLE_EQ(g.xmax, 3.0);
  EXPECT_DOUBLE_EQ(g.ymin, 2.0);
  EXPECT_DOUBLE_EQ(g.ymax, 6.0);
  EXPECT_DOUBLE_EQ(g.sample(-1.0, 2.0), 1.0);  // row 0, column 0
  EXPECT_DOUBLE_EQ(g.sample(3.0, 2.0), 3.0);   // row 0, last column
  EXPECT_DOUBLE_EQ(g.sample(-1.0, 6.0), 4.0);  // last row, column 0
}

TEST_F(ScenarioTest, CsvAcceptsCrlfSpacesAndBlankLines) {
  const auto lf = read_grid_csv(write("lf.csv", "0.5,1.5,2.5\n3,4,5e-1\n"), unit_bounds);
  const auto crlf = read_grid_csv(write("crlf.csv", "0.5,1.5,2.5\r\n3,4,5e-1\r\n"), unit_bounds);
  const auto loose =
      read_grid_csv(write("loose.csv", "\r\n 0.5 , 1.5,\t2.5 \r\n\r\n3,4,5e-1"), unit_bounds);
  ASSERT_EQ(crlf.rows, 2u);
  ASSERT_EQ(crlf.cols, 3u);
  EXPECT_EQ(crlf.values, lf.values);
  EXPECT_EQ(loose.rows, 2u);
  EXPECT_EQ(loose.cols, 3u);
  EXPECT_EQ(loose.values, lf.values);
}

TEST_F(ScenarioTest, CsvErrorsNameTheProblem) {
  auto msg = [&](const std::string& text) {
    const fs::path p = write("bad.csv", text);
    return error_of([&] { read_grid_csv(p, unit_bounds); });
  };
  EXPECT_NE(msg("").find("empty"), std::string::npos);
  EXPECT_NE(msg("1,2\n3\n").find("ragged"), std::string::npos);
  EXPECT_NE(msg("1,2\n3,x\n").find("row 2, column 2: not a number"), std::string::npos);
  EXPECT_NE(msg("1,nan\n3,4\n").find("NaN"), std::string::npos);
  EXPECT_NE(msg("1,2\n-inf,4\n").find("infinite"), std::string::npos);
  EXPECT_NE(msg("1,2,3\n").find("at least 2 rows"), std::string::npos);
  EXPECT_NE(msg("1\n2\n").find("at least 2 rows and 2 columns"), std::string::npos);
  const std::string missing = error_of([&] { read_grid_csv(dir_ / "none.csv", unit_bounds); });
  EXPECT_NE(missing.find("none.csv"), std::string::npos);
  EXPECT_NE(missing.find("cannot be read"), std::string::npos);
}

TEST_F(ScenarioTest, CsvRoundTrip) {
  const auto g =
      test::grid_from(4, 5, 0.0, 2.0, [](double x, double y) { return 0.25 * x + 0.5 * y; });
  write_grid_csv(dir_ / "rt.csv", g);
  const double b[2][2] = {{0.0, 2.0}, {0.0, 2.0}};
  const auto back = read_grid_csv(dir_ / "rt.csv", b);
  ASSERT_EQ(back.rows, 4u);
  ASSERT_EQ(back.cols, 5u);
  // write_grid_csv keeps 6 significant digits.
  for (std::size_t k = 0; k < g.values.size(); ++k)
    EXPECT_NEAR(back.values[k], g.values[k], 5e-6 * std::fmax(1.0, std::fabs(g.values[k])));
}

// ---- the bilinear map of a loaded scenario ----

TEST_F(ScenarioTest, BilinearMapEqualsGridValuesAtGridPoints) {
  write("m.csv", "0.1,0.7,0.3,0.9\n1.2,0.4,2.0,0.0\n0.5,0.6,0.8,3.5\n");
  const PlaneScenario s = scenario_from_json(plane_json({{"file", "m.csv"}}), dir_);
  ASSERT_TRUE(s.map);
  const auto& g = *s.map;
  ASSERT_EQ(g.rows, 3u);
  ASSERT_EQ(g.cols, 4u);
  // Map bounds default to the space bounds.
  EXPECT_DOUBLE_EQ(g.xmin, 0.0);
  EXPECT_DOUBLE_EQ(g.xmax, 10.0);
  EXPECT_DOUBLE_EQ(g.ymin, -2.0);
  EXPECT_DOUBLE_EQ(g.ymax, 4.0);
  for (std::size_t i = 0; i < g.rows; ++i)
    for (std::size_t j = 0; j < g.cols; ++j) {
      const double x = g.xmin + static_cast<double>(j) * g.hx();
      const double y = g.ymin + static_cast<double>(i) * g.hy();
      EXPECT_NEAR(g.sample(x, y), g.at(i, j), 1e-12) << "i=" << i << " j=" << j;
    }
  // Between grid points: bilinear, as the independent reference computes it.
  for (double x : {0.3, 2.5, 4.9, 7.77, 9.99})
    for (double y : {-1.9, 0.0, 1.3, 3.2})
      EXPECT_NEAR(g.sample(x, y), test::ref_sample(g, x, y), 1e-12) << "x=" << x << " y=" << y;
  // The midpoint of a cell is the mean of its four corners.
  const double xm = g.xmin + 0.5 * g.hx(), ym = g.ymin + 0.5 * g.hy();
  EXPECT_NEAR(g.sample(xm, ym), 0.25 * (g.at(0, 0) + g.at(0, 1) + g.at(1, 0) + g.at(1, 1)), 1e-12);
}

TEST_F(ScenarioTest, QueriesOutsideTheBoundsClampToTheEdge) {
  write("m.csv", "0.1,0.7,0.3,0.9\n1.2,0.4,2.0,0.0\n0.5,0.6,0.8,3.5\n");
  json j = plane_json({{"file", "m.csv"}, {"bounds", {{1.0, 7.0}, {0.0, 2.0}}}});
  const PlaneScenario s = scenario_from_json(j, dir_);
  const auto& g = *s.map;
  EXPECT_DOUBLE_EQ(g.xmin, 1.0);
  EXPECT_DOUBLE_EQ(g.xmax, 7.0);
  // Corners.
  EXPECT_DOUBLE_EQ(g.sample(-100.0, -100.0), g.at(0, 0));
  EXPECT_DOUBLE_EQ(g.sample(100.0, -100.0), g.at(0, 3));
  EXPECT_DOUBLE_EQ(g.sample(-100.0, 100.0), g.at(2, 0));
  EXPECT_DOUBLE_EQ(g.sample(100.0, 100.0), g.at(2, 3));
  // Edges: clamping one coordinate keeps the interpolation along the other.
  for (double y : {0.0, 0.37, 1.0, 1.5, 2.0}) {
    EXPECT_DOUBLE_EQ(g.sample(0.0, y), g.sample(1.0, y)) << y;
    EXPECT_DOUBLE_EQ(g.sample(9.5, y), g.sample(7.0, y)) << y;
  }
  for (double x : {1.0, 2.2, 4.0, 6.9, 7.0}) {
    EXPECT_DOUBLE_EQ(g.sample(x, -1.0), g.sample(x, 0.0)) << x;
    EXPECT_DOUBLE_EQ(g.sample(x, 3.5), g.sample(x, 2.0)) << x;
  }
}

// ---- "gp" maps ----

PlaneScenario gp_scenario(std::uint64_t seed, const char* cost_type = "integral") {
  return scenario_from_json(
      plane_json({{"type", "gp"}, {"seed", seed}, {"resolution", 0.25}, {"length_scale", 1.5}},
                 cost_type),
      fs::path());
}

TEST_F(ScenarioTest, GpMapIsReproducibleAndSpansItsRange) {
  const PlaneScenario a = gp_scenario(11);
  const PlaneScenario b = gp_scenario(11);
  ASSERT_EQ(a.map->rows, 25u);  // (4 - -2) / 0.25 + 1
  ASSERT_EQ(a.map->cols, 41u);  // 10 / 0.25 + 1
  ASSERT_EQ(a.map->values.size(), b.map->values.size());
  EXPECT_EQ(std::memcmp(a.map->values.data(), b.map->values.data(),
                        a.map->values.size() * sizeof(double)),
            0);
  EXPECT_DOUBLE_EQ(a.map->min_value(), 0.05);
  EXPECT_DOUBLE_EQ(a.map->max_value(), 1.05);
}

TEST_F(ScenarioTest, GpMapHonoursRange) {
  json j = plane_json({{"type", "gp"}, {"seed", 3}, {"resolution", 0.5}, {"range", {-1.0, 2.0}}},
                      "mechanical_work");
  const PlaneScenario s = scenario_from_json(j, fs::path());
  EXPECT_DOUBLE_EQ(s.map->min_value(), -1.0);
  EXPECT_DOUBLE_EQ(s.map->max_value(), 2.0);
  // A negative range is a negative cost map: rejected for the integral cost.
  j["cost"]["type"] = "integral";
  EXPECT_NE(error_of([&] { scenario_from_json(j, fs::path()); }).find("negative"),
            std::string::npos);
}

TEST_F(ScenarioTest, GpMapsOfDifferentSeedsDiffer) {
  const PlaneScenario a = gp_scenario(11);
  const PlaneScenario b = gp_scenario(12);
  ASSERT_EQ(a.map->values.size(), b.map->values.size());
  EXPECT_NE(a.map->values, b.map->values);
}

TEST_F(ScenarioTest, GaussianProcessGridIsDeterministic) {
  const double b[2][2] = {{-2.0, 2.0}, {0.0, 3.0}};
  const auto g1 = gaussian_process_grid(42, 1.0, 0.2, b);
  const auto g2 = gaussian_process_grid(42, 1.0, 0.2, b);
  EXPECT_EQ(g1.rows, 16u);
  EXPECT_EQ(g1.cols, 21u);
  EXPECT_EQ(std::memcmp(g1.values.data(), g2.values.data(), g1.values.size() * sizeof(double)), 0);
  EXPECT_DOUBLE_EQ(g1.min_value(), 0.05);
  EXPECT_DOUBLE_EQ(g1.max_value(), 1.05);
}

TEST_F(ScenarioTest, GpMapWithTinyLengthScaleIsFinite) {
  // The square of the length scale underflows to 0; the field is then white noise.
  const PlaneScenario s = scenario_from_json(
      plane_json({{"type", "gp"}, {"seed", 4}, {"resolution", 1.0}, {"length_scale", 1e-200}}),
      fs::path());
  for (double v : s.map->values) ASSERT_TRUE(std::isfinite(v));
  EXPECT_DOUBLE_EQ(s.map->min_value(), 0.05);
  EXPECT_DOUBLE_EQ(s.map->max_value(), 1.05);
}

TEST_F(ScenarioTest, GpMapTooFineIsRefusedBeforeAllocating) {
  const json skinny = plane_json({{"type", "gp"},
                                  {"seed", 1},
                                  {"resolution", 0.001},
                                  {"bounds", {{0.0, 1000.0}, {0.0, 0.001}}}});
  EXPECT_NE(error_of([&] { scenario_from_json(skinny, fs::path()); }).find("'cost.map.resolution'"),
            std::string::npos);
  const json dense = plane_json({{"type", "gp"}, {"seed", 1}, {"resolution", 1e-4}});
  EXPECT_NE(error_of([&] { scenario_from_json(dense, fs::path()); }).find("too fine"),
            std::string::npos);
}

TEST_F(ScenarioTest, GpSeedAcceptsTheWholeUnsignedRange) {
  const json j = plane_json(
      {{"type", "gp"}, {"seed", json::parse("18446744073709551615")}, {"resolution", 1.0}});
  PlaneScenario s;
  ASSERT_NO_THROW(s = scenario_from_json(j, fs::path()));
  EXPECT_EQ(s.map->values.size(), 11u * 7u);
}

TEST_F(ScenarioTest, GpSeedMustBeANonNegativeInteger) {
  for (const json& seed : {json(-1), json(1.5), json("7")}) {
    const std::string m = error_of([&] {
      scenario_from_json(plane_json({{"type", "gp"}, {"seed", seed}}), fs::path());
    });
    EXPECT_NE(m.find("'cost.map.seed'"), std::string::npos) << seed.dump() << ": " << m;
  }
}

// ---- scenario_from_json / load_scenario ----

TEST_F(ScenarioTest, FromJsonReadsEveryField) {
  write("m.csv", "0,1\n2,3\n");
  json j = plane_json({{"file", "m.csv"}}, "mechanical_work");
  j["obstacles"] = {{{"type", "box"}, {"min", {4.0, 0.0}}, {"max", {5.0, 1.0}}},
                    {{"type", "circle"}, {"center", {6.0, 2.0}}, {"radius", 0.5}}};
  j["robot"] = {{"type", "unicycle"}, {"speed", 3.0}, {"dt", 0.02}};
  j["cost"]["epsilon"] = 0.2;
  j["cost"]["mass"] = 4.0;
  const PlaneScenario s = scenario_from_json(j, dir_);
  EXPECT_EQ(s.name, "t");
  EXPECT_DOUBLE_EQ(s.lo[0], 0.0);
  EXPECT_DOUBLE_EQ(s.hi[0], 10.0);
  EXPECT_DOUBLE_EQ(s.lo[1], -2.0);
  EXPECT_DOUBLE_EQ(s.hi[1], 4.0);
  EXPECT_DOUBLE_EQ(s.start[0], 1.0);
  EXPECT_DOUBLE_EQ(s.goal_center[1], 3.0);
  EXPECT_DOUBLE_EQ(s.goal_radius, 0.5);
  ASSERT_EQ(s.obstacles.boxes.size(), 1u);
  ASSERT_EQ(s.obstacles.circles.size(), 1u);
  EXPECT_TRUE(s.obstacles.contains(4.5, 0.5));
  EXPECT_TRUE(s.obstacles.contains(6.0, 2.4));
  EXPECT_FALSE(s.obstacles.contains(6.0, 2.6));
  EXPECT_DOUBLE_EQ(s.robot.speed, 3.0);
  EXPECT_DOUBLE_EQ(s.robot.dt, 0.02);
  EXPECT_EQ(s.cost_type, CostType::MechanicalWork);
  EXPECT_DOUBLE_EQ(s.epsilon, 0.2);
  EXPECT_DOUBLE_EQ(s.work.epsilon, 0.2);
  EXPECT_DOUBLE_EQ(s.work.mass, 4.0);
  EXPECT_DOUBLE_EQ(s.work.speed, 3.0);  // defaults to the robot's speed
}

TEST_F(ScenarioTest, FromJsonErrorsNameTheField) {
  write("m.csv", "1,1\n1,1\n");
  const json base = plane_json({{"file", "m.csv"}});
  EXPECT_NO_THROW(scenario_from_json(base, dir_));
  auto msg = [&](auto edit) {
    json j = base;
    edit(j);
    return error_of([&] { scenario_from_json(j, dir_); });
  };
  EXPECT_NE(msg([](json& j) { j.erase("start"); }).find("'start': missing"), std::string::npos);
  EXPECT_NE(msg([](json& j) { j["goal"].erase("radius"); }).find("'goal.radius': missing"),
            std::string::npos);
  EXPECT_NE(msg([](json& j) { j["goal"]["radius"] = 0; }).find("'goal.radius': must be > 0"),
            std::string::npos);
  EXPECT_NE(msg([](json& j) { j["cost"]["epsilon"] = -1; }).find("'cost.epsilon'"),
            std::string::npos);
  EXPECT_NE(msg([](json& j) {
              j["robot"] = {{"type", "unicycle"}, {"speed", 0}};
            }).find("'robot.speed'"),
            std::string::npos);
  EXPECT_NE(msg([](json& j) {
              j["start"] = {20.0, 0.0};
            }).find("'start': outside"),
            std::string::npos);
  EXPECT_NE(msg([](json& j) { j = json::array(); }).find("(top level)"), std::string::npos);
}

TEST_F(ScenarioTest, LoadScenarioResolvesGridRelativeToTheFile) {
  fs::create_directories(dir_ / "sub" / "maps");
  write("sub/maps/m.csv", "1,2\n3,4\n");
  write("sub/s.json", plane_json({{"file", "maps/m.csv"}}).dump());
  const PlaneScenario s = load_scenario(dir_ / "sub" / "s.json");
  EXPECT_EQ(s.map->values, (std::vector<double>{1, 2, 3, 4}));
}

TEST_F(ScenarioTest, LoadScenarioErrorsNameTheFile) {
  const std::string missing = error_of([&] { load_scenario(dir_ / "nope.json"); });
  EXPECT_NE(missing.find("nope.json"), std::string::npos);
  EXPECT_NE(missing.find("cannot be read"), std::string::npos);
  write("bad.json", "{ \"a\": ");
  EXPECT_NE(error_of([&] { load_scenario(dir_ / "bad.json"); }).find("malformed JSON"),
            std::string::npos);
  write("s.json", plane_json({{"file", "m.csv"}}).dump());
  const std::string no_csv = error_of([&] { load_scenario(dir_ / "s.json"); });
  EXPECT_NE(no_csv.find("s.json"), std::string::npos);
  EXPECT_NE(no_csv.find("m.csv"), std::string::npos);
  EXPECT_NE(no_csv.find("cannot be read"), std::string::npos);
}

TEST_F(ScenarioTest, ShippedScenariosLoad) {
  std::size_t loaded = 0;
  for (const auto& e : fs::directory_iterator(CARRT_SCENARIO_DIR)) {
    if (e.path().extension() != ".json") continue;
    SCOPED_TRACE(e.path().string());
    if (std::holds_alternative<ArmScenario>(load_any_scenario(e.path())))
      continue;  // arm_test.cc, shipped_scenarios_test.cc
    PlaneScenario s;
    ASSERT_NO_THROW(s = load_scenario(e.path()));
    EXPECT_EQ(s.name, e.path().stem().string());
    ASSERT_TRUE(s.map);
    EXPECT_GE(s.map->rows, 2u);
    EXPECT_GE(s.map->cols, 2u);
    EXPECT_EQ(s.map->values.size(), s.map->rows * s.map->cols);
    EXPECT_NO_THROW(s.validate());
    ++loaded;
  }
  EXPECT_GE(loaded, 3u);
}

TEST_F(ScenarioTest, ShippedP1S1IsA301By301Costmap) {
  const PlaneScenario s = load_scenario(fs::path(CARRT_SCENARIO_DIR) / "p1-s1.json");
  EXPECT_EQ(s.cost_type, CostType::Integral);
  EXPECT_EQ(s.map->rows, 301u);
  EXPECT_EQ(s.map->cols, 301u);
  EXPECT_GE(s.map->min_value(), 0.0);
}

// The loader computes the CE ranking's step with the ranking copy, outside any
// solve's budget; a scenario built in memory gets the same step from
// make_integral_problem. On the shared P1 maps it is 7.7-8.9 cells
// (docs/performance.md); terrains rank in one cell as before.
TEST_F(ScenarioTest, TheRankingStepComesWithTheMapsRankingCopy) {
  for (const char* name : {"p1-s1", "p1o-s2", "p1-s4"}) {
    SCOPED_TRACE(name);
    const PlaneScenario s =
        load_scenario(fs::path(CARRT_SCENARIO_DIR) / "shared" / (std::string(name) + ".json"));
    EXPECT_GE(s.rank_step, 7.5 * s.map->hx());
    EXPECT_LE(s.rank_step, 9.0 * s.map->hx());
    const auto problem = make_integral_problem(s);
    EXPECT_EQ(problem.objective.polyline_model().max_step, s.rank_step);
    PlaneScenario in_memory = s;
    in_memory.rank_map.reset();
    in_memory.rank_of.reset();
    in_memory.rank_step = 0;
    EXPECT_EQ(make_integral_problem(in_memory).objective.polyline_model().max_step, s.rank_step);
  }
  const PlaneScenario terrain = load_scenario(fs::path(CARRT_SCENARIO_DIR) / "p2-s3.json");
  EXPECT_EQ(make_work_problem(terrain).objective.polyline_model().max_step,
            std::min(terrain.map->hx(), terrain.map->hy()));
}

}  // namespace
}  // namespace carrt

// ---- hostile input: the loader's limits (docs/scenario-format.md, "Limits";
//      docs/hardening.md) ----

namespace carrt {
namespace {

// An endless CSV: rows of `cols` zeros, generated on the fly so the test holds no big buffer.
class EndlessCsv : public std::streambuf {
 public:
  explicit EndlessCsv(std::size_t cols) {
    for (std::size_t j = 0; j < cols; ++j) row_ += j ? ",0" : "0";
    row_ += '\n';
  }

 protected:
  int_type underflow() override {
    setg(row_.data(), row_.data(), row_.data() + row_.size());
    return traits_type::to_int_type(row_[0]);
  }

 private:
  std::string row_;
};

TEST_F(ScenarioTest, CsvFromAStreamMatchesTheFileReader) {
  const std::string text = "1,2,3\r\n\n 4 ,5,6\n";
  const auto from_file = read_grid_csv(write("g.csv", text), unit_bounds);
  std::istringstream in(text);
  const auto from_stream = read_grid_csv(in, unit_bounds, "in-memory");
  EXPECT_EQ(from_stream.rows, from_file.rows);
  EXPECT_EQ(from_stream.cols, from_file.cols);
  EXPECT_EQ(from_stream.values, from_file.values);
  std::istringstream bad("1,2\n3,x\n");
  EXPECT_NE(error_of([&] {
              read_grid_csv(bad, unit_bounds, "in-memory");
            }).find("grid file 'in-memory': row 2, column 2"),
            std::string::npos);
}

// Review finding: strtod stops at a NUL byte and the reader took it for the end of the
// line, so "1,2<NUL>garbage" silently became the row 1,2.
TEST_F(ScenarioTest, CsvWithAnEmbeddedNulByteIsRejected) {
  const std::string text("1,2\n3,4\0,junk\n", 14);
  const std::string m = error_of([&] { read_grid_csv(write("nul.csv", text), unit_bounds); });
  EXPECT_NE(m.find("row 2, column 2: unexpected character"), std::string::npos) << m;
}

// Review finding: a grid "file" that is a device or a FIFO made the loader read forever
// (/dev/zero: one endless line) or block in open() (a FIFO without a writer).
TEST_F(ScenarioTest, GridThatIsNotARegularFileIsRejected) {
  const std::string dev = error_of([&] { read_grid_csv("/dev/zero", unit_bounds); });
  EXPECT_NE(dev.find("not a regular file"), std::string::npos) << dev;
  const fs::path fifo = dir_ / "fifo.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  write("s.json", plane_json({{"file", "fifo.csv"}}).dump());
  const std::string m = error_of([&] { load_scenario(dir_ / "s.json"); });
  EXPECT_NE(m.find("fifo.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("not a regular file"), std::string::npos) << m;
}

TEST_F(ScenarioTest, GridFileAboveTheByteLimitIsRejectedBeforeReading) {
  const fs::path big = dir_ / "big.csv";
  write("big.csv", "1,2\n3,4\n");
  fs::resize_file(big, kMaxGridFileBytes + 1);  // sparse: no disk space, no reading
  const std::string m = error_of([&] { read_grid_csv(big, unit_bounds); });
  EXPECT_NE(m.find("larger than the limit of 1073741824 bytes"), std::string::npos) << m;
}

TEST_F(ScenarioTest, GridWithMoreValuesThanTheLimitIsRejected) {
  EndlessCsv endless(5000);
  std::istream in(&endless);
  const std::string m = error_of([&] { read_grid_csv(in, unit_bounds, "endless"); });
  EXPECT_NE(m.find("grid file 'endless': more than the limit of 25000000 values"),
            std::string::npos)
      << m;
}

TEST_F(ScenarioTest, ScenarioFileAboveTheByteLimitIsRejected) {
  write("huge.json", "{}");
  fs::resize_file(dir_ / "huge.json", kMaxScenarioFileBytes + 1);
  const std::string m = error_of([&] { load_scenario(dir_ / "huge.json"); });
  EXPECT_NE(m.find("larger than the limit of 67108864 bytes"), std::string::npos) << m;
}

TEST_F(ScenarioTest, MoreObstaclesThanTheLimitAreRejected) {
  write("m.csv", "1,1\n1,1\n");
  json j = plane_json({{"file", "m.csv"}});
  j["obstacles"] = json::array();
  for (std::size_t i = 0; i <= kMaxObstacles; ++i)
    j["obstacles"].push_back({{"type", "circle"}, {"center", {5.0, 1.0}}, {"radius", 0.1}});
  const std::string m = error_of([&] { scenario_from_json(j, dir_); });
  EXPECT_NE(m.find("'obstacles': more than the limit of 10000 obstacles"), std::string::npos) << m;
  j["obstacles"].erase(j["obstacles"].size() - 1);
  EXPECT_NO_THROW(scenario_from_json(j, dir_));
}

TEST_F(ScenarioTest, NumbersAboveTheMagnitudeLimitAreRejected) {
  write("m.csv", "1,1\n1,1\n");
  const json base = plane_json({{"file", "m.csv"}});
  auto msg = [&](auto edit) {
    json j = base;
    edit(j);
    return error_of([&] { scenario_from_json(j, dir_); });
  };
  EXPECT_NE(msg([](json& j) {
              j["space"]["bounds"] = {{-1e300, 1e300}, {-2.0, 4.0}};
            }).find("'space.bounds[0][0]': magnitude above the limit of 1e15"),
            std::string::npos);
  EXPECT_NE(msg([](json& j) { j["cost"]["epsilon"] = 1e16; }).find("'cost.epsilon': magnitude"),
            std::string::npos);
  EXPECT_NO_THROW(scenario_from_json(plane_json({{"file", "m.csv"}}), dir_));
  write("huge.csv", "1,1\n1,1e16\n");
  EXPECT_NE(error_of([&] {
              read_grid_csv(dir_ / "huge.csv", unit_bounds);
            }).find("row 2, column 2: magnitude"),
            std::string::npos);
  write("ok.csv", "1e12,1e12\n1e12,1e15\n");
  EXPECT_NO_THROW(read_grid_csv(dir_ / "ok.csv", unit_bounds));
}

TEST_F(ScenarioTest, ValidateRejectsInfiniteBoundsAndHugeMapValuesOfInMemoryScenarios) {
  auto s = test::plane_scenario(
      test::grid_from(3, 3, 0.0, 10.0, [](double, double) { return 1.0; }), {1, 1}, {9, 9});
  EXPECT_NO_THROW(s.validate());
  auto wide = s;
  wide.lo[0] = -std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of([&] { wide.validate(); }).find("'space.bounds': magnitude"),
            std::string::npos);
  auto huge = s;
  huge.map = std::make_shared<const kernels::Grid2>(
      test::grid_from(3, 3, 0.0, 10.0, [](double, double) { return 1e300; }));
  EXPECT_NE(error_of([&] { huge.validate(); }).find("'cost.map': holds a value of magnitude"),
            std::string::npos);
  // Maps an embedder builds by hand: too small, empty or inverted bounds, huge bounds.
  auto none = s;
  none.map = nullptr;
  EXPECT_NE(error_of([&] { none.validate(); }).find("'cost.map': missing"), std::string::npos);
  auto one_row = s;
  one_row.map = std::make_shared<const kernels::Grid2>(
      test::grid_from(1, 3, 0.0, 10.0, [](double, double) { return 1.0; }));
  EXPECT_NE(error_of([&] {
              one_row.validate();
            }).find("'cost.map': needs at least 2 rows and 2 columns of values"),
            std::string::npos);
  auto short_values = s;
  auto g = test::grid_from(3, 3, 0.0, 10.0, [](double, double) { return 1.0; });
  g.values.pop_back();
  short_values.map = std::make_shared<const kernels::Grid2>(g);
  EXPECT_NE(error_of([&] { short_values.validate(); }).find("needs at least 2 rows"),
            std::string::npos);
  auto inverted = s;
  g = test::grid_from(3, 3, 0.0, 10.0, [](double, double) { return 1.0; });
  g.ymin = g.ymax;
  inverted.map = std::make_shared<const kernels::Grid2>(g);
  EXPECT_NE(error_of([&] { inverted.validate(); }).find("'cost.map.bounds': min must be < max"),
            std::string::npos);
  auto far = s;
  g = test::grid_from(3, 3, 0.0, 10.0, [](double, double) { return 1.0; });
  g.xmin = -1e16;
  far.map = std::make_shared<const kernels::Grid2>(g);
  EXPECT_NE(error_of([&] { far.validate(); }).find("'cost.map.bounds': magnitude above the limit"),
            std::string::npos);
}

}  // namespace
}  // namespace carrt

namespace carrt {
namespace {

// Fuzzer finding (tests/fuzz): nlohmann-json reports a number that overflows a double
// as out_of_range.406, not as parse_error, so it escaped the loader as an internal error.
TEST_F(ScenarioTest, NumberOverflowingADoubleIsMalformedJson) {
  write("m.csv", "1,1\n1,1\n");
  std::string text = plane_json({{"file", "m.csv"}}).dump();
  text.replace(text.find("\"start\":[1.0,0.0]"), 17, "\"start\":[5.8372508157e64982,0.0]");
  write("s.json", text);
  const std::string m = error_of([&] { load_scenario(dir_ / "s.json"); });
  EXPECT_NE(m.find("s.json': malformed JSON"), std::string::npos) << m;
  EXPECT_NE(m.find("number overflow"), std::string::npos) << m;
}

}  // namespace
}  // namespace carrt
