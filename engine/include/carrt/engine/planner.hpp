#pragma once
// RRT, RRT* and CARRT* over any problem type (see PlanningProblem below).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <concepts>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "carrt/engine/ce_sampling.hpp"
#include "carrt/engine/cost.hpp"
#include "carrt/engine/errors.hpp"
#include "carrt/engine/profile.hpp"
#include "carrt/engine/result.hpp"
#include "carrt/engine/settings.hpp"
#include "carrt/engine/tree.hpp"
#include "carrt/engine/tsan_annotations.hpp"
#include "carrt/kernels/cross_entropy.hpp"
#include "carrt/kernels/polyline_batch.hpp"
#include "carrt/kernels/rollout_batch.hpp"
#include "carrt/kernels/simd.hpp"
#include "carrt/kernels/rng.hpp"
#include "carrt/kernels/unicycle.hpp"
#include "carrt/spatial/kd_index.hpp"

namespace carrt {

/// What the planners need of a problem: a box-bounded state space of fixed
/// dimension, point and straight-segment validity, a goal ball, the free
/// volume (for the radius of Theorem 3) and a cost objective.
template <class P>
concept PlanningProblem = requires(const P& p, const typename P::State& a) {
  { P::kDim } -> std::convertible_to<int>;
  requires CostObjective<typename P::Objective, typename P::State>;
  { p.valid(a) } -> std::same_as<bool>;
  { p.segment_valid(a, a) } -> std::same_as<bool>;
  { p.in_goal(a) } -> std::same_as<bool>;
  { p.free_volume() } -> std::convertible_to<double>;
  p.lo[0];
  p.hi[0];
  p.start;
  p.goal_center;
  p.goal_radius;
  p.objective;
};

/// Cost-aware RRT* (CARRT*) after Suh, Gong and Oh, "Fast Sampling-Based
/// Cost-Aware Path Planning with Nonmyopic Extensions Using Cross Entropy"
/// (IEEE T-RO 2017), with RRT and RRT* (Karaman and Frazzoli, IJRR 2011) as the
/// special cases that skip the cross-entropy extension (RRT* keeps T = T_e) and,
/// for RRT, also Choose_Parent and rewiring. Each iteration samples x_rand,
/// finds its nearest vertex in T and either steers by `range` (standard
/// extension) or, when x_rand is farther than `ce_threshold`, optimises a
/// low-cost path towards it by cross entropy (waypoint or unicycle
/// motion primitives), cuts it into pieces of length `range` and inserts the
/// first piece into both trees (Plan_DoubleTrees) and the rest into T_e only
/// (Plan_SingleTree). Edges are straight lines whose costs come from the
/// problem's exact objective, so every stored cost is the cost of its path.
/// Threading: one solve at a time per instance; CE samples are evaluated
/// in parallel on `threads` workers, with results independent of the count.
template <PlanningProblem Problem>
class Planner {
 public:
  static constexpr int D = Problem::kDim;
  using State = typename Problem::State;
  using Tree = TreeArena<D>;

  struct CeOutcome {
    bool ok = false;
    std::vector<State> path;  // from ... end (x_rand for waypoints, near it for motions)
    double cost = std::numeric_limits<double>::infinity();  // ranking cost of `path`
    std::vector<double> best_by_iteration;
  };

  Planner(const Problem& problem, PlannerKind kind, const PlannerSettings& settings)
      : problem_(problem),
        kind_(kind),
        s_(settings),
        rng_(settings.seed),
        index_te_(tree_.pos),
        index_t_(tree_.pos),
        arena_(settings.threads == 0 ? tbb::task_arena::automatic : static_cast<int>(settings.threads)) {
    s_.validate();
    if (kind_ == PlannerKind::CarrtM && !kHasUnicycle)
      throw InputError("planner 'carrt-m' needs a unicycle robot in the plane");
    ce_ = make_ce_sampler<D>(kind_, s_, &problem_.lo[0], &problem_.hi[0]);  // SCERRT* / TCERRT*
    constexpr double d = D;
    const double zeta = std::pow(std::numbers::pi, d / 2) / std::tgamma(d / 2 + 1);
    gamma_ = s_.rewire_factor * std::pow(2 * (1 + 1 / d), 1 / d) *
             std::pow(problem_.free_volume() / zeta, 1 / d);
    start_clock();
  }
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Grows the trees until the time limit or the iteration limit and returns
  /// the cheapest goal-reaching path of T_e.
  PlanResult solve() {
    start_clock();
    prof_.start(s_.profile || s_.trace || s_.profile_every > 0, t0_,
                static_cast<std::size_t>(arena_.max_concurrency()));
    if (tree_.size() == 0) add_vertex(problem_.start, kNoVertex, 0.0, true);
    checkpoints_.clear();
    next_checkpoint_ = 0;
    while (stats_.iterations < s_.max_iterations && !out_of_time()) {
      if (s_.trace) prof_.set_tracing(trace_this_iteration(stats_.iterations));
      iterate();
      ++stats_.iterations;
      if (s_.profile_every > 0 && stats_.iterations % s_.profile_every == 0) snapshot();
      if (next_checkpoint_ < s_.checkpoints_s.size()) record_checkpoints(elapsed());
    }
    prof_.set_tracing(false);
    record_checkpoints(kInf);  // the ones the solve did not reach: its final state
    return result();
  }

