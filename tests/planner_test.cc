// Planner behaviour: tree invariants, CE_Extend, convergence, determinism.
#include "carrt/engine/planner.hpp"

#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <type_traits>

#include "carrt/engine/api.hpp"
#include "carrt/engine/choose_parent.hpp"
#include "carrt/engine/plane_problem.hpp"
#include "test_support.hpp"

namespace carrt {
namespace {

using test::bumpy_with_obstacles;

PlannerSettings iterations(std::uint64_t n, std::uint64_t seed = 1) {
  PlannerSettings s;
  s.time_limit_s = 1e6;  // the iteration limit ends every test solve
  s.max_iterations = n;
  s.seed = seed;
  s.threads = 1;
  return s;
}

class TreeInvariants : public ::testing::TestWithParam<std::tuple<PlannerKind, CostType>> {};

TEST_P(TreeInvariants, HoldAfterThousandsOfIterations) {
  // Not a structured binding: clang 14 cannot capture one in a lambda.
  const PlannerKind kind = std::get<0>(GetParam());
  const CostType type = std::get<1>(GetParam());
  const auto s = bumpy_with_obstacles(type);
  auto run = [&](const auto& problem) {
    Planner planner(problem, kind, iterations(3000));
    const PlanResult r = planner.solve();
    test::expect_tree_invariants(problem, planner.tree(), 101);
    EXPECT_EQ(r.stats.iterations, 3000u);
    EXPECT_EQ(r.stats.vertices_te, planner.tree().size());
    if (kind == PlannerKind::CarrtW || kind == PlannerKind::CarrtM) {
      EXPECT_GT(r.stats.ce_extensions, 0u);
    } else {
      EXPECT_EQ(r.stats.vertices_t, r.stats.vertices_te);
    }
    ASSERT_TRUE(r.solved);
    const PathCheck c = check_path(s, r.path);
    EXPECT_TRUE(c.valid) << c.problem;
    EXPECT_NEAR(c.cost, r.cost, 1e-9 * r.cost);
    EXPECT_NEAR(test::ref_path_cost(s, r.path), r.cost, 0.01 * r.cost);
    for (std::size_t i = 1; i < r.trace.size(); ++i)
      EXPECT_LT(r.trace[i].cost, r.trace[i - 1].cost);
    EXPECT_DOUBLE_EQ(r.trace.back().cost, r.cost);
  };
  if (type == CostType::Integral)
    run(make_integral_problem(s));
  else
    run(make_work_problem(s));
}

INSTANTIATE_TEST_SUITE_P(
    AllPlanners, TreeInvariants,
    ::testing::Combine(::testing::Values(PlannerKind::Rrt, PlannerKind::RrtStar,
                                         PlannerKind::CarrtW, PlannerKind::CarrtM,
                                         PlannerKind::Scerrt, PlannerKind::Tcerrt),
                       ::testing::Values(CostType::Integral, CostType::MechanicalWork)),
    [](const auto& param_info) {
      return test::test_name(std::get<0>(param_info.param)) +
             (std::get<1>(param_info.param) == CostType::Integral ? "_integral" : "_work");
    });

// A sample left out of every block would keep its zero-initialised cost and
// win the CE ranking; one in two blocks would be drawn twice.
TEST(CeBlockLayout, CoversEverySampleOnceInBlocksOfAtMostOneBatch) {
  for (const std::size_t width : {1u, 2u, 4u, 8u})
    for (std::size_t parts = 1; parts <= 3; ++parts)
      for (std::size_t n = 1; n <= 130; ++n) {
        const CeBlockLayout layout(n, parts, width);
        std::vector<int> seen(n, 0);
        for (std::size_t b = 0; b < layout.blocks; ++b) {
          const auto [lo, hi] = layout.range(b);
          ASSERT_LE(lo, hi);
          ASSERT_LE(hi - lo, width);
          for (std::size_t i = lo; i < hi; ++i) ++seen[i];
        }
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_EQ(seen[i], 1) << "n " << n << " parts " << parts << " width " << width
                                << " sample " << i;
      }
  // 100 samples in halves: 6 batches of 8 and a pair each, instead of 12 + 4.
  const CeBlockLayout halves(100, 2, 8);
  EXPECT_EQ(halves.blocks, 14u);
  EXPECT_EQ(halves.range(6), (std::pair<std::size_t, std::size_t>{48, 50}));
  EXPECT_EQ(halves.range(13), (std::pair<std::size_t, std::size_t>{98, 100}));
}

// Choose_Parent picks minima one at a time before it sorts: it must return
// what a walk of the stable sort by total returns, after the same collision
// checks in the same order, with ties, known-free and known-colliding
// candidates, all colliding, none at all, and every number of picks.
TEST(ChooseParent, FirstFreeByTotalMatchesTheStableSortWalk) {
  struct C {
    double total;
    signed char valid;
  };
  std::mt19937_64 rng(20261217);
  std::size_t sorted_walks = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t n = rng() % 50;
    const int levels = 1 + static_cast<int>(rng() % 8);  // few levels: many ties
    const double p_free = static_cast<double>(rng() % 11) / 10.0;
    std::vector<C> cand(n);
    std::vector<bool> free_if_checked(n);
    for (std::size_t i = 0; i < n; ++i) {
      cand[i].total = static_cast<double>(rng() % levels) +
                      (rng() % 4 == 0 ? std::numeric_limits<double>::infinity() : 0.0);
      const auto state = rng() % 6;
      cand[i].valid = state == 0 ? 0 : state == 1 ? 1 : -1;
      free_if_checked[i] = static_cast<double>(rng() % 1000) < 1000.0 * p_free;
    }
    std::vector<C> ref = cand;
    std::vector<std::size_t> ref_order(n), ref_checks;
    std::iota(ref_order.begin(), ref_order.end(), std::size_t{0});
    std::stable_sort(ref_order.begin(), ref_order.end(),
                     [&](std::size_t a, std::size_t b) { return ref[a].total < ref[b].total; });
    std::size_t expected = n;
    for (const std::size_t i : ref_order) {
      if (ref[i].valid < 0) {
        ref_checks.push_back(i);
        ref[i].valid = free_if_checked[i] ? 1 : 0;
      }
      if (ref[i].valid) {
        expected = i;
        break;
      }
    }
    for (const int picks : {0, 1, 4, 64}) {
      std::vector<C> got = cand;
      std::vector<std::size_t> order, checks;
      const std::size_t chosen = first_free_by_total(got, order, picks, [&](std::size_t i) {
        checks.push_back(i);
        return static_cast<bool>(free_if_checked[i]);
      });
      ASSERT_EQ(chosen, expected) << "trial " << trial << " picks " << picks;
      ASSERT_EQ(checks, ref_checks) << "trial " << trial << " picks " << picks;
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(got[i].valid, ref[i].valid) << "trial " << trial;
      if (picks == 4 && !order.empty()) ++sorted_walks;
    }
  }
  EXPECT_GT(sorted_walks, 100u) << sorted_walks;  // four picks collided and the sort ran
}

// Choose_Parent under a lower bound (direction-dependent costs) picks minima
// one at a time before it sorts: it must visit, integrate, check and return
// what a walk of the stable sort by bound does (the code before the picks),
// with ties in bounds and in exact costs, infinite bounds, known-free and
// known-colliding candidates, every number of picks, and a given order.
TEST(ChooseParent, CheapestByBoundMatchesTheStableSortWalk) {
  struct C {
    double total;
    signed char valid;
  };
  std::mt19937_64 rng(20261224);
  std::size_t sorted_walks = 0, lazy_walks = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t n = rng() % 50;
    const int levels = 1 + static_cast<int>(rng() % 8);  // few levels: many ties
    const double p_free = static_cast<double>(rng() % 11) / 10.0;
    std::vector<C> cand(n);
    std::vector<double> exact_of(n);
    std::vector<bool> free_if_checked(n);
    for (std::size_t i = 0; i < n; ++i) {
      cand[i].total = static_cast<double>(rng() % levels) +
                      (rng() % 8 == 0 ? std::numeric_limits<double>::infinity() : 0.0);
      exact_of[i] = cand[i].total + static_cast<double>(rng() % 3);  // >= the bound
      const auto state = rng() % 6;
      cand[i].valid = state == 0 ? 0 : state == 1 ? 1 : -1;
      free_if_checked[i] = static_cast<double>(rng() % 1000) < 1000.0 * p_free;
    }
    // The reference: the walk of the stable sort, as choose_parent_bounded was.
    std::vector<C> ref = cand;
    std::vector<std::size_t> ref_order(n), ref_exact, ref_checks;
    std::iota(ref_order.begin(), ref_order.end(), std::size_t{0});
    std::stable_sort(ref_order.begin(), ref_order.end(),
                     [&](std::size_t a, std::size_t b) { return ref[a].total < ref[b].total; });
    std::size_t expected = n;
    double best_total = std::numeric_limits<double>::infinity();
    // Equal exact costs go to the lowest position (so the answer does not depend
    // on the bounds); a bound equal to the best can still tie it from below.
    const auto beats = [&](double total, std::size_t i) {
      return total < best_total || (total == best_total && expected < n && i < expected);
    };
    for (const std::size_t i : ref_order) {
      if (!beats(ref[i].total, i)) break;
      ref_exact.push_back(i);
      if (!beats(exact_of[i], i)) continue;
      if (ref[i].valid < 0) {
        ref_checks.push_back(i);
        ref[i].valid = free_if_checked[i] ? 1 : 0;
      }
      if (ref[i].valid) {
        expected = i;
        best_total = exact_of[i];
      }
    }
    if (expected < n) ref[expected].total = best_total;
    for (const int picks : {0, 1, 2, 8, 64, -1}) {  // -1: the sorted order given
      std::vector<C> got = cand;
      std::vector<std::size_t> order, exacts, checks;
      if (picks < 0) order = ref_order;
      const std::size_t chosen = cheapest_by_bound(
          got, order, picks < 0, std::max(picks, 0),
          [&](std::size_t i) {
            exacts.push_back(i);
            return exact_of[i];
          },
          [&](std::size_t i) {
            checks.push_back(i);
            return static_cast<bool>(free_if_checked[i]);
          });
      ASSERT_EQ(chosen, expected) << "trial " << trial << " picks " << picks;
      ASSERT_EQ(exacts, ref_exact) << "trial " << trial << " picks " << picks;
      ASSERT_EQ(checks, ref_checks) << "trial " << trial << " picks " << picks;
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(got[i].valid, ref[i].valid) << "trial " << trial;
        ASSERT_EQ(got[i].total, ref[i].total) << "trial " << trial;
      }
      if (picks >= 0) {
        ASSERT_TRUE(order.empty() || order == ref_order) << "trial " << trial;
        if (picks == 2) ++(order.empty() ? lazy_walks : sorted_walks);
      }
      if (picks < 0) continue;
      // Sorting only the candidates that can still win visits the same ones.
      std::vector<C> part = cand;
      std::vector<std::size_t> part_order, part_exacts, part_checks;
      const std::size_t part_chosen = cheapest_by_bound<true>(
          part, part_order, false, std::max(picks, 0),
          [&](std::size_t i) {
            part_exacts.push_back(i);
            return exact_of[i];
          },
          [&](std::size_t i) {
            part_checks.push_back(i);
            return static_cast<bool>(free_if_checked[i]);
          });
      ASSERT_EQ(part_chosen, expected) << "trial " << trial << " picks " << picks;
      ASSERT_EQ(part_exacts, ref_exact) << "trial " << trial << " picks " << picks;
      ASSERT_EQ(part_checks, ref_checks) << "trial " << trial << " picks " << picks;
      ASSERT_TRUE(part_order.empty());
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(part[i].total, ref[i].total);
    }
  }
  EXPECT_GT(sorted_walks, 100u) << sorted_walks;  // two visits did not end the walk
  EXPECT_GT(lazy_walks, 100u) << lazy_walks;
}

