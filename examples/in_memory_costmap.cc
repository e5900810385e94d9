// Plans on a scenario built in memory (no files, ridge_scenario.hpp): a costmap
// from a formula, two obstacles, start and goal; CARRT*(W) for a fixed number of
// iterations.
//   in_memory_costmap [ITERATIONS]    (default 2000)
#include <carrt/engine/api.hpp>
#include <cstdio>
#include <cstdlib>

#include "ridge_scenario.hpp"

int main(int argc, char** argv) {
  const carrt::PlaneScenario s = ridge_scenario();

  carrt::PlannerSettings settings;  // the paper's Table I defaults
  settings.max_iterations = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 2000;
  settings.time_limit_s = 60.0;  // the iteration count ends the solve: reproducible
  settings.seed = 1;
  try {
    const carrt::PlanResult r = carrt::plan(s, carrt::parse_planner_kind("carrt-w"), settings);
    std::printf("carrt %s, carrt-w, %llu iterations\n", carrt::version(),
                static_cast<unsigned long long>(r.stats.iterations));
    if (!r.solved) {
      std::printf("no solution\n");
      return 1;
    }
    std::printf("cost %.6f, %zu points\n", r.cost, r.path.size());
    for (const auto& p : r.path) std::printf("  %.4f %.4f\n", p[0], p[1]);
  } catch (const carrt::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
