// carrt_ompl: `carrt bench` with OMPL's RRT*, Informed RRT*, BIT* and T-RRT next
// to the carrt planners, on the same 2-D scenarios and the same cost
// (docs/benchmarks.md, "OMPL side by side").
//
//   carrt_ompl bench suite.json --out out/   # planners "ompl-rrtstar", "carrt-w", ...
//   mpirun -np 4 carrt_ompl bench suite.json --out out/ --mpi   # over MPI (docs/cluster.md)
//
// OMPL sees the scenario through three adapters: a state validity checker and an
// exact motion validator (carrt's segment test against the bounds and obstacles,
// not OMPL's discretised one), and an OptimizationObjective whose motion cost is
// carrt's exact edge cost and whose motionCostHeuristic is c_min * distance, the
// planner's own admissible heuristic, so the informed planners can prune. Every
// final path is re-costed with carrt::check_path. "<planner>+polish" labels run
// OMPL's planner for the first (1 - polish) of each deadline, or until its first
// solution, then refine its path with carrt's PathRefiner until the deadline:
// the same post-processing as carrt's "+polish" planners, so polished results
// compare like for like (one solve per deadline, as there).
#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "bench_mpi.hpp"
#include "bench_runner.hpp"
#include "carrt/engine/api.hpp"
#include "carrt/engine/path_refine.hpp"
#include "carrt/engine/plane_problem.hpp"

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using carrt::Point2;
using carrt::bench::JobKey;
using carrt::bench::JobOutput;
using carrt::bench::kInf;

const std::vector<std::string> kPlanners = {"ompl-rrtstar",        "ompl-informed-rrtstar",
                                            "ompl-bitstar",        "ompl-trrt",
                                            "ompl-rrtstar+polish", "ompl-informed-rrtstar+polish",
                                            "ompl-bitstar+polish", "ompl-trrt+polish"};

Point2 point_of(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

template <class P>
class Validity : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const P& p) : ob::StateValidityChecker(si), p_(p) {}
  bool isValid(const ob::State* s) const override { return p_.valid(point_of(s)); }

 private:
  const P& p_;
};

// carrt's exact segment test (bounds and closed obstacles), so every edge OMPL keeps
// is valid for check_path too; OMPL's default validator only tests sampled points.
template <class P>
class ExactMotion : public ob::MotionValidator {
 public:
  ExactMotion(const ob::SpaceInformationPtr& si, const P& p) : ob::MotionValidator(si), p_(p) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = p_.segment_valid(point_of(s1), point_of(s2));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  // The last valid state along the motion, found at 1 cm steps (used by planners
  // that extend as far as possible; none of the four benchmarked ones do).
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    const Point2 a = point_of(s1), b = point_of(s2);
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.01)));
    double good = 0;
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const Point2 q = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
      if (!p_.segment_valid(a, q)) break;
      good = t;
    }
    if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, good, last_valid.first);
    last_valid.second = good;
    return false;
  }

 private:
  const P& p_;
};

// The heuristics OMPL sees are c_min * distance shrunk by this factor. On a descent
// the mechanical work of an edge is epsilon times the sum of its ~1 cm steps, which
// rounding can put 1e-13 below epsilon * distance: an admissible bound in exact
// arithmetic that is not one in floating point. BIT* prunes a vertex when g + h is
// strictly worse than its solution cost, so such an edge on its best path made it
// disconnect part of that path, and OMPL 1.5.2 then dereferenced the missing parent
// in BITstar::bestPathFromGoalToStart (a segfault in about 5-12 % of 0.03 s BIT*
// runs on the toy valley, about 0.2 % after this change: 1.5.2 has a second fault
// there; cf. ompl/ompl#1317). 1e-9 is far above that rounding and
// far below any cost difference the benchmarks resolve.
constexpr double kHeuristicShrink = 1.0 - 1e-9;

