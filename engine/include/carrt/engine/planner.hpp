#pragma once
// RRT, RRT* and CARRT* over any problem type (see PlanningProblem below).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <concepts>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "carrt/engine/ce_sampling.hpp"
#include "carrt/engine/choose_parent.hpp"
#include "carrt/engine/cost.hpp"
#include "carrt/engine/errors.hpp"
#include "carrt/engine/path_refine.hpp"
#include "carrt/engine/profile.hpp"
#include "carrt/engine/result.hpp"
#include "carrt/engine/settings.hpp"
#include "carrt/engine/snapshot.hpp"
#include "carrt/engine/tree.hpp"
#include "carrt/engine/tsan_annotations.hpp"
#include "carrt/kernels/cross_entropy.hpp"
#include "carrt/kernels/polyline_batch.hpp"
#include "carrt/kernels/rng.hpp"
#include "carrt/kernels/rollout_batch.hpp"
#include "carrt/kernels/simd.hpp"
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

/// How CE_Extend cuts its n samples into evaluation blocks of at most `width`
/// (one SIMD batch): `parts` equal ranges, each cut into batches with a
/// partial last one. The layout depends on neither the thread count nor the
/// block order, so neither do the results.
struct CeBlockLayout {
  std::size_t n, width, part, per_part, blocks;
  CeBlockLayout(std::size_t n_samples, std::size_t parts, std::size_t w)
      : n(n_samples),
        width(w),
        part((n_samples + parts - 1) / parts),
        per_part((part + w - 1) / w),
        blocks(parts * per_part) {}
  /// Block b's samples [first, second); empty when n is too small to fill every part.
  std::pair<std::size_t, std::size_t> range(std::size_t b) const {
    const std::size_t lo = std::min(n, (b / per_part) * part + (b % per_part) * width);
    return {lo, std::min({n, (b / per_part + 1) * part, lo + width})};
  }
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
///
/// Parallel growth (threads > 1, docs/parallel.md): rounds of samples are first
/// speculated on all workers against the frozen trees (Sample, Nearest,
/// CE_Extend, Fragment, Near, edge costs, collision checks), then committed one
/// by one in sample order by the exact sequential algorithm, which reuses every
/// speculative result that is still the right one and computes the rest. Each
/// sample draws from its own random stream (seed, sample index), so the result
/// of an iteration-limited solve is the same for every thread count.
/// Threading: one solve() at a time per instance; best() and cancel() may be
/// called from any thread at any time, also during solve().
template <PlanningProblem Problem>
class Planner {
 public:
  /// Choose_Parent and rewiring integrate exactly only the edges a lower bound
  /// cannot rule out: always for direction-dependent costs, whose edges go one
  /// by one anyway, and for symmetric ones with an edge_bound (P1's certified
  /// midpoint bound, several times cheaper than the exact edge: about one
  /// candidate in ten needs its exact edge there). Symmetric costs without one
  /// (the arms) integrate every candidate edge in SIMD batches.
  static constexpr bool kBoundedEdges =
      !Problem::Objective::kSymmetric ||
      requires(const typename Problem::Objective& o, const typename Problem::State& s) {
    o.edge_bound(s, s);
  };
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
        arena_(settings.threads == 0 ? tbb::task_arena::automatic
                                     : static_cast<int>(settings.threads)) {
    s_.validate(kind_);
    s_.ce_iterations = ce_iterations_for(s_, kind_);
    s_.rewire_factor = rewire_factor_for(s_, kind_, static_cast<std::size_t>(D));
    if (kind_ == PlannerKind::CarrtM && !kHasUnicycle)
      throw InputError("planner 'carrt-m' needs a unicycle robot in the plane");
    if (s_.polish > 0 && !kCanPolish)
      throw InputError("planner setting 'polish' needs a 2-D scenario (it refines planar paths)");
    if (carrt() && static_cast<double>(s_.ce_samples) * s_.ce_primitives * D > 2e6)
      // Allocating and touching the buffer cannot be interrupted: N_t = 1000,
      // m = 1000 on a 10-D arm took 0.2 s of a 0.05 s budget; at the cap
      // (N_t = 10^6, m = 1, 2-D) a 0.05 s solve returned after 0.065 s.
      throw InputError(
          "planner settings 'ce_samples' (N_t) x 'ce_primitives' (m) x the state dimension must "
          "be <= 2 000 000 (the CE sample buffer)");
    if (carrt()) {
      // Fragment inserts a vertex every rho along a CE path, at once: a rho of
      // 1e-8 of the map made ~10^9 points (memory, no deadline check between).
      double diagonal2 = 0;
      for (int a = 0; a < D; ++a)
        diagonal2 += (problem_.hi[a] - problem_.lo[a]) * (problem_.hi[a] - problem_.lo[a]);
      if (!(s_.range >= 1e-4 * std::sqrt(diagonal2)))
        throw InputError(
            "planner setting 'range' (rho) must be >= 1e-4 of the space's diagonal for CARRT* "
            "(Fragment inserts a vertex every rho along a CE path)");
      if constexpr (kHasUnicycle) {
        // A rollout is integrated step by step with no deadline check inside: on a
        // 10^12 m map at the default 2 m/s and 0.01 s one took ~10^13 steps.
        const double steps = std::sqrt(diagonal2) / (problem_.robot.speed * problem_.robot.dt);
        if (kind_ == PlannerKind::CarrtM && !(steps <= 1e5))
          throw InputError(
              "planner 'carrt-m': crossing the space's diagonal takes more than 100 000 unicycle "
              "steps of robot.speed x robot.dt; raise robot.dt or robot.speed");
      }
    }
    ce_ = make_ce_sampler<D>(kind_, s_, &problem_.lo[0], &problem_.hi[0]);  // SCERRT* / TCERRT*
    constexpr double d = D;
    const double zeta = std::pow(std::numbers::pi, d / 2) / std::tgamma(d / 2 + 1);
    gamma_ = s_.rewire_factor * std::pow(2 * (1 + 1 / d), 1 / d) *
             std::pow(problem_.free_volume() / zeta, 1 / d);
    near_cap_ = s_.max_near_radius > 0 ? s_.max_near_radius : kInf;
    const auto workers = static_cast<std::size_t>(arena_.max_concurrency());
    // The CE baselines' sampler is sequential state (refitted on every new best path,
    // TCERRT*'s trajectory queue), so they grow on the solving thread only.
    parallel_ = workers > 1 && !ce_;
    // The arena's own start (~20 us once the runtime runs, carrt::WorkerThreads)
    // happens here, so a Solver pays it at construction rather than in solve().
    if (workers > 1) arena_.initialize();
    workers_ = std::vector<PhaseProfiler>(workers);
    slot_ran_ = std::make_unique<std::atomic<bool>[]>(workers);
    worker_scratch_ = std::vector<Scratch>(parallel_ ? workers : 0);
    round_ = s_.round_samples > 0 ? s_.round_samples : 16 * workers;
    round_now_ = s_.round_samples > 0 ? s_.round_samples : workers;
    if (parallel_) specs_.resize(round_);
    start_clock();
  }
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Grows the trees until the time limit, the iteration limit or cancel() and
  /// returns the cheapest goal-reaching path of T_e.
  PlanResult solve() { return solve(std::chrono::steady_clock::now()); }
  /// As solve(), with the time budget counted from `started` (a caller's own
  /// set-up before solve() then counts against the deadline too).
  PlanResult solve(std::chrono::steady_clock::time_point started) {
    start_clock(started);
    const bool profiling = s_.profile || s_.trace || s_.profile_every > 0;
    prof_.start(profiling, t0_, workers_.size());
    for (auto& w : workers_) w.start(profiling, t0_, 0);
    if (tree_.size() == 0) add_vertex(problem_.start, kNoVertex, 0.0, true);
    publish_best();
    checkpoints_.clear();
    next_checkpoint_ = 0;
    if (s_.polish > 0) {
      // Growth's share of the budget; every deadline check inside it (rounds,
      // CE_Extend, block builds) then aims at this earlier end.
      end_phase_at(1 - s_.polish);
      grow(false);
      end_phase_at(1);
      if (best_goal_ == kNoVertex) grow(true);  // nothing to polish yet: use the rest
      prof_.set_tracing(false);
      polish_best();
    } else {
      grow(false);
    }
    prof_.set_tracing(false);
    record_checkpoints(kInf);  // the ones the solve did not reach: its final state
    return result();
  }

  /// The best solution so far, copied out of the solver's last published
  /// snapshot: nothing before a goal is reached. Any thread, lock-free, never
  /// waits for the solver; O(path length).
  std::optional<BestSolution> best() const { return board_.read(); }
  /// Ends a running solve() at its next deadline check (as if its time were
  /// up); it still returns its best path. Any thread; sticky for this planner.
  void cancel() noexcept { cancel_.store(true, std::memory_order_relaxed); }

  const Tree& tree() const { return tree_; }
  /// The heap bytes the solve holds, estimated as the deadline's release
  /// reserve counts them: the trees, their KD indexes and the speculation
  /// slots' buffers (as of the latest round). Not while solve() runs.
  std::size_t held_bytes() const {
    return tree_.bytes() + index_te_.bytes() + index_t_.bytes() + spec_bytes_;
  }
  double near_radius() const { return radius_for(static_cast<double>(tree_.size()) + 1.0); }
  double gamma() const { return gamma_; }

