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
#include "carrt/engine/plane_problem.hpp"

namespace carrt {

void ReferenceSettings::validate() const {
  if (!std::isfinite(spacing) || spacing < 0)
    throw InputError(
        "reference setting 'spacing' must be a finite number >= 0 (0: the map's grid spacing)");
  if (neighbourhood != 8 && neighbourhood != 16 && neighbourhood != 32)
    throw InputError("reference setting 'neighbourhood' must be 8, 16 or 32");
  if (refine_rounds < 0) throw InputError("reference setting 'refine_rounds' must be >= 0");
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

Lattice make_lattice(const PlaneScenario& s, double h) {
  // Whole steps from the start to each side of the bounds; the tiny slack keeps a
  // node that lands on the boundary up to rounding (validity is checked later).
  const auto steps = [&](double d) { return std::floor(d / h + 1e-9); };
  const double left = steps(s.start[0] - s.lo[0]), right = steps(s.hi[0] - s.start[0]);
  const double down = steps(s.start[1] - s.lo[1]), up = steps(s.hi[1] - s.start[1]);
  const double nx = left + right + 1, ny = down + up + 1;
  if (nx * ny > kMaxLatticeNodes)
    throw InputError("reference setting 'spacing': the lattice would have " +
                     std::to_string(nx * ny) + " points (more than 2.5e7); use a coarser spacing");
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

/// Local refinement of a valid polyline from the start into the goal disc.
/// Every change keeps all segments valid, and every move, shortcut and corner
/// cut lowers the exact cost by more than rounding noise. (Subdivision is
/// cost-neutral for the integral cost; for the mechanical work it shifts the
/// 1 cm step grid and so the cost by a hair either way.) The work is a fixed
/// sequence of operations on the path; the parallel moves touch disjoint
/// stretches of it, so the outcome does not depend on the thread count.
template <class Problem>
class Refiner {
 public:
  Refiner(const Problem& p, std::vector<Point2> points, double h, tbb::task_arena& arena)
      : p_(p), pts_(std::move(points)), h_(h), arena_(arena) {
    seg_.resize(pts_.size() - 1);
    for (std::size_t i = 0; i + 1 < pts_.size(); ++i) seg_[i] = cost(pts_[i], pts_[i + 1]);
  }

  /// Rounds of: shortcuts and corner cuts, subdivision to pieces of at most
  /// max_len, then pattern search from step 2h down to h/256 with hats from 16
  /// vertices wide down to single vertices. When a round gains less than
  /// kRoundTol, max_len halves (2h, h, h/2): a coarse path first moves cheaply
  /// as a whole, finer ones can then bend more; after the finest, stop.
  void run(int rounds) {
    if (rounds == 0) return;
    double max_len = 2.0 * h_;
    const double finest = 0.5 * h_;
    for (int r = 0; r < rounds && pts_.size() > 1; ++r) {
      const double before = total();
      shortcut_pass();
      truncate_at_goal();
      subdivide(max_len);
      for (double step = 2 * h_; step >= h_ / 256.0; step *= 0.5)
        for (const std::size_t w :
             {std::size_t{16}, std::size_t{8}, std::size_t{4}, std::size_t{2}, std::size_t{1}})
          for (int sweep = 0; sweep < kMaxSweeps; ++sweep)
            if (move_sweep(w, step) <= kRoundTol * total()) break;
      truncate_at_goal();
      if (before - total() <= kRoundTol * before) {
        if (max_len <= finest) break;
        max_len *= 0.5;
      }
    }
    // The last moves may have made some vertices removable.
    shortcut_pass();
    truncate_at_goal();
  }

  const std::vector<Point2>& points() const { return pts_; }

 private:
  static constexpr int kMaxSweeps = 8;
  // Relative gain below which a sweep or round counts as converged: far below
  // the accuracy a reference needs, and looser values stop too early.
  static constexpr double kRoundTol = 1e-6;
  static constexpr double kAcceptTol =
      1e-12;  // relative gain a change must bring (beats rounding noise)

  double cost(const Point2& a, const Point2& b) const {
    return p_.objective.motion_cost(a, b).value;
  }
  static bool better(double candidate, double current) {
    return candidate < current - kAcceptTol * current;
  }
  double total() const { return std::accumulate(seg_.begin(), seg_.end(), 0.0); }

  /// (a) Drops vertex i when the direct segment from i-1 to i+1 is valid and
  /// cheaper, or when i (all but) coincides with a neighbour: hat moves can
  /// pile vertices up, and dropping one changes the cost by rounding only.
  /// Where the direct segment is blocked, tries cutting the corner instead.
  void shortcut_pass() {
    const auto close = [&](const Point2& a, const Point2& b) {
      return std::hypot(b[0] - a[0], b[1] - a[1]) <= 1e-9 * h_;
    };
    std::size_t i = 1;
    while (i + 1 < pts_.size()) {
      if (p_.segment_valid(pts_[i - 1], pts_[i + 1])) {
        const double c = cost(pts_[i - 1], pts_[i + 1]);
        const double now = seg_[i - 1] + seg_[i];
        const bool degenerate = close(pts_[i - 1], pts_[i]) || close(pts_[i], pts_[i + 1]);
        if (better(c, now) || (degenerate && c <= now + kAcceptTol * now)) {
          pts_.erase(pts_.begin() + static_cast<std::ptrdiff_t>(i));
          seg_.erase(seg_.begin() + static_cast<std::ptrdiff_t>(i));
          seg_[i - 1] = c;
          continue;  // the new neighbour of i-1 may go too
        }
      } else if (cut_corner(i)) {
        i += 2;  // past both new vertices
        continue;
      }
      ++i;
    }
  }

  /// Replaces vertex i by q1 = p_i + t (p_{i-1} - p_i) and q2 = p_i + t (p_{i+1} - p_i)
  /// for the best t in 1/2, 1/4, ..., 1/1024 that is valid and cheaper. A path
  /// wrapped around an obstacle with one vertex beyond it (two corners, as at a
  /// thick wall) needs a vertex at each corner; no move of the one vertex gets there.
  bool cut_corner(std::size_t i) {
    const Point2 a = pts_[i - 1], v = pts_[i], b = pts_[i + 1];
    const double now = seg_[i - 1] + seg_[i];
    double best = now, best_t = 0;
    std::array<double, 3> best_c{};
    for (double t = 0.5; t >= 1.0 / 1024; t *= 0.5) {
      const Point2 q1{v[0] + t * (a[0] - v[0]), v[1] + t * (a[1] - v[1])};
      const Point2 q2{v[0] + t * (b[0] - v[0]), v[1] + t * (b[1] - v[1])};
      if (!p_.segment_valid(a, q1) || !p_.segment_valid(q1, q2) || !p_.segment_valid(q2, b))
        continue;
      const std::array<double, 3> c{cost(a, q1), cost(q1, q2), cost(q2, b)};
      const double sum = c[0] + c[1] + c[2];
      if (sum < best && better(sum, now)) {
        best = sum;
        best_t = t;
        best_c = c;
      }
    }
    if (best_t == 0) return false;
    const Point2 q1{v[0] + best_t * (a[0] - v[0]), v[1] + best_t * (a[1] - v[1])};
    const Point2 q2{v[0] + best_t * (b[0] - v[0]), v[1] + best_t * (b[1] - v[1])};
    pts_[i] = q1;
    pts_.insert(pts_.begin() + static_cast<std::ptrdiff_t>(i + 1), q2);
    seg_[i - 1] = best_c[0];
    seg_[i] = best_c[2];
    seg_.insert(seg_.begin() + static_cast<std::ptrdiff_t>(i), best_c[1]);
    return true;
  }

  /// (c) Splits every segment longer than max_len into equal pieces, so the next
  /// pattern search can bend it. The pieces lie on a valid segment; they are
  /// checked anyway because rounding could nudge a point onto an obstacle.
  void subdivide(double max_len) {
    std::vector<Point2> pts{pts_[0]};
    std::vector<double> seg;
    for (std::size_t i = 0; i + 1 < pts_.size(); ++i) {
      const Point2& a = pts_[i];
      const Point2& b = pts_[i + 1];
      const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      const double pieces = std::ceil(len / max_len);
      std::vector<Point2> inner;
      for (double k = 1; k < pieces; ++k) {
        const double t = k / pieces;
        inner.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
      }
      bool ok = true;
      for (std::size_t k = 0; k <= inner.size() && ok; ++k)
        ok = p_.segment_valid(k == 0 ? a : inner[k - 1], k == inner.size() ? b : inner[k]);
      if (!ok) inner.clear();
      for (const auto& q : inner) {
        seg.push_back(cost(pts.back(), q));
        pts.push_back(q);
      }
      seg.push_back(inner.empty() ? seg_[i] : cost(pts.back(), b));
      pts.push_back(b);
    }
    pts_ = std::move(pts);
    seg_ = std::move(seg);
  }

  /// A tentative move of the vertices first..first+q.size()-1; c[k] is the new
  /// cost of segment first-1+k.
  struct Proposal {
    bool moved = false;
    double gain = 0;
    std::size_t first = 0;
    std::vector<Point2> q;
    std::vector<double> c;
  };

  /// The best of the 8 compass displacements of a hat of half-width w centred
  /// at vertex c: vertex c+k moves by (1 - |k|/w) step d. w = 1 moves c alone.
  /// Wider hats move stretches of the path together: single-vertex moves
  /// converge slowly for long-wavelength corrections and stall where the cost
  /// couples neighbours (the mechanical work's kink at the slope where descending
  /// stops paying friction: moving one vertex steepens the next segment).
  /// The start stays fixed; the last vertex only moves within the goal disc.
  Proposal propose(std::size_t c, std::size_t w, double step) const {
    static constexpr double kDiag = 0.70710678118654752;
    static constexpr std::array<std::array<double, 2>, 8> kDirs{{{1, 0},
                                                                 {kDiag, kDiag},
                                                                 {0, 1},
                                                                 {-kDiag, kDiag},
                                                                 {-1, 0},
                                                                 {-kDiag, -kDiag},
                                                                 {0, -1},
                                                                 {kDiag, -kDiag}}};
    const std::size_t n = pts_.size();
    const std::size_t first = c >= w ? c - w + 1 : 1;
    const std::size_t last = std::min(c + w - 1, n - 1);
    const bool moves_end = last == n - 1;
    const std::size_t s0 = first - 1, s1 = moves_end ? n - 2 : last;  // changed segments, inclusive
    double before = 0;
    for (std::size_t s = s0; s <= s1; ++s) before += seg_[s];

    Proposal best;
    best.first = first;
    double best_cost = before;
    std::vector<Point2> q(last - first + 1);
    std::vector<double> cs(s1 - s0 + 1);
    const auto at = [&](std::size_t k) -> const Point2& {
      return k >= first && k <= last ? q[k - first] : pts_[k];
    };
    // A single vertex also tries the pull towards the chord of its neighbours:
    // that tautens the path around an obstacle corner, where every compass
    // move is blocked or costlier (pattern search stalls on such boundaries).
    std::array<std::array<double, 2>, 9> dirs{};
    std::copy(kDirs.begin(), kDirs.end(), dirs.begin());
    std::size_t n_dirs = kDirs.size();
    if (w == 1 && c + 1 < n) {
      const double mx = 0.5 * (pts_[c - 1][0] + pts_[c + 1][0]) - pts_[c][0];
      const double my = 0.5 * (pts_[c - 1][1] + pts_[c + 1][1]) - pts_[c][1];
      const double len = std::hypot(mx, my);
      if (len > step) dirs[n_dirs++] = {mx / len, my / len};
    }
    for (std::size_t di = 0; di < n_dirs; ++di) {
      const auto& d = dirs[di];
      for (std::size_t k = first; k <= last; ++k) {
        const double off = static_cast<double>(k > c ? k - c : c - k);
        const double wk = (1.0 - off / static_cast<double>(w)) * step;
        q[k - first] = {pts_[k][0] + wk * d[0], pts_[k][1] + wk * d[1]};
      }
      if (moves_end && !p_.in_goal(q.back())) {
        // Slide along the goal circle rather than lose the move: project back
        // onto the disc (a hair inside, against rounding).
        Point2& e = q.back();
        const double ex = e[0] - p_.goal_center[0], ey = e[1] - p_.goal_center[1];
        const double scale = p_.goal_radius * (1 - 1e-12) / std::hypot(ex, ey);
        e = {p_.goal_center[0] + ex * scale, p_.goal_center[1] + ey * scale};
        if (!p_.in_goal(e)) continue;
      }
      bool ok = true;
      for (std::size_t s = s0; s <= s1 && ok; ++s) ok = p_.segment_valid(at(s), at(s + 1));
      if (!ok) continue;
      double sum = 0;
      for (std::size_t s = s0; s <= s1 && sum < best_cost; ++s)
        sum += cs[s - s0] = cost(at(s), at(s + 1));
      if (sum < best_cost && better(sum, before)) {
        best_cost = sum;
        best.moved = true;
        best.gain = before - sum;
        best.q = q;
        best.c = cs;
      }
    }
    return best;
  }

  /// (b) One pattern-search sweep with hats of half-width w centred at vertices
  /// 1, 1 + w, 1 + 2w, ...: first every other centre, then the rest. Hats 2w
  /// apart change disjoint segments, so each half is evaluated in parallel
  /// against a fixed path and applied together. Returns the cost decrease.
  double move_sweep(std::size_t w, double step) {
    double gain = 0;
    for (std::size_t first_centre : {std::size_t{1}, 1 + w}) {
      if (first_centre >= pts_.size()) break;
      const std::size_t count = (pts_.size() - 1 - first_centre) / (2 * w) + 1;
      std::vector<Proposal> props(count);
      arena_.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                            for (std::size_t k = r.begin(); k != r.end(); ++k)
                              props[k] = propose(first_centre + 2 * w * k, w, step);
                          });
      });
      for (const auto& pr : props) {
        if (!pr.moved) continue;
        std::copy(pr.q.begin(), pr.q.end(), pts_.begin() + static_cast<std::ptrdiff_t>(pr.first));
        std::copy(pr.c.begin(), pr.c.end(),
                  seg_.begin() + static_cast<std::ptrdiff_t>(pr.first - 1));
        gain += pr.gain;
      }
    }
    return gain;
  }

  /// Costs are non-negative, so the path may stop at the first vertex that has
  /// moved into the goal disc.
  void truncate_at_goal() {
    for (std::size_t i = 1; i < pts_.size(); ++i)
      if (p_.in_goal(pts_[i])) {
        pts_.resize(i + 1);
        seg_.resize(i);
        return;
      }
  }

  const Problem& p_;
  std::vector<Point2> pts_;
  std::vector<double> seg_;  // seg_[i] = cost(pts_[i] -> pts_[i + 1])
  double h_;
  tbb::task_arena& arena_;
};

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

  Refiner<Problem> refiner(p, lp.points, h, arena);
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