TEST(TreeInvariants, CarrtKeepsExtraBranchesInTe) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  const auto problem = make_integral_problem(s);
  Planner planner(problem, PlannerKind::CarrtW, iterations(200));
  const auto r = planner.solve();
  EXPECT_LT(r.stats.vertices_t, r.stats.vertices_te);
}

// A high-cost ridge across the straight line from (-5, 0) to (5, 0) that can be
// walked around at |y| > 1.5.
kernels::Grid2 ridge_map() {
  return test::grid_from(121, 121, -15, 15, [](double x, double y) {
    const double across = 5.0 * std::exp(-x * x / 0.3);
    const double extent = 1.0 / (1.0 + std::exp(4.0 * (std::abs(y) - 1.5)));
    return 0.1 + across * extent;
  });
}
PlaneScenario ridge() { return test::plane_scenario(ridge_map(), {-5, 0}, {5, 0}, 0.5); }

TEST(PreparedRankMap, IsUsedOnlyForItsOwnMapAndChangesNothing) {
  // Loaded scenarios come with the CE ranking copy of their map, so a solve does
  // not rebuild it inside its budget; a scenario whose map was replaced after
  // the copy was made must not rank with the old one.
  const PlaneScenario loaded = load_scenario(std::string(CARRT_SCENARIO_DIR) + "/p1-s1.json");
  ASSERT_TRUE(loaded.rank_map);
  EXPECT_EQ(loaded.rank_of, loaded.map);
  EXPECT_EQ(make_integral_problem(loaded).objective.rank_map, loaded.rank_map);

  auto s = bumpy_with_obstacles(CostType::Integral);
  EXPECT_FALSE(s.rank_map);  // built in code: each problem makes its own
  const auto fresh = make_integral_problem(s);
  s.prepare_rank_map();
  const auto prepared = make_integral_problem(s);
  EXPECT_EQ(prepared.objective.rank_map, s.rank_map);
  if constexpr (std::is_same_v<kernels::RankGrid2, kernels::Grid2>)
    EXPECT_EQ(fresh.objective.rank_map, s.map);  // the x86-64 baseline ranks with the map itself
  else
    EXPECT_NE(fresh.objective.rank_map, s.rank_map);  // a copy of its own

  PlaneScenario replaced = s;
  replaced.map = std::make_shared<const kernels::Grid2>(ridge_map());
  const auto other = make_integral_problem(replaced);
  EXPECT_NE(other.objective.rank_map, s.rank_map);
  EXPECT_NE(make_work_problem(replaced).objective.rank_height, s.rank_map);
  EXPECT_EQ(make_work_problem(s).objective.rank_height, s.rank_map);

  // The same CE ranking either way: the solves are bit-identical.
  for (const PlannerKind kind : {PlannerKind::CarrtW, PlannerKind::CarrtM}) {
    Planner a(fresh, kind, iterations(300));
    Planner b(prepared, kind, iterations(300));
    const PlanResult ra = a.solve(), rb = b.solve();
    EXPECT_EQ(ra.path, rb.path);
    EXPECT_EQ(ra.cost, rb.cost);
    EXPECT_EQ(ra.stats.ce_extensions, rb.stats.ce_extensions);
    EXPECT_GT(ra.stats.ce_extensions, 0u);
  }
}

