#include "carrt/engine/reference.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "carrt/engine/api.hpp"
#include "carrt/engine/errors.hpp"
#include "carrt/engine/path_refine.hpp"
#include "carrt/engine/plane_problem.hpp"

namespace carrt {

void ReferenceSettings::validate() const {
  if (!std::isfinite(spacing) || spacing < 0)
    throw InputError(
        "reference setting 'spacing' must be a finite number >= 0 (0: the map's grid spacing)");
  if (neighbourhood != 8 && neighbourhood != 16 && neighbourhood != 32)
    throw InputError("reference setting 'neighbourhood' must be 8, 16 or 32");
  if (refine_rounds < 0) throw InputError("reference setting 'refine_rounds' must be >= 0");
  if (threads > kMaxThreads)
    throw InputError(std::string("reference setting 'threads' ") + kMaxThreadsRule);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxLatticeNodes =
    2.5e7;  // 14 bytes a point plus the heap: under 1 GB; the GP maps' cap
using Move = std::array<int, 2>;

/// The standard 8/16/32-connected move sets: every (dx, dy) with
/// max(|dx|, |dy|) <= reach and gcd 1 (a move with gcd > 1 repeats a shorter one).
std::vector<Move> lattice_moves(int neighbourhood) {
  const int reach = neighbourhood == 8 ? 1 : neighbourhood == 16 ? 2 : 3;
  std::vector<Move> moves;
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx)
      if ((dx != 0 || dy != 0) && std::gcd(dx, dy) == 1) moves.push_back({dx, dy});
  return moves;
}

/// A square lattice anchored at the start: node (i, j) sits at
/// start + ((j - sj) h, (i - si) h), so the start is a node exactly.
struct Lattice {
  Point2 start;
  double h;
  int nx, ny, sj, si;

  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  std::uint32_t index(int i, int j) const { return static_cast<std::uint32_t>(i * nx + j); }
  Point2 at(int i, int j) const {
    return {start[0] + static_cast<double>(j - sj) * h, start[1] + static_cast<double>(i - si) * h};
  }
  Point2 at(std::uint32_t v) const {
    return at(static_cast<int>(v) / nx, static_cast<int>(v) % nx);
  }
};

std::string format_count(double n) {
  if (!std::isfinite(n) || n > 1e18) return "more than 1e18";
  return std::to_string(static_cast<unsigned long long>(n));
}

Lattice make_lattice(const PlaneScenario& s, double h) {
  // Whole steps from the start to each side of the bounds; the tiny slack keeps a
  // node that lands on the boundary up to rounding (validity is checked later).
  const auto steps = [&](double d) { return std::floor(d / h + 1e-9); };
  const double left = steps(s.start[0] - s.lo[0]), right = steps(s.hi[0] - s.start[0]);
  const double down = steps(s.start[1] - s.lo[1]), up = steps(s.hi[1] - s.start[1]);
  const double nx = left + right + 1, ny = down + up + 1;
  // Fewer nodes would leave the lattice no room to route at all, and a spacing
  // near the largest double overflowed in the refinement (a hang).
  if (nx < 3 || ny < 3)
    throw InputError("reference setting 'spacing': the lattice would have " +
                     std::to_string(static_cast<long long>(nx)) + " x " +
                     std::to_string(static_cast<long long>(ny)) +
                     " points (at least 3 along each axis); use a finer spacing");
  if (nx * ny > kMaxLatticeNodes)
    throw InputError("reference setting 'spacing': the lattice would have " +
                     format_count(nx * ny) + " points (more than 2.5e7); use a coarser spacing");
  return {s.start,
          h,
          static_cast<int>(nx),
          static_cast<int>(ny),
          static_cast<int>(left),
          static_cast<int>(down)};
}

struct LatticePath {
  std::vector<Point2> points;  // empty when the goal was not reached
  double cost = kInf;
};

/// Dijkstra from the start over the valid lattice nodes plus one virtual node,
/// the goal centre (reachable from nodes within one move of it), so that a goal
/// disc too small to hold a lattice node is still found. Edge costs are exact
/// (motion_cost) and computed when their tail is settled, only towards unsettled
/// heads: each needed edge is evaluated once, in the direction of travel; edges
/// into settled nodes and beyond the goal's cost are never computed, i.e. at
/// most about half of the 2.9 M edges of a 301 x 301 lattice with 32 moves
/// (0.1-0.6 s on the shared scenarios, serially; the SIMD batch kernel was
/// slower here, 32 short segments per node fill its lanes poorly). dist[] sums the edge costs in
/// path order, exactly as check_path does, so the lattice cost is the path's cost.
template <class Problem>
LatticePath lattice_search(const Problem& p, const Lattice& lat, const std::vector<Move>& moves,
                           tbb::task_arena& arena) {
  const std::size_t n = lat.size();
  const auto goal_node = static_cast<std::uint32_t>(n);
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  std::vector<std::uint8_t> node_ok(n);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, lat.ny), [&](const tbb::blocked_range<int>& rows) {
      for (int i = rows.begin(); i != rows.end(); ++i)
        for (int j = 0; j < lat.nx; ++j) node_ok[lat.index(i, j)] = p.valid(lat.at(i, j)) ? 1 : 0;
    });
  });

  double max_move = 0;
  for (const auto& m : moves) max_move = std::max(max_move, std::hypot(m[0], m[1]));
  const double goal_reach = max_move * lat.h;

  std::vector<double> dist(n + 1, kInf);
  std::vector<std::uint32_t> parent(n + 1, kNone);
  std::vector<std::uint8_t> closed(n + 1, 0);
  // Ties in the key are broken by the node index, so the settle order (and thus
  // the path) is fully determined by the costs.
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  const std::uint32_t start = lat.index(lat.si, lat.sj);
  dist[start] = 0;
  heap.push({0.0, start});

  std::vector<Point2> heads;
  std::vector<std::uint32_t> head_ids;
  std::uint32_t found = kNone;
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (u == goal_node || p.in_goal(lat.at(u))) {
      found = u;
      break;
    }
    const Point2 pu = lat.at(u);
    const int iu = static_cast<int>(u) / lat.nx, ju = static_cast<int>(u) % lat.nx;
    heads.clear();
    head_ids.clear();
    for (const auto& m : moves) {
      const int i = iu + m[1], j = ju + m[0];
      if (i < 0 || i >= lat.ny || j < 0 || j >= lat.nx) continue;
      const std::uint32_t v = lat.index(i, j);
      if (!node_ok[v] || closed[v]) continue;
      const Point2 pv = lat.at(i, j);
      if (!p.segment_valid(pu, pv)) continue;
      heads.push_back(pv);
      head_ids.push_back(v);
    }
    if (std::hypot(pu[0] - p.goal_center[0], pu[1] - p.goal_center[1]) <= goal_reach &&
        p.segment_valid(pu, p.goal_center)) {
      heads.push_back(p.goal_center);
      head_ids.push_back(goal_node);
    }
    for (std::size_t k = 0; k < heads.size(); ++k) {
      const std::uint32_t v = head_ids[k];
      const double nd = d + p.objective.motion_cost(pu, heads[k]).value;
      if (nd < dist[v]) {
        dist[v] = nd;
        parent[v] = u;
        heap.push({nd, v});
      }
    }
  }

  LatticePath out;
  if (found == kNone) return out;
  out.cost = dist[found];
  for (std::uint32_t v = found; v != kNone; v = parent[v])
    out.points.push_back(v == goal_node ? p.goal_center : lat.at(v));
  std::reverse(out.points.begin(), out.points.end());
  return out;
}

