// Point-index variants over a node arena: "static" (one nanoflann tree built
// once), "dynamic" (nanoflann's dynamic adaptor), "rebuild" (one static tree
// rebuilt at geometric sizes plus a brute-force tail), "forest" (static trees
// at doubling sizes plus a bounded brute-force tail) and "brute" (linear scan).
// (a) BM_Radius / BM_Nearest: query throughput at a fixed size, with the
// planner's Near radius for that size. (b) BM_PlannerRun: a whole planner run
// (insert, then one nearest and one shrinking-radius query per point) against
// the static tree built once over all n points answering the same queries
// (its radius shrunk to the same expected neighbour count; see RunFixture).
// Compare ratios within one run of this binary only (CPU time; shared box).
//
// One run (--benchmark_min_time=0.2, 2 cores shared with other jobs), CPU time
// of BM_PlannerRun at n = 1e5 relative to static:
//            d = 2   d = 5   d = 10
//   dynamic  1.70    1.50    0.89
//   rebuild  2.40    1.61    0.68
//   forest   1.31    1.26    0.84
// so KdIndex is ForestIndex; BM_Radius at n = 1e5, d = 2 ran 27x faster than
// brute force for forest (38x static, 26x dynamic). In d = 10 the incremental
// variants beat "static" because their trees are smaller early in the run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "carrt/kernels/rng.hpp"
#include "carrt/spatial/kd_index.hpp"