// Mechanical work with the slope bound (MechanicalWorkObjective::edge_bound) or
// with the distance-only one (its heuristic), counting the exact edges.
template <bool kSlopeBound>
struct CountingWork : MechanicalWorkObjective {
  std::shared_ptr<std::atomic<std::uint64_t>> edges =
      std::make_shared<std::atomic<std::uint64_t>>(0);
  Cost motion_cost(const Point2& a, const Point2& b) const {
    edges->fetch_add(1, std::memory_order_relaxed);
    return MechanicalWorkObjective::motion_cost(a, b);
  }
  void motion_costs_to(const Point2* const* from, std::size_t n, const Point2& to,
                       double* out) const {
    for (std::size_t i = 0; i < n; ++i) out[i] = motion_cost(*from[i], to).value;
  }
  Cost edge_bound(const Point2& a, const Point2& b) const {
    if constexpr (kSlopeBound) {
      return MechanicalWorkObjective::edge_bound(a, b);
    } else {
      return heuristic(a, b);
    }
  }
};

template <class O>
PlaneProblem<O> counting_problem(const PlaneScenario& s) {
  O o;
  static_cast<MechanicalWorkObjective&>(o) = make_work_problem(s).objective;
  return make_plane_problem(s, std::move(o));
}
template <bool kSlopeBound>
PlaneProblem<CountingWork<kSlopeBound>> counting_work_problem(const PlaneScenario& s) {
  return counting_problem<CountingWork<kSlopeBound>>(s);
}

// The slope bound only saves exact integrations: every planner that has Near
// sets builds the same trees and path with it as with the distance-only bound,
// on one thread and on two, and integrates far fewer edges (4.5-15x fewer on
// the shipped terrains at 1 500 iterations, docs/performance.md). Not on every
// terrain and seed: where two candidates tie to the last bit on a descent, the
// distance bound, which the native build adds to Cost(u) in one fused
// multiply-add, can exceed the exact total by one ulp and stop the walk before
// the candidate that is one ulp cheaper (4 of 60 solves checked, ibid.).
TEST(EdgeBound, SavesExactEdgesAndChangesNoChoice) {
  const auto bumpy = bumpy_with_obstacles(CostType::MechanicalWork);
  const auto hill = load_scenario(std::string(CARRT_SCENARIO_DIR) + "/shared/p2-hill.json");
  for (const auto* s : {&bumpy, &hill}) {
    for (const PlannerKind kind : {PlannerKind::RrtStar, PlannerKind::CarrtW, PlannerKind::CarrtM,
                                   PlannerKind::Scerrt, PlannerKind::Tcerrt}) {
      SCOPED_TRACE(std::string(s->name) + " " + std::string(planner_name(kind)));
      const auto loose = counting_work_problem<false>(*s);
      const auto tight = counting_work_problem<true>(*s);
      const PlanResult a = Planner(loose, kind, iterations(1500)).solve();
      const PlanResult b = Planner(tight, kind, iterations(1500)).solve();
      ASSERT_TRUE(a.solved);
      EXPECT_EQ(a.path, b.path);
      EXPECT_EQ(a.cost, b.cost);
      EXPECT_EQ(a.stats.vertices_t, b.stats.vertices_t);
      EXPECT_EQ(a.stats.vertices_te, b.stats.vertices_te);
      EXPECT_LT(3 * tight.objective.edges->load(), loose.objective.edges->load());
      if (kind == PlannerKind::CarrtW) {
        PlannerSettings two = iterations(1500);
        two.threads = 2;
        const PlanResult c = Planner(tight, kind, two).solve();
        EXPECT_EQ(a.path, c.path);
        EXPECT_EQ(a.cost, c.cost);
      }
    }
  }
}