template <class Problem>
ReferenceResult solve_on(const Problem& p, const PlaneScenario& s, const ReferenceSettings& rs) {
  const double h = rs.spacing > 0 ? rs.spacing : std::min(s.map->hx(), s.map->hy());
  const Lattice lat = make_lattice(s, h);
  tbb::task_arena arena(rs.threads == 0 ? tbb::task_arena::automatic
                                        : static_cast<int>(rs.threads));

  ReferenceResult out;
  out.lattice_nodes = lat.size();
  LatticePath lp = lattice_search(p, lat, lattice_moves(rs.neighbourhood), arena);
  if (lp.points.empty()) return out;
  out.lattice_cost = lp.cost;

  PathRefiner<Problem> refiner(p, lp.points, h, arena);
  refiner.run(rs.refine_rounds);
  const auto as_path = [](const std::vector<Point2>& pts) {
    std::vector<std::vector<double>> path;
    for (const auto& q : pts) path.push_back({q[0], q[1]});
    return path;
  };
  // The reported cost is check_path's: the exact cost of exactly this polyline.
  out.path = as_path(refiner.points());
  PathCheck check = check_path(s, out.path);
  // Subdivision can shift the mechanical work's step grid by a hair, so guard
  // the promise that refinement never loses against the lattice path.
  if (check.valid && check.cost > lp.cost) {
    out.path = as_path(lp.points);
    check = check_path(s, out.path);
  }
  if (!check.valid)
    throw std::logic_error("reference_solve: the path is invalid: " + check.problem);
  out.cost = check.cost;
  return out;
}

}  // namespace

ReferenceResult reference_solve(const PlaneScenario& scenario, const ReferenceSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  settings.validate();
  scenario.validate();
  ReferenceResult out = scenario.cost_type == CostType::Integral
                            ? solve_on(make_integral_problem(scenario), scenario, settings)
                            : solve_on(make_work_problem(scenario), scenario, settings);
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace carrt
