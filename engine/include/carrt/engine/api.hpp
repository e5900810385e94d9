#pragma once
// The public entry points of the engine: plan on a scenario, check a path,
// and the result format shared with the CLI.
//
//   carrt::PlaneScenario s = carrt::load_scenario("scenarios/p1-s1.json");
//   carrt::PlannerSettings ps;  ps.time_limit_s = 2;  ps.seed = 1;
//   carrt::PlanResult r = carrt::plan(s, carrt::parse_planner_kind("carrt-w"), ps);
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "carrt/engine/arm_scenario.hpp"
#include "carrt/engine/errors.hpp"
#include "carrt/engine/result.hpp"
#include "carrt/engine/scenario.hpp"
#include "carrt/engine/settings.hpp"
#include "carrt/engine/snapshot.hpp"

namespace carrt {

/// Plans on the scenario with the named planner. Throws InputError for invalid
/// settings. Deterministic for a fixed seed, for every thread count, when the
/// iteration limit (not the clock) ends the solve.
/// Also throws InputError when scenario.validate() fails. Returns by
/// settings.time_limit_s after the call (set-up included), give or take the
/// overshoot of docs/performance.md (a fraction of a millisecond, typically).
/// Thread-safe: the scenario is only read and each call builds its own Planner,
/// so concurrent calls (on the same scenario too) are fine; each call grows its
/// trees on its own task arena of settings.threads workers (0 = all cores).
/// Cost: about O(n log n) for n iterations, plus the CE samples (N_t * N_iter
/// polylines or rollouts per long extension).
PlanResult plan(const PlaneScenario& scenario, PlannerKind kind, const PlannerSettings& settings);

/// The verdict of check_path: validity, the reason when invalid, and the cost.
struct PathCheck {
  bool valid = false;
  std::string problem;  // why not, when !valid
  double cost = 0.0;    // the scenario's cost of the polyline
};

/// Validity (bounds, obstacles, start, goal) and the exact cost of a polyline
/// under the scenario's cost definition.
/// `path` holds [x, y] points in metres, from the start (within 1e-9) to a point
/// inside the goal disc; a point that is not 2-D makes it invalid. Never throws
/// for a bad path (the reason goes into PathCheck::problem). Thread-safe (reads
/// the scenario only); O(points x obstacles + grid cells crossed).
PathCheck check_path(const PlaneScenario& scenario, const std::vector<std::vector<double>>& path);

/// The result document of `carrt plan` (docs/scenario-format.md): version,
/// scenario name, planner, seed, budget, solved, cost (null when unsolved), path,
/// trace and stats. Thread-safe (pure); O(path + trace).
nlohmann::json result_to_json(const PlanResult& r, const std::string& scenario_name,
                              PlannerKind kind, const PlannerSettings& settings);

/// {"dim", "vertices": [[...], ...], "parent": [...] (-1 for the root), "in_T": [...]}
/// (in_T: 1 for vertices of T, 0 for T_e only), the file of `carrt plan --dump-tree`
/// that `carrt render --tree` draws. Thread-safe (pure); O(|V_e|).
nlohmann::json tree_to_json(const TreeDump& t);

/// A solve that other threads can watch and stop while it runs:
///
///   carrt::Solver solver(scenario, carrt::PlannerKind::CarrtW, settings);
///   // on the solving thread:        carrt::PlanResult r = solver.solve();
///   // on any other thread, any time: if (auto b = solver.best()) use(b->cost, b->path);
///   //                                 solver.cancel();
///
/// Same planner, settings and results as plan(). Threading: solve() on one
/// thread at a time; best() and cancel() from any threads, concurrently with
/// solve() and with each other; the Solver must outlive those calls. Called on
/// a oneTBB worker, solve() takes its threads - 1 helpers from the same worker
/// pool: give it room (tbb::global_control max_allowed_parallelism), or the
/// trees grow on fewer threads (stats.threads_used; docs/parallel.md,
/// examples/replanning_loop.cc).
class Solver {
 public:
  /// Validates settings and scenario (InputError) and prepares the planner
  /// (free-space estimate); the time budget starts when solve() is called.
  /// The scenario is copied (the grid is shared, read-only).
  Solver(const PlaneScenario& scenario, PlannerKind kind, const PlannerSettings& settings);
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  /// Runs until the time limit, the iteration limit or cancel(), as plan().
  /// A second call continues growing the same trees with a fresh budget.
  PlanResult solve();
  /// The best path so far and its exact cost, as one consistent snapshot
  /// (published by the solver after each improving iteration or polish pass; never a torn
  /// parent chain); nothing before the first goal path. Lock-free: never waits
  /// for the solver, which never waits for readers. O(path length) (a copy).
  std::optional<BestSolution> best() const;
  /// Makes a running or later solve() return at its next deadline check
  /// (within the deadline bounds of docs/parallel.md), with its best path.
  /// Sticky. Any thread; O(1).
  void cancel() noexcept;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Starts the task runtime's worker threads for `threads` workers (0 = all
/// cores) and keeps them started while it lives. oneTBB starts its runtime on
/// first use, once per process (2-3 ms on Debian 12's oneTBB 2021.8, measured in
/// docs/performance.md); without this object the first plan() or Solver with
/// threads != 1 pays that inside its budget. An application that plans
/// repeatedly pays it once either way; a one-off plan (the CLI) creates one before
/// loading its scenario. Nothing to do for threads == 1 (no runtime is used).
/// Threading: create and destroy on one thread; plans on any threads meanwhile.
class WorkerThreads {
 public:
  explicit WorkerThreads(unsigned threads);
  ~WorkerThreads();
  WorkerThreads(const WorkerThreads&) = delete;
  WorkerThreads& operator=(const WorkerThreads&) = delete;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Library version, "MAJOR.MINOR.PATCH" (project(carrt VERSION ...) in the top
/// CMakeLists.txt, the same as the CMake package's carrt_VERSION). Static storage;
/// thread-safe.
const char* version();

// ---- Arm scenarios (P3, docs/arm.md) and any scenario ---------------------------

/// Plans on an arm scenario (5-D for one arm, 10-D for two): rrt, rrtstar or
/// carrt-w; carrt-m (unicycle primitives) is rejected with InputError, as are
/// invalid settings and scenarios. The result path is a list of joint vectors
/// (radians) and its cost the scenario's energy (joules). Same threading,
/// determinism and time bound as the plane version.
PlanResult plan(const ArmScenario& scenario, PlannerKind kind, const PlannerSettings& settings);

/// Validity (joint limits, collisions at scenario.collision_step, start, goal) and
/// the energy of a joint-space polyline. Never throws for a bad path. Thread-safe;
/// O(path length / step).
PathCheck check_path(const ArmScenario& scenario, const std::vector<std::vector<double>>& path);

/// plan() / check_path() on whichever scenario kind `scenario` holds.
PlanResult plan(const Scenario& scenario, PlannerKind kind, const PlannerSettings& settings);
PathCheck check_path(const Scenario& scenario, const std::vector<std::vector<double>>& path);

}  // namespace carrt