  /// CE_Extend from `from` towards `to` with the planner's primitives
  /// (waypoints unless the planner is carrt-m). Public for tests.
  CeOutcome ce_extend(const State& from, const State& to) {
    Ctx c{prof_, rng_, scratch_};
    return ce_extend(c, from, to);
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr bool kHasUnicycle = (requires { Problem::kHasUnicycle; }) && D == 2;
  static constexpr bool kCanPolish = D == 2 && requires(const Problem& p) {
    p.objective.grid_spacing();
  };
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  static constexpr std::size_t kNoIndex = std::numeric_limits<std::size_t>::max();
  // Deferring KD block builds near the deadline: a build of the whole index
  // takes about this long per indexed vertex (nanoflann, 2-D, measured with margin).
  static constexpr double kMergeSecondsPerVertex = 2e-7;
  // Freeing the solve's heap (glibc hands the pages back to the kernel) took
  // 0.08-0.18 ns a byte on a 2-vCPU VM, one or two threads; with margin.
  static constexpr double kReleaseSecondsPerByte = 0.25e-9;
  // A warm helper's longest spin: several times a fragment's insertion on P1
  // (~0.2 ms, docs/parallel.md), short enough not to hold a core through a long
  // serial stretch.
  static constexpr auto kWarmSpin = std::chrono::microseconds(1000);

  struct Candidate {
    std::uint32_t v;    // the vertex, or kNoVertex for a speculative point not yet inserted
    const State* p;     // its position
    double cost;        // Cost(v) when the candidate list was built
    double edge;        // J(Line(v, x_new)), kUnknown until computed
    double total;       // Cost(v) + edge (a lower bound while edge is unknown)
    double rev;         // J(Line(x_new, v)) for direction-dependent costs, kUnknown until computed
    signed char valid;  // -1 unknown, 0 colliding, 1 free
    double d2 = 0;      // squared distance to x_new (kept from a speculation's Near query)
    double key = kUnknown;  // the objective's bound_key of the position, where it has one
    double lb = kUnknown;   // heuristic(position, x_new) once computed (symmetric bounded costs)
  };

  /// Buffers of one Choose_Parent / rewiring pass (one per speculation slot and one for the
  /// commit).
  struct Scratch {
    std::vector<Candidate> cand;
    std::vector<std::size_t> order;
    std::vector<std::uint32_t> near;
    std::vector<spatial::detail::Match> kd;
    std::vector<std::pair<double, std::uint32_t>> fresh;
    std::vector<std::size_t> unknown;
    std::vector<const State*> from_pos;
    std::vector<double> edges;
    std::vector<std::size_t> kept;  // gather_candidates: memo candidate -> position in cand
    bool order_ready = false;       // order already holds the sorted candidates
  };

  /// Where a step runs: its profiler, its random stream and its buffers.
  struct Ctx {
    PhaseProfiler& prof;
    kernels::Rng& rng;
    Scratch& s;
    const std::atomic<bool>* stop = nullptr;  // a look-ahead CE_Extend's own stop (LateCe)
  };

  /// A CE_Extend for the next sample, run on a worker while the commit inserts
  /// the current CE_Extend's fragment points (serial work that leaves the other
  /// workers idle). Its inputs are copies (the guessed nearest position, x_rand and
  /// the sample's stream after Sample), so it never reads the trees while the
  /// commit writes them. The commit uses its outcome only when the sample's live
  /// nearest vertex sits at exactly that position: the sequential algorithm then
  /// runs the same CE_Extend, so results stay those of one thread.
  struct LateCe {
    bool pending = false;     // started for `index` and not yet taken or discarded
    bool running = false;     // its task not yet waited for
    std::uint64_t index = 0;  // the sample it is for
    State from{}, to{};
    kernels::Rng rng{0};
    CeOutcome out;
    std::size_t slot = 0;  // the worker that ran it, and what its profile spent on it
    Profile mark, spent;
    std::atomic<bool> stop{false};
    std::optional<tsan::ForkJoin> region;
    tbb::task_group tasks;
  };

  /// One insertion point prepared against the frozen trees.
  struct PointMemo {
    State x{};
    std::uint32_t from = kNoVertex;  // the frozen vertex it is connected from, unless from_prev
    bool from_prev = false;          // from the previous fragment point (not yet a vertex)
    State from_pos{};                // that point
    bool ok = false;                 // a parent was found in the frozen trees
    double cost = 0;                 // its cost-to-come there (tentative)
    std::vector<Candidate> cand;     // from, then Near \ {from} in (distance, id) order
    std::vector<std::size_t> order;  // cand sorted by Choose_Parent's totals
  };

  /// One sample's speculative work (docs/parallel.md).
  struct Speculation {
    bool done = false;
    std::size_t slot = 0;  // the worker that ran it
    kernels::Rng rng{0};   // the sample's stream, right after Sample
    State x_rand{};
    std::uint32_t nearest = kNoVertex;
    bool has_ce = false;
    CeOutcome ce;
    std::vector<State> pieces;
    bool steer_known = false, steer_valid = false;
    std::vector<PointMemo> points;
    std::size_t n_points = 0;
    Profile mark, spent;  // the worker's profile after Nearest; what the rest cost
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

  Profile merged_profile() const {
    Profile p = prof_.profile;
    for (const auto& w : workers_) p.add(w.profile);
    for (const auto& o : owed_) p.discard(o);  // not yet settled (mid-round snapshots)
    return p;
  }

  void snapshot() {
    wait_look_ahead();  // its worker's profile is being written while it runs
    ProfileSample p;
    p.iterations = stats_.iterations;
    p.t = elapsed();
    p.vertices_t = vertices_t_;
    p.vertices_te = tree_.size();
    p.long_extensions = stats_.long_extensions;
    p.standard_extensions = stats_.standard_extensions;
    p.profile = merged_profile();
    samples_.push_back(p);
  }

  /// Records every checkpoint due by time `now` (all remaining ones for now = inf).
  void record_checkpoints(double now) {
    const double t = elapsed();
    for (; next_checkpoint_ < s_.checkpoints_s.size() && s_.checkpoints_s[next_checkpoint_] <= now;
         ++next_checkpoint_) {
      const bool solved = best_goal_ != kNoVertex;
      checkpoints_.push_back({s_.checkpoints_s[next_checkpoint_], t, solved,
                              solved ? reported_cost() : 0.0, stats_.iterations, vertices_t_,
                              tree_.size(), stats_.ce_extensions, stats_.long_extensions});
    }
  }

  void start_clock(Clock::time_point t0 = Clock::now()) {
    t0_ = t0;
    end_phase_at(1);
  }
  /// Ends the current phase at `share` of the time budget after t0_.
  void end_phase_at(double share) {
    end_ = t0_ + std::chrono::duration_cast<Clock::duration>(
                     std::chrono::duration<double>(share * std::min(s_.time_limit_s, 1e9)));
    refresh_deadline();
  }
  /// When work must stop: the phase's end less the time to free what the solve
  /// holds (release_reserve_s). Any thread.
  Clock::time_point deadline() const {
    return Clock::time_point(Clock::duration(deadline_ticks_.load(std::memory_order_relaxed)));
  }
  /// Freeing a solve's memory after its last deadline check returns the heap's
  /// pages to the kernel inside carrt::plan, after the deadline: 1.0-2.4 ms for
  /// a one-second two-thread solve's 14-16 MB (docs/performance.md, "The
  /// budget covers freeing the solve's memory"), so growth ends that much sooner.
  double release_reserve_s() const {
    return kReleaseSecondsPerByte * static_cast<double>(held_bytes());
  }
  /// Moves deadline() to end_ less release_reserve_s(). The solving thread, as
  /// the trees grow.
  void refresh_deadline() {
    const auto reserve = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(release_reserve_s()));
    deadline_ticks_.store((end_ - reserve).time_since_epoch().count(), std::memory_order_relaxed);
  }
  /// The speculation slots' buffers (memo candidate lists above all: ~40 % of a
  /// two-thread P1 solve's heap). The solving thread, between rounds.
  std::size_t speculation_bytes() const {
    std::size_t b = specs_.capacity() * sizeof(Speculation);
    for (const auto& sp : specs_) {
      b += (sp.pieces.capacity() + sp.ce.path.capacity()) * sizeof(State) +
           sp.points.capacity() * sizeof(PointMemo);
      for (const auto& m : sp.points)
        b += m.cand.capacity() * sizeof(Candidate) + m.order.capacity() * sizeof(std::size_t);
    }
    return b;
  }
  bool carrt() const { return kind_ == PlannerKind::CarrtW || kind_ == PlannerKind::CarrtM; }
  bool out_of_time() const {
    return cancel_.load(std::memory_order_relaxed) || Clock::now() >= deadline();
  }
  /// out_of_time(), or a look-ahead CE_Extend told to stop (c.stop).
  bool ce_stopped(const Ctx& c) const {
    return out_of_time() || (c.stop && c.stop->load(std::memory_order_relaxed));
  }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  bool at_cap() const { return s_.max_vertices > 0 && tree_.size() >= s_.max_vertices; }
  /// Whether a KD block build (up to the whole index) still fits before the deadline.
  bool merges_allowed() const { return build_fits(tree_.size()); }
  /// Whether a KD block build of n points still fits before the deadline (any thread).
  bool build_fits(std::size_t n) const {
    const double left = std::chrono::duration<double>(deadline() - Clock::now()).count();
    return !cancel_.load(std::memory_order_relaxed) &&
           left > kMergeSecondsPerVertex * static_cast<double>(n);
  }
  /// r(n) = gamma (log n / n)^(1/d), at most max_near_radius when that is set:
  /// the paper's Near allows any r up to the formula, and Karaman and Frazzoli's
  /// RRT* and OMPL's cap it at the steering range.
  double radius_for(double n) const {
    return std::min(gamma_ * std::pow(std::log(n) / n, 1.0 / D), near_cap_);
  }
  const spatial::KdIndex<D>& index_t() const { return carrt() ? index_t_ : index_te_; }
  double edge_cost(const State& a, const State& b) const {
    return problem_.objective.motion_cost(a, b).value;
  }
  /// A lower bound of edge_cost(a, b): the objective's edge_bound where it has
  /// one (tighter, from the states themselves), its heuristic otherwise.
  double heuristic(const State& a, const State& b) const {
    if constexpr (requires { problem_.objective.edge_bound(a, b); }) {
      return problem_.objective.edge_bound(a, b).value;
    } else {
      return problem_.objective.heuristic(a, b).value;
    }
  }
  /// Objectives whose edge_bound reads something at each end (a height) say
  /// what with bound_key, so a pass bounding every candidate edge from or to
  /// x_new reads x_new's once and each candidate's once, not per bound.
  static constexpr bool kKeyedBound =
      requires(const typename Problem::Objective& o, const State& s) {
    o.bound_key(s);
    o.edge_bound(s, 0.0, s, 0.0);
  };
  double bound_key(const State& s) const {
    if constexpr (kKeyedBound) {
      return problem_.objective.bound_key(s);
    } else {
      return 0.0;
    }
  }
  /// heuristic(a, b), with ka, kb the bound keys of a and b (the same bits).
  double heuristic(const State& a, double ka, const State& b, double kb) const {
    if constexpr (kKeyedBound) {
      return problem_.objective.edge_bound(a, ka, b, kb).value;
    } else {
      return heuristic(a, b);
    }
  }
  /// A candidate's bound key: its vertex's, or read on first use for a
  /// speculative point not yet inserted.
  double key_of(Candidate& cd) const {
    if constexpr (kKeyedBound) {
      if (std::isnan(cd.key)) cd.key = cd.v != kNoVertex ? vertex_key(cd.v) : bound_key(*cd.p);
      return cd.key;
    } else {
      return 0.0;
    }
  }
  /// A vertex's stored bound key (0 where the objective has none).
  double vertex_key(std::uint32_t v) const {
    if constexpr (kKeyedBound) {
      return key_[v];
    } else {
      return 0.0;
    }
  }
  /// heuristic(pos[u], pos[v]) from the vertices' stored keys.
  double vertex_heuristic(std::uint32_t u, std::uint32_t v) const {
    return heuristic(tree_.pos[u], vertex_key(u), tree_.pos[v], vertex_key(v));
  }
  static double distance(const State& a, const State& b) {
    double s = 0;
    for (int k = 0; k < D; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
    return std::sqrt(s);
  }
  static double distance2(const State& a, const State& b) {
    return spatial::detail::squared_distance<D>(a.data(), b);
  }

  // ---- Rounds of parallel growth -----------------------------------------------
  /// Speculates up to round_ samples on all workers against the frozen trees,
  /// then commits them in sample order. Workers only read the trees; the commit
  /// runs after they have all finished, so reads and writes never overlap.
  void grow_round() {
    const auto n = static_cast<std::size_t>(
        std::min<std::uint64_t>(round_now_, s_.max_iterations - stats_.iterations));
    frozen_size_ = tree_.size();
    r_spec_ = radius_for(
        std::max(static_cast<double>(frozen_size_) + 1.0, 3.0));  // >= every later radius
    t_added_.clear();
    for (const auto u : changed_log_) cost_changed_[u] = 0;
    changed_log_.clear();
    cost_changed_.resize(frozen_size_, 0);
    tend_index_builds();  // before the speculation: nobody queries the indexes here
    // The slots' buffers settle after the first rounds; summing them is ~1000 reads.
    if (rounds_run_++ % 16 == 0) spec_bytes_ = speculation_bytes();
    refresh_deadline();
    const std::uint64_t first = stats_.iterations, replayed = stats_replayed_;
    const auto t_begin = Clock::now();
    parallel_region(
        [&](const auto& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i)
            speculate(specs_[i], first + i, i == 0);
        },
        [&](const auto& part) {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), part,
                            tbb::simple_partitioner());
        });
    const auto t_commit = Clock::now();
    round_first_ = first;
    round_size_ = n;
    std::size_t committed = 0;
    {
      // No look-ahead outlives the commit: the next speculation needs the workers.
      const LookAheadJoin join(*this);
      for (; committed < n && !out_of_time(); ++committed) {
        if (s_.trace) prof_.set_tracing(trace_this_iteration(stats_.iterations));
        iterate(stats_.iterations, specs_[committed].done ? &specs_[committed] : nullptr);
        finish_iteration();
        tend_index_builds();  // the commit is the only one querying the indexes now
      }
    }
    settle_discards();
    round_size_ = 0;
    const auto t_end = Clock::now();
    const double speculated = std::chrono::duration<double>(t_commit - t_begin).count();
    stats_.speculate_s += speculated;
    stats_.commit_s += std::chrono::duration<double>(t_end - t_commit).count();
    if (s_.round_samples == 0) adapt_round(n, stats_replayed_ - replayed, speculated, t_end);
  }

