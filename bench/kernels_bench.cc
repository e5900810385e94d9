// Kernel throughput: unicycle rollouts (scalar reference vs SIMD batch, one
// thread vs all; through many obstacles, scanned vs cell lists), edge costs (fixed 0.01 steps vs
// exact per cell, scalar and batch; mechanical work sampled vs per-cell quadratic) and CE waypoint
// polylines (scalar vs batch), on a shipped P1 map.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <vector>

#include "carrt/engine/plane_problem.hpp"
#include "carrt/engine/scenario.hpp"
#include "carrt/kernels/polyline_batch.hpp"
#include "carrt/kernels/rng.hpp"
#include "carrt/kernels/rollout_batch.hpp"
#include "carrt/kernels/segment_cost.hpp"

namespace {

using namespace carrt;
using kernels::simd::kLanes;

const IntegralProblem& problem() {
  static const PlaneScenario s = load_scenario(CARRT_SCENARIO_DIR "/p1o-s2.json");
  static const IntegralProblem p = make_integral_problem(s);
  return p;
}

constexpr std::size_t kPrimitives = 6;

// N samples of (heading, u_1, t_1, ..., u_m, t_m) as CE_Extend draws them for a
// 10 m extension from (-10, -10): about 500 steps each.
struct RolloutSet {
  std::vector<double> theta, prim;
  explicit RolloutSet(std::size_t n) {
    kernels::Rng rng(11);
    for (std::size_t i = 0; i < n; ++i) {
      theta.push_back(0.78 + rng.normal() * 0.5);
      for (std::size_t j = 0; j < kPrimitives; ++j) {
        prim.push_back(rng.normal() * 0.8);
        prim.push_back(std::fmax(0.0, 10.0 / 2.0 / kPrimitives * (1 + 0.3 * rng.normal())));
      }
    }
  }
};

kernels::UnicycleParams robot() {
  kernels::UnicycleParams up;
  up.t_max = 4.0;
  return up;
}

void BM_Rollout_Scalar(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const RolloutSet set(n);
  const auto& p = problem();
  const auto up = robot();
  std::vector<double> cost(n);
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i)
      cost[i] = kernels::rollout_unicycle(
          up, -10, -10, set.theta[i], &set.prim[i * 2 * kPrimitives], kPrimitives,
          [&](double a, double b, double c, double d) { return p.objective.step_cost(a, b, c, d); },
          [&](double x, double y) {
            return p.valid({x, y});
          });
    benchmark::DoNotOptimize(cost.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}

void rollout_block(const RolloutSet& set, std::size_t begin, std::size_t count, double* cost) {
  const auto& p = problem();
  std::array<const double*, kLanes> prim{};
  std::array<double, kLanes> ex{}, ey{};
  for (std::size_t l = 0; l < count; ++l) prim[l] = &set.prim[(begin + l) * 2 * kPrimitives];
  kernels::rollout_unicycle_batch(robot(), -10, -10, &set.theta[begin], prim.data(), count,
                                  kPrimitives, p.feasibility, p.objective.rollout_model(),
                                  cost + begin, ex.data(), ey.data());
}

void BM_Rollout_Batch(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const RolloutSet set(n);
  std::vector<double> cost(n);
  for (auto _ : state) {
    for (std::size_t b = 0; b < n; b += kLanes)
      rollout_block(set, b, std::min(kLanes, n - b), cost.data());
    benchmark::DoNotOptimize(cost.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}

void BM_Rollout_BatchAllThreads(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const RolloutSet set(n);
  std::vector<double> cost(n);
  const std::size_t blocks = (n + kLanes - 1) / kLanes;
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b)
        rollout_block(set, b * kLanes, std::min(kLanes, n - b * kLanes), cost.data());
    });
    benchmark::DoNotOptimize(cost.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}

BENCHMARK(BM_Rollout_Scalar)->Arg(64)->Arg(100)->Arg(256)->Arg(1024)->UseRealTime();
BENCHMARK(BM_Rollout_Batch)->Arg(64)->Arg(100)->Arg(256)->Arg(1024)->UseRealTime();
BENCHMARK(BM_Rollout_BatchAllThreads)->Arg(64)->Arg(100)->Arg(256)->Arg(1024)->UseRealTime();

// Rollouts through many small obstacles (random 2-8 cm boxes and discs over
// p1o-s2's square, as in collision_bench): every step tests all of them
// (Scan) or only those of each lane's cell (Grid, PlanarFeasibility::build_index).
// The two give the same costs; items are rollouts. Of the n obstacles drawn, the
// few (about 0.4 %) that fall near the start are dropped.
kernels::PlanarFeasibility obstacle_field(std::size_t n, bool indexed) {
  kernels::PlanarFeasibility f;
  f.lo[0] = f.lo[1] = -15;
  f.hi[0] = f.hi[1] = 15;
  kernels::Rng rng(29);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = rng.uniform(-15, 15), y = rng.uniform(-15, 15), r = rng.uniform(0.01, 0.04);
    if (x > -11 && x < -9 && y > -11 && y < -9) continue;  // keep the start free
    if (k % 2 == 0) {
      f.box_x0.push_back(x - r);
      f.box_x1.push_back(x + r);
      f.box_y0.push_back(y - r);
      f.box_y1.push_back(y + r);
    } else {
      f.disc_x.push_back(x);
      f.disc_y.push_back(y);
      f.disc_r2.push_back(r * r);
    }
  }
  if (indexed) f.build_index(1);  // also below kIndexFrom, to show the crossover
  return f;
}

