// Deadline adherence: overshoot = the time carrt::plan returns - (the time it
// was called + its budget), over a sweep of solves with budgets from 1 ms to
// 1 s (log-spaced, mostly short), cycling over the shipped scenarios and the
// rrtstar / carrt-w / carrt-m planners, seed = solve number. One benchmark
// iteration is the whole sweep; the counters are the overshoot's p50 / p99 /
// max in milliseconds (targets: p99 <= 1 ms, max <= 5 ms; docs/performance.md).
// CARRT_DEADLINE_SOLVES (default 1000) scales the sweep (CTest's smoke run: 24).
// CARRT_DEADLINE_CSV=FILE writes one row per solve (threads, scenario, planner,
// seed, budget, overshoot, iterations, stats.time_s, polish, vertices), to see which solves make
// the tail. BM_DeadlineOvershootPolished is the same sweep with polish = 0.2: the last fifth of
// each budget refines the best path, whose stop checks must hold the same targets.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "carrt/engine/api.hpp"

namespace {

const std::vector<carrt::PlaneScenario>& scenarios() {
  static const std::vector<carrt::PlaneScenario> s = {
      carrt::load_scenario(CARRT_SCENARIO_DIR "/p1-s1.json"),
      carrt::load_scenario(CARRT_SCENARIO_DIR "/p1o-s2.json"),
      carrt::load_scenario(CARRT_SCENARIO_DIR "/p2-s3.json")};
  return s;
}

std::size_t sweep_size() {
  const char* env = std::getenv("CARRT_DEADLINE_SOLVES");
  const long n = env ? std::atol(env) : 1000;
  return static_cast<std::size_t>(std::max(1L, n));
}

/// Budgets in seconds: 13 log-spaced levels from 1 ms to 1 s with 150 solves
/// at each level up to 10 ms, 60 up to 56 ms, 20 up to 316 ms and 6 above
/// (1002 solves, about 31 s of budgets), scaled to `n` solves.
std::vector<double> budgets(std::size_t n) {
  const int counts[13] = {150, 150, 150, 150, 150, 60, 60, 60, 20, 20, 20, 6, 6};
  std::vector<double> out;
  for (int level = 0; level < 13; ++level) {
    const double b = 1e-3 * std::pow(10.0, level / 4.0);
    const auto c = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::lround(counts[level] * static_cast<double>(n) / 1002.0)));
    for (std::size_t i = 0; i < c; ++i) out.push_back(b);
  }
  return out;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

void overshoot_sweep(benchmark::State& state, double polish) {
  const auto threads = static_cast<unsigned>(state.range(0));
  const carrt::PlannerKind kinds[] = {carrt::PlannerKind::RrtStar, carrt::PlannerKind::CarrtW,
                                      carrt::PlannerKind::CarrtM};
  const auto& scen = scenarios();
  const auto plan_budgets = budgets(sweep_size());
  std::vector<double> over;
  std::string worst;
  double worst_over = -1e9;
  const char* csv_path = std::getenv("CARRT_DEADLINE_CSV");
  std::ofstream csv;
  if (csv_path != nullptr) csv.open(csv_path, std::ios::app);
  for (auto _ : state) {
    over.clear();
    for (std::size_t i = 0; i < plan_budgets.size(); ++i) {
      const auto& s = scen[i % scen.size()];
      const auto kind = kinds[(i / scen.size()) % 3];
      carrt::PlannerSettings ps;
      ps.time_limit_s = plan_budgets[i];
      ps.threads = threads;
      ps.seed = i + 1;
      ps.polish = polish;
      const auto t0 = std::chrono::steady_clock::now();
      const carrt::PlanResult r = carrt::plan(s, kind, ps);
      const auto t1 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(r.cost);
      const double o = std::chrono::duration<double>(t1 - t0).count() - plan_budgets[i];
      over.push_back(o);
      if (csv.is_open())
        csv << threads << ',' << s.name << ',' << carrt::planner_name(kind) << ',' << ps.seed << ','
            << plan_budgets[i] << ',' << o << ',' << r.stats.iterations << ',' << r.stats.time_s
            << ',' << polish << ',' << r.stats.vertices_te << '\n';
      if (o > worst_over) {
        worst_over = o;
        worst = s.name + " " + std::string(carrt::planner_name(kind)) + " budget " +
                std::to_string(plan_budgets[i] * 1e3) + " ms";
      }
    }
  }
  state.counters["solves"] = static_cast<double>(over.size());
  state.counters["p50_ms"] = 1e3 * percentile(over, 0.50);
  state.counters["p99_ms"] = 1e3 * percentile(over, 0.99);
  state.counters["max_ms"] = 1e3 * *std::max_element(over.begin(), over.end());
  state.counters["min_ms"] = 1e3 * *std::min_element(over.begin(), over.end());
  state.SetLabel("max: " + worst);
}

void BM_DeadlineOvershoot(benchmark::State& state) { overshoot_sweep(state, 0.0); }
void BM_DeadlineOvershootPolished(benchmark::State& state) { overshoot_sweep(state, 0.2); }

BENCHMARK(BM_DeadlineOvershoot)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK(BM_DeadlineOvershootPolished)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
