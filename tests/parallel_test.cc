// Parallel tree growth: invariants, determinism across thread counts and round
// sizes, the lock-free best-solution reader, the vertex cap, deadlines and
// cancel. Small, iteration-bounded solves, so the suite also runs under
// ThreadSanitizer (every suite name starts with "Parallel").
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "carrt/engine/api.hpp"
#include "carrt/engine/plane_problem.hpp"
#include "carrt/engine/planner.hpp"
#include "carrt/engine/snapshot.hpp"
#include "carrt/engine/tsan_annotations.hpp"
#include "carrt/spatial/kd_index.hpp"
#include "test_support.hpp"

namespace carrt {
namespace {

using test::bumpy_with_obstacles;

PlannerSettings iterations(std::uint64_t n, unsigned threads, std::uint64_t seed = 3) {
  PlannerSettings s;
  s.time_limit_s = 1e6;  // the iteration limit ends every solve here
  s.max_iterations = n;
  s.seed = seed;
  s.threads = threads;
  return s;
}

constexpr PlannerKind kAllPlanners[] = {PlannerKind::Rrt, PlannerKind::RrtStar, PlannerKind::CarrtW,
                                        PlannerKind::CarrtM};

template <class Problem, int D>
void expect_same_trees(const TreeArena<D>& a, const TreeArena<D>& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.pos, b.pos);
  EXPECT_EQ(a.parent, b.parent);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.in_t, b.in_t);
}

void expect_honest(const PlaneScenario& s, const PlanResult& r) {
  ASSERT_TRUE(r.solved);
  const PathCheck c = check_path(s, r.path);
  EXPECT_TRUE(c.valid) << c.problem;
  EXPECT_NEAR(c.cost, r.cost, 1e-9 * r.cost);
  EXPECT_NEAR(test::ref_path_cost(s, r.path), r.cost, 0.01 * r.cost);
}

class ParallelGrowth : public ::testing::TestWithParam<std::tuple<PlannerKind, CostType>> {};

// Two workers grow the trees; the invariants hold and the trees are exactly
// those of one worker (so Near ranged over all vertices, as in the sequential
// algorithm), for a small and a large round.
TEST_P(ParallelGrowth, KeepsTheInvariantsAndEqualsTheSequentialTrees) {
  // Not a structured binding: clang 14 cannot capture one in a lambda.
  const PlannerKind kind = std::get<0>(GetParam());
  const CostType type = std::get<1>(GetParam());
  const auto s = bumpy_with_obstacles(type);
  auto run = [&](const auto& problem) {
    Planner one(problem, kind, iterations(1200, 1));
    const PlanResult r1 = one.solve();
    for (unsigned round : {0u, 5u}) {
      auto settings = iterations(1200, 2);
      settings.round_samples = round;
      Planner two(problem, kind, settings);
      const PlanResult r2 = two.solve();
      test::expect_tree_invariants(problem, two.tree());
      expect_same_trees<decltype(problem)>(one.tree(), two.tree());
      EXPECT_EQ(r2.stats.iterations, 1200u);
      EXPECT_EQ(r1.path, r2.path);
      EXPECT_EQ(r1.cost, r2.cost);
      EXPECT_EQ(r1.stats.vertices_t, r2.stats.vertices_t);
      EXPECT_EQ(r1.stats.ce_extensions, r2.stats.ce_extensions);
      expect_honest(s, r2);
      for (std::size_t i = 1; i < r2.trace.size(); ++i)
        EXPECT_LT(r2.trace[i].cost, r2.trace[i - 1].cost);
    }
  };
  if (type == CostType::Integral)
    run(make_integral_problem(s));
  else
    run(make_work_problem(s));
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, ParallelGrowth,
                         ::testing::Combine(::testing::ValuesIn(kAllPlanners),
                                            ::testing::Values(CostType::Integral,
                                                              CostType::MechanicalWork)),
                         [](const auto& param_info) {
                           return test::test_name(std::get<0>(param_info.param)) +
                                  (std::get<1>(param_info.param) == CostType::Integral ? "_integral"
                                                                                       : "_work");
                         });