  /// A parallel solve's KD block builds leave the commit (ForestIndex's deferred
  /// builds): a full tail is offered, a warm helper builds it while it would
  /// otherwise spin, and it is installed here, between the commit's iterations
  /// or before a speculation, where only this thread queries. An offer no helper
  /// has claimed by the time its tail has doubled is built here (no helper came:
  /// a busy host, solve() on a oneTBB worker). Queries answer the same either way.
  void tend_index_builds() {
    for (auto* index : {&index_te_, &index_t_}) {
      if (index->install_build()) {
        ++kd_deferred_;
      } else if (index->build_offered() && index->tail_size() >= 2 * spatial::KdIndex<D>::kTail &&
                 build_fits(index->offered_size()) && index->try_build()) {
        index->install_build();
      }
      if (index->build_due() && merges_allowed()) index->offer_build();
    }
  }

  /// The next round's size (results do not depend on it): halve it while more
  /// than three quarters of the speculations are wasted (a tiny tree, where
  /// each commit moves most samples' nearest vertex), double it up to round_
  /// otherwise; and keep one round's speculation below an eighth of the time
  /// left, so a round cut off by the deadline wastes little. Since CE_Extend is
  /// only speculated for a round's first sample, a replay costs one standard
  /// extension on an otherwise idle worker, so rounds shrink late: halving at a
  /// quarter (as before) cost 4-10 % of the two-worker time to 5 % (docs/parallel.md).
  void adapt_round(std::size_t n, std::uint64_t replayed, double speculated,
                   Clock::time_point now) {
    if (4 * replayed > 3 * n) {
      round_now_ = std::max<std::size_t>(1, round_now_ / 2);
    } else {
      round_now_ = std::min(round_, 2 * round_now_);
    }
    const double per_sample = speculated / static_cast<double>(n);
    const double left = std::chrono::duration<double>(deadline() - now).count();
    if (per_sample > 0 && left > 0) {
      const double fit = left / 8 / per_sample;
      if (fit < static_cast<double>(round_now_))
        round_now_ = std::max<std::size_t>(1, static_cast<std::size_t>(fit));
    }
  }

  void finish_iteration() {
    publish_best();
    ++stats_.iterations;
    if (s_.profile_every > 0 && stats_.iterations % s_.profile_every == 0) snapshot();
    if (next_checkpoint_ < s_.checkpoints_s.size()) record_checkpoints(elapsed());
  }

  /// A worker's read-only pass over sample `index`: everything iterate() will
  /// need that depends only on the frozen trees, stored in sp. `leads`: the
  /// round's first sample, whose nearest vertex no earlier commit can change.
  void speculate(Speculation& sp, std::uint64_t index, bool leads) {
    sp.done = false;
    if (out_of_time()) return;
    sp.slot = static_cast<std::size_t>(tbb::this_task_arena::current_thread_index());
    note_slot(sp.slot);
    PhaseProfiler& prof = workers_[sp.slot];
    if (s_.trace) prof.set_tracing(trace_this_iteration(index));
    kernels::Rng rng(s_.seed, index);
    Ctx c{prof, rng, worker_scratch_[sp.slot]};  // the worker's, warm in its cache
    sp.x_rand = sample(c);
    sp.rng = rng;
    {
      auto scope = prof.scope(Phase::Nearest, 1);
      sp.nearest = index_t().nearest(sp.x_rand.data());
    }
    if (prof.enabled()) sp.mark = prof.profile;
    sp.has_ce = false;
    sp.steer_known = false;
    sp.n_points = 0;
    sp.pieces.clear();
    if (s_.max_vertices > 0 && frozen_size_ >= s_.max_vertices) {
      sp.done = true;
      return;
    }
    const State& from = tree_.pos[sp.nearest];
    bool long_ok = false;
    if (carrt() && distance(from, sp.x_rand) > s_.ce_threshold) {
      if (!leads) {
        // A CE_Extend behind another sample is thrown away whenever an earlier
        // commit moves its nearest vertex (likely early on, when every long
        // extension adds ~10 vertices), and it would run on one worker while the
        // rest of the round is short. Left to the commit, it always counts and
        // its evaluation blocks get every worker.
        if (prof.enabled()) sp.spent = profile_minus(prof.profile, sp.mark);
        sp.done = true;
        return;
      }
      sp.has_ce = true;
      sp.ce = ce_extend(c, from, sp.x_rand);
      if (sp.ce.ok) {
        {
          auto scope = prof.scope(Phase::Fragment);
          sp.pieces = fragment(sp.ce.path);
          prof.add_items(Phase::Fragment, sp.pieces.size());
        }
        double prev_cost = 0;
        for (std::size_t k = 0; k < sp.pieces.size() && !out_of_time(); ++k) {
          PointMemo& m = next_memo(sp);
          m.x = sp.pieces[k];
          m.from_prev = k > 0;
          m.from = k == 0 ? sp.nearest : kNoVertex;
          if (k > 0) m.from_pos = sp.pieces[k - 1];
          if (!memo_point(c, m, prev_cost, k == 0)) break;
          prev_cost = m.cost;
          long_ok |= k == 0;
        }
      }
    }
    if (!long_ok) {  // the standard extension (or the fall-back)
      const double d = distance(from, sp.x_rand);
      if (d > 0) {
        const State x_new = steer(from, sp.x_rand, d);
        sp.steer_known = true;
        sp.steer_valid = collision_free(c, from, x_new);
        if (sp.steer_valid) {
          PointMemo& m = next_memo(sp);
          m.x = x_new;
          m.from_prev = false;
          m.from = sp.nearest;
          memo_point(c, m, 0.0, true);
        }
      }
    }
    if (prof.enabled()) sp.spent = profile_minus(prof.profile, sp.mark);
    sp.done = true;
  }

  static PointMemo& next_memo(Speculation& sp) {
    if (sp.points.size() <= sp.n_points) sp.points.resize(sp.n_points + 1);
    return sp.points[sp.n_points++];
  }

  static Profile profile_minus(const Profile& a, const Profile& b) {
    Profile d = a;
    for (std::size_t i = 0; i < d.phases.size(); ++i) {
      d.phases[i].time_s -= b.phases[i].time_s;
      d.phases[i].calls -= b.phases[i].calls;
      d.phases[i].items -= b.phases[i].items;
    }
    return d;
  }

  /// The speculation's work after Nearest was wasted (its nearest vertex changed
  /// or the vertex cap was reached): take it out of the phase totals.
  void discard(const Speculation& sp) {
    if (s_.max_vertices > 0 && frozen_size_ >= s_.max_vertices) return;  // it stopped after Nearest
    ++stats_replayed_;
    if (!workers_[sp.slot].enabled()) return;
    // Owed, not subtracted now: a look-ahead CE_Extend may be timing itself on
    // that worker's profiler (settled after the commit, settle_discards).
    if (owed_.size() != workers_.size()) owed_.resize(workers_.size());
    owed_[sp.slot].add(sp.spent);
  }

  /// Takes the discarded speculations' work out of the workers' phase totals.
  void settle_discards() {
    for (std::size_t slot = 0; slot < owed_.size(); ++slot) {
      workers_[slot].profile.discard(owed_[slot]);
      owed_[slot] = Profile{};
    }
  }

  /// Choose_Parent for m.x in the frozen trees, and the edge costs and checks
  /// that rewiring would need if nothing changed before the commit.
  /// `from_cost` is the tentative cost of the previous point (from_prev).
  bool memo_point(Ctx& c, PointMemo& m, double from_cost, bool into_t) {
    const State& fp = m.from_prev ? m.from_pos : tree_.pos[m.from];
    if (distance(fp, m.x) == 0.0) return m.ok = false;
    auto& cand = c.s.cand;
    cand.clear();
    std::size_t chosen;
    {
      auto scope = c.prof.scope(Phase::ChooseParent);
      cand.push_back(
          {m.from, &fp, m.from_prev ? from_cost : tree_.cost[m.from], kUnknown, 0, kUnknown, -1});
      if (kind_ != PlannerKind::Rrt) {
        auto near_scope = c.prof.scope(Phase::Near);
        index_te_.radius(m.x.data(), r_spec_, c.s.near, c.s.kd);
        c.prof.add_items(Phase::Near, c.s.near.size());
        for (std::size_t i = 0; i < c.s.near.size(); ++i) {
          const auto u = c.s.near[i];
          if (!m.from_prev && u == m.from) continue;
          cand.push_back({u, &tree_.pos[u], tree_.cost[u], kUnknown, 0, kUnknown, -1});
          cand.back().d2 = c.s.kd[i].second;  // the index's own distance, as Near compares it
        }
      }
      chosen = choose_parent(c, m.x);
    }
    m.ok = chosen < cand.size();
    if (m.ok) {
      m.cost = cand[chosen].total;
      if (kind_ != PlannerKind::Rrt) {
        auto scope = c.prof.continue_scope(into_t || !carrt() ? Phase::RewireT : Phase::RewireTe);
        prepare_rewire(c, chosen, m.cost, m.x);
      }
    }
    // The scratch buffers are refilled before their next use: hand them over
    // instead of copying them.
    m.cand.swap(cand);
    m.order.swap(c.s.order);
    return m.ok;
  }

  /// The checks (and, for direction-dependent costs, the edges) of the rewires
  /// that would happen in the frozen trees with x_new at cost c_new.
  void prepare_rewire(Ctx& c, std::size_t chosen, double c_new, const State& x_new) {
    [[maybe_unused]] const double k_new = bound_key(x_new);
    for (std::size_t i = 0; i < c.s.cand.size(); ++i) {
      Candidate& cd = c.s.cand[i];
      if (i == chosen || cd.v == kNoVertex) continue;
      double e = cd.edge;
      if constexpr (!Problem::Objective::kSymmetric) {
        if (!(c_new + heuristic(x_new, k_new, *cd.p, key_of(cd)) < cd.cost)) continue;
        auto scope = c.prof.scope(Phase::EdgeCost, 1);
        cd.rev = edge_cost(x_new, *cd.p);
        e = cd.rev;
      } else if constexpr (kBoundedEdges) {
        if (!(c_new + edge_lower(cd, x_new, k_new) < cd.cost)) continue;
        if (std::isnan(cd.edge)) {
          auto scope = c.prof.scope(Phase::EdgeCost, 1);
          cd.edge = edge_cost(*cd.p, x_new);  // the direction Choose_Parent integrates
        }
        e = cd.edge;
      }
      if (!(c_new + e < cd.cost)) continue;
      if (cd.valid < 0) cd.valid = collision_free(c, x_new, *cd.p) ? 1 : 0;
    }
  }

