#include "carrt/engine/scenario.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "carrt/engine/errors.hpp"
#include "carrt/kernels/polyline_batch.hpp"
#include "carrt/kernels/rng.hpp"
#include "json_fields.hpp"

namespace carrt {

void PlaneScenario::prepare_rank_map() {
  rank_map = map ? kernels::make_rank_grid(map) : nullptr;
  rank_of = map;
  rank_step = map ? kernels::ranking_step(*map) : 0.0;
  edge_bound = map ? kernels::make_integral_edge_bound(*map, kernels::kEdgeBoundTolerance)
                   : kernels::IntegralEdgeBound{};
}

namespace {

using nlohmann::json;
using namespace json_fields;

std::array<double, 2> vec2(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 2) fail_field(path, "must be an array of 2 numbers");
  return {number(v[0], path + "[0]"), number(v[1], path + "[1]")};
}

void bounds2(const json& v, const std::string& path, double out[2][2]) {
  if (!v.is_array() || v.size() != 2) fail_field(path, "must be [[xmin, xmax], [ymin, ymax]]");
  for (int k = 0; k < 2; ++k) {
    const auto p = vec2(v[static_cast<std::size_t>(k)], path + "[" + std::to_string(k) + "]");
    if (!(p[0] < p[1])) fail_field(path + "[" + std::to_string(k) + "]", "min must be < max");
    out[k][0] = p[0];
    out[k][1] = p[1];
  }
}

std::shared_ptr<const kernels::Grid2> load_map(const json& cost, const std::string& prefix,
                                               const std::filesystem::path& base_dir,
                                               const double space[2][2], bool is_cost) {
  const json& m = require(cost, prefix, "map");
  const std::string mp = join(prefix, "map");
  if (!m.is_object()) fail_field(mp, "must be an object");
  check_keys(m, mp, {"file", "bounds", "type", "seed", "length_scale", "resolution", "range"});
  double b[2][2] = {{space[0][0], space[0][1]}, {space[1][0], space[1][1]}};
  if (m.contains("bounds")) bounds2(m.at("bounds"), join(mp, "bounds"), b);
  std::string type = "file";
  if (m.contains("type")) type = string_field(m, mp, "type");
  kernels::Grid2 grid;
  if (type == "gp") {
    const json& seed = require(m, mp, "seed");
    if (!seed.is_number_integer() || (!seed.is_number_unsigned() && seed.get<long long>() < 0))
      fail_field(join(mp, "seed"), "must be a non-negative integer");
    const double ls = positive_or(m, mp, "length_scale", 3.0);
    const double res = positive_or(m, mp, "resolution", 0.1);
    double range[2] = {0.05, 1.05};
    if (m.contains("range")) {
      const auto r = vec2(m.at("range"), join(mp, "range"));
      if (!(r[0] < r[1])) fail_field(join(mp, "range"), "min must be < max");
      range[0] = r[0];
      range[1] = r[1];
    }
    // Grid points per axis as gaussian_process_grid counts them; each axis also
    // needs a dense n x n kernel factor, so both the total and each axis are capped.
    const double nx = std::max(std::round((b[0][1] - b[0][0]) / res) + 1, 2.0);
    const double ny = std::max(std::round((b[1][1] - b[1][0]) / res) + 1, 2.0);
    // The dense factors and the product L_y Z L_x^T are what cost memory and time
    // (O(n^2) and O(R C (R + C))), so the axis limit is the binding one.
    const auto axis = static_cast<double>(kMaxGpAxisPoints);
    if (!(nx * ny <= static_cast<double>(kMaxGridCells)) || !(nx <= axis) || !(ny <= axis))
      fail_field(join(mp, "resolution"), "too fine for the bounds (more than the limit of " +
                                             std::to_string(kMaxGpAxisPoints) +
                                             " points along an axis)");
    grid = gaussian_process_grid(seed.get<std::uint64_t>(), ls, res, b, range[0], range[1]);
  } else if (type == "file") {
    const std::string file = string_field(m, mp, "file");
    grid = read_grid_csv(base_dir / file, b);
  } else {
    fail_field(join(mp, "type"), "unknown map type '" + type + "' (expected \"file\" or \"gp\")");
  }
  if (is_cost) {
    for (double v : grid.values)
      if (v < 0) fail_field(mp, "cost map holds a negative value (" + std::to_string(v) + ")");
  }
  return std::make_shared<const kernels::Grid2>(std::move(grid));
}

}  // namespace