template <bool kIndexed>
void BM_RolloutObstacles(benchmark::State& state) {
  constexpr std::size_t n = 256;
  const RolloutSet set(n);
  const auto feas = obstacle_field(static_cast<std::size_t>(state.range(0)), kIndexed);
  const auto model = problem().objective.rollout_model();
  std::vector<double> cost(n);
  std::array<const double*, kLanes> prim{};
  std::array<double, kLanes> ex{}, ey{};
  for (auto _ : state) {
    for (std::size_t b = 0; b < n; b += kLanes) {
      for (std::size_t l = 0; l < kLanes; ++l) prim[l] = &set.prim[(b + l) * 2 * kPrimitives];
      kernels::rollout_unicycle_batch(robot(), -10, -10, &set.theta[b], prim.data(), kLanes,
                                      kPrimitives, feas, model, cost.data() + b, ex.data(),
                                      ey.data());
    }
    benchmark::DoNotOptimize(cost.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
void obstacle_counts(benchmark::internal::Benchmark* b) {
  for (const int n : {16, 32, 64, 128, 256, 1000, 10000}) b->Arg(n);
}
BENCHMARK(BM_RolloutObstacles<false>)->Name("BM_RolloutObstacles_Scan")->Apply(obstacle_counts);
BENCHMARK(BM_RolloutObstacles<true>)->Name("BM_RolloutObstacles_Grid")->Apply(obstacle_counts);

// 1-unit segments in random directions on the 0.1-resolution map.
struct Segments {
  std::vector<double> ax, ay, bx, by;
  Segments() {
    kernels::Rng rng(5);
    for (int i = 0; i < 4096; ++i) {
      const double x = rng.uniform(-14, 14), y = rng.uniform(-14, 14), d = rng.uniform(0, 6.283);
      ax.push_back(x);
      ay.push_back(y);
      bx.push_back(x + std::cos(d));
      by.push_back(y + std::sin(d));
    }
  }
};

const kernels::Grid2& map() { return *problem().objective.map; }

// Largest relative error of the fixed-step rule against the exact integral.
double fixed_step_error(const Segments& s, std::size_t steps) {
  double worst = 0;
  for (std::size_t i = 0; i < s.ax.size(); ++i) {
    const double a[2] = {s.ax[i], s.ay[i]}, b[2] = {s.bx[i], s.by[i]};
    const double exact = kernels::line_integral_exact(map(), a, b);
    worst = std::fmax(
        worst, std::abs(kernels::line_integral_midpoint(map(), a, b, steps) - exact) / exact);
  }
  return worst;
}

void BM_EdgeCost_FixedStep001(benchmark::State& state) {
  const Segments s;
  double sum = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < s.ax.size(); ++i) {
      const double a[2] = {s.ax[i], s.ay[i]}, b[2] = {s.bx[i], s.by[i]};
      sum += kernels::line_integral_midpoint(map(), a, b, 100);  // 0.01 steps on 1-unit segments
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["max_rel_error"] = fixed_step_error(s, 100);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.ax.size()));
}

void BM_EdgeCost_ExactPerCell(benchmark::State& state) {
  const Segments s;
  double sum = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < s.ax.size(); ++i) {
      const double a[2] = {s.ax[i], s.ay[i]}, b[2] = {s.bx[i], s.by[i]};
      sum += kernels::line_integral_exact(map(), a, b);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["max_rel_error"] = 0.0;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.ax.size()));
}