  const PointMemo* find_memo(const Speculation* sp, std::uint32_t from, const State& x) const {
    if (!sp) return nullptr;
    for (std::size_t i = 0; i < sp->n_points; ++i) {
      const PointMemo& m = sp->points[i];
      if (m.x != x) continue;
      if (!m.from_prev && m.from == from) return &m;
      if (m.from_prev && from >= frozen_size_ && tree_.pos[from] == m.from_pos) return &m;
    }
    return nullptr;
  }

  // ---- Sample ---------------------------------------------------------------
  State sample(Ctx& c) {
    auto scope = c.prof.scope(Phase::Sample, 1);
    kernels::Rng& rng = c.rng;
    State x{};
    if (ce_) {  // SCERRT* / TCERRT*: the CE density, refitted on each new best goal path
      if (ce_stale_) {
        std::vector<State> path;
        for (auto v = best_goal_; v != kNoVertex; v = tree_.parent[v]) path.push_back(tree_.pos[v]);
        std::reverse(path.begin(), path.end());
        ce_->observe(path, best_cost_);
        ce_stale_ = false;
      }
      if (ce_->draw(rng, x) && problem_.valid(x)) return x;
    }
    if (s_.goal_bias > 0 && rng.uniform() < s_.goal_bias) {
      for (int attempt = 0; attempt < 100; ++attempt) {
        double n2 = 0;
        for (int k = 0; k < D; ++k) {
          x[k] = rng.normal();
          n2 += x[k] * x[k];
        }
        const double r = goal_sample_radius(problem_.goal_radius, s_.goal_shell, rng.uniform(), D) /
                         std::sqrt(n2);
        for (int k = 0; k < D; ++k) x[k] = problem_.goal_center[k] + r * x[k];
        if (problem_.valid(x)) return x;
      }
    }
    for (int attempt = 0; attempt < 100; ++attempt) {
      for (int k = 0; k < D; ++k) x[k] = rng.uniform(problem_.lo[k], problem_.hi[k]);
      if (problem_.valid(x)) break;
    }
    return x;
  }

  // ---- One iteration of Algorithm 2 -----------------------------------------
  /// Iteration `index` on the live trees. With a speculation sp of the same
  /// sample, its results are reused where they are still exact: the sample and
  /// its stream always; Nearest is the frozen answer unless a vertex that joined
  /// T in this round is closer (then everything after Nearest is recomputed).
  void iterate(std::uint64_t index, Speculation* sp) {
    kernels::Rng rng = sp ? sp->rng : kernels::Rng(s_.seed, index);
    Ctx c{prof_, rng, scratch_};
    State x_rand;
    std::uint32_t nearest;
    if (sp) {
      x_rand = sp->x_rand;
      nearest = live_nearest(x_rand, sp->nearest);
      if (nearest != sp->nearest || at_cap()) {
        discard(*sp);
        sp = nullptr;
      }
    } else {
      x_rand = sample(c);
      auto scope = prof_.scope(Phase::Nearest, 1);
      nearest = index_t().nearest(x_rand.data());
    }
    const CeOutcome* ahead = take_look_ahead(index, nearest, x_rand);
    if (at_cap()) {
      refine(c, x_rand);
      return;
    }
    if (carrt() && distance(tree_.pos[nearest], x_rand) > s_.ce_threshold) {
      if (extend_long(c, sp, nearest, x_rand, ahead, index)) return;
    }
    extend_standard(c, sp, nearest, x_rand);
  }

  /// Nearest(T) now for a sample whose frozen answer is `frozen`: that vertex
  /// unless one that joined T in this round (a short list, scanned) is closer.
  std::uint32_t live_nearest(const State& x, std::uint32_t frozen) const {
    std::uint32_t nearest = frozen;
    double best = distance2(x, tree_.pos[nearest]);
    for (const auto u : t_added_) {
      const double d2 = distance2(x, tree_.pos[u]);
      if (d2 < best) {
        best = d2;
        nearest = u;
      }
    }
    return nearest;
  }

  // ---- Look-ahead CE_Extend (LateCe) -----------------------------------------
  /// Starts the next sample's CE_Extend on a worker, before the commit inserts
  /// the current fragment, if that sample is in this round and will most likely
  /// need one: its nearest vertex of T now, or the first fragment point (which
  /// joins T first) if that is closer, is farther than ce_threshold.
  void start_look_ahead(std::uint64_t next, const State& first_piece) {
    if (!parallel_ || next < round_first_ || next >= round_first_ + round_size_) return;
    if (late_ && late_->pending) return;  // taken before its sample's extension, so not here
    const Speculation& nx = specs_[next - round_first_];
    if (!nx.done) return;
    const State& x = nx.x_rand;
    const std::uint32_t v = live_nearest(x, nx.nearest);
    State from = tree_.pos[v];
    if (distance2(x, first_piece) < distance2(x, from)) from = first_piece;
    if (!(distance(from, x) > s_.ce_threshold)) return;
    if (!late_) late_ = std::make_unique<LateCe>();
    LateCe& L = *late_;
    L.pending = true;
    L.running = true;
    L.index = next;
    L.from = from;
    L.to = x;
    L.rng = nx.rng;
    L.stop.store(false, std::memory_order_relaxed);
    L.region.emplace();
    cool_helpers();
    arena_.execute([&] { L.tasks.run(L.region->body([this] { run_look_ahead(); })); });
  }

  /// The task: on whichever thread takes it (a worker, or the commit's thread
  /// when it waits for it first); reads only its copies and the problem.
  void run_look_ahead() {
    LateCe& L = *late_;
    L.slot = static_cast<std::size_t>(tbb::this_task_arena::current_thread_index());
    note_slot(L.slot);
    PhaseProfiler& prof = workers_[L.slot];
    if (s_.trace) prof.set_tracing(trace_this_iteration(L.index));
    if (prof.enabled()) L.mark = prof.profile;
    kernels::Rng rng = L.rng;
    Ctx c{prof, rng, worker_scratch_[L.slot], &L.stop};
    L.out = ce_extend(c, L.from, L.to);
    if (prof.enabled()) L.spent = profile_minus(prof.profile, L.mark);
  }

  /// The look-ahead outcome for sample `index` if its live nearest vertex is at
  /// the position it started from (the same CE_Extend), else nullptr; either way
  /// the task has finished when this returns (waiting in the arena, this thread
  /// helps with its evaluation blocks).
  const CeOutcome* take_look_ahead(std::uint64_t index, std::uint32_t nearest,
                                   const State& x_rand) {
    if (!late_ || !late_->pending || late_->index != index) return nullptr;
    LateCe& L = *late_;
    // Only extend_long starts one, after checking that L.from is farther than
    // ce_threshold from L.to: equal positions need no second check.
    const bool same = !at_cap() && x_rand == L.to && tree_.pos[nearest] == L.from;
    if (!same) L.stop.store(true, std::memory_order_relaxed);
    join_look_ahead(!same);
    return same ? &L.out : nullptr;
  }

  /// Waits for the look-ahead task, if it still runs (its outcome stays pending).
  void wait_look_ahead() {
    if (!late_ || !late_->running) return;
    LateCe& L = *late_;
    arena_.execute([&] {
      L.tasks.wait();
      L.region.reset();  // the join edge, for ThreadSanitizer
      warm_helpers();
    });
    L.running = false;
  }

  void join_look_ahead(bool discarded) {
    LateCe& L = *late_;
    wait_look_ahead();
    L.pending = false;
    if (!discarded) {
      ++look_ahead_used_;
      return;
    }
    ++look_ahead_discarded_;
    if (workers_[L.slot].enabled()) workers_[L.slot].profile.discard(L.spent);
  }

  // ---- Warm helpers -------------------------------------------------------------
  // Between two forks the solving thread runs serial work (a round's commit, a
  // fragment's insertion) of tens to hundreds of microseconds: long enough for an
  // idle oneTBB worker to go to sleep, and waking it cost 13-60 us at the next fork
  // (docs/performance.md). So each of the solving thread's joins opens a warm
  // period, which its next fork (cool_helpers) closes, and posts spinning tasks:
  // one per helper, less those posted and not yet started. A spinner that starts
  // inside a warm period keeps its worker in the arena until the period closes
  // or for at most kWarmSpin; one that starts outside returns. So spinners never
  // pile up when no helper comes (a busy host, solve() on a oneTBB worker).
  // Spinners read only the atomics below and their own captures, and build a KD
  // block the commit offered (tend_index_builds: ForestIndex's deferred builds,
  // which touch only the offered block and its atomics); results do not change.

  /// Inside arena_.execute, after a parallel step of a parallel solve has joined
  /// (the spinners' tasks may reuse its tasks' memory). Solving thread only.
  void warm_helpers() {
    if (!warming_ || std::this_thread::get_id() != solving_thread_) return;
    warm_open_.store(warm_epoch_.load(std::memory_order_relaxed), std::memory_order_release);
    if (!warm_region_) warm_region_.emplace();
    for (std::size_t k = warm_queued_.load(std::memory_order_acquire) + 1; k < workers_.size();
         ++k) {
      warm_queued_.fetch_add(1, std::memory_order_relaxed);
      warm_tasks_->run(warm_region_->body([this, solving = solving_thread_] {
        warm_queued_.fetch_sub(1, std::memory_order_release);
        // The solving thread may take a spinner while it waits in the arena.
        if (std::this_thread::get_id() == solving) return;
        const auto epoch = warm_epoch_.load(std::memory_order_acquire);
        if (warm_open_.load(std::memory_order_acquire) != epoch) return;  // no warm period
        const auto until = Clock::now() + kWarmSpin;
        for (unsigned k2 = 1; warm_epoch_.load(std::memory_order_acquire) == epoch; ++k2) {
          // A KD block the commit offered: built here, installed by the solving thread.
          // Only with twice its estimated time left: the solve's end waits for it.
          for (auto* index : {&index_te_, &index_t_})
            if (index->build_offered() && build_fits(2 * index->offered_size())) index->try_build();
          kernels::simd::spin_pause();
          if (k2 % 64 == 0 && Clock::now() > until) return;
        }
      }));
    }
  }
  /// One parallel loop in the arena: run(part) runs it over part, the loop body
  /// `body` handed through a tsan::ForkJoin. The helpers are cooled before the
  /// fork and warmed after the region's join (the spinners' tasks may reuse the
  /// region's task memory). From the solving thread or, nested, from a worker.
  template <class Body, class Run>
  void parallel_region(const Body& body, const Run& run) {
    cool_helpers();
    arena_.execute([&] {
      {
        tsan::ForkJoin region;  // TBB's fork/join, told to ThreadSanitizer (no-op otherwise)
        run(region.body(body));
      }
      warm_helpers();  // the commit or the next serial stretch follows
    });
  }
  /// Before the solving thread's next fork: the spinners end, so the workers
  /// take its tasks. Under ThreadSanitizer it also waits for them: oneTBB hands
  /// a finished task's memory to the next task without a sign TSan can see, and
  /// every other task the planner runs is joined before the solving thread goes
  /// on. Without it, nothing waits (a spinner touches no planner data).
  void cool_helpers() {
    if (!warming_ || std::this_thread::get_id() != solving_thread_) return;
    warm_epoch_.fetch_add(1, std::memory_order_release);
#ifdef CARRT_TSAN_ANNOTATE
    join_helpers();
#endif
  }
  void join_helpers() {
    if (!warm_region_) return;
    arena_.execute([&] { warm_tasks_->wait(); });
    warm_region_.reset();  // the join edge, for ThreadSanitizer
  }
  /// A parallel growth loop's warm helpers: none outlives it (also when it throws).
  struct WarmHelpers {
    Planner& p;
    explicit WarmHelpers(Planner& planner) : p(planner) {
      if (!p.parallel_) return;
      p.solving_thread_ = std::this_thread::get_id();
      if (!p.warm_tasks_) p.warm_tasks_ = std::make_unique<tbb::task_group>();
      p.warming_ = true;
      p.index_te_.defer_builds(true);
      p.index_t_.defer_builds(true);
    }
    WarmHelpers(const WarmHelpers&) = delete;
    WarmHelpers& operator=(const WarmHelpers&) = delete;
    ~WarmHelpers() {
      if (!p.warming_) return;
      p.cool_helpers();
      p.warming_ = false;
      try {
        p.join_helpers();
      } catch (...) {  // a spinner throws nothing; wait() itself may (bad_alloc)
        p.warm_region_.reset();
        return;  // a spinner may still be building: the indexes stay deferred
      }
      // No spinner runs now: a built block goes in, an unclaimed offer is dropped.
      p.index_te_.defer_builds(false);
      p.index_t_.defer_builds(false);
    }
  };