// CountingWork<true> hides the keyed edge_bound, so the planner bounds from the
// two states and looks up both heights every time; this one keeps it, so the
// planner reads each height once per pass (bound_key). The bits are the same,
// so are the trees; a key passed for the wrong end or a stale cached key would
// change them.
struct KeyedWork : CountingWork<true> {
  using MechanicalWorkObjective::edge_bound;
  std::shared_ptr<std::atomic<std::uint64_t>> lookups =
      std::make_shared<std::atomic<std::uint64_t>>(0);
  double bound_key(const Point2& p) const {
    lookups->fetch_add(1, std::memory_order_relaxed);
    return MechanicalWorkObjective::bound_key(p);
  }
};
struct TwoLookupWork : CountingWork<true> {
  std::shared_ptr<std::atomic<std::uint64_t>> lookups =
      std::make_shared<std::atomic<std::uint64_t>>(0);
  Cost edge_bound(const Point2& a, const Point2& b) const {
    lookups->fetch_add(2, std::memory_order_relaxed);
    return MechanicalWorkObjective::edge_bound(a, b);
  }
};

TEST(EdgeBound, HeightsReadOncePerPassChangeNothing) {
  const auto bumpy = bumpy_with_obstacles(CostType::MechanicalWork);
  const auto hill = load_scenario(std::string(CARRT_SCENARIO_DIR) + "/shared/p2-hill.json");
  for (const auto* s : {&bumpy, &hill}) {
    for (const PlannerKind kind : {PlannerKind::RrtStar, PlannerKind::CarrtW, PlannerKind::CarrtM,
                                   PlannerKind::Scerrt, PlannerKind::Tcerrt}) {
      for (const unsigned threads : {1U, 2U}) {
        SCOPED_TRACE(std::string(s->name) + " " + std::string(planner_name(kind)) + " threads " +
                     std::to_string(threads));
        PlannerSettings st = iterations(1500);
        st.threads = threads;
        const auto two = counting_problem<TwoLookupWork>(*s);
        const auto keyed = counting_problem<KeyedWork>(*s);
        const PlanResult a = Planner(two, kind, st).solve();
        const PlanResult b = Planner(keyed, kind, st).solve();
        ASSERT_TRUE(a.solved);
        EXPECT_EQ(a.path, b.path);
        EXPECT_EQ(a.cost, b.cost);
        EXPECT_EQ(a.stats.vertices_t, b.stats.vertices_t);
        EXPECT_EQ(a.stats.vertices_te, b.stats.vertices_te);
        EXPECT_EQ(two.objective.edges->load(), keyed.objective.edges->load());
        EXPECT_LT(3 * keyed.objective.lookups->load(), two.objective.lookups->load());
      }
    }
  }
}

TEST(FreeVolume, CountsObstaclesThatReachFarOutsideTheSpace) {
  // Found by plan_fuzz: a box reaching x = 2.2e9 overflowed the int column
  // number (undefined behaviour; on x86 the box then blocked nothing, so the
  // free volume, and with it the Near radius, came out as if it were absent).
  auto s = test::plane_scenario(ridge_map(), {-5, 0}, {5, 0}, 0.5);
  const double area = (s.hi[0] - s.lo[0]) * (s.hi[1] - s.lo[1]);
  auto with_box = [&](double x0, double x1) {
    PlaneScenario t = s;
    t.obstacles.boxes.push_back({{x0, -10.28}, {x1, -6.86}});
    return make_integral_problem(t).free_volume();
  };
  const double inside = with_box(-15, 15);  // the box across the whole space
  EXPECT_NEAR(inside, area - 30 * 3.42, 0.01 * area);
  EXPECT_EQ(with_box(-74.5, 2205673244.0), inside);
  EXPECT_EQ(with_box(-1e15, 1e15), inside);
  EXPECT_EQ(with_box(2205673244.0, 1e15), area);  // wholly to the right of the space
  EXPECT_EQ(with_box(-1e15, -2205673244.0), area);
}

class CeExtend : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(CeExtend, FindsAPathCheaperThanTheStraightLineOverARidge) {
  const auto s = ridge();
  const auto problem = make_integral_problem(s);
  for (std::uint64_t seed : {1, 2, 3}) {
    // Ten CE iterations for both: this checks that one CE_Extend converges around
    // the ridge. CARRT*(M)'s own three (kCeIterationsMotion) trade that depth for
    // earlier solutions, and do not always get around it.
    auto settings = iterations(1, seed);
    settings.ce_iterations = 10;
    Planner planner(problem, GetParam(), settings);
    const Point2 from{-5, 0}, to{5, 0};
    const auto ce = planner.ce_extend(from, to);
    ASSERT_TRUE(ce.ok);
    const double straight = problem.objective.motion_cost(from, to).value;
    // The exact cost of the returned path (as straight segments) beats the line.
    double path_cost = 0;
    for (std::size_t i = 1; i < ce.path.size(); ++i)
      path_cost += problem.objective.motion_cost(ce.path[i - 1], ce.path[i]).value;
    EXPECT_LT(path_cost, 0.7 * straight);
    EXPECT_LT(ce.cost, 0.7 * straight);
    ASSERT_EQ(ce.best_by_iteration.size(), 10u);
    for (std::size_t i = 1; i < ce.best_by_iteration.size(); ++i)
      EXPECT_LE(ce.best_by_iteration[i], ce.best_by_iteration[i - 1]);
    EXPECT_LT(std::hypot(ce.path.back()[0] - to[0], ce.path.back()[1] - to[1]), 1.0 + 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Primitives, CeExtend,
                         ::testing::Values(PlannerKind::CarrtW, PlannerKind::CarrtM),
                         [](const auto& param_info) {
                           return param_info.param == PlannerKind::CarrtW ? "waypoints" : "motions";
                         });

class Convergence : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(Convergence, WithinOnePercentOfTheStraightLineOnAConstantMap) {
  auto s =
      test::plane_scenario(test::grid_from(31, 31, -15, 15, [](double, double) { return 1.0; }),
                           {-10, -2}, {10, 3}, 0.5);
  const double optimum = (1.0 + s.epsilon) * (std::hypot(20.0, 5.0) - 0.5);
  const auto r = plan(s, GetParam(), iterations(4000, 5));
  ASSERT_TRUE(r.solved);
  EXPECT_GE(r.cost, optimum * (1 - 1e-9));
  EXPECT_LE(r.cost, optimum * 1.01);
}

INSTANTIATE_TEST_SUITE_P(Planners, Convergence,
                         ::testing::Values(PlannerKind::RrtStar, PlannerKind::CarrtW,
                                           PlannerKind::CarrtM, PlannerKind::Scerrt,
                                           PlannerKind::Tcerrt),
                         [](const auto& param_info) { return test::test_name(param_info.param); });

TEST(Determinism, SameSeedSameResultAcrossThreadCounts) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  auto settings = iterations(800, 9);
  const auto a = plan(s, PlannerKind::CarrtW, settings);
  settings.threads = 2;
  const auto b = plan(s, PlannerKind::CarrtW, settings);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.cost, b.cost);
  settings.seed = 10;
  const auto c = plan(s, PlannerKind::CarrtW, settings);
  EXPECT_NE(a.path, c.path);
}