// The same cost as the carrt planners: motion cost = the exact edge cost of the
// scenario's cost definition (direction of travel for mechanical work), heuristic =
// c_min * distance (the smallest cost per metre the map allows, times
// kHeuristicShrink), additive with identity 0. stateCost (used only by T-RRT's cost
// range) is the cost density C(x) + epsilon for P1 and the potential energy m g h(x) for P2.
template <class P>
class ExactObjective : public ob::OptimizationObjective {
 public:
  ExactObjective(const ob::SpaceInformationPtr& si, const P& p)
      : ob::OptimizationObjective(si), p_(p) {
    description_ = "carrt exact edge cost";
    c_min_ = kHeuristicShrink * p_.objective.heuristic(Point2{0, 0}, Point2{1, 0}).value;
    setCostThreshold(ob::Cost(
        -std::numeric_limits<double>::infinity()));  // never "good enough": run to the budget
    const Point2 c = p_.goal_center;
    const double r = p_.goal_radius, cm = c_min_;
    setCostToGoHeuristic([c, r, cm](const ob::State* s, const ob::Goal*) {
      const Point2 q = point_of(s);
      return ob::Cost(cm * std::max(0.0, std::hypot(q[0] - c[0], q[1] - c[1]) - r));
    });
  }
  ob::Cost stateCost(const ob::State* s) const override {
    const Point2 q = point_of(s);
    if constexpr (std::is_same_v<typename P::Objective, carrt::IntegralObjective>)
      return ob::Cost(p_.objective.map->sample(q[0], q[1]) + p_.objective.epsilon);
    else
      return ob::Cost(p_.objective.params.mass * 9.81 * p_.objective.height->sample(q[0], q[1]));
  }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    return ob::Cost(p_.objective.motion_cost(point_of(s1), point_of(s2)).value);
  }
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    return ob::Cost(kHeuristicShrink * p_.objective.heuristic(point_of(s1), point_of(s2)).value);
  }
  bool isSymmetric() const override { return P::Objective::kSymmetric; }

 private:
  const P& p_;
  double c_min_ = 0;
};

// The goal disc, sampleable (RRT*'s goal bias and BIT*'s goal samples draw from it),
// in the outer shell of `shell` of its radius as carrt's planners sample it
// (PlannerSettings::goal_shell; 1 is OMPL's whole region).
class DiscGoal : public ob::GoalSampleableRegion {
 public:
  DiscGoal(const ob::SpaceInformationPtr& si, Point2 c, double r, double shell)
      : ob::GoalSampleableRegion(si), c_(c), r_(r), shell_(shell) {
    setThreshold(r);
  }
  double distanceGoal(const ob::State* s) const override {
    const Point2 q = point_of(s);
    return std::hypot(q[0] - c_[0], q[1] - c_[1]);
  }
  void sampleGoal(ob::State* s) const override {
    auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    for (int attempt = 0; attempt < 100; ++attempt) {
      const double rho = carrt::goal_sample_radius(r_, shell_, rng_.uniform01(), 2);
      const double phi = rng_.uniformReal(-M_PI, M_PI);
      v->values[0] = c_[0] + rho * std::cos(phi);
      v->values[1] = c_[1] + rho * std::sin(phi);
      if (si_->isValid(s)) return;
    }
  }
  // Finite on purpose: BIT* draws goal states until this count is reached (an
  // unbounded count keeps it sampling goals, and growing, until the deadline).
  unsigned int maxSampleCount() const override { return 50; }

 private:
  Point2 c_;
  double r_, shell_;
  mutable ompl::RNG rng_;
};

std::function<std::string()> property(const ob::PlannerPtr& planner,
                                      std::initializer_list<const char*> names) {
  const auto& props = planner->getPlannerProgressProperties();
  for (const char* n : names) {
    const auto it = props.find(n);
    if (it != props.end()) return it->second;
  }
  return {};
}

std::uint64_t as_count(const std::function<std::string()>& f) {
  if (!f) return 0;
  try {
    return std::stoull(f());
  } catch (const std::exception&) {
    return 0;
  }
}