  /// Ends a round's commit with no look-ahead running (also when a commit throws).
  struct LookAheadJoin {
    Planner& p;
    explicit LookAheadJoin(Planner& planner) : p(planner) {}
    LookAheadJoin(const LookAheadJoin&) = delete;
    LookAheadJoin& operator=(const LookAheadJoin&) = delete;
    ~LookAheadJoin() {
      if (!p.late_ || !p.late_->pending) return;
      p.late_->stop.store(true, std::memory_order_relaxed);
      try {
        p.join_look_ahead(true);
      } catch (...) {  // its exception (bad_alloc) cannot leave a destructor
        p.late_->pending = false;
        p.late_->running = false;
      }
    }
  };

  State steer(const State& from, const State& x_rand, double d) const {
    State x_new = x_rand;
    if (d > s_.range)
      for (int k = 0; k < D; ++k) x_new[k] = from[k] + (x_rand[k] - from[k]) * (s_.range / d);
    return x_new;
  }

  void extend_standard(Ctx& c, const Speculation* sp, std::uint32_t nearest, const State& x_rand) {
    const State& from = tree_.pos[nearest];
    const double d = distance(from, x_rand);
    if (d == 0.0) return;
    const State x_new = steer(from, x_rand, d);
    ++stats_.standard_extensions;
    const bool free = sp && sp->steer_known ? sp->steer_valid : collision_free(c, from, x_new);
    if (free) connect(c, sp, nearest, x_new, true);
  }

  /// Lines 7-13 of Algorithm 2. False when CE found no feasible path (the
  /// caller then falls back to a standard extension).
  /// `ahead`: this sample's CE_Extend, already run by a look-ahead (or null).
  bool extend_long(Ctx& c, const Speculation* sp, std::uint32_t nearest, const State& x_rand,
                   const CeOutcome* ahead, std::uint64_t index) {
    ++stats_.ce_extensions;
    CeOutcome computed;
    std::vector<State> cut;
    const bool cached = sp && sp->has_ce;  // speculated from this same nearest vertex
    if (!cached && !ahead) computed = ce_extend(c, tree_.pos[nearest], x_rand);
    const CeOutcome& ce = cached ? sp->ce : ahead ? *ahead : computed;
    if (!ce.ok) return false;
    if (!cached) {
      auto scope = c.prof.scope(Phase::Fragment);
      cut = fragment(ce.path);
      c.prof.add_items(Phase::Fragment, cut.size());
    }
    const std::vector<State>& pieces = cached ? sp->pieces : cut;
    if (pieces.empty()) return false;
    start_look_ahead(index + 1, pieces[0]);
    std::uint32_t prev = connect(c, sp, nearest, pieces[0], true);  // Plan_DoubleTrees
    if (prev == kNoVertex) return false;
    ++stats_.long_extensions;
    for (std::size_t i = 1; i < pieces.size() && !out_of_time(); ++i) {
      const std::uint32_t v = connect(c, sp, prev, pieces[i], false);  // Plan_SingleTree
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
        for (int k = 0; k < D; ++k)
          p[k] = path[i - 1][k] + (path[i][k] - path[i - 1][k]) * (along / len);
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
  std::uint32_t connect(Ctx& c, const Speculation* sp, std::uint32_t nearest, const State& x_new,
                        bool into_t) {
    if (distance(tree_.pos[nearest], x_new) == 0.0 || at_cap()) return kNoVertex;
    const PointMemo* memo = find_memo(sp, nearest, x_new);
    std::size_t chosen;
    {
      // A memo completes a Choose_Parent call counted by its speculation.
      auto scope =
          memo ? c.prof.continue_scope(Phase::ChooseParent) : c.prof.scope(Phase::ChooseParent);
      gather_candidates(c, nearest, x_new, memo);
      chosen = choose_parent(c, x_new);
    }
    if (chosen == c.s.cand.size()) return kNoVertex;
    const Candidate parent = c.s.cand[chosen];
    if (into_t && carrt() && !tree_.in_t[parent.v]) update_tree(c, parent.v);  // Algorithm 6
    const std::uint32_t v = add_vertex(x_new, parent.v, parent.edge, into_t || !carrt());
    if (kind_ != PlannerKind::Rrt) {
      auto scope = c.prof.scope(into_t || !carrt() ? Phase::RewireT : Phase::RewireTe);
      rewire(c, v, chosen, into_t);
    }
    return v;
  }

  /// The candidate parents of x_new: x_nearest, then Near(T_e, x_new) \ {x_nearest}
  /// in (distance, id) order, radius near_radius(). From a memo: its frozen
  /// near vertices still inside the (smaller) radius, with their edge costs and
  /// checks, merged with the vertices added in this round inside the radius
  /// (a scan), which is exactly Near over all vertices.
  void gather_candidates(Ctx& c, std::uint32_t nearest, const State& x_new, const PointMemo* memo) {
    auto& cand = c.s.cand;
    cand.clear();
    if (!memo) {
      cand.push_back(
          {nearest, &tree_.pos[nearest], tree_.cost[nearest], kUnknown, 0, kUnknown, -1});
      if (kind_ == PlannerKind::Rrt) return;
      auto scope = c.prof.scope(Phase::Near);
      index_te_.radius(x_new.data(), near_radius(), c.s.near, c.s.kd);
      c.prof.add_items(Phase::Near, c.s.near.size());
      // Filled by index: push_back stayed an out-of-line call per point, 5.7 %
      // of a long P2 solve (`perf record`), for sets of up to ~1 000 points.
      std::size_t k = cand.size();
      cand.resize(k + c.s.near.size());
      for (const auto u : c.s.near)
        if (u != nearest) cand[k++] = {u, &tree_.pos[u], tree_.cost[u], kUnknown, 0, kUnknown, -1};
      cand.resize(k);
      return;
    }
    Candidate first = memo->cand[0];
    first.v = nearest;
    first.p = &tree_.pos[nearest];
    first.cost = tree_.cost[nearest];
    // Symmetric costs pick their parent without a sorted order, so only
    // direction-dependent ones track whether the speculation's order still holds.
    constexpr bool kReuseOrder = !Problem::Objective::kSymmetric;
    bool same_costs = first.cost == memo->cand[0].cost;
    cand.push_back(first);
    auto& kept = c.s.kept;
    if constexpr (kReuseOrder) {
      kept.assign(memo->cand.size(), kNoIndex);
      kept[0] = 0;
    }
    if (kind_ != PlannerKind::Rrt) {
      auto scope = c.prof.continue_scope(Phase::Near);
      const double r = near_radius();
      const double r2 = r * r;
      auto& fresh = c.s.fresh;
      fresh.clear();
      for (std::uint32_t u = frozen_size_; u < tree_.size(); ++u) {
        if (u == nearest) continue;
        const double d2 = distance2(x_new, tree_.pos[u]);
        if (d2 < r2) fresh.emplace_back(d2, u);
      }
      std::sort(fresh.begin(), fresh.end());
      c.prof.add_items(Phase::Near, fresh.size());
      std::size_t f = 0;
      // Filled by index, as above (this is the serial commit's copy of the set).
      std::size_t k = cand.size();
      cand.resize(k + memo->cand.size() - 1 + fresh.size());
      auto push_fresh = [&] {
        const auto u = fresh[f++].second;
        cand[k++] = {u, &tree_.pos[u], tree_.cost[u], kUnknown, 0, kUnknown, -1};
      };
      for (std::size_t i = 1; i < memo->cand.size(); ++i) {
        const Candidate& from = memo->cand[i];
        // x_new is the memo's point, so its distances hold; the frozen costs
        // still hold unless a commit of this round changed them. Neither read
        // touches the live arrays, whose lines the speculating worker pulled
        // into its own cache.
        const double d2 = from.d2;
        if (!(d2 < r2)) continue;
        // Equal distances: frozen ids are smaller than this round's.
        while (f < fresh.size() && fresh[f].first < d2) push_fresh();
        // Copied whole into its slot, then two fields overwritten: changing a
        // local copy first made the whole-record move read back two fresh
        // 8-byte stores (a store-forwarding stall, 3/4 of this function in perf).
        Candidate& cd = cand[k];
        cd = from;
        cd.p = &tree_.pos[cd.v];
        cd.cost = live_cost(from);
        if constexpr (kReuseOrder) {
          same_costs &= cd.cost == from.cost;
          kept[i] = k;
        }
        ++k;
      }
      while (f < fresh.size()) push_fresh();
      cand.resize(k);
      if (!fresh.empty()) return;
    }
    // Same candidates (or a subset) at the same costs: the speculation's order,
    // restricted to the kept ones, is the sorted order (when the speculation's
    // Choose_Parent sorted them all; cheapest_by_bound seldom needs to).
    if (!kReuseOrder || !same_costs || memo->order.size() != memo->cand.size()) return;
    c.s.order.clear();
    for (const auto i : memo->order)
      if (kept[i] != kNoIndex) c.s.order.push_back(kept[i]);
    c.s.order_ready = true;
  }

  /// Choose_Parent (Algorithm 5) over c.s.cand: the index of the cheapest
  /// collision-free candidate, or c.s.cand.size() if there is none. Known edge
  /// costs and checks are reused. c.s.cand keeps every candidate for rewiring.
  std::size_t choose_parent(Ctx& c, const State& x_new) {
    if constexpr (kBoundedEdges) {
      return choose_parent_bounded(c, x_new);
    } else {
      return choose_parent_all_edges(c, x_new);
    }
  }

  /// All edge costs in one call (the objective batches them), then collision
  /// checks lazily in increasing cost-to-come order: the first free one is the
  /// cheapest free one. Rewiring reuses these edge costs (the cost is symmetric).
  std::size_t choose_parent_all_edges(Ctx& c, const State& x_new) {
    auto& cand = c.s.cand;
    auto& unknown = c.s.unknown;
    unknown.clear();
    for (std::size_t i = 0; i < cand.size(); ++i)
      if (std::isnan(cand[i].edge)) unknown.push_back(i);
    if (!unknown.empty()) {
      auto edge_scope = c.prof.scope(Phase::EdgeCost, unknown.size());
      auto& edges = c.s.edges;
      edges.resize(unknown.size());
      if constexpr (requires {
                      problem_.objective.motion_costs_to(nullptr, std::size_t{}, x_new, nullptr);
                    }) {
        auto& from_pos = c.s.from_pos;
        from_pos.resize(unknown.size());
        for (std::size_t k = 0; k < unknown.size(); ++k) from_pos[k] = cand[unknown[k]].p;
        share_in_commit(c, unknown.size(), [&](std::size_t lo, std::size_t hi) {
          problem_.objective.motion_costs_to(from_pos.data() + lo, hi - lo, x_new,
                                             edges.data() + lo);
        });
      } else {
        for (std::size_t k = 0; k < unknown.size(); ++k)
          edges[k] = edge_cost(*cand[unknown[k]].p, x_new);
      }
      for (std::size_t k = 0; k < unknown.size(); ++k) cand[unknown[k]].edge = edges[k];
    }
    for (auto& cd : cand) cd.total = cd.cost + cd.edge;
    return first_free_by_total(cand, c.s.order, kPicksBeforeSort,
                               [&](std::size_t i) { return collision_free(c, *cand[i].p, x_new); });
  }
  /// f(lo, hi) over [0, n), in two halves on the solving thread and a helper when
  /// this is a parallel solve's commit, n is large enough and no look-ahead holds
  /// the helper: a fragment's insertion is serial, and its helper would only spin
  /// (warm_helpers). Results as for f(0, n) whenever each item is a pure function
  /// of its own inputs (edge costs are, one segment per SIMD lane).
  template <class F>
  void share_in_commit(const Ctx& c, std::size_t n, F&& f) {
    const bool share =
        warming_ && &c.s == &scratch_ && n >= kShareItems && !(late_ && late_->running);
    if (!share) {
      f(std::size_t{0}, n);
      return;
    }
    ++stats_shared_;
    constexpr std::size_t lanes = kernels::simd::kLanes;
    const std::size_t half = (n / 2 + lanes - 1) / lanes * lanes;  // whole batches first
    parallel_region(
        [&](const auto& r) {
          for (std::size_t k = r.begin(); k != r.end(); ++k)
            k == 0 ? f(std::size_t{0}, half) : f(half, n);
        },
        [&](const auto& part) {
          tbb::this_task_arena::isolate([&] {
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, 2, 1), part,
                              tbb::simple_partitioner());
          });
        });
  }
  /// Below this many items a fork costs more than half the work saves (P1 edge
  /// costs: about 0.4 us each, --profile; a CE evaluation's fork and join cost a
  /// median 2 us beyond the work before the warm helpers, docs/performance.md).
  static constexpr std::size_t kShareItems = 24;