// The deadline keeps back the time to free what a solve holds (held_bytes()
// times a per-byte rate), so the estimate must track the real heap: checked
// against glibc's count of the bytes in use, on one and two threads.
template <class Problem>
void expect_held_bytes_track_the_heap(const Problem& problem, PlannerKind kind, unsigned threads) {
  auto settings = iterations(12000, 4);
  settings.threads = threads;
  const auto in_use = [] {
    const struct mallinfo2 m = mallinfo2();
    return static_cast<double>(m.uordblks + m.hblkhd);
  };
  const double before = in_use();
  Planner<Problem> planner(problem, kind, settings);
  const PlanResult r = planner.solve();
  const double heap = in_use() - before;
  ASSERT_TRUE(r.solved);
  const auto held = static_cast<double>(planner.held_bytes());
  // Below the trees' own arrays: the allocator does not count (a sanitizer's).
  if (heap < static_cast<double>(planner.tree().bytes()))
    GTEST_SKIP() << "the allocator's statistics do not count this heap";
  // Short of the heap by the solve's fixed buffers (CE samples, scratch, result).
  EXPECT_GT(held, 0.65 * heap) << test::test_name(kind) << ", " << threads << " thread(s)";
  EXPECT_LT(held, 1.25 * heap) << test::test_name(kind) << ", " << threads << " thread(s)";
}

TEST(ReleaseReserve, HeldBytesTrackTheHeap) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator keeps no glibc statistics";
#endif
  const auto integral = make_integral_problem(bumpy_with_obstacles(CostType::Integral));
  const auto work = make_work_problem(bumpy_with_obstacles(CostType::MechanicalWork));
  for (const unsigned threads : {1u, 2u}) {
    expect_held_bytes_track_the_heap(integral, PlannerKind::RrtStar, threads);
    expect_held_bytes_track_the_heap(integral, PlannerKind::CarrtW, threads);
    expect_held_bytes_track_the_heap(work, PlannerKind::CarrtM, threads);
  }
}

class DeterminismCe : public ::testing::TestWithParam<PlannerKind> {};

// The CE samplers draw from the planner's stream only: the seed alone fixes the path.
TEST_P(DeterminismCe, SameSeedSameResultAcrossThreadCounts) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  auto settings = iterations(1500, 9);
  const auto a = plan(s, GetParam(), settings);
  settings.threads = 2;
  const auto b = plan(s, GetParam(), settings);
  ASSERT_TRUE(a.solved);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.stats.vertices_te, b.stats.vertices_te);
  settings.seed = 10;
  const auto c = plan(s, GetParam(), settings);
  EXPECT_NE(a.path, c.path);
}

INSTANTIATE_TEST_SUITE_P(Baselines, DeterminismCe,
                         ::testing::Values(PlannerKind::Scerrt, PlannerKind::Tcerrt),
                         [](const auto& param_info) { return test::test_name(param_info.param); });

TEST(Settings, InvalidValuesAreErrors) {
  const auto s = ridge();
  auto bad = iterations(10);
  bad.range = 0;
  EXPECT_THROW(plan(s, PlannerKind::RrtStar, bad), InputError);
  bad = iterations(10);
  bad.ce_elite = 0.5;  // > eta_a
  EXPECT_THROW(plan(s, PlannerKind::CarrtW, bad), InputError);
  bad = iterations(10);
  bad.time_limit_s = 0;
  EXPECT_THROW(plan(s, PlannerKind::Rrt, bad), InputError);
  bad = iterations(10);
  bad.threads = kMaxThreads + 1;  // oneTBB crashed tearing down an arena of 10^5 slots
  EXPECT_THROW(plan(s, PlannerKind::CarrtW, bad), InputError);
  EXPECT_THROW(WorkerThreads(100000), InputError);
  bad = iterations(10);
  bad.goal_shell = 1.5;
  EXPECT_THROW(plan(s, PlannerKind::RrtStar, bad), InputError);
  bad.goal_shell = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(plan(s, PlannerKind::RrtStar, bad), InputError);
  bad = iterations(10);
  bad.ce_primitives = 1001;
  EXPECT_THROW(plan(s, PlannerKind::CarrtW, bad), InputError);
  bad = iterations(10);
  bad.ce_samples = 1000001;
  EXPECT_THROW(plan(s, PlannerKind::CarrtW, bad), InputError);
  bad = iterations(10);
  bad.ce_samples = 2000;  // x m = 1000 x 2-D: a 32 MB buffer touched at once
  bad.ce_primitives = 1000;
  EXPECT_THROW(plan(s, PlannerKind::CarrtW, bad), InputError);
  EXPECT_NO_THROW(plan(s, PlannerKind::RrtStar, bad));  // no CE buffer
  bad = iterations(10);
  bad.range = 1e-8;  // Fragment: ~10^9 points along one CE path
  EXPECT_THROW(plan(s, PlannerKind::CarrtW, bad), InputError);
  EXPECT_NO_THROW(plan(s, PlannerKind::RrtStar, bad));
  EXPECT_THROW(parse_planner_kind("rrt-star"), InputError);
  EXPECT_EQ(parse_planner_kind("carrt-m"), PlannerKind::CarrtM);
  EXPECT_EQ(parse_planner_kind("scerrt"), PlannerKind::Scerrt);
  EXPECT_EQ(parse_planner_kind("tcerrt"), PlannerKind::Tcerrt);
  EXPECT_EQ(planner_name(PlannerKind::Scerrt), "scerrt");
  EXPECT_EQ(planner_name(PlannerKind::Tcerrt), "tcerrt");
}