kernels::Grid2 read_grid_csv(const std::filesystem::path& file, const double bounds[2][2]) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status) || std::filesystem::is_directory(status))
    throw InputError("grid file '" + file.string() + "': cannot be read");
  // Opening a FIFO blocks until a writer appears and a device such as /dev/zero never
  // ends: a grid named by a scenario must be a regular file.
  if (!std::filesystem::is_regular_file(status))
    throw InputError("grid file '" + file.string() + "': not a regular file");
  if (std::filesystem::file_size(file, ec) > kMaxGridFileBytes && !ec)
    throw InputError("grid file '" + file.string() + "': larger than the limit of " +
                     std::to_string(kMaxGridFileBytes) + " bytes");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("grid file '" + file.string() + "': cannot be read");
  return read_grid_csv(in, bounds, file.string());
}

kernels::Grid2 read_grid_csv(std::istream& in, const double bounds[2][2], const std::string& name) {
  kernels::Grid2 g;
  g.xmin = bounds[0][0];
  g.xmax = bounds[0][1];
  g.ymin = bounds[1][0];
  g.ymax = bounds[1][1];
  auto fail = [&](std::size_t row, std::size_t col, const char* what) {
    throw InputError("grid file '" + name + "': row " + std::to_string(row) + ", column " +
                     std::to_string(col) + ": " + what);
  };
  std::size_t row = 0;
  std::string line;
  auto parse_line = [&](const char* text, std::size_t n) {
    ++row;
    if (n > 0 && text[n - 1] == '\r') --n;
    // A copy ends in NUL for strtod, which would otherwise skip the newline into the next row.
    line.assign(text, n);
    if (line.find_first_not_of(" \t") == std::string::npos) return;
    std::size_t cols = 0;
    const char* p = line.c_str();
    // The end of the line, not the first NUL: an embedded NUL byte must not hide the rest of the
    // line.
    const char* const line_end = p + line.size();
    while (true) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(p, &end);
      if (end == p) fail(row, cols + 1, "not a number");
      if (!std::isfinite(v)) fail(row, cols + 1, "value is NaN or infinite");
      if (!(std::fabs(v) <= kMaxMagnitude))
        fail(row, cols + 1, "magnitude above the limit of 1e15");
      if (g.values.size() >= kMaxGridCells)
        throw InputError("grid file '" + name + "': more than the limit of " +
                         std::to_string(kMaxGridCells) + " values");
      g.values.push_back(v);
      ++cols;
      p = end;
      while (*p == ' ' || *p == '\t') ++p;
      if (p == line_end) break;
      if (*p != ',') fail(row, cols, "unexpected character");
      ++p;
    }
    if (g.cols == 0) g.cols = cols;
    if (cols != g.cols) {
      throw InputError("grid file '" + name + "': ragged rows (row " + std::to_string(row) +
                       " has " + std::to_string(cols) + " values, the first row " +
                       std::to_string(g.cols) + ")");
    }
    ++g.rows;
  };
  // Read in blocks and count every byte against kMaxGridFileBytes: std::getline on a
  // stream without newlines (a huge one-line file, a device) would grow one line
  // until memory runs out.
  std::string pending;
  std::uint64_t total = 0;
  std::vector<char> block(1 << 16);
  while (true) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == 0) break;
    total += got;
    if (total > kMaxGridFileBytes)
      throw InputError("grid file '" + name + "': larger than the limit of " +
                       std::to_string(kMaxGridFileBytes) + " bytes");
    // Search only the new bytes for the first newline: rescanning a long pending line
    // for every block would be quadratic.
    const std::size_t old_size = pending.size();
    pending.append(block.data(), got);
    std::size_t from = 0;
    for (std::size_t nl = pending.find('\n', old_size); nl != std::string::npos;
         nl = pending.find('\n', from)) {
      parse_line(pending.data() + from, nl - from);
      from = nl + 1;
    }
    pending.erase(0, from);
  }
  if (!pending.empty()) parse_line(pending.data(), pending.size());
  if (in.bad()) throw InputError("grid file '" + name + "': cannot be read");
  if (g.rows == 0) throw InputError("grid file '" + name + "': empty");
  if (g.rows < 2 || g.cols < 2)
    throw InputError("grid file '" + name + "': needs at least 2 rows and 2 columns");
  return g;
}