namespace {

namespace sp = carrt::spatial;

/// Never rebuilds on insert: fill, then flush() once, is a plain static tree
/// with the same arena indirection as the incremental variants.
template <int D>
using StaticIndex = sp::RebuildIndex<D, std::numeric_limits<std::size_t>::max()>;

template <int D>
using Points = std::vector<std::array<double, D>>;

template <int D>
Points<D> uniform_points(std::size_t n, std::uint64_t seed) {
  carrt::kernels::Rng rng(seed, D);
  Points<D> pts(n);
  for (auto& p : pts)
    for (auto& x : p) x = rng.uniform();
  return pts;
}

/// Planner::near_radius for the unit cube (free volume 1) with rewire_factor 1.1,
/// so the neighbour counts are of the planner's order (a few dozen; 2.25x that
/// with the planar default 1.5). Kept at 1.1, the default before 1.5, so the
/// figures compare over time.
template <int D>
double near_radius(std::size_t tree_size) {
  constexpr double d = D;
  const double zeta = std::pow(std::numbers::pi, d / 2) / std::tgamma(d / 2 + 1);
  const double gamma = 1.1 * std::pow(2 * (1 + 1 / d), 1 / d) * std::pow(1 / zeta, 1 / d);
  const double m = static_cast<double>(tree_size) + 1.0;
  return gamma * std::pow(std::log(m) / m, 1 / d);
}

std::string bench_name(const char* what, int d, std::size_t n, const char* variant) {
  return std::string(what) + "/d:" + std::to_string(d) + "/n:" + std::to_string(n) + "/" + variant;
}

template <class Index, int D>
std::unique_ptr<Index> filled_index(const Points<D>& pts) {
  auto index = std::make_unique<Index>(pts);
  for (std::size_t i = 0; i < pts.size(); ++i) index->insert(static_cast<std::uint32_t>(i));
  if constexpr (std::is_same_v<Index, StaticIndex<D>>) index->flush();
  return index;
}

// ---- (a) query throughput ----------------------------------------------------

constexpr std::size_t kQueries = 1024;  // cycled, so the loop touches no allocation

template <class Index, int D>
void query_benchmark(benchmark::State& state, const Index& index, const Points<D>& queries,
                     bool radius) {
  const double r = near_radius<D>(index.size());
  std::vector<std::uint32_t> out;
  std::size_t qi = 0, found = 0;
  for (auto _ : state) {
    const double* q = queries[qi].data();
    qi = (qi + 1) % kQueries;
    if (radius) {
      index.radius(q, r, out);
      found += out.size();
      benchmark::DoNotOptimize(out.data());
    } else {
      benchmark::DoNotOptimize(index.nearest(q));
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  if (radius)
    state.counters["neighbours"] =
        static_cast<double>(found) / static_cast<double>(state.iterations());
}

template <class Index, int D>
void register_queries(const char* variant, const std::shared_ptr<const Points<D>>& pts,
                      const std::shared_ptr<const Points<D>>& queries) {
  // Built on the first run and kept: Google Benchmark calls the function once per
  // trial iteration count, and rebuilding a 1e5-point index each time would dominate.
  auto slot = std::make_shared<std::unique_ptr<Index>>();
  auto index = [slot, pts]() -> const Index& {
    if (!*slot) *slot = filled_index<Index, D>(*pts);
    return **slot;
  };
  const std::size_t n = pts->size();
  for (const bool radius : {true, false})
    benchmark::RegisterBenchmark(
        bench_name(radius ? "BM_Radius" : "BM_Nearest", D, n, variant).c_str(),
        [index, queries, radius](benchmark::State& state) {
          query_benchmark<Index, D>(state, index(), *queries, radius);
        });
}

template <int D>
void register_query_benchmarks() {
  const auto queries = std::make_shared<const Points<D>>(uniform_points<D>(kQueries, 7));
  for (const std::size_t n : {std::size_t{1000}, std::size_t{10000}, std::size_t{100000}}) {
    const auto pts = std::make_shared<const Points<D>>(uniform_points<D>(n, 1));
    register_queries<StaticIndex<D>, D>("static", pts, queries);
    register_queries<sp::DynamicIndex<D>, D>("dynamic", pts, queries);
    register_queries<sp::RebuildIndex<D>, D>("rebuild", pts, queries);
    register_queries<sp::ForestIndex<D>, D>("forest", pts, queries);
    register_queries<sp::BruteForceIndex<D>, D>("brute", pts, queries);
  }
}

// ---- (b) a planner run ---------------------------------------------------------

template <int D>
struct RunFixture {
  std::size_t steps = 0;      // n, or fewer in a smoke run
  Points<D> points;           // inserted in order, like the planner's new vertices
  Points<D> samples;          // one query point per step, like x_rand
  std::vector<double> radii;  // near_radius after each insert, precomputed so it costs nobody
  // The static tree holds all n points from the start, so its ball is shrunk
  // by ((i + 1) / n)^(1/d) to hold as many points on average as the
  // incremental index's ball at step i; with the same radius it would return
  // up to half the arena early on and be no lower bound at all.
  std::vector<double> static_radii;
};

/// One iteration = a whole run over n points. The static variant builds its
/// tree over all n points up front and then answers the same n query pairs.
template <class Index, int D>
void planner_run(benchmark::State& state, const RunFixture<D>& fx) {
  constexpr bool kStatic = std::is_same_v<Index, StaticIndex<D>>;
  const std::size_t n = fx.steps;
  std::vector<std::uint32_t> out;
  std::uint64_t sink = 0;
  double tail_sum = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    std::unique_ptr<Index> index;
    if constexpr (kStatic)
      index = filled_index<Index, D>(fx.points);
    else
      index = std::make_unique<Index>(fx.points);
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (!kStatic) index->insert(static_cast<std::uint32_t>(i));
      sink += index->nearest(fx.samples[i].data());
      index->radius(fx.samples[i].data(), kStatic ? fx.static_radii[i] : fx.radii[i], out);
      sink += out.size();
      found += out.size();
      if constexpr (requires { index->built_size(); })
        tail_sum += static_cast<double>(index->size() - index->built_size());
    }
    benchmark::DoNotOptimize(sink);
  }
  const auto steps = static_cast<double>(state.iterations()) * static_cast<double>(n);
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
  state.counters["neighbours"] = static_cast<double>(found) / steps;
  if constexpr (!kStatic && requires(const Index& x) { x.built_size(); })
    state.counters["mean_tail"] = tail_sum / steps;
  if (n < fx.points.size()) state.SetLabel("smoke: first " + std::to_string(n) + " steps only");
}

template <class Index, int D>
void register_run(const char* variant, const std::shared_ptr<const RunFixture<D>>& fx) {
  benchmark::RegisterBenchmark(bench_name("BM_PlannerRun", D, fx->points.size(), variant).c_str(),
                               [fx](benchmark::State& state) { planner_run<Index, D>(state, *fx); })
      ->Unit(benchmark::kMillisecond);
}

template <int D>
void register_run_benchmarks(std::size_t step_limit) {
  for (const std::size_t n : {std::size_t{10000}, std::size_t{100000}}) {
    auto fx = std::make_shared<RunFixture<D>>();
    fx->steps = std::min(n, step_limit);
    fx->points = uniform_points<D>(n, 2);
    fx->samples = uniform_points<D>(n, 3);
    for (std::size_t i = 0; i < n; ++i) {
      fx->radii.push_back(near_radius<D>(i + 1));
      const double fraction = static_cast<double>(i + 1) / static_cast<double>(n);
      fx->static_radii.push_back(fx->radii.back() * std::pow(fraction, 1.0 / D));
    }
    const std::shared_ptr<const RunFixture<D>> shared = fx;
    register_run<StaticIndex<D>, D>("static", shared);
    register_run<sp::DynamicIndex<D>, D>("dynamic", shared);
    register_run<sp::RebuildIndex<D>, D>("rebuild", shared);
    register_run<sp::ForestIndex<D>, D>("forest", shared);
    // The tail policies around the defaults, kept to show the trade-off:
    // RebuildIndex<D, MinTail, TailDivisor> and ForestIndex<D, Tail>.
    register_run<sp::RebuildIndex<D, 64, 4>, D>("rebuild_64_4", shared);
    register_run<sp::RebuildIndex<D, 64, 64>, D>("rebuild_64_64", shared);
    register_run<sp::ForestIndex<D, 64>, D>("forest_64", shared);
    register_run<sp::ForestIndex<D, 1024>, D>("forest_1024", shared);
  }
}

/// A whole run at n = 1e5, d = 10 takes seconds per variant, so a smoke run
/// (a --benchmark_min_time under 10 ms, as CTest passes) cuts every planner
/// run short; the label says so. Read before benchmark::Initialize eats the flag.
std::size_t run_step_limit(int argc, char** argv) {
  constexpr std::string_view kFlag = "--benchmark_min_time=";
  std::size_t limit = std::numeric_limits<std::size_t>::max();
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.starts_with(kFlag) && std::strtod(argv[i] + kFlag.size(), nullptr) < 0.01) limit = 2000;
  }
  return limit;
}

}  // namespace