  /// Minima picked before Choose_Parent sorts its candidates (first_free_by_total).
  /// carrt-w, seed 1, 3 000 iterations: the first pick was free for 98 % of the
  /// insertion points on shared p1o-s1 and p1o-s2 and 93 % on the 10-D p3-s2-2arm;
  /// 0.3-0.4 % got to the sort.
  static constexpr int kPicksBeforeSort = 4;

  /// The bounds of the candidates' edges that are neither known nor bounded yet,
  /// in SIMD batches where the objective has them.
  void bound_edges(Ctx& c, const State& x_new) {
    if constexpr (requires {
                    problem_.objective.edge_bounds_to(nullptr, std::size_t{}, x_new, nullptr);
                  }) {
      auto& cand = c.s.cand;
      auto& unknown = c.s.unknown;
      unknown.clear();
      for (std::size_t i = 0; i < cand.size(); ++i)
        if (std::isnan(cand[i].edge) && std::isnan(cand[i].lb)) unknown.push_back(i);
      if (unknown.empty()) return;
      auto& from_pos = c.s.from_pos;
      auto& edges = c.s.edges;
      from_pos.resize(unknown.size());
      edges.resize(unknown.size());
      for (std::size_t k = 0; k < unknown.size(); ++k) from_pos[k] = cand[unknown[k]].p;
      problem_.objective.edge_bounds_to(from_pos.data(), unknown.size(), x_new, edges.data());
      for (std::size_t k = 0; k < unknown.size(); ++k) cand[unknown[k]].lb = edges[k];
    }
  }
  /// A lower bound of candidate cd's edge J(Line(cd, x_new)): its exact edge when
  /// known, else the bound (symmetric costs keep it: rewiring reads it again).
  double edge_lower(Candidate& cd, const State& x_new, [[maybe_unused]] double k_new) const {
    if constexpr (Problem::Objective::kSymmetric) {
      if (!std::isnan(cd.edge)) return cd.edge;
      if (std::isnan(cd.lb)) cd.lb = heuristic(*cd.p, x_new);
      return cd.lb;
    } else {
      return heuristic(*cd.p, key_of(cd), x_new, k_new);
    }
  }
  /// For costs with an edge bound (kBoundedEdges: mechanical work, P1's integral):
  /// candidates in increasing order of Cost(u) + a lower bound of the edge (the
  /// exact edge where known), a lower bound of their cost-to-come through u; the
  /// exact edge is integrated only while that bound can still beat the best free
  /// candidate found, so the result equals the exhaustive minimum (ties to the
  /// lowest position).
  std::size_t choose_parent_bounded(Ctx& c, const State& x_new) {
    auto& cand = c.s.cand;
    const double k_new = bound_key(x_new);
    if constexpr (Problem::Objective::kSymmetric) bound_edges(c, x_new);
    for (auto& cd : cand) cd.total = cd.cost + edge_lower(cd, x_new, k_new);
    // gather_candidates may have derived the sorted order from the speculation's.
    const bool order_ready = c.s.order_ready;
    c.s.order_ready = false;
    constexpr bool kSymmetric = Problem::Objective::kSymmetric;
    return cheapest_by_bound<kSymmetric>(
        cand, c.s.order, order_ready, kSymmetric ? kSymmetricPicks : kBoundedPicks,
        [&](std::size_t i) {
          Candidate& cd = cand[i];
          if (std::isnan(cd.edge)) {
            auto edge_scope = c.prof.scope(Phase::EdgeCost, 1);
            cd.edge = edge_cost(*cd.p, x_new);
          }
          return cd.cost + cd.edge;
        },
        [&](std::size_t i) { return collision_free(c, *cand[i].p, x_new); });
  }
  /// Visits before choose_parent_bounded sorts its candidates. With the slope
  /// bound a P2 walk ends after about two visits (1 s carrt-w solve of shared
  /// p2-hill: 134k exact edges in 57.6k iterations, rewiring's included), and
  /// sorting every candidate took 22 % of an rrtstar solve there (perf).
  static constexpr int kBoundedPicks = 8;
  /// The same for a symmetric cost's midpoint bound: after the first visit only
  /// about one candidate in ten can still beat it, and those are sorted alone.
  static constexpr int kSymmetricPicks = 1;

  /// Lines 10-23 of Algorithm 3 (into_t) or 5-10 of Algorithm 4.
  void rewire(Ctx& c, std::uint32_t v, std::size_t chosen, bool into_t) {
    const State x_new = tree_.pos[v];
    const double c_v = tree_.cost[v];  // rewiring below v does not change it
    [[maybe_unused]] const double k_v = vertex_key(v);
    for (std::size_t i = 0; i < c.s.cand.size(); ++i) {
      if (i == chosen) continue;
      Candidate& cd = c.s.cand[i];
      double e = cd.edge;
      const double c_u = live_cost(cd);
      if constexpr (!Problem::Objective::kSymmetric) {
        // The heuristic is a lower bound of the edge cost: most near vertices are
        // not dearer than x_new by even that much, and need no exact integration.
        if (!(c_v + heuristic(x_new, k_v, tree_.pos[cd.v], key_of(cd)) < c_u)) continue;
        if (std::isnan(cd.rev)) {
          auto scope = c.prof.scope(Phase::EdgeCost, 1);
          cd.rev = edge_cost(x_new, tree_.pos[cd.v]);
        }
        e = cd.rev;
      } else if constexpr (kBoundedEdges) {
        if (!(c_v + edge_lower(cd, x_new, k_v) < c_u)) continue;
        if (std::isnan(cd.edge)) {
          auto scope = c.prof.scope(Phase::EdgeCost, 1);
          cd.edge = edge_cost(tree_.pos[cd.v], x_new);  // the direction Choose_Parent integrates
        }
        e = cd.edge;
      }
      if (!(c_v + e < c_u)) continue;
      if (cd.valid < 0) cd.valid = collision_free(c, x_new, tree_.pos[cd.v]) ? 1 : 0;
      if (!cd.valid) continue;
      if (carrt()) {
        if (into_t && !tree_.in_t[cd.v]) {
          mark_in_t(cd.v);  // lines 12-14: x_near joins T under x_new
        } else if (!into_t && tree_.in_t[cd.v] && !tree_.in_t[v]) {
          // A vertex of T may only hang below a vertex of T (E is a subset of E_e):
          // pull x_new and its T_e ancestors into T first, as Update_Tree does.
          update_tree(c, v);
        }
      }
      tree_.reparent(cd.v, v, e, [&](std::uint32_t u) { note_cost(u); });
    }
  }

  /// Cost(u) of a candidate now. Its cost when the list was built holds unless
  /// it changed since (a commit of this round rewired it or an ancestor; costs
  /// of this round's new vertices are always read).
  double live_cost(const Candidate& cd) const {
    if (!parallel_ || cd.v >= frozen_size_ || cost_changed_[cd.v]) return tree_.cost[cd.v];
    return cd.cost;
  }

  /// With |V_e| at max_vertices: no new vertex; the vertex nearest to x_rand
  /// moves under its cheapest collision-free near vertex if that strictly
  /// lowers its cost (a strict improvement cannot make a cycle: a descendant
  /// costs at least as much). A vertex of T moving below one outside T pulls
  /// that one and its ancestors into T first.
  void refine(Ctx& c, const State& x_rand) {
    auto scope = c.prof.scope(Phase::RewireTe);
    const std::uint32_t v = index_te_.nearest(x_rand.data());
    if (v == 0 || kind_ == PlannerKind::Rrt) return;
    ++stats_rewire_only_;
    index_te_.radius(tree_.pos[v].data(), near_radius(), c.s.near, c.s.kd);
    std::uint32_t best = kNoVertex;
    double best_total = tree_.cost[v], best_edge = 0;
    for (const auto u : c.s.near) {
      if (u == v || u == tree_.parent[v]) continue;
      if (!(tree_.cost[u] + vertex_heuristic(u, v) < best_total)) continue;
      const double e = edge_cost(tree_.pos[u], tree_.pos[v]);
      if (!(tree_.cost[u] + e < best_total) || !collision_free(c, tree_.pos[u], tree_.pos[v]))
        continue;
      best = u;
      best_total = tree_.cost[u] + e;
      best_edge = e;
    }
    if (best == kNoVertex) return;
    if (carrt() && tree_.in_t[v] && !tree_.in_t[best]) update_tree(c, best);
    tree_.reparent(v, best, best_edge, [&](std::uint32_t u) { note_cost(u); });
  }