TEST(Settings, CeIterationsZeroMeansEachPlannersOwn) {
  PlannerSettings st;
  EXPECT_EQ(st.ce_iterations, 0u);
  EXPECT_EQ(ce_iterations_for(st, PlannerKind::CarrtW), kCeIterationsWaypoints);
  EXPECT_EQ(ce_iterations_for(st, PlannerKind::CarrtM), kCeIterationsMotion);
  st.ce_iterations = 7;
  EXPECT_EQ(ce_iterations_for(st, PlannerKind::CarrtW), 7u);
  EXPECT_EQ(ce_iterations_for(st, PlannerKind::CarrtM), 7u);
  // The default reaches the solves: carrt-m with 0 is carrt-m with 3, not with 10,
  // and carrt-w with 0 is carrt-w with 10. The trees tell them apart (the best
  // paths of two settings may coincide).
  const auto s = ridge();
  const auto solve = [&](PlannerKind kind, unsigned n) {
    auto solve_settings = iterations(300, 2);
    solve_settings.ce_iterations = n;
    solve_settings.record_tree = true;
    return plan(s, kind, solve_settings);
  };
  for (const auto kind : {PlannerKind::CarrtM, PlannerKind::CarrtW}) {
    SCOPED_TRACE(std::string(planner_name(kind)));
    const auto own = solve(kind, 0);
    ASSERT_TRUE(own.solved);
    const unsigned n = ce_iterations_for(PlannerSettings{}, kind);
    const auto same = solve(kind, n), other = solve(kind, n == 3 ? 10 : 3);
    EXPECT_EQ(own.cost, same.cost);
    EXPECT_EQ(own.path, same.path);
    EXPECT_EQ(own.tree.positions, same.tree.positions);
    EXPECT_NE(own.tree.positions, other.tree.positions);
  }
}

// Goal-biased samples land on the goal region's boundary by default (goal_shell
// 0), anywhere in it with goal_shell 1: the goal vertices of a solve with a
// strong bias lie on the boundary, yet count as in the goal, and the best path
// ends there.
TEST(GoalShell, BoundarySamplesStayInTheGoal) {
  const auto s = ridge();
  const auto share_on_boundary = [&](double shell, PlanResult& r) {
    auto st = iterations(2000, 4);
    st.goal_bias = 0.5;
    st.goal_shell = shell;
    st.record_tree = true;
    r = plan(s, PlannerKind::RrtStar, st);
    std::size_t in_goal = 0, on_boundary = 0;
    for (std::size_t i = 0; i + 1 < r.tree.positions.size(); i += 2) {
      const double d = std::hypot(r.tree.positions[i] - 5.0, r.tree.positions[i + 1]);
      if (d > 0.5) continue;
      ++in_goal;
      if (d > 0.5 * (1 - 1e-6)) ++on_boundary;
    }
    EXPECT_GT(in_goal, 500u);
    return static_cast<double>(on_boundary) / static_cast<double>(in_goal);
  };
  PlanResult boundary, disc;
  EXPECT_GT(share_on_boundary(0.0, boundary), 0.9);
  EXPECT_LT(share_on_boundary(1.0, disc), 0.05);
  ASSERT_TRUE(boundary.solved);
  ASSERT_TRUE(disc.solved);
  // The boundary's path ends on the boundary and is checked like any other.
  const auto& end = boundary.path.back();
  EXPECT_NEAR(std::hypot(end[0] - 5.0, end[1]), 0.5, 1e-6);
  const auto check = check_path(s, boundary.path);
  EXPECT_TRUE(check.valid);
  EXPECT_NEAR(check.cost, boundary.cost, 1e-9 * boundary.cost);
}

TEST(Settings, RewireFactorZeroMeansThePlannersDefaultForTheSpace) {
  PlannerSettings st;
  EXPECT_EQ(st.rewire_factor, 0.0);
  for (const auto kind : {PlannerKind::RrtStar, PlannerKind::CarrtW, PlannerKind::CarrtM}) {
    EXPECT_EQ(rewire_factor_for(st, kind, 2), kRewireFactorSpread);
    EXPECT_EQ(rewire_factor_for(st, kind, 5), kRewireFactorSpread);
    EXPECT_EQ(rewire_factor_for(st, kind, 10), kRewireFactorSpread);
    EXPECT_EQ(rewire_factor_for(st, kind, 11), kRewireFactorOther);  // not measured there
  }
  for (const auto kind : {PlannerKind::Rrt, PlannerKind::Scerrt, PlannerKind::Tcerrt}) {
    EXPECT_EQ(rewire_factor_for(st, kind, 2), kRewireFactorOther);
    EXPECT_EQ(rewire_factor_for(st, kind, 5), kRewireFactorOther);
  }
  st.rewire_factor = 1.3;
  EXPECT_EQ(rewire_factor_for(st, PlannerKind::CarrtW, 2), 1.3);
  EXPECT_EQ(rewire_factor_for(st, PlannerKind::Scerrt, 10), 1.3);
  st.rewire_factor = -1;
  EXPECT_THROW(st.validate(), InputError);
  // The default reaches the solves: 0 is 1.5, not 1.1, for the planners whose
  // samples are spread, and 1.1, not 1.5, for SCERRT*.
  const auto s = bumpy_with_obstacles(CostType::Integral);
  const auto solve = [&](PlannerKind kind, double factor) {
    auto solve_settings = iterations(600, 2);
    solve_settings.rewire_factor = factor;
    return plan(s, kind, solve_settings);
  };
  for (const auto kind : {PlannerKind::RrtStar, PlannerKind::CarrtW, PlannerKind::Scerrt}) {
    SCOPED_TRACE(std::string(planner_name(kind)));
    const auto own = solve(kind, 0);
    ASSERT_TRUE(own.solved);
    const double factor = rewire_factor_for(PlannerSettings{}, kind, 2);
    const auto same = solve(kind, factor),
               other = solve(
                   kind, factor == kRewireFactorSpread ? kRewireFactorOther : kRewireFactorSpread);
    EXPECT_EQ(own.cost, same.cost);
    EXPECT_EQ(own.path, same.path);
    EXPECT_EQ(own.stats.vertices_te, same.stats.vertices_te);
    EXPECT_NE(own.path, other.path);
  }
}