// (c) BM_NearOrder_*: putting a Near result of n points (random distances and
// ids, an eighth of them tied) into the canonical (distance, id) order, with
// std::sort and closer, with insertion sort (emit_sorted's path up to 160
// points until 2026-12-24) and with emit_sorted itself: insertion up to
// detail::kInsertionSortMax points, then ranks, which fall back to insertion
// when two distances tie. BM_NearOrderUntied_*: the same without ties, as
// Near sets of random samples are. One run on 2026-12-24, untied, insertion /
// emit_sorted: 16 points 50 / 54 ns, 43 points 342 / 212 ns (1.6x), 83 points
// 1 441 / 474 ns (3.0x), 160 points 4 098 / 1 231 ns (3.3x); tied, emit_sorted
// pays the rank pass before falling back: 83 points 1 368 / 1 648 ns.
// Beyond 256 points (the goal region's Near sets, filled by goal-biased
// samples) emit_sorted sorts by buckets: untied, std::sort / emit_sorted, 512
// points 26 906 / 7 733 ns (3.5x), 1 024 points 58 851 / 14 831 ns (4.0x);
// BM_NearOrderUntied_Buckets shows buckets alone, slower than ranks below 256.
// Earlier (2026-12-17), std::sort / insertion: 43 points 747-815 / 424-468 ns.
std::vector<std::vector<carrt::spatial::detail::Match>> near_sets(std::size_t n, bool tied) {
  carrt::kernels::Rng rng(11);
  std::vector<std::vector<carrt::spatial::detail::Match>> sets(256);
  for (auto& m : sets)
    for (std::size_t i = 0; i < n; ++i)
      m.emplace_back(static_cast<std::size_t>(rng.uniform(0, 1e5)),
                     tied && rng.uniform(0, 1) < 0.125 ? 0.5 : rng.uniform(0, 1));
  return sets;
}