  const Tree& tree() const { return tree_; }
  double near_radius() const {
    const double n = static_cast<double>(tree_.size()) + 1.0;
    return gamma_ * std::pow(std::log(n) / n, 1.0 / D);
  }
  double gamma() const { return gamma_; }

  /// CE_Extend from `from` towards `to` with the planner's primitives
  /// (waypoints unless the planner is carrt-m). Public for tests.
  CeOutcome ce_extend(const State& from, const State& to) {
    if constexpr (kHasUnicycle) {
      if (kind_ == PlannerKind::CarrtM) return ce_motion(from, to);
    }
    return ce_waypoints(from, to);
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr bool kHasUnicycle = requires { Problem::kHasUnicycle; } && D == 2;
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  struct Candidate {
    std::uint32_t v;
    double edge;   // J(Line(v, x_new))
    double total;  // Cost(v) + edge
    signed char valid;  // -1 unknown, 0 colliding, 1 free
  };

  /// The first trace_full_iterations iterations are traced; after that the stride
  /// doubles every trace_full_iterations traced iterations, so a trace of n
  /// iterations holds O(trace_full_iterations * log n) of them.
  bool trace_this_iteration(std::uint64_t it) const {
    const std::uint64_t n = s_.trace_full_iterations;
    if (it < n) return true;
    std::uint64_t stride = 2, start = n;
    while (it >= start + stride * n) {
      start += stride * n;
      stride *= 2;
    }
    return (it - start) % stride == 0;
  }

  void snapshot() {
    ProfileSample p;
    p.iterations = stats_.iterations;
    p.t = elapsed();
    p.vertices_t = vertices_t_;
    p.vertices_te = tree_.size();
    p.long_extensions = stats_.long_extensions;
    p.standard_extensions = stats_.standard_extensions;
    p.profile = prof_.profile;
    samples_.push_back(p);
  }

  /// Records every checkpoint due by time `now` (all remaining ones for now = inf).
  void record_checkpoints(double now) {
    const double t = elapsed();
    for (; next_checkpoint_ < s_.checkpoints_s.size() && s_.checkpoints_s[next_checkpoint_] <= now; ++next_checkpoint_) {
      const bool solved = best_goal_ != kNoVertex;
      checkpoints_.push_back({s_.checkpoints_s[next_checkpoint_], t, solved, solved ? best_cost_ : 0.0,
                              stats_.iterations, vertices_t_, tree_.size(), stats_.ce_extensions,
                              stats_.long_extensions});
    }
  }

  void start_clock() {
    t0_ = Clock::now();
    deadline_ = t0_ + std::chrono::duration_cast<Clock::duration>(
                          std::chrono::duration<double>(std::min(s_.time_limit_s, 1e9)));
  }
  bool carrt() const { return kind_ == PlannerKind::CarrtW || kind_ == PlannerKind::CarrtM; }
  bool out_of_time() const { return Clock::now() >= deadline_; }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  const spatial::KdIndex<D>& index_t() const { return carrt() ? index_t_ : index_te_; }
  double edge_cost(const State& a, const State& b) const { return problem_.objective.motion_cost(a, b).value; }
  static double distance(const State& a, const State& b) {
    double s = 0;
    for (int k = 0; k < D; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
    return std::sqrt(s);
  }

  // ---- Sample ---------------------------------------------------------------
  State sample() {
    auto scope = prof_.scope(Phase::Sample, 1);
    State x{};
    if (ce_) {  // SCERRT* / TCERRT*: the CE density, refitted on each new best goal path
      if (ce_stale_) {
        std::vector<State> path;
        for (auto v = best_goal_; v != kNoVertex; v = tree_.parent[v]) path.push_back(tree_.pos[v]);
        std::reverse(path.begin(), path.end());
        ce_->observe(path, best_cost_);
        ce_stale_ = false;
      }
      if (ce_->draw(rng_, x) && problem_.valid(x)) return x;
    }
    if (s_.goal_bias > 0 && rng_.uniform() < s_.goal_bias) {
      for (int attempt = 0; attempt < 100; ++attempt) {
        double n2 = 0;
        for (int k = 0; k < D; ++k) {
          x[k] = rng_.normal();
          n2 += x[k] * x[k];
        }
        const double r = problem_.goal_radius * std::pow(rng_.uniform(), 1.0 / D) / std::sqrt(n2);
        for (int k = 0; k < D; ++k) x[k] = problem_.goal_center[k] + r * x[k];
        if (problem_.valid(x)) return x;
      }
    }
    for (int attempt = 0; attempt < 100; ++attempt) {
      for (int k = 0; k < D; ++k) x[k] = rng_.uniform(problem_.lo[k], problem_.hi[k]);
      if (problem_.valid(x)) break;
    }
    return x;
  }

  // ---- One iteration of Algorithm 2 -----------------------------------------
  void iterate() {
    const State x_rand = sample();
    std::uint32_t nearest;
    {
      auto scope = prof_.scope(Phase::Nearest, 1);
      nearest = index_t().nearest(x_rand.data());
    }
    if (carrt() && distance(tree_.pos[nearest], x_rand) > s_.ce_threshold) {
      if (extend_long(nearest, x_rand)) return;
    }
    extend_standard(nearest, x_rand);
  }

  void extend_standard(std::uint32_t nearest, const State& x_rand) {
    const State& from = tree_.pos[nearest];
    const double d = distance(from, x_rand);
    if (d == 0.0) return;
    State x_new = x_rand;
    if (d > s_.range)
      for (int k = 0; k < D; ++k) x_new[k] = from[k] + (x_rand[k] - from[k]) * (s_.range / d);
    ++stats_.standard_extensions;
    if (collision_free(from, x_new)) connect(nearest, x_new, true);
  }

  /// Lines 7-13 of Algorithm 2. False when CE found no feasible path (the
  /// caller then falls back to a standard extension).
  bool extend_long(std::uint32_t nearest, const State& x_rand) {
    ++stats_.ce_extensions;
    const CeOutcome ce = ce_extend(tree_.pos[nearest], x_rand);
    if (!ce.ok) return false;
    std::vector<State> pieces;
    {
      auto scope = prof_.scope(Phase::Fragment);
      pieces = fragment(ce.path);
      prof_.add_items(Phase::Fragment, pieces.size());
    }
    if (pieces.empty()) return false;
    std::uint32_t prev = connect(nearest, pieces[0], true);  // Plan_DoubleTrees
    if (prev == kNoVertex) return false;
    ++stats_.long_extensions;
    for (std::size_t i = 1; i < pieces.size() && !out_of_time(); ++i) {
      const std::uint32_t v = connect(prev, pieces[i], false);  // Plan_SingleTree
      if (v == kNoVertex) break;
      prev = v;
    }
    return true;
  }

  /// Fragment(P*, rho): the points at arc length rho, 2 rho, ... and the end.
  std::vector<State> fragment(const std::vector<State>& path) const {
    std::vector<State> out;
    double carried = 0;  // arc length since the last emitted point
    for (std::size_t i = 1; i < path.size(); ++i) {
      const double len = distance(path[i - 1], path[i]);
      double along = s_.range - carried;
      while (along <= len) {
        State p;
        for (int k = 0; k < D; ++k) p[k] = path[i - 1][k] + (path[i][k] - path[i - 1][k]) * (along / len);
        out.push_back(p);
        along += s_.range;
      }
      carried = len - (along - s_.range);
    }
    if (path.size() >= 2 && carried > 1e-9 * s_.range) out.push_back(path.back());
    return out;
  }

  // ---- Plan_DoubleTrees (into_t) / Plan_SingleTree (!into_t) -----------------
  /// Inserts x_new under the cheapest collision-free parent among x_nearest and
  /// Near(T_e, x_new), then rewires. Returns the new vertex or kNoVertex.
  std::uint32_t connect(std::uint32_t nearest, const State& x_new, bool into_t) {
    if (distance(tree_.pos[nearest], x_new) == 0.0) return kNoVertex;
    std::size_t chosen;
    {
      auto scope = prof_.scope(Phase::ChooseParent);
      chosen = choose_parent(nearest, x_new);
    }
    if (chosen == cand_.size()) return kNoVertex;
    const Candidate parent = cand_[chosen];
    if (into_t && carrt() && !tree_.in_t[parent.v]) update_tree(parent.v);  // Algorithm 6
    const std::uint32_t v = add_vertex(x_new, parent.v, parent.edge, into_t || !carrt());
    if (kind_ != PlannerKind::Rrt) {
      auto scope = prof_.scope(into_t || !carrt() ? Phase::RewireT : Phase::RewireTe);
      rewire(v, chosen, into_t);
    }
    return v;
  }

  /// Choose_Parent (Algorithm 5): the index in cand_ of the cheapest
  /// collision-free parent of x_new among x_nearest and Near(T_e, x_new), or
  /// cand_.size() if there is none. cand_ keeps every candidate for rewiring.
  std::size_t choose_parent(std::uint32_t nearest, const State& x_new) {
    cand_.clear();
    from_.clear();
    from_.push_back(nearest);
    if (kind_ != PlannerKind::Rrt) {
      auto scope = prof_.scope(Phase::Near);
      index_te_.radius(x_new.data(), near_radius(), near_);
      prof_.add_items(Phase::Near, near_.size());
      for (const auto u : near_)
        if (u != nearest) from_.push_back(u);
    }
    if constexpr (Problem::Objective::kSymmetric) {
      return choose_parent_all_edges(x_new);
    } else {
      return choose_parent_bounded(x_new);
    }
  }

  /// All edge costs in one call (the objective batches them), then collision
  /// checks lazily in increasing cost-to-come order: the first free one is the
  /// cheapest free one. Rewiring reuses these edge costs (the cost is symmetric).
  std::size_t choose_parent_all_edges(const State& x_new) {
    edges_.resize(from_.size());
    {
      auto edge_scope = prof_.scope(Phase::EdgeCost, from_.size());
      if constexpr (requires { problem_.objective.motion_costs_to(nullptr, std::size_t{}, x_new, nullptr); }) {
        from_pos_.resize(from_.size());
        for (std::size_t i = 0; i < from_.size(); ++i) from_pos_[i] = &tree_.pos[from_[i]];
        problem_.objective.motion_costs_to(from_pos_.data(), from_.size(), x_new, edges_.data());
      } else {
        for (std::size_t i = 0; i < from_.size(); ++i) edges_[i] = edge_cost(tree_.pos[from_[i]], x_new);
      }
    }
    for (std::size_t i = 0; i < from_.size(); ++i)
      cand_.push_back({from_[i], edges_[i], tree_.cost[from_[i]] + edges_[i], -1});
    sort_candidates();
    for (const std::size_t i : order_) {
      Candidate& c = cand_[i];
      c.valid = collision_free(tree_.pos[c.v], x_new) ? 1 : 0;
      if (c.valid) return i;
    }
    return cand_.size();
  }

  /// For a direction-dependent cost (mechanical work): candidates in increasing
  /// order of Cost(u) + heuristic(u, x_new), a lower bound of their cost-to-come
  /// through u; the exact edge is integrated only while that bound can still beat
  /// the best free candidate found, so the result equals the exhaustive minimum.
  std::size_t choose_parent_bounded(const State& x_new) {
    for (const auto u : from_)
      cand_.push_back({u, kInf, tree_.cost[u] + problem_.objective.heuristic(tree_.pos[u], x_new).value, -1});
    sort_candidates();
    std::size_t best = cand_.size();
    double best_total = kInf;
    for (const std::size_t i : order_) {
      Candidate& c = cand_[i];
      if (!(c.total < best_total)) break;
      {
        auto edge_scope = prof_.scope(Phase::EdgeCost, 1);
        c.edge = edge_cost(tree_.pos[c.v], x_new);
      }
      const double total = tree_.cost[c.v] + c.edge;
      if (!(total < best_total)) continue;
      c.valid = collision_free(tree_.pos[c.v], x_new) ? 1 : 0;
      if (c.valid) {
        best = i;
        best_total = total;
      }
    }
    if (best < cand_.size()) cand_[best].total = best_total;
    return best;
  }

  void sort_candidates() {
    order_.resize(cand_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
    std::stable_sort(order_.begin(), order_.end(),
                     [&](std::size_t a, std::size_t b) { return cand_[a].total < cand_[b].total; });
  }

  /// Lines 10-23 of Algorithm 3 (into_t) or 5-10 of Algorithm 4.
  void rewire(std::uint32_t v, std::size_t chosen, bool into_t) {
    const State x_new = tree_.pos[v];
    for (std::size_t i = 0; i < cand_.size(); ++i) {
      if (i == chosen) continue;
      Candidate& c = cand_[i];
      double e = c.edge;
      if constexpr (!Problem::Objective::kSymmetric) {
        // The heuristic is a lower bound of the edge cost: most near vertices are
        // not dearer than x_new by even that much, and need no exact integration.
        if (!(tree_.cost[v] + problem_.objective.heuristic(x_new, tree_.pos[c.v]).value < tree_.cost[c.v])) continue;
        auto scope = prof_.scope(Phase::EdgeCost, 1);
        e = edge_cost(x_new, tree_.pos[c.v]);
      }
      if (!(tree_.cost[v] + e < tree_.cost[c.v])) continue;
      if (c.valid < 0) c.valid = collision_free(x_new, tree_.pos[c.v]) ? 1 : 0;
      if (!c.valid) continue;
      if (carrt()) {
        if (into_t && !tree_.in_t[c.v]) {
          mark_in_t(c.v);  // lines 12-14: x_near joins T under x_new
        } else if (!into_t && tree_.in_t[c.v] && !tree_.in_t[v]) {
          // A vertex of T may only hang below a vertex of T (E is a subset of E_e):
          // pull x_new and its T_e ancestors into T first, as Update_Tree does.
          update_tree(v);
        }
      }
      tree_.reparent(c.v, v, e, [&](std::uint32_t u) { note_cost(u); });
    }
  }

  /// Update_Tree (Algorithm 6): adds v and its T_e ancestors to T.
  void update_tree(std::uint32_t v) {
    auto scope = prof_.scope(Phase::UpdateTree);
    while (v != kNoVertex && !tree_.in_t[v]) {
      prof_.add_items(Phase::UpdateTree, 1);
      mark_in_t(v);
      v = tree_.parent[v];
    }
  }

  void mark_in_t(std::uint32_t v) {
    tree_.in_t[v] = 1;
    index_t_.insert(v);
    ++vertices_t_;
  }

  bool collision_free(const State& a, const State& b) {
    auto scope = prof_.scope(Phase::CollisionCheck, 1);
    return problem_.segment_valid(a, b);
  }

  std::uint32_t add_vertex(const State& x, std::uint32_t parent, double edge, bool in_t) {
    const std::uint32_t v = tree_.add(x, parent, edge, in_t, problem_.in_goal(x));
    index_te_.insert(v);
    if (in_t) {
      if (carrt()) index_t_.insert(v);
      ++vertices_t_;
    }
    note_cost(v);
    return v;
  }

  void note_cost(std::uint32_t v) {
    if (!tree_.in_goal[v] || !(tree_.cost[v] < best_cost_)) return;
    best_cost_ = tree_.cost[v];
    best_goal_ = v;
    ce_stale_ = ce_ != nullptr;
    trace_.push_back({elapsed(), stats_.iterations + 1, best_cost_});
  }

  // ---- CE_Extend with waypoint primitives (CARRT*(W)) ------------------------
  CeOutcome ce_waypoints(const State& from, const State& to) {
    auto scope = prof_.scope(Phase::CeExtend);
    const std::size_t m = s_.ce_primitives, k = D, P = m * k, N = s_.ce_samples;
    const double dist = distance(from, to);
    kernels::GaussianPrimitives g;
    const double sigma0 = std::max(s_.ce_init_sigma * dist, s_.ce_min_sigma);
    for (std::size_t j = 0; j < m; ++j) {
      Eigen::VectorXd mu(D);
      const double t = static_cast<double>(j + 1) / static_cast<double>(m + 1);
      for (int a = 0; a < D; ++a) mu[a] = from[a] + t * (to[a] - from[a]);
      g.mean.push_back(mu);
      g.cov.push_back(Eigen::MatrixXd::Identity(D, D) * sigma0 * sigma0);
    }
    auto rank = [&](const double* w, std::size_t count, double* out) { rank_waypoints(from, to, w, count, out); };
    std::vector<double> best(P);
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t a = 0; a < k; ++a) best[j * k + a] = g.mean[j][static_cast<Eigen::Index>(a)];
    double best_cost;
    rank(best.data(), 1, &best_cost);  // the straight line
    std::vector<double> buf(N * P), costs(N);
    CeOutcome out;
    for (unsigned it = 0; it < s_.ce_iterations && !out_of_time(); ++it) {
      {
        auto sampling = prof_.scope(Phase::CeSample, N);
        const auto chol = kernels::cholesky_factors(g);
        for (std::size_t i = 0; i < N; ++i) {
          double* w = &buf[i * P];
          kernels::sample_gaussians(g, chol, rng_, w);
          for (std::size_t j = 0; j < m; ++j)
            for (std::size_t a = 0; a < k; ++a)
              w[j * k + a] = std::clamp(w[j * k + a], problem_.lo[a], problem_.hi[a]);
        }
      }
      {
        auto evaluation = prof_.scope(Phase::CeEvaluate, N * (m + 1));
        evaluate_blocks(N, [&](std::size_t begin, std::size_t count) { rank(&buf[begin * P], count, &costs[begin]); });
      }
      std::vector<std::size_t> elite;
      {
        auto selection = prof_.scope(Phase::CeSelect, N);
        elite = kernels::select_smallest(costs, elite_count());
      }
      refit(elite, elite.empty() ? kInf : costs[elite.back()], buf, P, best, best_cost, g);
      if (!elite.empty() && costs[elite[0]] < best_cost) {
        best_cost = costs[elite[0]];
        std::copy(&buf[elite[0] * P], &buf[elite[0] * P] + P, best.begin());
      }
      out.best_by_iteration.push_back(best_cost);
    }
    if (!std::isfinite(best_cost)) return out;
    out.ok = true;
    out.cost = best_cost;
    out.path.push_back(from);
    for (std::size_t j = 0; j < m; ++j) {
      State p;
      std::copy(&best[j * k], &best[(j + 1) * k], p.begin());
      out.path.push_back(p);
    }
    out.path.push_back(to);
    return out;
  }

  /// Ranking costs of `count` waypoint samples w[i * m * D ...] as polylines
  /// from -> w_1 .. w_m -> to: +inf when a segment is invalid, otherwise the
  /// objective's batched polyline cost (2-D maps) or the exact edge costs.
  void rank_waypoints(const State& from, const State& to, const double* w, std::size_t count,
                      double* out) const {
    const std::size_t m = s_.ce_primitives, n = m + 2, P = m * D;
    std::vector<double> pts(count * n * D);
    std::vector<bool> ok(count, true);
    for (std::size_t i = 0; i < count; ++i) {
      double* q = &pts[i * n * D];
      std::copy(from.begin(), from.end(), q);
      std::copy(w + i * P, w + (i + 1) * P, q + D);
      std::copy(to.begin(), to.end(), q + (n - 1) * D);
      for (std::size_t j = 1; j < n && ok[i]; ++j) {
        State a, b;
        std::copy(q + (j - 1) * D, q + j * D, a.begin());
        std::copy(q + j * D, q + (j + 1) * D, b.begin());
        ok[i] = problem_.segment_valid(a, b);
      }
    }
    if constexpr (requires { problem_.objective.polyline_model(); } && D == 2) {
      for (std::size_t begin = 0; begin < count; begin += kernels::simd::kLanes) {
        const std::size_t c = std::min(kernels::simd::kLanes, count - begin);
        std::array<const double*, kernels::simd::kLanes> ptr{};
        for (std::size_t l = 0; l < c; ++l) ptr[l] = &pts[(begin + l) * n * D];
        kernels::polyline_costs_batch(problem_.objective.polyline_model(), ptr.data(), c, n, out + begin);
      }
    } else {
      for (std::size_t i = 0; i < count; ++i) {
        double total = 0;
        if (!ok[i]) continue;  // +inf below; exact edge costs are too dear to waste on it
        for (std::size_t j = 1; j < n; ++j) {
          State a, b;
          std::copy(&pts[(i * n + j - 1) * D], &pts[(i * n + j) * D], a.begin());
          std::copy(&pts[(i * n + j) * D], &pts[(i * n + j + 1) * D], b.begin());
          total += edge_cost(a, b);
        }
        out[i] = total;
      }
    }
    for (std::size_t i = 0; i < count; ++i)
      if (!ok[i]) out[i] = kInf;
  }

  std::size_t elite_count() const {
    return std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(s_.ce_elite * s_.ce_samples)));
  }