// eta > rho is CARRT*'s rule (it alone reads eta): a range above the default eta
// is valid for the other four planners, and validate() without a kind, which
// holds for every planner at once, refuses it.
TEST(Settings, EtaAboveRangeBindsOnlyCarrt) {
  PlannerSettings st;
  st.range = 8;
  for (const auto kind :
       {PlannerKind::Rrt, PlannerKind::RrtStar, PlannerKind::Scerrt, PlannerKind::Tcerrt})
    EXPECT_NO_THROW(st.validate(kind)) << planner_name(kind);
  for (const auto kind : {PlannerKind::CarrtW, PlannerKind::CarrtM})
    EXPECT_THROW(st.validate(kind), InputError) << planner_name(kind);
  EXPECT_THROW(st.validate(), InputError);
  const auto r = plan(bumpy_with_obstacles(CostType::Integral), PlannerKind::RrtStar, [&] {
    auto s = iterations(300, 1);
    s.range = 8;
    return s;
  }());
  ASSERT_TRUE(r.solved);
  st.ce_threshold = 9;
  EXPECT_NO_THROW(st.validate());
  st.ce_threshold = std::numeric_limits<double>::infinity();
  EXPECT_THROW(st.validate(PlannerKind::RrtStar), InputError);
}

// The cap bounds every edge Near can create, so no edge of either tree is
// longer than max(range, cap) (steering makes edges up to range); without it
// the early radius (several metres here) makes longer ones. A cap above every
// radius changes nothing, and two workers still build one worker's trees.
TEST(Settings, MaxNearRadiusCapsEveryEdgeOfBothTrees) {
  PlannerSettings st;
  EXPECT_EQ(st.max_near_radius, 0.0);
  for (const double bad :
       {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    st.max_near_radius = bad;
    EXPECT_THROW(st.validate(), InputError) << bad;
  }
  const auto s = bumpy_with_obstacles(CostType::Integral);
  const auto problem = make_integral_problem(s);
  const auto longest_edge = [](const auto& tree) {
    double longest = 0;
    for (std::uint32_t v = 1; v < tree.size(); ++v) {
      const auto& a = tree.pos[v];
      const auto& b = tree.pos[tree.parent[v]];
      longest = std::max(longest, std::hypot(a[0] - b[0], a[1] - b[1]));
    }
    return longest;
  };
  for (const auto kind : {PlannerKind::RrtStar, PlannerKind::CarrtW}) {
    SCOPED_TRACE(std::string(planner_name(kind)));
    auto settings = iterations(1500);
    Planner uncapped(problem, kind, settings);
    const auto r0 = uncapped.solve();
    ASSERT_TRUE(r0.solved);
    EXPECT_GT(longest_edge(uncapped.tree()), 2 * settings.range);
    settings.max_near_radius = 1e6;
    const auto huge = plan(s, kind, settings);
    EXPECT_EQ(huge.path, r0.path);
    EXPECT_EQ(huge.cost, r0.cost);
    settings.max_near_radius = settings.range;
    Planner capped(problem, kind, settings);
    const auto r1 = capped.solve();
    ASSERT_TRUE(r1.solved);
    EXPECT_LE(longest_edge(capped.tree()), settings.range * (1 + 1e-12));
    test::expect_tree_invariants(problem, capped.tree());
    const PathCheck c = check_path(s, r1.path);
    EXPECT_TRUE(c.valid) << c.problem;
    EXPECT_NEAR(c.cost, r1.cost, 1e-9 * r1.cost);
    settings.threads = 2;
    const auto two = plan(s, kind, settings);
    EXPECT_EQ(two.path, r1.path);
    EXPECT_EQ(two.cost, r1.cost);
  }
}

// A result file says how to reproduce it: its "settings" are the ones that
// ran (0s resolved), and read back into fresh settings they give the same solve.
TEST(Solve, ResultNamesTheSettingsThatRanAndReproducesFromThem) {
  const auto fields = setting_fields();
  for (std::size_t i = 0; i < fields.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) EXPECT_STRNE(fields[i].name, fields[k].name);
    PlannerSettings st;
    fields[i].set(st, 7);
    EXPECT_EQ(fields[i].get(st), 7.0) << fields[i].name;
  }
  const auto s = bumpy_with_obstacles(CostType::Integral);
  for (const auto kind : {PlannerKind::CarrtW, PlannerKind::Scerrt}) {
    SCOPED_TRACE(std::string(planner_name(kind)));
    auto asked = iterations(800, 3);
    asked.range = 1.25;
    asked.ce_samples = 60;
    const PlanResult r = plan(s, kind, asked);
    ASSERT_TRUE(r.solved);
    EXPECT_EQ(r.settings.rewire_factor, rewire_factor_for(asked, kind, 2));
    EXPECT_EQ(r.settings.ce_iterations, ce_iterations_for(asked, kind));
    EXPECT_NE(r.settings.rewire_factor, 0.0);
    const auto j = result_to_json(r, "bumpy", kind, asked);
    ASSERT_TRUE(j.contains("settings"));
    const auto& ran = j["settings"];
    EXPECT_EQ(ran["range"].get<double>(), 1.25);
    EXPECT_EQ(ran["ce_samples"].get<unsigned>(), 60u);
    EXPECT_EQ(ran["rewire_factor"].get<double>(), r.settings.rewire_factor);
    EXPECT_EQ(ran["threads"].get<unsigned>(), 1u);
    PlannerSettings again = iterations(800, 3);
    for (const auto& f : fields) {
      ASSERT_TRUE(ran.contains(f.name)) << f.name;
      f.set(again, ran[f.name].get<double>());
    }
    const PlanResult r2 = plan(s, kind, again);
    EXPECT_EQ(r2.path, r.path);
    EXPECT_EQ(r2.cost, r.cost);
  }
}

