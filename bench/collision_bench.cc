// Planar collision queries with many obstacles: Obstacles2's linear scan against
// ObstacleIndex2's grid broad phase, on the same random scene of boxes and discs
// in a 30 m square and the same segments (length 1 m, a typical RRT* step here,
// and 30 m, across the scene). Args: obstacles, segment length. Compare the two
// within one run (items/s = segment queries per second).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "carrt/kernels/rng.hpp"
#include "carrt/spatial/collision2d.hpp"

namespace {

using carrt::spatial::ObstacleIndex2;
using carrt::spatial::Obstacles2;

Obstacles2 scene(std::size_t n) {
  carrt::kernels::Rng rng(1);
  Obstacles2 o;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = rng.uniform(-15, 15), y = rng.uniform(-15, 15), r = rng.uniform(0.02, 0.08);
    if (k % 2 == 0)
      o.boxes.push_back({{x - r, y - r}, {x + r, y + r}});
    else
      o.circles.push_back({{x, y}, r});
  }
  return o;
}

std::vector<double> segments(double length) {
  carrt::kernels::Rng rng(2);
  std::vector<double> s;
  for (int k = 0; k < 4096; ++k) {
    const double x = rng.uniform(-15, 15), y = rng.uniform(-15, 15), a = rng.uniform(0, 6.283);
    s.insert(s.end(), {x, y, x + length * std::cos(a), y + length * std::sin(a)});
  }
  return s;
}

template <class Index>
void run(benchmark::State& state, const Index& index, const std::vector<double>& segs) {
  std::int64_t hits = 0;
  for (auto _ : state)
    for (std::size_t k = 0; k < segs.size(); k += 4)
      hits += index.segment_hits(&segs[k], &segs[k + 2]);
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(segs.size() / 4));
}

void BM_SegmentHits_Scan(benchmark::State& state) {
  const Obstacles2 o = scene(static_cast<std::size_t>(state.range(0)));
  run(state, o, segments(static_cast<double>(state.range(1))));
}
void BM_SegmentHits_Grid(benchmark::State& state) {
  const ObstacleIndex2 index(scene(static_cast<std::size_t>(state.range(0))));
  run(state, index, segments(static_cast<double>(state.range(1))));
}
BENCHMARK(BM_SegmentHits_Scan)->ArgsProduct({{16, 1000, 10000}, {1, 30}});
BENCHMARK(BM_SegmentHits_Grid)->ArgsProduct({{16, 1000, 10000}, {1, 30}});

}  // namespace

BENCHMARK_MAIN();