using carrt::spatial::detail::Match;

void near_order(benchmark::State& state,
                void (*sort)(std::vector<Match>&, std::vector<std::uint32_t>&), bool tied) {
  const auto sets = near_sets(static_cast<std::size_t>(state.range(0)), tied);
  std::vector<Match> m;
  std::vector<std::uint32_t> out;
  std::size_t k = 0;
  for (auto _ : state) {
    m = sets[k++ % sets.size()];
    sort(m, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// Each orders m and writes the ids to out, as emit_sorted does.
void ids_of(const std::vector<Match>& m, std::vector<std::uint32_t>& out) {
  out.clear();
  for (const auto& x : m) out.push_back(static_cast<std::uint32_t>(x.first));
}
void by_std_sort(std::vector<Match>& m, std::vector<std::uint32_t>& out) {
  std::sort(m.begin(), m.end(), carrt::spatial::detail::closer);
  ids_of(m, out);
}
void by_insertion(std::vector<Match>& m, std::vector<std::uint32_t>& out) {
  carrt::spatial::detail::insertion_sort(m);
  ids_of(m, out);
}
void by_buckets(std::vector<Match>& m, std::vector<std::uint32_t>& out) {
  carrt::spatial::detail::bucket_sort(m, out);
  ids_of(m, out);
}
void by_emit_sorted(std::vector<Match>& m, std::vector<std::uint32_t>& out) {
  carrt::spatial::detail::emit_sorted(m, out);
}

void BM_NearOrder_StdSort(benchmark::State& s) { near_order(s, by_std_sort, true); }
void BM_NearOrder_EmitSorted(benchmark::State& s) { near_order(s, by_emit_sorted, true); }
void BM_NearOrder_Insertion(benchmark::State& s) { near_order(s, by_insertion, true); }
void BM_NearOrderUntied_StdSort(benchmark::State& s) { near_order(s, by_std_sort, false); }
void BM_NearOrderUntied_EmitSorted(benchmark::State& s) { near_order(s, by_emit_sorted, false); }
void BM_NearOrderUntied_Insertion(benchmark::State& s) { near_order(s, by_insertion, false); }
void BM_NearOrderUntied_Buckets(benchmark::State& s) { near_order(s, by_buckets, false); }

// Sizes: a handful (insertion's range), a 2-D Near set's few dozen (ranks),
// the goal region's hundreds (buckets).
void small_and_large(benchmark::internal::Benchmark* b) {
  for (const int n : {10, 43, 64, 83, 160, 256, 512, 1024}) b->Arg(n);
}
void up_to_ranks(benchmark::internal::Benchmark* b) {
  for (const int n : {10, 16, 24, 43, 64, 83, 160, 256}) b->Arg(n);
}
BENCHMARK(BM_NearOrder_StdSort)->Apply(small_and_large);
BENCHMARK(BM_NearOrder_EmitSorted)->Apply(small_and_large);
BENCHMARK(BM_NearOrder_Insertion)->Apply(up_to_ranks);
BENCHMARK(BM_NearOrderUntied_StdSort)->Arg(83)->Arg(256)->Arg(512)->Arg(1024);
BENCHMARK(BM_NearOrderUntied_EmitSorted)->Apply(up_to_ranks)->Arg(512)->Arg(1024);
BENCHMARK(BM_NearOrderUntied_Insertion)->Apply(up_to_ranks);
BENCHMARK(BM_NearOrderUntied_Buckets)->Arg(43)->Arg(83)->Arg(160)->Arg(256)->Arg(512)->Arg(1024);

int main(int argc, char** argv) {
  const std::size_t step_limit = run_step_limit(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_query_benchmarks<2>();
  register_query_benchmarks<5>();
  register_query_benchmarks<10>();
  register_run_benchmarks<2>(step_limit);
  register_run_benchmarks<5>(step_limit);
  register_run_benchmarks<10>(step_limit);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