  /// Update_Tree (Algorithm 6): adds v and its T_e ancestors to T.
  void update_tree(Ctx& c, std::uint32_t v) {
    auto scope = c.prof.scope(Phase::UpdateTree);
    while (v != kNoVertex && !tree_.in_t[v]) {
      c.prof.add_items(Phase::UpdateTree, 1);
      mark_in_t(v);
      v = tree_.parent[v];
    }
  }

  void mark_in_t(std::uint32_t v) {
    tree_.in_t[v] = 1;
    index_t_.insert(v, merges_allowed());
    if (parallel_) t_added_.push_back(v);
    ++vertices_t_;
  }

  bool collision_free(Ctx& c, const State& a, const State& b) const {
    auto scope = c.prof.scope(Phase::CollisionCheck, 1);
    return problem_.segment_valid(a, b);
  }

  std::uint32_t add_vertex(const State& x, std::uint32_t parent, double edge, bool in_t) {
    const bool merge = merges_allowed();
    const std::uint32_t v = tree_.add(x, parent, edge, in_t, problem_.in_goal(x));
    if constexpr (kKeyedBound) key_.push_back(bound_key(x));
    index_te_.insert(v, merge);
    if (in_t) {
      if (carrt()) index_t_.insert(v, merge);
      if (parallel_) t_added_.push_back(v);
      ++vertices_t_;
    }
    note_cost(v);
    return v;
  }

  void note_cost(std::uint32_t v) {
    if (parallel_ && v < frozen_size_ && !cost_changed_[v]) {
      cost_changed_[v] = 1;
      changed_log_.push_back(v);
    }
    if (!tree_.in_goal[v] || !(tree_.cost[v] < best_cost_)) return;
    best_cost_ = tree_.cost[v];
    best_goal_ = v;
    ce_stale_ = ce_ != nullptr;
    best_dirty_ = true;
  }

  /// After each iteration that improved the best goal cost: one immutable
  /// snapshot {cost, path} for readers and one trace entry, built from the
  /// parent chain while no one writes the tree.
  void publish_best() {
    if (!best_dirty_) return;
    best_dirty_ = false;
    if (best_cost_ >= polish_cost_) return;  // an earlier solve's polished path is still better
    BestSolution b;
    b.cost = best_cost_;
    b.t = elapsed();
    b.iterations = stats_.iterations + 1;
    for (auto v = best_goal_; v != kNoVertex; v = tree_.parent[v])
      b.path.emplace_back(tree_.pos[v].begin(), tree_.pos[v].end());
    std::reverse(b.path.begin(), b.path.end());
    trace_.push_back({b.t, b.iterations, b.cost});
    board_.publish(std::move(b));
  }

  CeOutcome ce_extend(Ctx& c, const State& from, const State& to) {
    if constexpr (kHasUnicycle) {
      if (kind_ == PlannerKind::CarrtM) return ce_motion(c, from, to);
    }
    return ce_waypoints(c, from, to);
  }