// The result file's optional parts, as `carrt plan` writes them: the polish's
// fields, the vertex cap's rewire-only iterations, the profile snapshots and the
// dumped trees all say what the solve did, and survive a round trip through text.
TEST(Solve, ResultJsonHoldsThePolishTheCapTheSnapshotsAndTheTrees) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  auto st = iterations(1500, 1);
  st.polish = 0.2;
  st.polish_rounds = 5;
  st.max_vertices = 600;
  st.record_tree = true;
  st.profile_every = kProfilingCompiledIn ? 500 : 0;
  const PlanResult r = plan(s, PlannerKind::CarrtW, st);
  ASSERT_TRUE(r.solved);
  const auto j = nlohmann::json::parse(result_to_json(r, "bumpy", PlannerKind::CarrtW, st).dump());
  const auto& stats = j["stats"];
  EXPECT_EQ(stats["vertices_Te"].get<std::uint64_t>(), 600u);
  ASSERT_TRUE(stats.contains("rewire_only_iterations"));
  EXPECT_GT(stats["rewire_only_iterations"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(stats["rewire_only_iterations"].get<std::uint64_t>(), r.stats.rewire_only_iterations);
  ASSERT_TRUE(stats.contains("polish_s"));
  EXPECT_GE(stats["polish_s"].get<double>(), 0.0);
  EXPECT_GE(stats["unpolished_cost"].get<double>(), j["cost"].get<double>());
  const PathCheck c = check_path(s, j["path"].get<std::vector<std::vector<double>>>());
  ASSERT_TRUE(c.valid) << c.problem;
  EXPECT_NEAR(c.cost, j["cost"].get<double>(), 1e-9 * c.cost);
  if (kProfilingCompiledIn) {
    ASSERT_EQ(j["profile_samples"].size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(j["profile_samples"][k]["iterations"].get<std::uint64_t>(), 500 * (k + 1));
      EXPECT_TRUE(j["profile_samples"][k]["phases"].contains("edge_cost"));
    }
  }
  const auto t = nlohmann::json::parse(tree_to_json(r.tree).dump());
  EXPECT_EQ(t["dim"].get<int>(), 2);
  const auto n = t["vertices"].size();
  ASSERT_EQ(n, r.stats.vertices_te);
  ASSERT_EQ(t["parent"].size(), n);
  ASSERT_EQ(t["in_T"].size(), n);
  EXPECT_EQ(t["vertices"][0].get<std::vector<double>>(),
            (std::vector<double>{s.start[0], s.start[1]}));
  EXPECT_EQ(t["parent"][0].get<long long>(), -1);
  std::uint64_t in_t = 0;
  for (std::size_t v = 1; v < n; ++v) {
    const auto u = t["parent"][v].get<long long>();
    EXPECT_GE(u, 0);
    EXPECT_LT(u, static_cast<long long>(n));
    // T is a subtree of T_e: a vertex of T hangs below a vertex of T.
    if (t["in_T"][v].get<int>() == 1) {
      EXPECT_EQ(t["in_T"][static_cast<std::size_t>(u)], 1);
    }
  }
  for (const auto& f : t["in_T"]) in_t += f.get<int>() == 1;
  EXPECT_EQ(in_t, r.stats.vertices_t);
}

TEST(Solve, CheckpointsRecordTheStateAtEachRequestedTime) {
  const auto s = bumpy_with_obstacles(CostType::Integral);
  auto settings = iterations(1500, 4);
  settings.checkpoints_s = {1e-9, 1e6, 2e6};  // one after the first iteration, two past the end
  const auto r = plan(s, PlannerKind::CarrtW, settings);
  ASSERT_TRUE(r.solved);
  ASSERT_EQ(r.checkpoints.size(), 3u);
  EXPECT_GE(r.checkpoints[0].iterations, 1u);
  EXPECT_LT(r.checkpoints[0].iterations, 1500u);
  for (const auto& c : {r.checkpoints[1], r.checkpoints[2]}) {  // not reached: the final state
    EXPECT_EQ(c.iterations, r.stats.iterations);
    EXPECT_EQ(c.vertices_te, r.stats.vertices_te);
    EXPECT_EQ(c.vertices_t, r.stats.vertices_t);
    EXPECT_EQ(c.long_extensions, r.stats.long_extensions);
    EXPECT_TRUE(c.solved);
    EXPECT_EQ(c.cost, r.cost);
    EXPECT_LT(c.t, c.at);
  }
  if (r.checkpoints[0]
          .solved) {  // then its cost is one of the trace's, at or before that iteration
    bool found = false;
    for (const auto& e : r.trace)
      found |= e.cost == r.checkpoints[0].cost && e.iterations <= r.checkpoints[0].iterations;
    EXPECT_TRUE(found);
  }
  settings.checkpoints_s = {2.0, 1.0};
  EXPECT_THROW(plan(s, PlannerKind::CarrtW, settings), InputError);
}

// check_path is the embedder's independent verdict on a path: each way a path can
// be wrong is named, and a valid one costs the sum of its exact edges.
TEST(CheckPath, NamesWhatIsWrongWithAPlanePath) {
  for (const CostType type : {CostType::Integral, CostType::MechanicalWork}) {
    SCOPED_TRACE(type == CostType::Integral ? "integral" : "work");
    const PlaneScenario s = bumpy_with_obstacles(type);
    // Below the two boxes and the disc, then up the east side into the goal disc.
    const std::vector<std::vector<double>> ok{{-11, -9}, {-5, -9}, {12, -9}, {12, 9.5}, {11, 10}};
    const PathCheck good = check_path(s, ok);
    ASSERT_TRUE(good.valid) << good.problem;
    EXPECT_NEAR(good.cost, test::ref_path_cost(s, ok), 1e-3 * good.cost);
    auto problem = [&](std::vector<std::vector<double>> path) {
      const PathCheck c = check_path(s, path);
      EXPECT_FALSE(c.valid);
      return c.problem;
    };
    EXPECT_EQ(problem({}), "empty path");
    auto three_d = ok;
    three_d[2].push_back(0.0);
    EXPECT_EQ(problem(three_d), "point 2 is not 2-D");
    auto moved = ok;
    moved[0][0] += 1e-6;
    EXPECT_EQ(problem(moved), "path does not start at the start");
    auto short_of = ok;
    short_of.pop_back();
    EXPECT_EQ(problem(short_of), "path does not end inside the goal region");
    // Straight through the first box, and out of the bounds and back.
    EXPECT_EQ(problem({{-11, -9}, {0, 0}, {11, 10}}),
              "segment 0 leaves the bounds or hits an obstacle");
    EXPECT_EQ(problem({{-11, -9}, {-5, -9}, {12, -9}, {16, 0}, {11, 10}}),
              "segment 2 leaves the bounds or hits an obstacle");
    // The same through carrt::Scenario.
    EXPECT_EQ(check_path(Scenario{s}, moved).problem, "path does not start at the start");
    EXPECT_EQ(check_path(Scenario{s}, ok).cost, good.cost);
  }
}

TEST(Solve, UnreachableGoalIsUnsolvedNotAnError) {
  auto s = ridge();
  s.obstacles.boxes.push_back({{3, -2}, {7, -1.5}});
  s.obstacles.boxes.push_back({{3, 1.5}, {7, 2}});
  s.obstacles.boxes.push_back({{3, -2}, {3.5, 2}});
  s.obstacles.boxes.push_back({{6.5, -2}, {7, 2}});
  const auto r = plan(s, PlannerKind::CarrtW, iterations(500));
  EXPECT_FALSE(r.solved);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.stats.iterations, 500u);
}

}  // namespace
}  // namespace carrt
