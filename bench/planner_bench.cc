// Whole-planner throughput: iterations per second on a shipped P1 scenario.
#include <benchmark/benchmark.h>

#include "carrt/engine/api.hpp"
#include "carrt/engine/plane_problem.hpp"
#include "carrt/engine/planner.hpp"

namespace {

const carrt::PlaneScenario& p1_scenario() {
  static const carrt::PlaneScenario s = carrt::load_scenario(CARRT_SCENARIO_DIR "/p1-s1.json");
  return s;
}

void run_planner(benchmark::State& state, carrt::PlannerKind kind, unsigned threads = 1) {
  carrt::PlannerSettings s;
  s.profile = state.range(1) != 0;  // the built-in per-phase profile on (1) or off (0)
  s.time_limit_s = 1e6;
  s.max_iterations = static_cast<std::uint64_t>(state.range(0));
  s.threads = threads;
  std::uint64_t iterations = 0;
  for (auto _ : state) {
    const carrt::PlanResult r = carrt::plan(p1_scenario(), kind, s);
    benchmark::DoNotOptimize(r.cost);
    iterations += r.stats.iterations;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(iterations));
  state.counters["iterations/s"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kIsRate);
}

void BM_Plan_RrtStar(benchmark::State& state) { run_planner(state, carrt::PlannerKind::RrtStar); }
void BM_Plan_CarrtW(benchmark::State& state) { run_planner(state, carrt::PlannerKind::CarrtW); }
void BM_Plan_CarrtM(benchmark::State& state) { run_planner(state, carrt::PlannerKind::CarrtM); }
void BM_Plan_Rrt(benchmark::State& state) { run_planner(state, carrt::PlannerKind::Rrt); }
void BM_Plan_Scerrt(benchmark::State& state) { run_planner(state, carrt::PlannerKind::Scerrt); }
void BM_Plan_Tcerrt(benchmark::State& state) { run_planner(state, carrt::PlannerKind::Tcerrt); }

// Args: iterations, profile on/off (the profiling overhead is the ratio of the two).
BENCHMARK(BM_Plan_Rrt)->Args({20000, 1})->Args({20000, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan_RrtStar)->Args({20000, 1})->Args({20000, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan_CarrtW)->Args({20000, 1})->Args({20000, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan_CarrtM)->Args({20000, 1})->Args({20000, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan_Scerrt)->Args({20000, 1})->Args({20000, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan_Tcerrt)->Args({20000, 1})->Args({20000, 0})->Unit(benchmark::kMillisecond);

// Parallel growth: the same solves on 1 and 2 workers (Args: iterations, profile,
// threads), timed in wall-clock time, so the speed-up is the ratio of two rows of
// one run. The results are identical for every thread count.
void BM_Threads_RrtStar(benchmark::State& state) {
  run_planner(state, carrt::PlannerKind::RrtStar, static_cast<unsigned>(state.range(2)));
}
void BM_Threads_CarrtW(benchmark::State& state) {
  run_planner(state, carrt::PlannerKind::CarrtW, static_cast<unsigned>(state.range(2)));
}
void BM_Threads_CarrtM(benchmark::State& state) {
  run_planner(state, carrt::PlannerKind::CarrtM, static_cast<unsigned>(state.range(2)));
}
BENCHMARK(BM_Threads_RrtStar)
    ->Args({20000, 0, 1})
    ->Args({20000, 0, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Threads_CarrtW)
    ->Args({20000, 0, 1})
    ->Args({20000, 0, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Threads_CarrtM)
    ->Args({20000, 0, 1})
    ->Args({20000, 0, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The CE-heavy start of a CARRT* solve, where its time to 5 % of c_ref falls
// (54-1 737 iterations on p1o-s2, seeds 1-5): the first `iterations`
// iterations of seeds 1-8 on p1-s1, on 1 and 2 workers (Args: iterations,
// threads). Wall-clock time; the ratio of the two rows is the early speed-up.
void BM_Start_CarrtW(benchmark::State& state) {
  carrt::PlannerSettings s;
  s.time_limit_s = 1e6;
  s.max_iterations = static_cast<std::uint64_t>(state.range(0));
  s.threads = static_cast<unsigned>(state.range(1));
  const carrt::WorkerThreads workers(s.threads);  // the runtime's start is not the solve's
  std::uint64_t iterations = 0;
  for (auto _ : state) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      s.seed = seed;
      const carrt::PlanResult r = carrt::plan(p1_scenario(), carrt::PlannerKind::CarrtW, s);
      benchmark::DoNotOptimize(r.cost);
      iterations += r.stats.iterations;
    }
  }
  state.counters["iterations/s"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Start_CarrtW)
    ->Args({300, 1})
    ->Args({300, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// One CE_Extend (waypoint primitives, default N_t = 100, N_iter = 10) across
// p1-s1, on 1 and 2 workers (Args: threads): the start of a CARRT* solve is
// mostly these, so their scaling bounds the early speed-up.
void BM_CeExtend(benchmark::State& state) {
  carrt::PlannerSettings s;
  s.time_limit_s = 1e6;
  s.threads = static_cast<unsigned>(state.range(0));
  const auto problem = carrt::make_integral_problem(p1_scenario());
  carrt::Planner planner(problem, carrt::PlannerKind::CarrtW, s);
  const auto from = problem.start;
  const auto to = problem.goal_center;
  std::uint64_t samples = 0;
  for (auto _ : state) {
    const auto out = planner.ce_extend(from, to);
    benchmark::DoNotOptimize(out.cost);
    samples += s.ce_samples * out.best_by_iteration.size();
  }
  state.counters["ce_samples/s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CeExtend)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

// Mechanical work with only the distance bound (epsilon * length): what
// Choose_Parent and rewiring had before MechanicalWorkObjective::edge_bound.
struct DistanceBoundWork : carrt::MechanicalWorkObjective {
  carrt::Cost edge_bound(const carrt::Point2& a, const carrt::Point2& b) const {
    return heuristic(a, b);
  }
};

// A P2 solve (shipped p2-s3, one thread, Args: iterations, planner) with the
// slope bound (BM_WorkBound_Slope) and the distance bound (BM_WorkBound_Distance).
// Both build the same trees here (seed 1: `carrt plan --dump-tree` of both
// planners against the binary before the bound), so the ratio of the two is what
// the bound saves.
template <class O>
void run_work_bound(benchmark::State& state) {
  static const carrt::PlaneScenario scenario =
      carrt::load_scenario(CARRT_SCENARIO_DIR "/p2-s3.json");
  O objective;
  static_cast<carrt::MechanicalWorkObjective&>(objective) =
      carrt::make_work_problem(scenario).objective;
  const auto problem = carrt::make_plane_problem(scenario, std::move(objective));
  carrt::PlannerSettings s;
  s.time_limit_s = 1e6;
  s.max_iterations = static_cast<std::uint64_t>(state.range(0));
  s.threads = 1;
  const auto kind = static_cast<carrt::PlannerKind>(state.range(1));
  std::uint64_t iterations = 0;
  for (auto _ : state) {
    carrt::Planner planner(problem, kind, s);
    const carrt::PlanResult r = planner.solve();
    benchmark::DoNotOptimize(r.cost);
    iterations += r.stats.iterations;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(iterations));
  state.counters["iterations/s"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kIsRate);
}
void BM_WorkBound_Slope(benchmark::State& state) {
  run_work_bound<carrt::MechanicalWorkObjective>(state);
}
void BM_WorkBound_Distance(benchmark::State& state) { run_work_bound<DistanceBoundWork>(state); }
constexpr auto kRrtStar = static_cast<std::int64_t>(carrt::PlannerKind::RrtStar);
constexpr auto kCarrtW = static_cast<std::int64_t>(carrt::PlannerKind::CarrtW);
BENCHMARK(BM_WorkBound_Slope)
    ->Args({5000, kRrtStar})
    ->Args({5000, kCarrtW})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WorkBound_Distance)
    ->Args({5000, kRrtStar})
    ->Args({5000, kCarrtW})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