  // ---- CE_Extend with waypoint primitives (CARRT*(W)) ------------------------
  CeOutcome ce_waypoints(Ctx& c, const State& from, const State& to) {
    auto scope = c.prof.scope(Phase::CeExtend);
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
    auto rank = [&](const double* w, std::size_t count, double* out) {
      rank_waypoints(from, to, w, count, out);
    };
    std::vector<double> best(P);
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t a = 0; a < k; ++a) best[j * k + a] = g.mean[j][static_cast<Eigen::Index>(a)];
    double best_cost = kInf;           // set by rank(); the initialiser quiets GCC 12
    rank(best.data(), 1, &best_cost);  // the straight line
    std::vector<double> buf(N * P), costs(N);
    CeOutcome out;
    std::vector<Eigen::MatrixXd> chol;
    std::uint64_t stream = 0;
    for (unsigned it = 0; it < s_.ce_iterations && !ce_stopped(c); ++it) {
      {
        auto sampling = c.prof.scope(Phase::CeSample, N);
        chol = kernels::cholesky_factors(g);
        stream = c.rng.next();
      }
      {
        // Each sample is drawn from its own stream (this CE iteration's stream
        // id, sample index), so drawing runs in parallel with the ranking and
        // the samples depend neither on the thread count nor on the SIMD width.
        auto evaluation = c.prof.scope(Phase::CeEvaluate, N * (m + 1));
        if (!evaluate_blocks(c, N, 2, [&](std::size_t begin, std::size_t count) {
              for (std::size_t i = begin; i < begin + count; ++i) {
                double* w = &buf[i * P];
                kernels::Rng rng(stream, i);
                kernels::sample_gaussians(g, chol, rng, w);
                for (std::size_t j = 0; j < m; ++j)
                  for (std::size_t a = 0; a < k; ++a)
                    w[j * k + a] = std::clamp(w[j * k + a], problem_.lo[a], problem_.hi[a]);
              }
              rank(&buf[begin * P], count, &costs[begin]);
            }))
          break;
      }
      std::vector<std::size_t> elite;
      {
        auto selection = c.prof.scope(Phase::CeSelect, N);
        elite = kernels::select_smallest(costs, elite_count());
      }
      refit(c, elite, elite.empty() ? kInf : costs[elite.back()], buf, P, best, best_cost, g);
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
      // A block of at most half a batch is ranked scalar by the kernel; the
      // costs agree with the batch form only to rounding, so that choice
      // follows CeBlockLayout alone, never the thread count.
      const auto model = problem_.objective.polyline_model();
      for (std::size_t begin = 0; begin < count; begin += kernels::simd::kLanes) {
        const std::size_t c = std::min(kernels::simd::kLanes, count - begin);
        // A batch of only invalid samples is +inf whatever it would cost (dense
        // obstacle fields: nearly every batch); the others are ranked as they are.
        if (std::none_of(ok.begin() + static_cast<std::ptrdiff_t>(begin),
                         ok.begin() + static_cast<std::ptrdiff_t>(begin + c),
                         [](bool v) { return v; }))
          continue;
        std::array<const double*, kernels::simd::kLanes> ptr{};
        for (std::size_t l = 0; l < c; ++l) ptr[l] = &pts[(begin + l) * n * D];
        kernels::polyline_costs_batch(model, ptr.data(), c, n, out + begin);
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
    return std::max<std::size_t>(
        2, static_cast<std::size_t>(std::lround(s_.ce_elite * s_.ce_samples)));
  }

  /// Eqs. (3)/(4): refit the Gaussians on the elites, with the best sample so
  /// far taking the place of the worst elite when it is cheaper.
  void refit(Ctx& c, const std::vector<std::size_t>& elite, double worst_elite_cost,
             const std::vector<double>& buf, std::size_t P, const std::vector<double>& best,
             double best_cost, kernels::GaussianPrimitives& g) {
    std::vector<const double*> ptrs;
    for (const auto e : elite) ptrs.push_back(&buf[e * P]);
    if (std::isfinite(best_cost)) {
      if (ptrs.size() < elite_count())
        ptrs.push_back(best.data());
      else if (best_cost < worst_elite_cost)
        ptrs.back() = best.data();
    }
    if (ptrs.size() < 2) return;  // too few feasible samples: keep the distribution
    auto scope = c.prof.scope(Phase::CeUpdate, ptrs.size());
    kernels::refit_gaussians(ptrs, s_.ce_min_sigma * s_.ce_min_sigma, g);
  }

  /// Calls f(begin, count) for the blocks of CeBlockLayout(n, parts, one SIMD
  /// batch), in parallel on the planner's arena. parts = 2 gives two workers
  /// equal loads when a partial block is cheaper than a full one
  /// (polyline_costs_batch goes scalar below half a batch): 100 samples are then
  /// 2 x (6 batches + 2 samples) instead of 12 batches + 4 samples, which two
  /// workers split 7 : 6 blocks.
  /// Isolated: a worker waiting here for the other blocks runs only blocks of
  /// this call, never another speculation, so each worker's profiler sees
  /// properly nested phases.
  /// False when the deadline passed before every block ran: the caller then
  /// drops this CE iteration (its costs are incomplete) and keeps the best so far.
  template <class F>
  bool evaluate_blocks(const Ctx& c, std::size_t n, std::size_t parts, F&& f) {
    const CeBlockLayout layout(n, parts, kernels::simd::kLanes);
    const std::size_t blocks = layout.blocks;
    const auto run = [&](std::size_t b) {
      const auto [lo, hi] = layout.range(b);
      if (hi > lo) f(lo, hi - lo);
    };
    std::atomic<bool> late{false};
    if (workers_.size() == 1) {  // one thread: no task arena to enter
      for (std::size_t b = 0; b < blocks; ++b) {
        if (ce_stopped(c)) return false;
        run(b);
      }
      return true;
    }
    const auto body = [&](const auto& r) {
      const auto slot = static_cast<std::size_t>(tbb::this_task_arena::current_thread_index());
      note_slot(slot);
      block_event(slot, 'B');
      for (std::size_t b = r.begin(); b != r.end(); ++b) {
        if (late.load(std::memory_order_relaxed) || ce_stopped(c)) {
          late.store(true, std::memory_order_relaxed);
          break;
        }
        run(b);
      }
      block_event(slot, 'E');
    };
    parallel_region(body, [&](const auto& part) {
      tbb::this_task_arena::isolate(
          [&] { tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), part); });
    });
    return !late.load();
  }
  /// Marks an arena slot as having run planner work (stats.threads_used). Read
  /// before written, so the flag's line stays shared once it is set.
  void note_slot(std::size_t slot) {
    if (slot < workers_.size() && !slot_ran_[slot].load(std::memory_order_relaxed))
      slot_ran_[slot].store(true, std::memory_order_relaxed);
  }
  void block_event(std::size_t slot, char kind) {
    if (!parallel_) {
      prof_.worker_event(slot, Phase::CeEvaluate, kind);
    } else if (slot < workers_.size()) {
      workers_[slot].own_event(Phase::CeEvaluate, kind);
    }
  }

  // ---- CE_Extend with unicycle motion primitives (CARRT*(M)) -----------------
  // Parameters of one sample: [heading offset at x_nearest, u_1, t_1, ..., u_m, t_m].
  // The tree stores positions only, so the initial heading is free and optimised too.
  CeOutcome ce_motion(Ctx& c, const State& from, const State& to) {
    auto scope = c.prof.scope(Phase::CeExtend);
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
        const double rolled = kernels::rollout_unicycle(
            up, from[0], from[1], theta0 + w[0], w + 1, m,
            [&](double x0, double y0, double x1, double y1) {
              ex = x1;
              ey = y1;
              return obj.step_cost(x0, y0, x1, y1);
            },
            [&](double x, double y) {
              return problem_.valid(State{x, y});
            },
            pts);
        if (end_dist) *end_dist = std::hypot(ex - to[0], ey - to[1]);
        return rolled;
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
      const auto n_near = std::max<std::size_t>(
          2, static_cast<std::size_t>(std::lround(s_.ce_elite_near * static_cast<double>(N))));
      std::vector<Eigen::MatrixXd> chol;
      for (unsigned it = 0; it < s_.ce_iterations && !ce_stopped(c); ++it) {
        std::uint64_t stream;
        {
          auto sampling = c.prof.scope(Phase::CeSample, N);
          chol = kernels::cholesky_factors(g);
          stream = c.rng.next();
        }
        {
          auto evaluation = c.prof.scope(Phase::CeEvaluate);
          // Each sample from its own stream, as for waypoints.
          // One part: a partial rollout batch costs a full one, so two parts would
          // only add a block (a one-thread solve pays it).
          const bool complete = evaluate_blocks(c, N, 1, [&](std::size_t begin, std::size_t count) {
            constexpr std::size_t W = kernels::simd::kLanes;
            for (std::size_t i = begin; i < begin + count; ++i) {
              double* w = &buf[i * P];
              kernels::Rng rng(stream, i);
              kernels::sample_gaussians(g, chol, rng, w);
              w[0] = std::clamp(w[0], -std::numbers::pi, std::numbers::pi);
              for (std::size_t j = 0; j < m; ++j) {
                w[1 + 2 * j] = std::clamp(w[1 + 2 * j], -up.u_max, up.u_max);
                w[2 + 2 * j] = std::clamp(w[2 + 2 * j], 0.0, up.t_max);
              }
            }
            std::array<double, W> theta{}, ex{}, ey{};
            std::array<const double*, W> prim{};
            for (std::size_t l = 0; l < count; ++l) {
              theta[l] = theta0 + buf[(begin + l) * P];
              prim[l] = &buf[(begin + l) * P + 1];
            }
            kernels::rollout_unicycle_batch(up, from[0], from[1], theta.data(), prim.data(), count,
                                            m, problem_.feasibility, obj.rollout_model(),
                                            &costs[begin], ex.data(), ey.data());
            for (std::size_t l = 0; l < count; ++l)
              ends[begin + l] = std::hypot(ex[l] - to[0], ey[l] - to[1]);
          });
          if (c.prof.enabled()) {  // rollout steps, the items of the profile
            std::uint64_t steps = 0;
            for (std::size_t i = 0; i < N; ++i)
              for (std::size_t j = 0; j < m; ++j)
                steps += static_cast<std::uint64_t>(std::lround(buf[i * P + 2 + 2 * j] / up.dt));
            c.prof.add_items(Phase::CeEvaluate, steps);
          }
          if (!complete) break;
        }
        std::vector<std::size_t> elite;
        {
          auto selection = c.prof.scope(Phase::CeSelect, N);
          // Layer 1: at most eta_a N_t feasible samples, those ending within
          // arrive_tol of x_rand; while fewer than two arrive, the closest ones.
          std::vector<double> end_score(N);
          for (std::size_t i = 0; i < N; ++i)
            end_score[i] = std::isfinite(costs[i]) ? ends[i] : kInf;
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
        refit(c, elite, elite.empty() ? kInf : costs[elite.back()], buf, P, best, best_cost, g);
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
      for (std::size_t i = 0; i + 1 < pts.size(); i += 2)
        out.path.push_back(State{pts[i], pts[i + 1]});
    }
    return out;
  }

  /// The growth loop, until the iteration limit, deadline() or cancel(); with
  /// `until_solved`, also once a goal path exists.
  void grow(bool until_solved) {
    const WarmHelpers warm(*this);
    while (stats_.iterations < s_.max_iterations && !out_of_time() &&
           !(until_solved && best_goal_ != kNoVertex)) {
      if (parallel_) {
        grow_round();
        continue;
      }
      if (s_.trace) prof_.set_tracing(trace_this_iteration(stats_.iterations));
      iterate(stats_.iterations, nullptr);
      finish_iteration();
      refresh_deadline();
    }
  }

  // ---- Polish ----------------------------------------------------------------
  /// Refines T_e's best goal path under the exact cost until the deadline or
  /// polish_rounds rounds (PathRefiner). Every improvement is published as the
  /// new best (snapshot board, trace, checkpoints); the trees are not changed.
  void polish_best() {
    if constexpr (kCanPolish) {
      if (best_goal_ == kNoVertex || out_of_time()) return;
      const auto began = Clock::now();
      std::vector<State> pts;
      for (auto v = best_goal_; v != kNoVertex; v = tree_.parent[v]) pts.push_back(tree_.pos[v]);
      std::reverse(pts.begin(), pts.end());
      stats_.unpolished_cost = std::min(stats_.unpolished_cost, best_cost_);
      // One phase for the whole refinement: its edge costs run on the workers,
      // whose profilers do not see them.
      if (s_.trace) prof_.set_tracing(true);
      auto scope = prof_.scope(Phase::Polish);
      PathRefiner<Problem> refiner(problem_, std::move(pts), problem_.objective.grid_spacing(),
                                   arena_);
      const auto progress = [&] {
        const double c = refiner.best_total();
        if (c < reported_cost()) {
          prof_.add_items(Phase::Polish, 1);
          polish_cost_ = c;
          polish_path_ = refiner.best_points();
          BestSolution b;
          b.cost = c;
          b.t = elapsed();
          b.iterations = stats_.iterations;
          for (const auto& q : polish_path_) b.path.emplace_back(q.begin(), q.end());
          trace_.push_back({b.t, b.iterations, b.cost});
          board_.publish(std::move(b));
        }
        if (next_checkpoint_ < s_.checkpoints_s.size()) record_checkpoints(elapsed());
      };
      refiner.run(
          static_cast<int>(s_.polish_rounds), [this] { return out_of_time(); }, progress);
      stats_.polish_s += std::chrono::duration<double>(Clock::now() - began).count();
    }
  }
  /// The cost readers see: the tree's best, or the polished path when cheaper.
  double reported_cost() const { return std::min(best_cost_, polish_cost_); }

  // ---- Result ---------------------------------------------------------------
  PlanResult result() const {
    PlanResult r;
    r.settings = s_;
    r.stats = stats_;
    r.stats.vertices_te = tree_.size();
    r.stats.vertices_t = vertices_t_;
    r.stats.speculations_replayed = stats_replayed_;
    r.stats.commit_shared = stats_shared_;
    r.stats.kd_builds_deferred = kd_deferred_;
    r.stats.look_ahead_used = look_ahead_used_;
    r.stats.look_ahead_discarded = look_ahead_discarded_;
    r.stats.rewire_only_iterations = stats_rewire_only_;
    if (parallel_) {
      r.stats.threads_used = 0;
      for (std::size_t i = 0; i < workers_.size(); ++i)
        r.stats.threads_used += slot_ran_[i].load(std::memory_order_relaxed) ? 1 : 0;
    }
    r.stats.time_s = elapsed();
    r.trace = trace_;
    r.checkpoints = checkpoints_;
    r.profile = merged_profile();
    r.profile_samples = samples_;
    if (s_.trace) {
      r.phase_trace = prof_.trace;
      for (std::size_t k = 0; k < workers_.size() && k + 1 < r.phase_trace.tracks.size(); ++k) {
        const auto& own = workers_[k].trace.tracks;
        if (!own.empty())
          r.phase_trace.tracks[k + 1].insert(r.phase_trace.tracks[k + 1].end(), own[0].begin(),
                                             own[0].end());
      }
    }
    if (best_goal_ != kNoVertex && polish_cost_ < tree_.cost[best_goal_]) {
      r.solved = true;
      r.cost = polish_cost_;
      for (const auto& q : polish_path_) r.path.emplace_back(q.begin(), q.end());
    } else if (best_goal_ != kNoVertex) {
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
  kernels::Rng rng_;  // ce_extend() for tests; solves draw from per-sample streams
  Tree tree_;
  /// bound_key of every vertex, where the objective has one (kKeyedBound);
  /// the tree's threading contract (written only with it).
  std::vector<double> key_;
  spatial::KdIndex<D> index_te_;  // all of T_e (Near)
  spatial::KdIndex<D> index_t_;   // T only (Nearest); unused unless CARRT*
  tbb::task_arena arena_;
  double gamma_ = 0;
  double near_cap_ = kInf;  // max_near_radius, or no cap
  std::uint64_t vertices_t_ = 0;
  std::uint32_t best_goal_ = kNoVertex;
  double best_cost_ = kInf;
  bool best_dirty_ = false;
  double polish_cost_ = kInf;       // the polished path's exact cost (kInf: none)
  std::vector<State> polish_path_;  // cheaper than T_e's best when polish_cost_ is
  std::vector<TraceEntry> trace_;
  std::vector<Checkpoint> checkpoints_;
  std::size_t next_checkpoint_ = 0;
  SolveStats stats_;
  std::uint64_t stats_replayed_ = 0, stats_rewire_only_ = 0, stats_shared_ = 0;
  std::uint64_t kd_deferred_ = 0;   // KD blocks built by a helper (tend_index_builds)
  Clock::time_point t0_{}, end_{};  // the solve's start; the current phase's end
  // deadline() as steady_clock ticks: written by the solving thread, read by all.
  std::atomic<Clock::rep> deadline_ticks_{0};
  std::size_t spec_bytes_ = 0;    // speculation_bytes() at the last refresh
  std::uint64_t rounds_run_ = 0;  // parallel rounds so far
  std::atomic<bool> cancel_{false};
  Scratch scratch_;                      // the commit's (and the sequential solve's)
  std::vector<Scratch> worker_scratch_;  // parallel growth: one per arena slot
  PhaseProfiler prof_;  // the solving thread: commits, or everything when sequential
  std::vector<PhaseProfiler> workers_;  // parallel growth: one per arena slot
  // By arena slot: whether it ran any planner work (stats.threads_used). Each flag
  // is set by the slot's own thread; read after the solve's regions have joined.
  std::unique_ptr<std::atomic<bool>[]> slot_ran_;
  std::vector<ProfileSample> samples_;
  std::unique_ptr<CeSampler<D>> ce_;  // SCERRT* / TCERRT* only
  bool ce_stale_ = false;             // the best goal path changed since the last fit
  SnapshotBoard<BestSolution> board_;
  // Parallel growth
  bool parallel_ = false;
  std::size_t round_ = 1;      // the largest round
  std::size_t round_now_ = 1;  // the next round's size
  std::vector<Speculation> specs_;
  std::uint32_t frozen_size_ = 0;           // |V_e| when the round's speculation began
  double r_spec_ = 0;                       // the Near radius the speculation used
  std::vector<std::uint32_t> t_added_;      // vertices that joined T since then
  std::vector<std::uint8_t> cost_changed_;  // by frozen vertex: its cost changed since then
  std::vector<std::uint32_t> changed_log_;  // the vertices flagged there
  std::uint64_t round_first_ = 0;           // the committing round's first sample
  std::size_t round_size_ = 0;              // and its number of samples
  std::unique_ptr<LateCe> late_;            // the look-ahead CE_Extend (threads > 1)
  std::uint64_t look_ahead_used_ = 0, look_ahead_discarded_ = 0;
  std::vector<Profile> owed_;  // by worker: discarded speculations' work, not yet subtracted
  // Warm helpers (warm_helpers): the atomics are the spinners' only shared state;
  // the rest is the solving thread's.
  std::atomic<std::uint64_t> warm_epoch_{0};     // bumped by every fork (cool_helpers)
  std::atomic<std::uint64_t> warm_open_{~0ULL};  // the epoch of the open warm period
  std::atomic<std::size_t> warm_queued_{0};      // spinners posted and not yet started
  bool warming_ = false;                         // a parallel grow() runs
  std::optional<tsan::ForkJoin> warm_region_;    // spinners posted and not yet joined
  std::unique_ptr<tbb::task_group> warm_tasks_;  // its destructor may throw: not a plain member
  std::thread::id solving_thread_;
};

}  // namespace carrt