void write_grid_csv(const std::filesystem::path& file, const kernels::Grid2& grid) {
  std::ofstream out(file);
  if (!out) throw InputError("cannot write grid file '" + file.string() + "'");
  char buf[32];
  for (std::size_t i = 0; i < grid.rows; ++i) {
    for (std::size_t j = 0; j < grid.cols; ++j) {
      std::snprintf(buf, sizeof buf, "%.6g", grid.at(i, j));
      if (j) out << ',';
      out << buf;
    }
    out << '\n';
  }
  out.close();  // a full disk shows only when the buffer is flushed
  if (!out) throw InputError("writing grid file '" + file.string() + "' failed");
}

kernels::Grid2 gaussian_process_grid(std::uint64_t seed, double length_scale, double resolution,
                                     const double b[2][2], double lo, double hi) {
  kernels::Grid2 g;
  g.xmin = b[0][0];
  g.xmax = b[0][1];
  g.ymin = b[1][0];
  g.ymax = b[1][1];
  g.cols = static_cast<std::size_t>(std::llround((g.xmax - g.xmin) / resolution)) + 1;
  g.rows = static_cast<std::size_t>(std::llround((g.ymax - g.ymin) / resolution)) + 1;
  g.cols = std::max<std::size_t>(g.cols, 2);
  g.rows = std::max<std::size_t>(g.rows, 2);
  auto factor = [&](std::size_t n, double h) {
    const auto N = static_cast<Eigen::Index>(n);
    Eigen::MatrixXd k(N, N);
    for (Eigen::Index i = 0; i < N; ++i)
      for (Eigen::Index j = 0; j < N; ++j) {
        const double d = static_cast<double>(i - j) * h;
        // The diagonal is set directly: with a length scale so small that its
        // square underflows, 0 / 0 would make it NaN.
        k(i, j) = i == j ? 1.0 : std::exp(-0.5 * d * d / (length_scale * length_scale));
      }
    // The SE kernel is numerically singular on a fine grid; a small jitter keeps the
    // factor unique (hence reproducible) at a noise level far below the signal.
    double jitter = 1e-8;
    while (true) {
      Eigen::MatrixXd kj = k;
      kj.diagonal().array() += jitter;
      Eigen::LLT<Eigen::MatrixXd> llt(kj);
      if (llt.info() == Eigen::Success) return Eigen::MatrixXd(llt.matrixL());
      jitter *= 10;
    }
  };
  const Eigen::MatrixXd lx = factor(g.cols, g.hx());
  const Eigen::MatrixXd ly = factor(g.rows, g.hy());
  kernels::Rng rng(seed, 0x6770);
  Eigen::MatrixXd z(static_cast<Eigen::Index>(g.rows), static_cast<Eigen::Index>(g.cols));
  for (Eigen::Index i = 0; i < z.rows(); ++i)
    for (Eigen::Index j = 0; j < z.cols(); ++j) z(i, j) = rng.normal();
  const Eigen::MatrixXd f = ly * z * lx.transpose();
  const double fmin = f.minCoeff(), fmax = f.maxCoeff();
  const double scale = fmax > fmin ? (hi - lo) / (fmax - fmin) : 0.0;
  g.values.resize(g.rows * g.cols);
  for (std::size_t i = 0; i < g.rows; ++i)
    for (std::size_t j = 0; j < g.cols; ++j)
      g.values[i * g.cols + j] =
          lo + (f(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) - fmin) * scale;
  return g;
}

