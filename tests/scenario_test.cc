// In-process tests of the scenario loader: CSV grids (values, layout, CRLF,
// errors), the bilinear map (exact at grid points, clamped outside), the "gp"
// map (reproducible, rescaled to its range), and the shipped scenarios.
#include <gtest/gtest.h>

#include <variant>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "carrt/engine/errors.hpp"
#include "carrt/engine/arm_scenario.hpp"
#include "carrt/engine/scenario.hpp"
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
  const auto loose = read_grid_csv(write("loose.csv", "\r\n 0.5 , 1.5,\t2.5 \r\n\r\n3,4,5e-1"), unit_bounds);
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
  const auto g = test::grid_from(4, 5, 0.0, 2.0, [](double x, double y) { return 0.25 * x + 0.5 * y; });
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
  return scenario_from_json(plane_json({{"type", "gp"}, {"seed", seed}, {"resolution", 0.25}, {"length_scale", 1.5}},
                                       cost_type),
                            fs::path());
}

TEST_F(ScenarioTest, GpMapIsReproducibleAndSpansItsRange) {
  const PlaneScenario a = gp_scenario(11);
  const PlaneScenario b = gp_scenario(11);
  ASSERT_EQ(a.map->rows, 25u);  // (4 - -2) / 0.25 + 1
  ASSERT_EQ(a.map->cols, 41u);  // 10 / 0.25 + 1
  ASSERT_EQ(a.map->values.size(), b.map->values.size());
  EXPECT_EQ(std::memcmp(a.map->values.data(), b.map->values.data(), a.map->values.size() * sizeof(double)), 0);
  EXPECT_DOUBLE_EQ(a.map->min_value(), 0.05);
  EXPECT_DOUBLE_EQ(a.map->max_value(), 1.05);
}

TEST_F(ScenarioTest, GpMapHonoursRange) {
  json j = plane_json({{"type", "gp"}, {"seed", 3}, {"resolution", 0.5}, {"range", {-1.0, 2.0}}}, "mechanical_work");
  const PlaneScenario s = scenario_from_json(j, fs::path());
  EXPECT_DOUBLE_EQ(s.map->min_value(), -1.0);
  EXPECT_DOUBLE_EQ(s.map->max_value(), 2.0);
  // A negative range is a negative cost map: rejected for the integral cost.
  j["cost"]["type"] = "integral";
  EXPECT_NE(error_of([&] { scenario_from_json(j, fs::path()); }).find("negative"), std::string::npos);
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
      plane_json({{"type", "gp"}, {"seed", 4}, {"resolution", 1.0}, {"length_scale", 1e-200}}), fs::path());
  for (double v : s.map->values) ASSERT_TRUE(std::isfinite(v));
  EXPECT_DOUBLE_EQ(s.map->min_value(), 0.05);
  EXPECT_DOUBLE_EQ(s.map->max_value(), 1.05);
}

TEST_F(ScenarioTest, GpMapTooFineIsRefusedBeforeAllocating) {
  const json skinny = plane_json(
      {{"type", "gp"}, {"seed", 1}, {"resolution", 0.001}, {"bounds", {{0.0, 1000.0}, {0.0, 0.001}}}});
  EXPECT_NE(error_of([&] { scenario_from_json(skinny, fs::path()); }).find("'cost.map.resolution'"), std::string::npos);
  const json dense = plane_json({{"type", "gp"}, {"seed", 1}, {"resolution", 1e-4}});
  EXPECT_NE(error_of([&] { scenario_from_json(dense, fs::path()); }).find("too fine"), std::string::npos);
}

TEST_F(ScenarioTest, GpSeedAcceptsTheWholeUnsignedRange) {
  const json j = plane_json({{"type", "gp"}, {"seed", json::parse("18446744073709551615")}, {"resolution", 1.0}});
  PlaneScenario s;
  ASSERT_NO_THROW(s = scenario_from_json(j, fs::path()));
  EXPECT_EQ(s.map->values.size(), 11u * 7u);
}

TEST_F(ScenarioTest, GpSeedMustBeANonNegativeInteger) {
  for (const json& seed : {json(-1), json(1.5), json("7")}) {
    const std::string m =
        error_of([&] { scenario_from_json(plane_json({{"type", "gp"}, {"seed", seed}}), fs::path()); });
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
  EXPECT_NE(msg([](json& j) { j["goal"].erase("radius"); }).find("'goal.radius': missing"), std::string::npos);
  EXPECT_NE(msg([](json& j) { j["goal"]["radius"] = 0; }).find("'goal.radius': must be > 0"), std::string::npos);
  EXPECT_NE(msg([](json& j) { j["cost"]["epsilon"] = -1; }).find("'cost.epsilon'"), std::string::npos);
  EXPECT_NE(msg([](json& j) { j["robot"] = {{"type", "unicycle"}, {"speed", 0}}; }).find("'robot.speed'"),
            std::string::npos);
  EXPECT_NE(msg([](json& j) { j["start"] = {20.0, 0.0}; }).find("'start': outside"), std::string::npos);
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
  EXPECT_NE(error_of([&] { load_scenario(dir_ / "bad.json"); }).find("malformed JSON"), std::string::npos);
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
    if (std::holds_alternative<ArmScenario>(load_any_scenario(e.path()))) continue;  // arm_test.cc, shipped_scenarios_test.cc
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

}  // namespace
}  // namespace carrt
