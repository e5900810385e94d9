#pragma once
// Local refinement of a 2-D path under the problem's exact cost (shortcuts,
// corner cuts, subdivision, pattern search): used by the reference solver and
// by the planners' optional polish phase. Generic over the 2-D problems
// (PlaneProblem): motion_cost, segment_valid, in_goal, goal_center, goal_radius.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numeric>
#include <vector>

#include "carrt/engine/tsan_annotations.hpp"

namespace carrt {

/// Local refinement of a valid polyline from the start into the goal disc: the
/// reference solver's polish of its lattice path, and the planners' `polish`
/// phase (docs/planners.md). Every change keeps all segments valid, and every
/// move, shortcut and corner cut lowers the exact cost by more than rounding
/// noise. (Subdivision is cost-neutral up to rounding for both costs, whose
/// edge integrals add along a line; best_points() keeps the best path seen all
/// the same.) The work is a
/// fixed sequence of operations on the path; the parallel moves touch disjoint
/// stretches of it, so the outcome does not depend on the thread count. A stop
/// request ends the work early at the next proposal; the path is then as valid
/// as after every other step, and the outcome depends on when it came.
/// Threading: one run() at a time; `stop` may be called from the arena's workers.
template <class Problem>
requires(Problem::kDim == 2) class PathRefiner {
  using Point2 = typename Problem::State;

 public:
  /// `points` must be a valid path: points[0] the start, the last point in the goal disc.
  PathRefiner(const Problem& p, std::vector<Point2> points, double h, tbb::task_arena& arena)
      : p_(p), pts_(std::move(points)), h_(h), arena_(arena) {
    seg_.resize(pts_.size() - 1);
    for (std::size_t i = 0; i + 1 < pts_.size(); ++i) seg_[i] = cost(pts_[i], pts_[i + 1]);
    best_pts_ = pts_;
    best_total_ = total();
  }

  /// Rounds of: shortcuts and corner cuts, subdivision to pieces of at most
  /// max_len, then pattern search from step 2h down to h/256 with hats from 16
  /// vertices wide down to single vertices. When a round gains less than
  /// kRoundTol, max_len halves (2h, h, h/2): a coarse path first moves cheaply
  /// as a whole, finer ones can then bend more; after the finest, stop.
  /// `stop()` is asked before every proposal (from any worker) and between
  /// passes; once it says true, run() returns within one proposal's work.
  /// `progress()` is called on the calling thread after every pass that lowered
  /// the cost (points() and total() are then consistent).
  void run(int rounds, const std::function<bool()>& stop = {},
           const std::function<void()>& progress = {}) {
    stop_ = stop;
    progress_ = progress;
    run_rounds(rounds);
    stop_ = {};
    progress_ = {};
  }

  const std::vector<Point2>& points() const { return pts_; }
  /// The exact cost of points(): the sum of its segments' motion costs in path
  /// order (bit for bit what check_path adds up).
  double total() const { return std::accumulate(seg_.begin(), seg_.end(), 0.0); }
  /// The cheapest path at the end of any pass so far (the input at first), and
  /// its total(): a subdivision may leave points() a hair costlier than that.
  const std::vector<Point2>& best_points() const { return best_pts_; }
  double best_total() const { return best_total_; }

 private:
  bool stopped() const { return stop_ && stop_(); }
  void report(double before) {
    const double now = total();
    if (now < best_total_) {
      best_total_ = now;
      best_pts_ = pts_;
    }
    if (progress_ && now < before) progress_();
  }

  void run_rounds(int rounds) {
    if (rounds == 0) return;
    double max_len = 2.0 * h_;
    const double finest = 0.5 * h_;
    for (int r = 0; r < rounds && pts_.size() > 1; ++r) {
      const double before = total();
      shortcut_pass();
      truncate_at_goal();
      report(before);
      if (stopped()) return;
      subdivide(max_len);
      for (double step = 2 * h_; step >= h_ / 256.0; step *= 0.5)
        for (const std::size_t w :
             {std::size_t{16}, std::size_t{8}, std::size_t{4}, std::size_t{2}, std::size_t{1}})
          for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
            const double sweep_before = total();
            const double gain = move_sweep(w, step);
            report(sweep_before);
            if (stopped()) return;
            if (gain <= kRoundTol * total()) break;
          }
      truncate_at_goal();
      if (before - total() <= kRoundTol * before) {
        if (max_len <= finest) break;
        max_len *= 0.5;
      }
    }
    // The last moves may have made some vertices removable.
    const double before = total();
    shortcut_pass();
    truncate_at_goal();
    report(before);
  }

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
      if (stopped()) return;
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
      {
        // TBB's fork/join, told to ThreadSanitizer (no-op otherwise); its join
        // edge is taken when it is destroyed, so before props is read below.
        tsan::ForkJoin region;
        arena_.execute([&] {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count),
                            region.body([&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t k = r.begin(); k != r.end() && !stopped(); ++k)
                                props[k] = propose(first_centre + 2 * w * k, w, step);
                            }));
        });
      }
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
  std::vector<Point2> best_pts_;
  double best_total_;
  std::function<bool()> stop_;
  std::function<void()> progress_;
};

}  // namespace carrt