void PlaneScenario::validate() const {
  for (int k = 0; k < 2; ++k)
    if (!(lo[k] < hi[k])) fail_field("space.bounds", "min must be < max");
  // In-memory scenarios skip the loader's number checks; an infinite box breaks sampling.
  for (int k = 0; k < 2; ++k)
    if (!(std::fabs(lo[k]) <= kMaxMagnitude && std::fabs(hi[k]) <= kMaxMagnitude))
      fail_field("space.bounds", "magnitude above the limit of 1e15");
  for (int k = 0; k < 2; ++k)
    if (!(hi[k] - lo[k] >= kMinLength))
      fail_field("space.bounds",
                 "a side shorter than the limit of 1e-100 (distances are compared as squares)");
  auto inside = [&](const std::array<double, 2>& p) {
    return p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1];
  };
  if (!inside(start)) fail_field("start", "outside space.bounds");
  if (obstacles.contains(start[0], start[1])) fail_field("start", "inside an obstacle");
  if (!inside(goal_center)) fail_field("goal.center", "outside space.bounds");
  if (obstacles.contains(goal_center[0], goal_center[1]))
    fail_field("goal.center", "inside an obstacle");
  if (!(goal_radius > 0)) fail_field("goal.radius", "must be > 0");
  if (!(goal_radius >= kMinLength))
    fail_field("goal.radius", "below the limit of 1e-100 (distances are compared as squares)");
  if (!(epsilon >= 0)) fail_field("cost.epsilon", "must be >= 0");
  if (!(robot.speed > 0)) fail_field("robot.speed", "must be > 0");
  if (!(robot.dt > 0)) fail_field("robot.dt", "must be > 0");
  if (!map) fail_field("cost.map", "missing");
  if (map->rows < 2 || map->cols < 2 || map->values.size() != map->rows * map->cols)
    fail_field("cost.map", "needs at least 2 rows and 2 columns of values");
  if (!(map->xmin < map->xmax) || !(map->ymin < map->ymax))
    fail_field("cost.map.bounds", "min must be < max");
  for (double v : {map->xmin, map->xmax, map->ymin, map->ymax})
    if (!(std::fabs(v) <= kMaxMagnitude))
      fail_field("cost.map.bounds", "magnitude above the limit of 1e15");
  for (double v : map->values)
    if (!std::isfinite(v)) fail_field("cost.map", "holds a NaN or infinite value");
  for (double v : map->values)
    if (!(std::fabs(v) <= kMaxMagnitude))
      fail_field("cost.map", "holds a value of magnitude above the limit of 1e15");
  if (cost_type == CostType::Integral)
    for (double v : map->values)
      if (v < 0) fail_field("cost.map", "cost map holds a negative value");
  // Exact edge costs visit every cell a segment crosses, and the grid's cells go on
  // (clamped) outside its bounds: map bounds of 1e-9 in a 30 m space made one CE
  // ranking cross ~10^10 cells, and carrt-w never returned.
  const double diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
  if (!(diagonal / std::min(map->hx(), map->hy()) <= kMaxCellsAcross))
    fail_field("cost.map",
               "cells too small for the space: a path across space.bounds would cross more than "
               "1e5 cells (coarsen the map, or use bounds closer to the map's)");
}