// P1's cost without its edge bound: Choose_Parent then integrates every
// candidate edge in one call (the path the arms take). Edge by edge with the
// scalar kernel, as the bounded path does, so that both see the same bits.
struct UnboundedIntegral : IntegralObjective {
  void edge_bound() const = delete;  // hides IntegralObjective::edge_bound
  void motion_costs_to(const Point2* const* from, std::size_t n, const Point2& to,
                       double* out) const {
    for (std::size_t i = 0; i < n; ++i) out[i] = motion_cost(*from[i], to).value;
  }
};
static_assert(!Planner<PlaneProblem<UnboundedIntegral>>::kBoundedEdges);
static_assert(Planner<PlaneProblem<IntegralObjective>>::kBoundedEdges);

// With its edge bound, P1's Choose_Parent and rewiring integrate a fraction of
// the edges and make the same choices as with every edge integrated: the same
// trees, with a fifth of the exact edges or fewer (an eighth to a twelfth here).
// (Against the batch kernel the trees part at the first tie that rounding
// decides: collinear fragment points cost the same through one edge or two.)
TEST(EdgeBound, ChoosesTheSameParentsAsEveryEdgeIntegrated) {
  const auto s = load_scenario(std::string(CARRT_SCENARIO_DIR) + "/shared/p1o-s1.json");
  for (const auto kind : {PlannerKind::RrtStar, PlannerKind::CarrtW}) {
    SCOPED_TRACE(planner_name(kind));
    auto settings = iterations(1500, 1, 3);
    settings.profile = true;
    const auto pb = make_integral_problem(s);
    const auto pe = make_plane_problem(s, UnboundedIntegral{pb.objective});
    Planner bounded(pb, kind, settings);
    Planner every(pe, kind, settings);
    const PlanResult rb = bounded.solve(), re = every.solve();
    ASSERT_EQ(bounded.tree().size(), every.tree().size());
    expect_same_trees<IntegralProblem>(bounded.tree(), every.tree());
    EXPECT_EQ(rb.path, re.path);
    const auto edges = [](const PlanResult& r) {
      return r.profile.phases[static_cast<std::size_t>(Phase::EdgeCost)].items;
    };
    EXPECT_LT(5 * edges(rb), edges(re));
  }
}

// The look-ahead CE_Extend (run during a fragment's insertion for the next
// sample): on a start where CE_Extends follow each other, some are used and
// some discarded (the next sample's nearest vertex was another), and the trees
// are still those of one worker, profiled or not, on both objectives.
TEST(ParallelLookAhead, IsUsedOrDiscardedWithoutChangingTheTrees) {
  const auto s = load_scenario(std::string(CARRT_SCENARIO_DIR) + "/shared/p1o-s1.json");
  const auto w = load_scenario(std::string(CARRT_SCENARIO_DIR) + "/p2-s3.json");
  std::uint64_t used = 0, discarded = 0, shared = 0;
  auto run = [&](const auto& problem, PlannerKind kind) {
    Planner one(problem, kind, iterations(400, 1, 1));
    const PlanResult r1 = one.solve();
    for (const bool profile : {false, true}) {
      auto settings = iterations(400, 2, 1);
      settings.profile = profile;
      Planner two(problem, kind, settings);
      const PlanResult r2 = two.solve();
      expect_same_trees<decltype(problem)>(one.tree(), two.tree());
      EXPECT_EQ(r1.path, r2.path) << planner_name(kind);
      EXPECT_EQ(r1.stats.ce_extensions, r2.stats.ce_extensions);
      EXPECT_EQ(r1.stats.look_ahead_used + r1.stats.look_ahead_discarded, 0u);
      EXPECT_LE(r2.stats.look_ahead_used, r2.stats.ce_extensions);
      used += r2.stats.look_ahead_used;
      discarded += r2.stats.look_ahead_discarded;
      EXPECT_EQ(r1.stats.commit_shared, 0u);
      shared += r2.stats.commit_shared;
      if (profile) {  // a discarded look-ahead's time is not counted as CE work
        EXPECT_EQ(r2.profile.phases[static_cast<std::size_t>(Phase::CeExtend)].calls,
                  r2.stats.ce_extensions);
      }
    }
  };
  for (const auto kind : {PlannerKind::CarrtW, PlannerKind::CarrtM}) {
    run(make_integral_problem(s), kind);
    run(make_work_problem(w), kind);
  }
  EXPECT_GT(used, 0u);
  EXPECT_GT(discarded, 0u);
  // Plane costs bound their edges and integrate them one by one: nothing to split.
  EXPECT_EQ(shared, 0u);
  // A symmetric cost without a bound (as the arms' energy): every candidate edge
  // in one call, which the commit split with the helper for some fragment
  // points, and the trees held.
  run(make_plane_problem(s, UnboundedIntegral{make_integral_problem(s).objective}),
      PlannerKind::CarrtW);
  EXPECT_GT(shared, 0u);
}