void BM_EdgeCost_ExactPerCellBatch(benchmark::State& state) {
  const Segments s;
  // Choose_Parent's batch: the edges from one new vertex's neighbours.
  const auto batch = static_cast<std::size_t>(state.range(0));
  std::vector<double> out(s.ax.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < s.ax.size(); i += batch)
      kernels::line_integral_exact_batch(map(), &s.ax[i], &s.ay[i], &s.bx[i], &s.by[i],
                                         std::min(batch, s.ax.size() - i), &out[i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.ax.size()));
}

BENCHMARK(BM_EdgeCost_FixedStep001);
BENCHMARK(BM_EdgeCost_ExactPerCell);
BENCHMARK(BM_EdgeCost_ExactPerCellBatch)->Arg(16)->Arg(64);

// Mechanical-work edges on a shipped P2 terrain: the same 1-unit segments, with
// the heights of every 1 cm step looked up in the map (the stepped scalar
// reference) or integrated in closed form from each cell's quadratic (what the
// planners use; the name predates the closed form). Ratio within one run:
// BM_WorkEdge_Sampled time / BM_WorkEdge_Quadratic time.
const WorkProblem& work_problem() {
  static const PlaneScenario s = load_scenario(CARRT_SCENARIO_DIR "/shared/p2-hill.json");
  static const WorkProblem p = make_work_problem(s);
  return p;
}

template <double (*Edge)(const kernels::Grid2&, const kernels::MechanicalWorkParams&, const double*,
                         const double*)>
void BM_WorkEdge(benchmark::State& state) {
  const Segments s;
  const auto& o = work_problem().objective;
  double sum = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < s.ax.size(); ++i) {
      const double a[2] = {s.ax[i], s.ay[i]}, b[2] = {s.bx[i], s.by[i]};
      sum += Edge(*o.height, o.params, a, b);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.ax.size()));
}

BENCHMARK(BM_WorkEdge<kernels::mechanical_work_segment_sampled>)->Name("BM_WorkEdge_Sampled");
BENCHMARK(BM_WorkEdge<kernels::mechanical_work_segment>)->Name("BM_WorkEdge_Quadratic");

// CE waypoint samples: polylines of m + 2 = 8 points across the map.
struct Polylines {
  std::vector<double> pts;
  static constexpr std::size_t kPoints = 8;
  explicit Polylines(std::size_t n) {
    kernels::Rng rng(7);
    for (std::size_t i = 0; i < n * kPoints * 2; ++i) pts.push_back(rng.uniform(-12, 12));
  }
};

void BM_Polyline_Scalar(benchmark::State& state) {
  const Polylines p(100);
  const auto model = problem().objective.polyline_model();
  std::vector<double> out(100);
  for (auto _ : state) {
    for (std::size_t i = 0; i < 100; ++i)
      out[i] = kernels::polyline_cost(model, &p.pts[i * 16], Polylines::kPoints);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 100));
}

void BM_Polyline_Batch(benchmark::State& state) {
  const Polylines p(100);
  const auto model = problem().objective.polyline_model();
  std::vector<double> out(100);
  for (auto _ : state) {
    for (std::size_t b = 0; b < 100; b += kLanes) {
      std::array<const double*, kLanes> ptr{};
      const std::size_t c = std::min(kLanes, 100 - b);
      for (std::size_t l = 0; l < c; ++l) ptr[l] = &p.pts[(b + l) * 16];
      kernels::polyline_costs_batch(model, ptr.data(), c, Polylines::kPoints, &out[b]);
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 100));
}

BENCHMARK(BM_Polyline_Scalar);
BENCHMARK(BM_Polyline_Batch);

}  // namespace

BENCHMARK_MAIN();