/// One OMPL solve of `planner` (an OMPL name) with rows at `deadlines` (the last
/// is the budget). With polish_share f > 0 it ends at (1 - f) of the budget once
/// a solution exists; `final_path` then receives the solution path.
template <class P>
JobOutput solve_ompl(const P& prob, const carrt::PlaneScenario& scenario,
                     const carrt::bench::Suite& suite, const JobKey& key, const std::string& name,
                     const std::vector<double>& deadlines, double polish_share,
                     std::vector<Point2>* final_path) {
  carrt::PlannerSettings cs = carrt::bench::planner_settings(suite, key.planner);
  // The same gamma as carrt's RRT* on this (planar) problem, not OMPL's own 1.1.
  cs.rewire_factor = carrt::rewire_factor_for(cs, carrt::PlannerKind::RrtStar, 2);
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  for (unsigned k = 0; k < 2; ++k) {
    bounds.setLow(k, prob.lo[k]);
    bounds.setHigh(k, prob.hi[k]);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<Validity<P>>(si, prob));
  si->setMotionValidator(std::make_shared<ExactMotion<P>>(si, prob));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space);
  start[0] = prob.start[0];
  start[1] = prob.start[1];
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<DiscGoal>(si, prob.goal_center, prob.goal_radius, cs.goal_shell));
  pdef->setOptimizationObjective(std::make_shared<ExactObjective<P>>(si, prob));

  // The carrt names of the shared parameters: range (rho), rewire_factor, goal_bias;
  // r-disc neighbourhoods like carrt's Theorem 3 radius (not k-nearest).
  ob::PlannerPtr planner;
  if (name == "ompl-rrtstar" || name == "ompl-informed-rrtstar") {
    std::shared_ptr<og::RRTstar> p = name == "ompl-rrtstar"
                                         ? std::make_shared<og::RRTstar>(si)
                                         : std::make_shared<og::InformedRRTstar>(si);
    p->setRange(cs.range);
    p->setRewireFactor(cs.rewire_factor);
    p->setGoalBias(cs.goal_bias);
    p->setKNearest(false);
    planner = p;
  } else if (name == "ompl-bitstar") {
    auto p = std::make_shared<og::BITstar>(si);
    p->setRewireFactor(cs.rewire_factor);
    p->setUseKNearest(false);
    planner = p;
  } else if (name == "ompl-trrt") {
    auto p = std::make_shared<og::TRRT>(si);
    p->setRange(cs.range);
    p->setGoalBias(cs.goal_bias);
    planner = p;
  } else {
    throw carrt::InputError("unknown OMPL planner '" + name + "'");
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  const auto iterations = property(planner, {"iterations INTEGER"});
  const auto vertices = property(planner, {"motions INTEGER", "current graph vertices INTEGER"});

  JobOutput o;
  o.key = key;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  double best = kInf;
  // OMPL's intermediate costs are sums of our exact motion costs; the final path is
  // re-costed with check_path below and must agree.
  pdef->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost c) {
        if (c.value() < best) {
          best = c.value();
          o.trace.push_back({elapsed(), as_count(iterations), best});
        }
      });
  const double budget = deadlines.back();
  const double growth_end = (1 - polish_share) * budget;
  std::size_t next = 0;
  auto record = [&](double at, double now) {
    o.rows.push_back({at, now, std::isfinite(best), best, as_count(iterations), as_count(vertices),
                      as_count(vertices), 0, 0});
  };
  const ob::PlannerTerminationCondition ptc([&] {
    const double now = elapsed();
    for (; next < deadlines.size() && deadlines[next] <= now; ++next) record(deadlines[next], now);
    return now >= budget || (polish_share > 0 && std::isfinite(best) && now >= growth_end) ||
           (suite.max_iterations > 0 && iterations && as_count(iterations) >= suite.max_iterations);
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  const double end = elapsed();
  o.time_s = end;
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  o.vertices_te = data.numVertices();
  o.iterations = as_count(iterations);
  if (status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution()) {
    const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    std::vector<std::vector<double>> pts;
    for (std::size_t i = 0; i < path->getStateCount(); ++i) {
      const Point2 q = point_of(path->getState(i));
      pts.push_back({q[0], q[1]});
    }
    const carrt::PathCheck check = carrt::check_path(scenario, pts);
    o.path_valid = check.valid;
    if (final_path && check.valid)
      for (const auto& q : pts) final_path->push_back({q[0], q[1]});
    if (check.valid) {
      o.solved = true;
      o.cost = check.cost;
      for (std::size_t i = 1; i < pts.size(); ++i)
        o.path_length += std::hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]);
      // T-RRT reports no intermediate solutions: its one solution ends the solve.
      if (o.trace.empty() || check.cost < o.trace.back().cost)
        o.trace.push_back({end, o.iterations, check.cost});
      if (std::abs(o.trace.back().cost - check.cost) > 1e-6 * std::max(1.0, check.cost))
        throw std::runtime_error(
            "job " + key.str() + ": OMPL's best cost " + std::to_string(o.trace.back().cost) +
            " differs from its path's recomputed cost " + std::to_string(check.cost));
      o.trace.back().cost = check.cost;
      best = check.cost;
    }
  }
  // Deadlines the solve did not live to see (T-RRT stops at its first solution)
  // hold the final state, as carrt's checkpoints do.
  for (; next < deadlines.size(); ++next) record(deadlines[next], end);
  for (auto& r : o.rows) {
    // Costs at a deadline: the best of the (OMPL-reported) trace by then, the last
    // entry being the recomputed final cost.
    double c = kInf;
    for (const auto& e : o.trace)
      if (e.t <= r.time) c = e.cost;
    r.cost = c;
    r.solved = std::isfinite(c);
  }
  o.settings = {{"planner", key.planner},
                {"ompl_version", OMPL_VERSION},
                {"range", std::to_string(cs.range)},
                {"rewire_factor", std::to_string(cs.rewire_factor)},
                {"goal_bias", std::to_string(cs.goal_bias)},
                {"goal_shell", std::to_string(cs.goal_shell)}};
  if (polish_share > 0) o.settings["polish"] = std::to_string(polish_share);
  return o;
}