// Same seed: the same path for 1, 2 and 3 workers (3 oversubscribes this
// machine) and for rounds of 1, 3 and 64 samples; another seed differs.
TEST(ParallelDeterminism, SameSeedSamePathForAnyThreadCountAndRoundSize) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  const std::pair<unsigned, unsigned> runs[] = {{2, 1}, {2, 64}, {3, 3}};  // (threads, round)
  for (const auto kind : {PlannerKind::RrtStar, PlannerKind::CarrtW, PlannerKind::CarrtM}) {
    const auto base = plan(s, kind, iterations(500, 1, 9));
    ASSERT_TRUE(base.solved) << planner_name(kind);
    for (const auto& [threads, round] : runs) {
      auto settings = iterations(500, threads, 9);
      settings.round_samples = round;
      const auto r = plan(s, kind, settings);
      EXPECT_EQ(r.path, base.path)
          << planner_name(kind) << " threads " << threads << " round " << round;
      EXPECT_EQ(r.cost, base.cost);
      EXPECT_EQ(r.stats.vertices_te, base.stats.vertices_te);
    }
    const auto other = plan(s, kind, iterations(500, 2, 10));
    EXPECT_NE(other.path, base.path);
  }
}

namespace {
// A two-thread plan run by a oneTBB worker (execute() would run it on this
// thread, which then is no worker), this thread asleep meanwhile so that both
// cores are the workers'.
PlanResult plan_on_a_worker(const PlaneScenario& s, const PlannerSettings& settings) {
  PlanResult there;
  std::atomic<bool> done{false};
  tbb::task_arena solving(1, 0);
  tsan::ForkJoin handoff;
  solving.enqueue(handoff.body([&] {
    there = plan(s, PlannerKind::CarrtW, settings);
    done.store(true, std::memory_order_release);
  }));
  while (!done.load(std::memory_order_acquire))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return there;
}
}  // namespace

// The planner's helpers come from the task runtime's one pool of workers. Called
// on a worker, a solve gets none when that worker is the pool's only one (the
// default on a 2-core machine), grows on one thread and says so. The result
// does not depend on it.
TEST(ParallelThreadsUsed, ASolveOnTheRuntimesOnlyWorkerGrowsAloneAndSaysSo) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  const auto base = plan(s, PlannerKind::CarrtW, iterations(600, 1, 6));
  ASSERT_TRUE(base.solved);
  EXPECT_EQ(base.stats.threads_used, 1u);
  const tbb::global_control room(tbb::global_control::max_allowed_parallelism, 2);
  const auto there = plan_on_a_worker(s, iterations(600, 2, 6));
  EXPECT_EQ(there.stats.threads_used, 1u);
  EXPECT_EQ(there.path, base.path);
  EXPECT_EQ(there.cost, base.cost);
}