PlaneScenario scenario_from_json(const json& j, const std::filesystem::path& base_dir) {
  PlaneScenario s;
  if (!j.is_object()) fail_field("(top level)", "must be a JSON object");
  check_keys(
      j, "",
      {"name", "description", "generator", "space", "start", "goal", "obstacles", "robot", "cost"});
  if (j.contains("name")) s.name = string_field(j, "", "name");

  const json& space = require(j, "", "space");
  const std::string stype = string_field(space, "space", "type");
  check_keys(space, "space", {"type", "bounds"});
  if (stype != "plane")
    fail_field("space.type", "unknown space type '" + stype +
                                 "' (expected \"plane\", or \"nao_arms\" for arm scenarios)");
  double b[2][2];
  bounds2(require(space, "space", "bounds"), "space.bounds", b);
  s.lo[0] = b[0][0];
  s.hi[0] = b[0][1];
  s.lo[1] = b[1][0];
  s.hi[1] = b[1][1];

  s.start = vec2(require(j, "", "start"), "start");
  const json& goal = require(j, "", "goal");
  s.goal_center = vec2(require(goal, "goal", "center"), "goal.center");
  check_keys(goal, "goal", {"center", "radius"});
  s.goal_radius = number_field(goal, "goal", "radius");
  if (!(s.goal_radius > 0)) fail_field("goal.radius", "must be > 0");

  if (j.contains("obstacles")) {
    const json& obs = j.at("obstacles");
    if (!obs.is_array()) fail_field("obstacles", "must be an array");
    // Every collision check visits every obstacle, so the count bounds the cost of each edge.
    if (obs.size() > kMaxObstacles)
      fail_field("obstacles",
                 "more than the limit of " + std::to_string(kMaxObstacles) + " obstacles");
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string p = "obstacles[" + std::to_string(i) + "]";
      const std::string t = string_field(obs[i], p, "type");
      if (t == "box") {
        check_keys(obs[i], p, {"type", "min", "max"});
        const auto mn = vec2(require(obs[i], p, "min"), p + ".min");
        const auto mx = vec2(require(obs[i], p, "max"), p + ".max");
        if (!(mn[0] < mx[0] && mn[1] < mx[1])) fail_field(p, "box min must be < max");
        s.obstacles.boxes.push_back({{mn[0], mn[1]}, {mx[0], mx[1]}});
      } else if (t == "circle") {
        check_keys(obs[i], p, {"type", "center", "radius"});
        const auto c = vec2(require(obs[i], p, "center"), p + ".center");
        const double r = number_field(obs[i], p, "radius");
        if (!(r > 0)) fail_field(p + ".radius", "must be > 0");
        s.obstacles.circles.push_back({{c[0], c[1]}, r});
      } else {
        fail_field(p + ".type",
                   "unknown obstacle type '" + t + "' (expected \"box\" or \"circle\")");
      }
    }
  }

  if (j.contains("robot")) {
    const json& r = j.at("robot");
    const std::string rt = string_field(r, "robot", "type");
    if (rt != "unicycle")
      fail_field("robot.type", "unknown robot type '" + rt + "' (expected \"unicycle\")");
    check_keys(r, "robot", {"type", "speed", "dt"});
    s.robot.speed = positive_or(r, "robot", "speed", 2.0);
    s.robot.dt = positive_or(r, "robot", "dt", 0.01);
  }

  const json& cost = require(j, "", "cost");
  const std::string ct = string_field(cost, "cost", "type");
  s.epsilon = number_or(cost, "cost", "epsilon", 0.01);
  if (!(s.epsilon >= 0)) fail_field("cost.epsilon", "must be >= 0");
  if (ct == "integral") {
    check_keys(cost, "cost", {"type", "epsilon", "map"});
    s.cost_type = CostType::Integral;
    s.map = load_map(cost, "cost", base_dir, b, true);
  } else if (ct == "mechanical_work") {
    check_keys(cost, "cost",
               {"type", "epsilon", "mass", "mu", "rho", "area", "cd", "speed", "map"});
    s.cost_type = CostType::MechanicalWork;
    s.work.epsilon = s.epsilon;
    s.work.mass = positive_or(cost, "cost", "mass", 9.0);
    s.work.mu = number_or(cost, "cost", "mu", 0.001);
    s.work.rho = number_or(cost, "cost", "rho", 1.22);
    s.work.area = number_or(cost, "cost", "area", 0.087);
    s.work.cd = number_or(cost, "cost", "cd", 0.05);
    s.work.speed = positive_or(cost, "cost", "speed", s.robot.speed);
    for (const char* k : {"mu", "rho", "area", "cd"})
      if (number_or(cost, "cost", k, 0.0) < 0) fail_field(join("cost", k), "must be >= 0");
    s.map = load_map(cost, "cost", base_dir, b, false);
  } else {
    fail_field("cost.type",
               "unknown cost type '" + ct + "' (expected \"integral\" or \"mechanical_work\")");
  }
  s.validate();
  s.prepare_rank_map();
  return s;
}

nlohmann::json read_scenario_json(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in || std::filesystem::is_directory(file))
    throw InputError("scenario file '" + file.string() + "': cannot be read");
  // Read with a cap before parsing: the path may be a pipe (carrt plan <(...)), and an
  // endless or huge stream must end in an error, not in exhausted memory.
  auto too_large = [&] {
    return InputError("scenario file '" + file.string() + "': larger than the limit of " +
                      std::to_string(kMaxScenarioFileBytes) + " bytes");
  };
  std::error_code ec;
  if (std::filesystem::is_regular_file(file, ec) &&
      std::filesystem::file_size(file, ec) > kMaxScenarioFileBytes && !ec)
    throw too_large();
  std::string text;
  std::vector<char> block(1 << 16);
  while (true) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == 0) break;
    if (text.size() + got > kMaxScenarioFileBytes) throw too_large();
    text.append(block.data(), got);
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // Not only parse_error: a number too large for a double ("1e99999") is out_of_range.406.
    throw InputError("scenario file '" + file.string() + "': malformed JSON: " + e.what());
  }
  return j;
}

PlaneScenario load_scenario(const std::filesystem::path& file) {
  const json j = read_scenario_json(file);
  try {
    return scenario_from_json(j, file.parent_path());
  } catch (const InputError& e) {
    throw InputError("scenario file '" + file.string() + "': " + e.what());
  }
}

}  // namespace carrt
