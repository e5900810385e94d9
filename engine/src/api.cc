#include "carrt/engine/api.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>

#include "carrt/engine/plane_problem.hpp"
#include "carrt/engine/planner.hpp"

#ifndef CARRT_VERSION
#define CARRT_VERSION "0.0.0"
#endif

namespace carrt {

const char* version() { return CARRT_VERSION; }

struct WorkerThreads::Impl {
  tbb::task_arena arena;
};

WorkerThreads::WorkerThreads(unsigned threads) {
  if (threads > kMaxThreads) throw InputError(std::string("worker threads: ") + kMaxThreadsRule);
  if (threads == 1) return;
  impl_ = std::make_unique<Impl>();
  impl_->arena.initialize(threads == 0 ? tbb::task_arena::automatic : static_cast<int>(threads));
  // initialize() starts the runtime; a parallel loop of one task per slot makes
  // it start the worker threads too (otherwise that waits for the first plan).
  const int n = impl_->arena.max_concurrency();
  impl_->arena.execute([n] {
    tbb::parallel_for(
        0, n, [](int) {}, tbb::simple_partitioner());
  });
}
WorkerThreads::~WorkerThreads() = default;

PlanResult plan(const PlaneScenario& scenario, PlannerKind kind, const PlannerSettings& settings) {
  const auto started = std::chrono::steady_clock::now();  // the budget covers the set-up too
  settings.validate(kind);
  scenario.validate();
  if (scenario.cost_type == CostType::Integral) {
    const auto problem = make_integral_problem(scenario);
    Planner<IntegralProblem> planner(problem, kind, settings);
    return planner.solve(started);
  }
  const auto problem = make_work_problem(scenario);
  Planner<WorkProblem> planner(problem, kind, settings);
  return planner.solve(started);
}

namespace {
template <class Problem>
PathCheck check_on(const Problem& p, const std::vector<std::vector<double>>& path) {
  PathCheck out;
  if (path.empty()) {
    out.problem = "empty path";
    return out;
  }
  std::vector<Point2> pts;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i].size() != 2) {
      out.problem = "point " + std::to_string(i) + " is not 2-D";
      return out;
    }
    pts.push_back({path[i][0], path[i][1]});
  }
  if (std::hypot(pts[0][0] - p.start[0], pts[0][1] - p.start[1]) > 1e-9) {
    out.problem = "path does not start at the start";
    return out;
  }
  if (!p.in_goal(pts.back())) {
    out.problem = "path does not end inside the goal region";
    return out;
  }
  if (!p.valid(pts[0])) {
    out.problem = "start is not valid";
    return out;
  }
  double cost = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (!p.segment_valid(pts[i - 1], pts[i])) {
      out.problem = "segment " + std::to_string(i - 1) + " leaves the bounds or hits an obstacle";
      return out;
    }
    cost += p.objective.motion_cost(pts[i - 1], pts[i]).value;
  }
  out.valid = true;
  out.cost = cost;
  return out;
}
}  // namespace

PathCheck check_path(const PlaneScenario& s, const std::vector<std::vector<double>>& path) {
  if (s.cost_type == CostType::Integral) return check_on(make_integral_problem(s), path);
  return check_on(make_work_problem(s), path);
}

nlohmann::json tree_to_json(const TreeDump& t) {
  nlohmann::json j;
  j["dim"] = t.dim;
  auto verts = nlohmann::json::array();
  auto parents = nlohmann::json::array();
  const auto d = static_cast<std::size_t>(t.dim);
  for (std::size_t v = 0; v < t.parent.size(); ++v) {
    verts.push_back(
        std::vector<double>(t.positions.begin() + static_cast<std::ptrdiff_t>(v * d),
                            t.positions.begin() + static_cast<std::ptrdiff_t>((v + 1) * d)));
    parents.push_back(t.parent[v] == TreeDump::kNoParent ? -1
                                                         : static_cast<long long>(t.parent[v]));
  }
  j["vertices"] = verts;
  j["parent"] = parents;
  j["in_T"] = t.in_t;
  return j;
}

