// A controller's replanning loop (docs/parallel.md): every cycle calls solve()
// with a hard budget and gets the best path found so far back by its deadline,
// while the controller's own thread reads the best path whenever it likes
// (Solver::best(): lock-free, it never waits for the solver, nor the solver for
// it). The trees persist between cycles, so each cycle carries on from the last
// one and the cost can only fall.
//   replanning_loop [CYCLES] [BUDGET_MS] [THREADS]    (defaults 5, 20, 2)
// Prints each cycle's solve time against its budget. The exit code checks what
// does not depend on the machine: 0 when every cycle's path is valid, costs
// what it reports, is no dearer than the cycle before and is the last snapshot
// the controller could read; 1 otherwise or without a path; 2 for bad arguments.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <carrt/engine/api.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>

#include "ridge_scenario.hpp"

namespace {

/// argv[i] as a whole number in [lo, hi], or the default when absent; -1 if malformed.
long argument(int argc, char** argv, int i, long fallback, long lo, long hi) {
  if (argc <= i) return fallback;
  char* end = nullptr;
  const long v = std::strtol(argv[i], &end, 10);
  return (*argv[i] != '\0' && *end == '\0' && v >= lo && v <= hi) ? v : -1;
}

}  // namespace

int main(int argc, char** argv) {
  const long cycles = argument(argc, argv, 1, 5, 1, 1000);
  const long budget_ms = argument(argc, argv, 2, 20, 1, 60000);
  const long threads = argument(argc, argv, 3, 2, 0, 256);
  if (argc > 4 || cycles < 0 || budget_ms < 0 || threads < 0) {
    std::fprintf(stderr,
                 "usage: replanning_loop [CYCLES 1-1000] [BUDGET_MS 1-60000] [THREADS 0-256]\n");
    return 2;
  }
  try {
    // solve() runs on a oneTBB worker here (planner_thread below), and the planner's
    // other threads - 1 workers come from the same pool, whose default size (cores -
    // 1) that one worker already fills: without room for them the trees grow on one
    // thread (stats.threads_used; docs/parallel.md, "Calling solve() from a oneTBB
    // worker").
    const std::size_t planner_threads = threads > 0
                                            ? static_cast<std::size_t>(threads)
                                            : std::max(1u, std::thread::hardware_concurrency());
    const tbb::global_control room(tbb::global_control::max_allowed_parallelism,
                                   planner_threads + 1);
    // The task runtime starts once per process; started here, outside the budgets.
    const carrt::WorkerThreads workers(static_cast<unsigned>(threads));
    const carrt::PlaneScenario s = ridge_scenario();
    carrt::PlannerSettings settings;
    settings.time_limit_s = static_cast<double>(budget_ms) / 1000.0;  // per solve() call
    settings.threads = static_cast<unsigned>(threads);
    settings.seed = 1;
    carrt::Solver solver(s, carrt::PlannerKind::CarrtW, settings);
    tbb::task_arena planner_thread(1, 0);  // one worker thread runs solve(); none of it is ours

    std::printf("carrt %s, carrt-w, %ld cycles of %ld ms, %ld threads\n", carrt::version(), cycles,
                budget_ms, threads);
    double previous = std::numeric_limits<double>::infinity();
    bool ok = true;
    for (long k = 1; k <= cycles; ++k) {
      carrt::PlanResult r;
      std::atomic<bool> done{false};
      planner_thread.enqueue([&] {
        r = solver.solve();
        done.store(true, std::memory_order_release);
      });
      // The controller: here it only polls, twice a millisecond; each read is
      // one consistent {cost, path} copy, whatever the solver is doing.
      long reads = 0, with_path = 0;
      while (!done.load(std::memory_order_acquire)) {
        ++reads;
        if (solver.best()) ++with_path;
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      }
      const double solve_ms = 1e3 * r.stats.time_s;
      std::printf("cycle %ld: solve %.2f ms (budget %ld, %+.2f), %llu iterations in all", k,
                  solve_ms, budget_ms, solve_ms - static_cast<double>(budget_ms),
                  static_cast<unsigned long long>(r.stats.iterations));
      std::printf(", %llu threads, %ld reads (%ld with a path)",
                  static_cast<unsigned long long>(r.stats.threads_used), reads, with_path);
      if (!r.solved) {
        std::printf(", no path yet\n");
        continue;
      }
      const carrt::PathCheck check = carrt::check_path(s, r.path);
      const auto last = solver.best();
      std::printf(", cost %.6f (check %.6f, %s)\n", r.cost, check.cost,
                  check.valid ? "valid" : check.problem.c_str());
      if (!check.valid || std::abs(check.cost - r.cost) > 1e-6 * r.cost) {
        std::printf("  the path is not valid or does not cost what it reports\n");
        ok = false;
      }
      if (r.cost > previous) {
        std::printf("  the cost rose from %.6f\n", previous);
        ok = false;
      }
      if (!last || last->cost != r.cost || last->path != r.path) {
        std::printf("  the result is not the last snapshot best() returns\n");
        ok = false;
      }
      previous = r.cost;
    }
    if (!std::isfinite(previous)) {
      std::printf("no path after %ld cycles\n", cycles);
      return 1;
    }
    return ok ? 0 : 1;
  } catch (const carrt::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
