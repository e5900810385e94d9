#pragma once
// Helpers shared by the tests: in-memory scenarios and an independent,
// deliberately simple recomputation of path costs (fine fixed steps, no
// per-cell logic) to hold the planners' exact costs against.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "carrt/engine/scenario.hpp"
#include "carrt/engine/settings.hpp"
#include "carrt/engine/tree.hpp"

namespace carrt::test {

/// The dual-tree invariants after growth: at least `min_size` vertices, the root
/// in T, T a subtree of T_e (a vertex of T hangs below a vertex of T), stored
/// edge costs and costs-to-come equal to the recomputed exact parent chain,
/// every edge valid, no cycles, children lists matching the parent array.
/// Violations are counted, so a broken large tree fails with one message.
template <class Problem>
void expect_tree_invariants(const Problem& p, const TreeArena<2>& t, std::uint32_t min_size = 2) {
  ASSERT_GE(t.size(), min_size);
  EXPECT_EQ(t.parent[0], kNoVertex);
  EXPECT_TRUE(t.in_t[0]);
  std::size_t bad = 0;
  for (std::uint32_t v = 1; v < t.size(); ++v) {
    const auto par = t.parent[v];
    ASSERT_LT(par, t.size()) << v;
    if (t.in_t[v] && !t.in_t[par]) ++bad;
    const double edge = p.objective.motion_cost(t.pos[par], t.pos[v]).value;
    if (std::abs(t.edge_cost[v] - edge) > 1e-12 * (1 + edge)) ++bad;
    if (std::abs(t.cost[v] - (t.cost[par] + edge)) > 1e-9 * (1 + t.cost[v])) ++bad;
    if (!p.segment_valid(t.pos[par], t.pos[v])) ++bad;
    std::uint32_t u = v, steps = 0;
    while (u != 0 && steps <= t.size()) {
      u = t.parent[u];
      ++steps;
    }
    if (u != 0) ++bad;
  }
  EXPECT_EQ(bad, 0u);
  std::size_t children = 0;
  for (std::uint32_t v = 0; v < t.size(); ++v)
    for (auto c = t.first_child[v]; c != kNoVertex; c = t.next_sibling[c]) {
      EXPECT_EQ(t.parent[c], v);
      ++children;
    }
  EXPECT_EQ(children, t.size() - 1);
}

/// A fixture with a fresh temporary directory per test (named after the test and
/// the process), removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("carrt_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(static_cast<long long>(::getpid())));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path dir_;
};

/// The whole file as bytes ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// s quoted for sh: 'a'\''b' for a'b.
inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// A planner's name usable in a test name ("carrt-w" -> "carrt_w").
inline std::string test_name(PlannerKind kind) {
  std::string n(planner_name(kind));
  for (auto& ch : n)
    if (ch == '-') ch = '_';
  return n;
}

template <class F>
kernels::Grid2 grid_from(std::size_t rows, std::size_t cols, double lo, double hi, F&& f) {
  kernels::Grid2 g;
  g.rows = rows;
  g.cols = cols;
  g.xmin = g.ymin = lo;
  g.xmax = g.ymax = hi;
  g.values.resize(rows * cols);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j)
      g.values[i * cols + j] =
          f(lo + static_cast<double>(j) * g.hx(), lo + static_cast<double>(i) * g.hy());
  return g;
}

/// A 2-D integral-cost scenario over [lo, hi]^2 with the given map.
inline PlaneScenario plane_scenario(kernels::Grid2 map, std::array<double, 2> start,
                                    std::array<double, 2> goal, double goal_radius = 0.5,
                                    CostType type = CostType::Integral, double epsilon = 0.01) {
  PlaneScenario s;
  s.name = "test";
  s.lo[0] = map.xmin;
  s.lo[1] = map.ymin;
  s.hi[0] = map.xmax;
  s.hi[1] = map.ymax;
  s.start = start;
  s.goal_center = goal;
  s.goal_radius = goal_radius;
  s.cost_type = type;
  s.epsilon = epsilon;
  s.work.epsilon = epsilon;
  s.map = std::make_shared<const kernels::Grid2>(std::move(map));
  return s;
}

/// Bilinear interpolation written out independently of Grid2::sample.
inline double ref_sample(const kernels::Grid2& g, double x, double y) {
  const double u = std::fmin(std::fmax((x - g.xmin) / (g.xmax - g.xmin), 0.0), 1.0) *
                   static_cast<double>(g.cols - 1);
  const double v = std::fmin(std::fmax((y - g.ymin) / (g.ymax - g.ymin), 0.0), 1.0) *
                   static_cast<double>(g.rows - 1);
  const auto j0 =
      static_cast<std::size_t>(std::fmin(std::floor(u), static_cast<double>(g.cols - 2)));
  const auto i0 =
      static_cast<std::size_t>(std::fmin(std::floor(v), static_cast<double>(g.rows - 2)));
  const double a = u - static_cast<double>(j0), b = v - static_cast<double>(i0);
  return (1 - a) * (1 - b) * g.at(i0, j0) + a * (1 - b) * g.at(i0, j0 + 1) +
         (1 - a) * b * g.at(i0 + 1, j0) + a * b * g.at(i0 + 1, j0 + 1);
}

/// Independent cost of a polyline: midpoint rule at `step` for the integral
/// cost; steps of at most `step` for mechanical work.
inline double ref_path_cost(const PlaneScenario& s, const std::vector<std::vector<double>>& path,
                            double step = 1e-3) {
  double total = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double x0 = path[i - 1][0], y0 = path[i - 1][1], x1 = path[i][0], y1 = path[i][1];
    const double len = std::hypot(x1 - x0, y1 - y0);
    const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(len / step)));
    const double ds = len / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double ta = static_cast<double>(k) / static_cast<double>(n);
      const double tb = static_cast<double>(k + 1) / static_cast<double>(n);
      if (s.cost_type == CostType::Integral) {
        const double tm = 0.5 * (ta + tb);
        total += (ref_sample(*s.map, x0 + tm * (x1 - x0), y0 + tm * (y1 - y0)) + s.epsilon) * ds;
      } else {
        const auto& w = s.work;
        const double dh = ref_sample(*s.map, x0 + tb * (x1 - x0), y0 + tb * (y1 - y0)) -
                          ref_sample(*s.map, x0 + ta * (x1 - x0), y0 + ta * (y1 - y0));
        const double g = 9.81;
        const double de =
            w.mass * g * dh + w.mu * w.mass * g * ds +
            0.5 * w.rho * w.area * w.cd * w.speed * w.speed * std::sqrt(ds * ds + dh * dh);
        total += std::fmax(0.0, de) + s.epsilon * ds;
      }
    }
  }
  return total;
}

/// A smooth bumpy cost map (or height map) on [-15, 15]^2 with two boxes and a disc
/// between the start (-11, -9) and the goal disc around (11, 10): the planner tests' scene.
inline PlaneScenario bumpy_with_obstacles(CostType type) {
  auto map = grid_from(61, 61, -15, 15, [](double x, double y) {
    return 0.55 + 0.5 * std::sin(0.4 * x) * std::cos(0.3 * y);
  });
  auto s = plane_scenario(std::move(map), {-11, -9}, {11, 10}, 1.0, type);
  s.obstacles.boxes.push_back({{-4, -3}, {1, 4}});
  s.obstacles.boxes.push_back({{4, 5}, {9, 7}});
  s.obstacles.circles.push_back({{5, -4}, 2.0});
  return s;
}

}  // namespace carrt::test