nlohmann::json result_to_json(const PlanResult& r, const std::string& scenario_name,
                              PlannerKind kind, const PlannerSettings& settings) {
  nlohmann::json j;
  j["carrt_version"] = version();
  j["scenario"] = scenario_name;
  j["planner"] = std::string(planner_name(kind));
  j["seed"] = settings.seed;
  j["budget_s"] = settings.time_limit_s;
  if (settings.max_iterations != std::numeric_limits<std::uint64_t>::max())
    j["max_iterations"] = settings.max_iterations;
  // Every parameter that shaped the solve, as it ran (0s resolved), so a result
  // file alone says how to reproduce it (with the scenario, seed and threads).
  auto ran = nlohmann::json::object();
  for (const auto& f : setting_fields()) {
    const double v = f.get(r.settings);
    ran[f.name] = f.integer ? nlohmann::json(static_cast<std::uint64_t>(v)) : nlohmann::json(v);
  }
  ran["threads"] = settings.threads;
  j["settings"] = ran;
  j["solved"] = r.solved;
  j["cost"] = r.solved ? nlohmann::json(r.cost) : nlohmann::json(nullptr);
  j["path"] = r.path;
  auto trace = nlohmann::json::array();
  for (const auto& t : r.trace)
    trace.push_back({{"t", t.t}, {"iterations", t.iterations}, {"cost", t.cost}});
  j["trace"] = trace;
  if (!r.checkpoints.empty()) {
    auto cps = nlohmann::json::array();
    for (const auto& c : r.checkpoints)
      cps.push_back({{"at", c.at},
                     {"t", c.t},
                     {"solved", c.solved},
                     {"cost", c.solved ? nlohmann::json(c.cost) : nlohmann::json(nullptr)},
                     {"iterations", c.iterations},
                     {"vertices_T", c.vertices_t},
                     {"vertices_Te", c.vertices_te},
                     {"ce_extensions", c.ce_extensions},
                     {"long_extensions", c.long_extensions}});
    j["checkpoints"] = cps;
  }
  if (r.profile.enabled) {
    j["profile"] = profile_to_json(r.profile);
    // Beside the phases, not among them: readers iterate "profile" as phase names.
    j["profile_discarded_s"] = r.profile.discarded_s;
  }
  if (!r.profile_samples.empty()) {
    auto samples = nlohmann::json::array();
    for (const auto& p : r.profile_samples)
      samples.push_back({{"iterations", p.iterations},
                         {"t", p.t},
                         {"vertices_T", p.vertices_t},
                         {"vertices_Te", p.vertices_te},
                         {"long_extensions", p.long_extensions},
                         {"standard_extensions", p.standard_extensions},
                         {"phases", profile_to_json(p.profile)}});
    j["profile_samples"] = samples;
  }
  j["stats"] = {{"iterations", r.stats.iterations},
                {"vertices_T", r.stats.vertices_t},
                {"vertices_Te", r.stats.vertices_te},
                {"ce_extensions", r.stats.ce_extensions},
                {"long_extensions", r.stats.long_extensions},
                {"standard_extensions", r.stats.standard_extensions},
                {"time_s", r.stats.time_s}};
  if (r.stats.speculations_replayed > 0)
    j["stats"]["speculations_replayed"] = r.stats.speculations_replayed;
  if (r.stats.look_ahead_used + r.stats.look_ahead_discarded > 0) {
    j["stats"]["look_ahead_used"] = r.stats.look_ahead_used;
    j["stats"]["look_ahead_discarded"] = r.stats.look_ahead_discarded;
  }
  if (r.stats.commit_s > 0) {
    j["stats"]["speculate_s"] = r.stats.speculate_s;
    j["stats"]["commit_s"] = r.stats.commit_s;
    j["stats"]["threads_used"] = r.stats.threads_used;
  }
  if (r.stats.commit_shared > 0) j["stats"]["commit_shared"] = r.stats.commit_shared;
  if (r.stats.kd_builds_deferred > 0) j["stats"]["kd_builds_deferred"] = r.stats.kd_builds_deferred;
  if (r.stats.rewire_only_iterations > 0)
    j["stats"]["rewire_only_iterations"] = r.stats.rewire_only_iterations;
  if (std::isfinite(r.stats.unpolished_cost)) {
    j["stats"]["polish_s"] = r.stats.polish_s;
    j["stats"]["unpolished_cost"] = r.stats.unpolished_cost;
  }
  return j;
}

// ---- Solver: a solve that other threads can watch (best) and stop (cancel) ----

struct Solver::Impl {
  virtual ~Impl() = default;
  virtual PlanResult solve() = 0;
  virtual std::optional<BestSolution> best() const = 0;
  virtual void cancel() noexcept = 0;
};

namespace {
template <class Problem>
struct SolverOn final : Solver::Impl {
  SolverOn(PlaneScenario s, Problem p, PlannerKind kind, const PlannerSettings& settings)
      : scenario(std::move(s)), problem(std::move(p)), planner(problem, kind, settings) {}
  PlanResult solve() override { return planner.solve(); }
  std::optional<BestSolution> best() const override { return planner.best(); }
  void cancel() noexcept override { planner.cancel(); }
  PlaneScenario scenario;  // keeps the grid alive
  Problem problem;         // the planner holds a reference to it
  Planner<Problem> planner;
};
}  // namespace

Solver::Solver(const PlaneScenario& scenario, PlannerKind kind, const PlannerSettings& settings) {
  settings.validate(kind);
  scenario.validate();
  if (scenario.cost_type == CostType::Integral)
    impl_ = std::make_unique<SolverOn<IntegralProblem>>(scenario, make_integral_problem(scenario),
                                                        kind, settings);
  else
    impl_ = std::make_unique<SolverOn<WorkProblem>>(scenario, make_work_problem(scenario), kind,
                                                    settings);
}
Solver::~Solver() = default;
PlanResult Solver::solve() { return impl_->solve(); }
std::optional<BestSolution> Solver::best() const { return impl_->best(); }
void Solver::cancel() noexcept { impl_->cancel(); }

}  // namespace carrt