// With room for one more worker, on this thread or on a worker, a helper may
// join and is then counted. Whether it joins before the solve ends is the
// runtime's and the host's scheduling: with one CPU-bound process beside them
// on this 2-core machine, 20 of 20 two-thread CLI solves ran alone
// (docs/parallel.md), and a CI run under `ctest -j2` once saw such a solve on a
// worker do so. So every solve must report 1 or 2 with the one-thread path, and
// the count of 2 is checked when a helper came in one of a bounded number of
// tries; when none did, the test says so and skips.
TEST(ParallelThreadsUsed, AHelperThatJoinsIsCounted) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  const auto base = plan(s, PlannerKind::CarrtW, iterations(600, 1, 6));
  ASSERT_TRUE(base.solved);
  constexpr int tries = 8;
  const auto helped = [&](const PlanResult& r, const char* where) {
    EXPECT_EQ(r.path, base.path) << where;
    EXPECT_EQ(r.cost, base.cost) << where;
    EXPECT_GE(r.stats.threads_used, 1u) << where;
    EXPECT_LE(r.stats.threads_used, 2u) << where;
    return r.stats.threads_used == 2;
  };
  const tbb::global_control room(tbb::global_control::max_allowed_parallelism, 3);
  bool here = false;
  bool there = false;
  for (int i = 0; i < tries && !here; ++i)
    here = helped(plan(s, PlannerKind::CarrtW, iterations(600, 2, 6)), "on this thread");
  for (int i = 0; i < tries && !there; ++i)
    there = helped(plan_on_a_worker(s, iterations(600, 2, 6)), "on a worker");
  if (!here || !there)
    GTEST_SKIP() << "no helper joined in " << tries << " solves" << (here ? "" : " on this thread")
                 << (!here && !there ? " nor" : "") << (there ? "" : " on a worker")
                 << " (a busy host)";
}

// Started worker threads (the CLI's carrt::WorkerThreads) change when the
// runtime starts, never a result; one thread or several, before or during plans.
TEST(ParallelDeterminism, StartedWorkerThreadsChangeNoResult) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  const auto base = plan(s, PlannerKind::CarrtW, iterations(300, 1, 4));
  ASSERT_TRUE(base.solved);
  for (const unsigned started : {1u, 2u, 0u}) {
    const WorkerThreads workers(started);
    const auto r = plan(s, PlannerKind::CarrtW, iterations(300, 2, 4));
    EXPECT_EQ(r.path, base.path) << "started " << started;
    EXPECT_EQ(r.cost, base.cost) << "started " << started;
  }
}

// A reader polls best() on another thread during a two-worker solve: every
// snapshot is a valid path whose stored cost is its exact cost, costs never go
// up, and the last snapshot is the result.
TEST(ParallelReader, EverySnapshotIsAValidPathWithItsExactCost) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  Solver solver(s, PlannerKind::CarrtW, iterations(2500, 2, 5));
  EXPECT_FALSE(solver.best().has_value());
  std::atomic<bool> done{false};
  PlanResult result;
  // Room for two workers: one runs solve(), one joins the planner's own arena
  // (docs/parallel.md, "Calling solve() from a oneTBB worker").
  const tbb::global_control room(tbb::global_control::max_allowed_parallelism, 3);
  tbb::task_arena solving(1, 0);  // one worker thread, no slot for this thread
  std::atomic<bool> go{false};    // orders the set-up before the solve for ThreadSanitizer too
  // The enqueue's hand-over happens inside the uninstrumented libtbb: without this
  // edge ThreadSanitizer takes the worker's first loads of `go` for races with its
  // construction.
  tsan::ForkJoin handoff;
  solving.enqueue(handoff.body([&] {
    while (!go.load(std::memory_order_acquire)) {
    }
    result = solver.solve();
    done.store(true, std::memory_order_release);
  }));
  go.store(true, std::memory_order_release);
  std::vector<BestSolution> seen;
  while (!done.load(std::memory_order_acquire)) {
    auto b = solver.best();
    if (b && (seen.empty() || b->iterations != seen.back().iterations))
      seen.push_back(std::move(*b));
  }
  ASSERT_TRUE(result.solved);
  ASSERT_GE(seen.size(), 2u) << "the reader saw too few improvements while the solve ran";
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const PathCheck c = check_path(s, seen[i].path);
    EXPECT_TRUE(c.valid) << "snapshot " << i << ": " << c.problem;
    EXPECT_NEAR(c.cost, seen[i].cost, 1e-9 * seen[i].cost) << "snapshot " << i;
    if (i > 0) {
      EXPECT_LT(seen[i].cost, seen[i - 1].cost);
      EXPECT_GT(seen[i].iterations, seen[i - 1].iterations);
    }
  }
  const auto last = solver.best();
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->cost, result.cost);
  EXPECT_EQ(last->path, result.path);
  // The anytime trace is made of the same snapshots.
  EXPECT_EQ(result.trace.back().cost, result.cost);
  EXPECT_EQ(result.trace.back().iterations, last->iterations);
}