  /// Eqs. (3)/(4): refit the Gaussians on the elites, with the best sample so
  /// far taking the place of the worst elite when it is cheaper.
  void refit(const std::vector<std::size_t>& elite, double worst_elite_cost,
             const std::vector<double>& buf, std::size_t P, const std::vector<double>& best, double best_cost,
             kernels::GaussianPrimitives& g) {
    std::vector<const double*> ptrs;
    for (const auto e : elite) ptrs.push_back(&buf[e * P]);
    if (std::isfinite(best_cost)) {
      if (ptrs.size() < elite_count()) ptrs.push_back(best.data());
      else if (best_cost < worst_elite_cost) ptrs.back() = best.data();
    }
    if (ptrs.size() < 2) return;  // too few feasible samples: keep the distribution
    auto scope = prof_.scope(Phase::CeUpdate, ptrs.size());
    kernels::refit_gaussians(ptrs, s_.ce_min_sigma * s_.ce_min_sigma, g);
  }

  /// Calls f(begin, count) for blocks of one SIMD batch of samples, in parallel
  /// on the planner's arena. Blocks are fixed by index, so results do not depend
  /// on the number of threads.
  template <class F>
  void evaluate_blocks(std::size_t n, F&& f) {
    constexpr std::size_t W = kernels::simd::kLanes;
    const std::size_t blocks = (n + W - 1) / W;
    tsan::ForkJoin region;  // TBB's fork/join, told to ThreadSanitizer (no-op otherwise)
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
        region.task_begin();
        const auto slot = static_cast<std::size_t>(tbb::this_task_arena::current_thread_index());
        prof_.worker_event(slot, Phase::CeEvaluate, 'B');
        for (std::size_t b = r.begin(); b != r.end(); ++b) f(b * W, std::min(W, n - b * W));
        prof_.worker_event(slot, Phase::CeEvaluate, 'E');
        region.task_end();
      });
    });
  }

  // ---- CE_Extend with unicycle motion primitives (CARRT*(M)) -----------------
  // Parameters of one sample: [heading offset at x_nearest, u_1, t_1, ..., u_m, t_m].
  // The tree stores positions only, so the initial heading is free and optimised too.
  CeOutcome ce_motion(const State& from, const State& to) {
    auto scope = prof_.scope(Phase::CeExtend);
    CeOutcome out;
    if constexpr (kHasUnicycle) {
      const std::size_t m = s_.ce_primitives, P = 1 + 2 * m, N = s_.ce_samples;
      kernels::UnicycleParams up = problem_.robot;
      up.u_max = s_.u_max;
      const double dist = distance(from, to);
      const double theta0 = std::atan2(to[1] - from[1], to[0] - from[0]);
      const double t0 = dist / up.speed / static_cast<double>(m);
      up.t_max = 4.0 * t0;
      kernels::GaussianPrimitives g;
      g.mean.push_back(Eigen::VectorXd::Zero(1));
      g.cov.push_back(Eigen::MatrixXd::Constant(1, 1, s_.ce_heading_sigma * s_.ce_heading_sigma));
      for (std::size_t j = 0; j < m; ++j) {
        g.mean.push_back(Eigen::Vector2d(0.0, t0));
        g.cov.push_back(Eigen::Vector2d(s_.u_max * s_.u_max, t0 * t0).asDiagonal());
      }
      const auto& obj = problem_.objective;
      auto roll = [&](const double* w, double* end_dist, std::vector<double>* pts) {
        double ex = from[0], ey = from[1];
        const double c = kernels::rollout_unicycle(
            up, from[0], from[1], theta0 + w[0], w + 1, m,
            [&](double x0, double y0, double x1, double y1) {
              ex = x1;
              ey = y1;
              return obj.step_cost(x0, y0, x1, y1);
            },
            [&](double x, double y) { return problem_.valid(State{x, y}); }, pts);
        if (end_dist) *end_dist = std::hypot(ex - to[0], ey - to[1]);
        return c;
      };
      // "Close to the goal region" (layer 1) means ending within arrive_tol of x_rand.
      const double arrive_tol = s_.range;
      std::vector<double> best(P, 0.0), buf(N * P), costs(N), ends(N);
      for (std::size_t j = 0; j < m; ++j) best[2 + 2 * j] = t0;
      double best_end = 0;
      double best_cost = roll(best.data(), &best_end, nullptr);  // straight towards x_rand
      if (best_end > arrive_tol) best_cost = kInf;
      std::vector<double> closest(best);
      double closest_end = std::isfinite(best_cost) ? best_end : kInf;
      const auto n_near = std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(s_.ce_elite_near * static_cast<double>(N))));
      for (unsigned it = 0; it < s_.ce_iterations && !out_of_time(); ++it) {
        std::uint64_t steps = 0;  // rollout steps, for the profile
        {
          auto sampling = prof_.scope(Phase::CeSample, N);
          const auto chol = kernels::cholesky_factors(g);
          for (std::size_t i = 0; i < N; ++i) {
            double* w = &buf[i * P];
            kernels::sample_gaussians(g, chol, rng_, w);
            w[0] = std::clamp(w[0], -std::numbers::pi, std::numbers::pi);
            for (std::size_t j = 0; j < m; ++j) {
              w[1 + 2 * j] = std::clamp(w[1 + 2 * j], -up.u_max, up.u_max);
              w[2 + 2 * j] = std::clamp(w[2 + 2 * j], 0.0, up.t_max);
              steps += static_cast<std::uint64_t>(std::lround(w[2 + 2 * j] / up.dt));
            }
          }
        }
        {
          auto evaluation = prof_.scope(Phase::CeEvaluate, steps);
          evaluate_blocks(N, [&](std::size_t begin, std::size_t count) {
            constexpr std::size_t W = kernels::simd::kLanes;
            std::array<double, W> theta{}, ex{}, ey{};
            std::array<const double*, W> prim{};
            for (std::size_t l = 0; l < count; ++l) {
              theta[l] = theta0 + buf[(begin + l) * P];
              prim[l] = &buf[(begin + l) * P + 1];
            }
            kernels::rollout_unicycle_batch(up, from[0], from[1], theta.data(), prim.data(), count, m,
                                            problem_.feasibility, obj.rollout_model(), &costs[begin],
                                            ex.data(), ey.data());
            for (std::size_t l = 0; l < count; ++l) ends[begin + l] = std::hypot(ex[l] - to[0], ey[l] - to[1]);
          });
        }
        std::vector<std::size_t> elite;
        {
          auto selection = prof_.scope(Phase::CeSelect, N);
          // Layer 1: at most eta_a N_t feasible samples, those ending within
          // arrive_tol of x_rand; while fewer than two arrive, the closest ones.
          std::vector<double> end_score(N);
          for (std::size_t i = 0; i < N; ++i) end_score[i] = std::isfinite(costs[i]) ? ends[i] : kInf;
          auto near_set = kernels::select_smallest(end_score, n_near);
          if (!near_set.empty() && ends[near_set[0]] < closest_end) {
            closest_end = ends[near_set[0]];
            std::copy(&buf[near_set[0] * P], &buf[near_set[0] * P] + P, closest.begin());
          }
          std::size_t arrived = 0;
          while (arrived < near_set.size() && ends[near_set[arrived]] <= arrive_tol) ++arrived;
          if (arrived >= 2) near_set.resize(arrived);
          // Layer 2: the eta_b N_t cheapest of those.
          std::vector<double> layer2(N, kInf);
          for (const auto i : near_set) layer2[i] = costs[i];
          elite = kernels::select_smallest(layer2, elite_count());
        }
        refit(elite, elite.empty() ? kInf : costs[elite.back()], buf, P, best, best_cost, g);
        for (const auto e : elite)
          if (ends[e] <= arrive_tol && costs[e] < best_cost) {
            best_cost = costs[e];
            std::copy(&buf[e * P], &buf[e * P] + P, best.begin());
          }
        out.best_by_iteration.push_back(best_cost);
      }
      if (!std::isfinite(best_cost) && !std::isfinite(closest_end)) return out;
      const std::vector<double>& chosen = std::isfinite(best_cost) ? best : closest;
      std::vector<double> pts;
      out.cost = roll(chosen.data(), nullptr, &pts);
      if (!std::isfinite(out.cost)) return out;
      out.ok = true;
      for (std::size_t i = 0; i + 1 < pts.size(); i += 2) out.path.push_back(State{pts[i], pts[i + 1]});
    }
    return out;
  }

  // ---- Result ---------------------------------------------------------------
  PlanResult result() const {
    PlanResult r;
    r.stats = stats_;
    r.stats.vertices_te = tree_.size();
    r.stats.vertices_t = vertices_t_;
    r.stats.time_s = elapsed();
    r.trace = trace_;
    r.checkpoints = checkpoints_;
    r.profile = prof_.profile;
    r.profile_samples = samples_;
    if (s_.trace) r.phase_trace = prof_.trace;
    if (best_goal_ != kNoVertex) {
      r.solved = true;
      r.cost = tree_.cost[best_goal_];
      for (auto v = best_goal_; v != kNoVertex; v = tree_.parent[v])
        r.path.emplace_back(tree_.pos[v].begin(), tree_.pos[v].end());
      std::reverse(r.path.begin(), r.path.end());
    }
    if (s_.record_tree) {
      r.tree.dim = D;
      for (std::uint32_t v = 0; v < tree_.size(); ++v) {
        r.tree.positions.insert(r.tree.positions.end(), tree_.pos[v].begin(), tree_.pos[v].end());
        r.tree.parent.push_back(tree_.parent[v]);
        r.tree.in_t.push_back(tree_.in_t[v]);
      }
    }
    return r;
  }

  const Problem& problem_;
  PlannerKind kind_;
  PlannerSettings s_;
  kernels::Rng rng_;
  Tree tree_;
  spatial::KdIndex<D> index_te_;  // all of T_e (Near)
  spatial::KdIndex<D> index_t_;   // T only (Nearest); unused unless CARRT*
  tbb::task_arena arena_;
  double gamma_ = 0;
  std::uint64_t vertices_t_ = 0;
  std::uint32_t best_goal_ = kNoVertex;
  double best_cost_ = kInf;
  std::vector<TraceEntry> trace_;
  std::vector<Checkpoint> checkpoints_;
  std::size_t next_checkpoint_ = 0;
  SolveStats stats_;
  Clock::time_point t0_{}, deadline_{};
  std::vector<Candidate> cand_;
  std::vector<std::size_t> order_;
  std::vector<std::uint32_t> near_;
  std::vector<std::uint32_t> from_;
  std::vector<const State*> from_pos_;
  std::vector<double> edges_;
  PhaseProfiler prof_;
  std::vector<ProfileSample> samples_;
  std::unique_ptr<CeSampler<D>> ce_;  // SCERRT* / TCERRT* only
  bool ce_stale_ = false;             // the best goal path changed since the last fit
};

}  // namespace carrt