template <class P>
JobOutput run_on(const P& prob, const carrt::PlaneScenario& scenario,
                 const carrt::bench::Suite& suite, const JobKey& key) {
  if (!carrt::bench::is_polish_label(key.planner))
    return solve_ompl(prob, scenario, suite, key, key.planner, suite.deadlines, 0.0, nullptr);
  // One solve per deadline: OMPL's planner, then carrt's refinement of its path
  // until that deadline, counted from before OMPL's set-up (which so shortens the polish).
  const std::string name = carrt::bench::polish_base(key.planner);
  const carrt::PlannerSettings cs = carrt::bench::planner_settings(suite, key.planner);
  JobOutput out;
  std::vector<carrt::bench::DeadlineRow> rows;
  for (const double d : suite.deadlines) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    std::vector<Point2> pts;
    JobOutput o = solve_ompl(prob, scenario, suite, key, name, {d}, cs.polish, &pts);
    if (o.solved) {
      tbb::task_arena arena(1);
      carrt::PathRefiner<P> refiner(prob, std::move(pts), prob.objective.grid_spacing(), arena);
      refiner.run(
          static_cast<int>(cs.polish_rounds), [&] { return elapsed() >= d; },
          [&] {
            if (refiner.best_total() < o.trace.back().cost)
              o.trace.push_back({elapsed(), o.iterations, refiner.best_total()});
          });
      if (refiner.best_total() < o.cost) {
        // best_points(), not points(): a subdivision may cost a mechanical-work
        // path a hair after its best.
        std::vector<std::vector<double>> path;
        for (const auto& q : refiner.best_points()) path.push_back({q[0], q[1]});
        const carrt::PathCheck check = carrt::check_path(scenario, path);
        if (!check.valid ||
            std::abs(check.cost - refiner.best_total()) > 1e-6 * std::max(1.0, check.cost))
          throw std::runtime_error("job " + key.str() +
                                   ": the polished OMPL path does not check (" +
                                   (check.valid ? "cost " + std::to_string(check.cost) + " vs " +
                                                      std::to_string(refiner.best_total())
                                                : check.problem) +
                                   ")");
        o.cost = check.cost;
        o.path_length = 0;
        for (std::size_t i = 1; i < path.size(); ++i)
          o.path_length += std::hypot(path[i][0] - path[i - 1][0], path[i][1] - path[i - 1][1]);
      }
      o.time_s = elapsed();
      o.rows.back().cost = o.cost;
    }
    o.rows.back().time = o.time_s;
    rows.push_back(o.rows.back());
    out = std::move(o);  // the job's final state is the last (longest) solve's
  }
  out.rows = std::move(rows);
  return out;
}

JobOutput run_ompl_job(const carrt::bench::PreparedScenario& ps, const carrt::bench::Suite& suite,
                       const JobKey& key) {
  const auto* plane = std::get_if<carrt::PlaneScenario>(&ps.scenario);
  if (!plane)
    throw carrt::InputError(
        "job " + key.str() + ": scenario '" + ps.name +
        "' is a joint-space (arm) scenario; the OMPL planners run on 2-D scenarios only");
  if (plane->cost_type == carrt::CostType::Integral)
    return run_on(carrt::make_integral_problem(*plane), *plane, suite, key);
  return run_on(carrt::make_work_problem(*plane), *plane, suite, key);
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  CLI::App app{"carrt_ompl: carrt bench with OMPL " OMPL_VERSION
               " planners (ompl-rrtstar, ompl-informed-rrtstar, "
               "ompl-bitstar, ompl-trrt) next to the carrt planners"};
  app.require_subcommand(1);
  carrt::bench::CliOptions bo;
  auto* bench = app.add_subcommand("bench", "Run a benchmark suite (docs/benchmarks.md)");
  carrt::bench::add_cli_options(*bench, bo);
  // --mpi: the same distributed sweep as `carrt bench --mpi` (docs/cluster.md); every
  // rank runs this binary, so every rank serves the OMPL planners too.
  carrt::bench::MpiOptions bmo;
  carrt::bench::add_mpi_cli_options(*bench, bmo);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return carrt::bench::run_bench_cli(bo, bmo, {carrt::bench::Backend{kPlanners, &run_ompl_job}});
  } catch (const carrt::InputError& e) {
    std::fprintf(stderr, "carrt_ompl: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "carrt_ompl: internal error: %s\n", e.what());
    return 1;
  }
}