TEST(ParallelSnapshotBoard, ReadersNeverSeeATornValue) {
  SnapshotBoard<std::vector<std::uint64_t>> board;
  constexpr std::uint64_t kPublishes = 20000;
  std::atomic<bool> reading{false}, done{false};
  std::atomic<std::uint64_t> reads{0}, torn{0}, backwards{0};
  tbb::task_arena writer(1, 0);  // one worker thread writes; this thread reads
  // The enqueue's hand-over happens inside the uninstrumented libtbb: without this
  // edge ThreadSanitizer takes the writer's loads of `reading` for races with its
  // construction (seen once in CI, 2026-12-14).
  tsan::ForkJoin handoff;
  writer.enqueue(handoff.body([&] {
    while (!reading.load(std::memory_order_acquire)) {
    }
    for (std::uint64_t i = 1; i <= kPublishes; ++i) {
      board.publish(std::vector<std::uint64_t>(1 + i % 37, i));
      // Every 500 publishes, wait for a read of a value, so reads and writes interleave.
      if (i % 500 == 0) {
        const auto seen = reads.load();
        while (reads.load() == seen) {
        }
      }
    }
    done.store(true, std::memory_order_release);
  }));
  std::uint64_t last = 0;
  while (!done.load(std::memory_order_acquire)) {
    const auto v = board.read();
    reading.store(true, std::memory_order_release);
    if (!v) continue;
    reads.fetch_add(1, std::memory_order_relaxed);
    const std::uint64_t id = v->front();
    if (v->size() != 1 + id % 37) torn.fetch_add(1);
    for (const auto x : *v)
      if (x != id) torn.fetch_add(1);
    if (id < last) backwards.fetch_add(1);
    last = id;
  }
  EXPECT_GE(reads.load(), kPublishes / 500);
  EXPECT_EQ(torn.load(), 0u);
  EXPECT_EQ(backwards.load(), 0u);
  EXPECT_EQ(board.read()->front(), kPublishes);
  // With no reader left, two more publishes free everything but the last replaced value.
  board.publish({1});
  board.publish({2});
  EXPECT_LE(board.retired(), 1u);
}

TEST(ParallelKdIndex, ConcurrentRadiusQueriesMatchSerialOnes) {
  std::vector<std::array<double, 2>> pts;
  kernels::Rng rng(7);
  for (int i = 0; i < 3000; ++i) pts.push_back({rng.uniform(-10, 10), rng.uniform(-10, 10)});
  spatial::KdIndex<2> index(pts);
  for (std::uint32_t i = 0; i < pts.size(); ++i) index.insert(i);
  std::vector<std::vector<std::uint32_t>> serial(400), parallel(400);
  for (std::size_t q = 0; q < serial.size(); ++q) index.radius(pts[q * 7].data(), 1.3, serial[q]);
  {
    // Two plain threads (joined by jthread's destructor), interleaving their queries:
    // ThreadSanitizer sees their start and join, which it cannot in Debian's oneTBB.
    auto queries = [&](std::size_t first) {
      std::vector<spatial::detail::Match> scratch;
      for (std::size_t q = first; q < parallel.size(); q += 2)
        index.radius(pts[q * 7].data(), 1.3, parallel[q], scratch);
    };
    std::jthread a(queries, 0), b(queries, 1);
  }
  EXPECT_EQ(serial, parallel);
}

// In a parallel solve the KD blocks are built by a helper while the commit goes
// on (ForestIndex's deferred builds): the trees are those of one thread. A solve
// with no helper to spare builds them itself; the test skips if that happened
// in every try (a busy host).
TEST(ParallelKdIndex, BlocksBuiltByAHelperChangeNoTree) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  const auto problem = make_integral_problem(s);
  Planner one(problem, PlannerKind::CarrtW, iterations(2000, 1, 4));
  const PlanResult r1 = one.solve();
  EXPECT_EQ(r1.stats.kd_builds_deferred, 0u);
  std::uint64_t deferred = 0;
  for (int attempt = 0; attempt < 8 && deferred == 0; ++attempt) {
    Planner two(problem, PlannerKind::CarrtW, iterations(2000, 2, 4));
    const PlanResult r2 = two.solve();
    expect_same_trees<decltype(problem)>(one.tree(), two.tree());
    EXPECT_EQ(r1.path, r2.path);
    test::expect_tree_invariants(problem, two.tree());
    deferred = r2.stats.kd_builds_deferred;
  }
  if (deferred == 0) GTEST_SKIP() << "no helper built a KD block in 8 solves (a busy host)";
}

// |V_e| never exceeds max_vertices; at the cap the solve keeps rewiring, the
// trees stay consistent and the result is the same on one and two workers.
// Both objectives: mechanical work's refinement bounds from the stored heights.
TEST(ParallelVertexCap, NeverExceededAndStillConsistent) {
  for (const auto type : {CostType::Integral, CostType::MechanicalWork}) {
    const auto s = bumpy_with_obstacles(type);
    auto run = [&](const auto& problem) {
      for (const auto kind : {PlannerKind::RrtStar, PlannerKind::CarrtW}) {
        SCOPED_TRACE(test::test_name(kind));
        auto settings = iterations(3000, 2, 4);
        settings.max_vertices = 600;
        Planner two(problem, kind, settings);
        const auto r = two.solve();
        EXPECT_EQ(r.stats.vertices_te, 600u);
        EXPECT_EQ(two.tree().size(), 600u);
        EXPECT_GT(r.stats.rewire_only_iterations, 1000u);
        test::expect_tree_invariants(problem, two.tree());
        expect_honest(s, r);
        settings.threads = 1;
        Planner one(problem, kind, settings);
        const auto r1 = one.solve();
        EXPECT_EQ(r1.path, r.path);
        EXPECT_EQ(r1.cost, r.cost);
      }
    };
    if (type == CostType::Integral)
      run(make_integral_problem(s));
    else
      run(make_work_problem(s));
  }
  auto bad = iterations(10, 1);
  bad.max_vertices = 1;
  EXPECT_THROW(plan(bumpy_with_obstacles(CostType::Integral), PlannerKind::RrtStar, bad),
               InputError);
}

// Generous wall-clock bounds only (the tight targets live in bench/deadline_bench).
TEST(ParallelDeadline, AnUnboundedSolveReturnsSoonAfterItsBudget) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  PlannerSettings settings;
  settings.time_limit_s = 0.05;
  settings.threads = 2;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = plan(s, PlannerKind::CarrtM, settings);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 1.0);
  EXPECT_LE(r.stats.time_s, took);
  if (r.solved) {
    EXPECT_TRUE(check_path(s, r.path).valid);
  }
}

TEST(ParallelDeadline, CancelEndsASolveWithItsBestPath) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  PlannerSettings settings;
  settings.time_limit_s = 600;
  settings.threads = 2;
  Solver solver(s, PlannerKind::CarrtW, settings);
  std::atomic<bool> done{false};
  PlanResult result;
  const tbb::global_control room(tbb::global_control::max_allowed_parallelism, 3);  // as above
  tbb::task_arena solving(1, 0);
  std::atomic<bool> go{false};  // orders the set-up before the solve for ThreadSanitizer too
  // The enqueue's hand-over happens inside the uninstrumented libtbb: without this
  // edge ThreadSanitizer takes the worker's first loads of `go` for races with its
  // construction.
  tsan::ForkJoin handoff;
  solving.enqueue(handoff.body([&] {
    while (!go.load(std::memory_order_acquire)) {
    }
    result = solver.solve();
    done.store(true, std::memory_order_release);
  }));
  go.store(true, std::memory_order_release);
  while (!solver.best() && !done.load(std::memory_order_acquire)) {
  }
  const auto t0 = std::chrono::steady_clock::now();
  solver.cancel();
  while (!done.load(std::memory_order_acquire)) {
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 1.0);
  expect_honest(s, result);
}

}  // namespace
}  // namespace carrt
