// The carrt command line: plan on a scenario, generate GP scenarios, draw a plan.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "bench_mpi.hpp"
#include "bench_runner.hpp"
#include "carrt/engine/api.hpp"
#include "carrt/engine/reference.hpp"
#include "carrt/kernels/rng.hpp"
#include "cli_checks.hpp"

extern "C" {
extern char** environ;  // for posix_spawnp
}

namespace {

struct PlanOptions {
  std::string scenario;
  std::string planner = "carrt-w";
  double time = 2.0;
  std::uint64_t iterations = 0;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  std::string out;
  std::string dump_tree;
  std::string trace_file;
  std::uint64_t profile_every = 0;
  bool profile = false;
  bool quiet = false;
  carrt::PlannerSettings settings;
};

struct GenOptions {
  std::uint64_t seed = 1;
  std::string name;
  std::string out_dir = ".";
  std::string type = "integral";
  int obstacles = 0;
  double length_scale = 3.0;
  double resolution = 0.1;
  double half_size = 15.0;
  double height = 1.5;
};

struct ReferenceOptions {
  std::string scenario;
  std::string out;
  carrt::ReferenceSettings settings;
};

// The near-optimal reference cost c_ref and its path.
/// Writes `text` to `path` and checks that it reached the file (a full disk or
/// a read-only pseudo-file fails only when the buffer is flushed).
void write_text_file(const std::string& path, const std::string& text, const char* option) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw carrt::InputError(std::string(option) + ": cannot write '" + path + "'");
  out << text;
  out.close();
  if (!out)
    throw carrt::InputError(std::string(option) + ": writing '" + path + "' failed (" +
                            std::strerror(errno) + ")");
}

int run_reference(const ReferenceOptions& o) {
  const carrt::Scenario any = carrt::load_any_scenario(o.scenario);
  if (!std::holds_alternative<carrt::PlaneScenario>(any))
    throw carrt::InputError("reference: '" + o.scenario +
                            "' is an arm scenario; the reference solver handles 2-D plane "
                            "scenarios only");
  const auto& scenario = std::get<carrt::PlaneScenario>(any);
  o.settings.validate();
  const carrt::ReferenceResult r = carrt::reference_solve(scenario, o.settings);
  const bool solved = std::isfinite(r.cost);
  nlohmann::json j;
  j["carrt_version"] = carrt::version();
  j["scenario"] = scenario.name;
  j["solver"] = "reference";
  j["solved"] = solved;
  j["cost"] = solved ? nlohmann::json(r.cost) : nlohmann::json(nullptr);
  j["lattice_cost"] =
      std::isfinite(r.lattice_cost) ? nlohmann::json(r.lattice_cost) : nlohmann::json(nullptr);
  j["lattice_nodes"] = r.lattice_nodes;
  j["neighbourhood"] = o.settings.neighbourhood;
  j["spacing"] = o.settings.spacing;
  j["time_s"] = r.time_s;
  j["path"] = r.path;
  j["trace"] = nlohmann::json::array();
  if (solved) j["trace"].push_back({{"t", r.time_s}, {"iterations", 0}, {"cost", r.cost}});
  if (!o.out.empty()) write_text_file(o.out, j.dump(1) + '\n', "--out");
  if (solved) {
    std::printf("%s: c_ref %.6f (lattice %.6f, %zu nodes, %.2f s)\n", scenario.name.c_str(), r.cost,
                r.lattice_cost, r.lattice_nodes, r.time_s);
  } else {
    std::printf("%s: the goal is unreachable on the lattice (%.2f s)\n", scenario.name.c_str(),
                r.time_s);
  }
  return 0;
}

struct RenderOptions {
  std::string scenario;
  std::string result;
  std::string out;
  std::string tree;
  std::string title;
  unsigned width = 0;   // pixels; 0: render.py's default
  unsigned height = 0;  // pixels; 0: from the map's aspect ratio
  bool has_tree = false;
  bool has_title = false;
};

// The best cost known at each of a few deadlines, read off the anytime trace.
void print_table(const carrt::PlanResult& r, double budget) {
  std::printf("%10s %12s %12s\n", "time [s]", "iterations", "best cost");
  const double marks[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1,   2,
                          5,    10,   20,   50,  100, 200, 500, 1000};
  for (double t : marks) {
    if (t > budget * 1.0000001) break;
    const carrt::TraceEntry* last = nullptr;
    for (const auto& e : r.trace)
      if (e.t <= t) last = &e;
    if (last)
      std::printf("%10.3g %12llu %12.6g\n", t, static_cast<unsigned long long>(last->iterations),
                  last->cost);
    else
      std::printf("%10.3g %12s %12s\n", t, "-", "no solution");
  }
  std::printf("%10.3g %12llu %12s\n", r.stats.time_s,
              static_cast<unsigned long long>(r.stats.iterations),
              r.solved ? std::to_string(r.cost).c_str() : "no solution");
}

int run_plan(const PlanOptions& o) {
  if (!(o.time > 0) || !std::isfinite(o.time))
    throw carrt::InputError("--time: must be finite and > 0 seconds");
  if (o.threads > carrt::kMaxThreads)
    throw carrt::InputError(std::string("--threads: ") + carrt::kMaxThreadsRule);
  // The task runtime's one-time start belongs to the process, not to the solve:
  // started before the scenario is read, it stays out of the budget, as in an
  // application that plans repeatedly (docs/parallel.md).
  const carrt::WorkerThreads workers(o.threads);
  const carrt::Scenario scenario = carrt::load_any_scenario(o.scenario);  // a plane or arm scenario
  const std::string& scenario_name = carrt::scenario_name(scenario);
  const carrt::PlannerKind kind = carrt::parse_planner_kind(o.planner);
  carrt::PlannerSettings s = o.settings;
  s.time_limit_s = o.time;
  if (o.iterations > 0) s.max_iterations = o.iterations;
  s.seed = o.seed;
  s.threads = o.threads;
  s.record_tree = !o.dump_tree.empty();
  s.profile = o.profile || o.profile_every > 0 || !o.trace_file.empty();
  s.profile_every = o.profile_every;
  s.trace = !o.trace_file.empty();
  s.validate(kind);
  const carrt::PlanResult r = carrt::plan(scenario, kind, s);
  const nlohmann::json j = carrt::result_to_json(r, scenario_name, kind, s);
  if (!o.out.empty()) write_text_file(o.out, j.dump(1) + '\n', "--out");
  if (!o.trace_file.empty())
    write_text_file(o.trace_file, carrt::trace_to_json(r.phase_trace).dump() + '\n', "--trace");
  if (!o.dump_tree.empty())
    write_text_file(o.dump_tree, carrt::tree_to_json(r.tree).dump() + '\n', "--dump-tree");
  if (!o.quiet) {
    std::printf("scenario %s, planner %s, seed %llu, budget %g s\n", scenario_name.c_str(),
                o.planner.c_str(), static_cast<unsigned long long>(o.seed), o.time);
    print_table(r, o.time);
    std::printf("vertices: T %llu, T_e %llu; CE extensions %llu\n",
                static_cast<unsigned long long>(r.stats.vertices_t),
                static_cast<unsigned long long>(r.stats.vertices_te),
                static_cast<unsigned long long>(r.stats.ce_extensions));
    if (!o.out.empty()) std::printf("result: %s\n", o.out.c_str());
  }
  return 0;
}

int run_gen(const GenOptions& o) {
  if (o.name.empty()) throw carrt::InputError("--name: required");
  // The name is a file stem inside --out-dir: '/abs' or '../x' wrote outside it
  // and left a scenario pointing at a grid that is not where it says.
  if (o.name.find_first_of("/\\") != std::string::npos || o.name == "." || o.name == ".." ||
      o.name.size() > 200)
    throw carrt::InputError(
        "--name: must be a file name without '/' or '\\' (not '.' or '..'), at most 200 "
        "characters; use --out-dir for the directory");
  if (o.type != "integral" && o.type != "mechanical_work")
    throw carrt::InputError("--type: expected integral or mechanical_work");
  // Start and goal are drawn 1 from the border and at least half-size apart: below 2 that may never
  // happen.
  if (!(o.half_size >= 2 && o.half_size <= 1e6))
    throw carrt::InputError("--half-size: must be in [2, 10^6]");
  if (!(o.length_scale > 0) || !std::isfinite(o.length_scale))
    throw carrt::InputError("--length-scale: must be finite and > 0");
  if (o.type == "mechanical_work" && !(o.height > 0 && o.height <= 1e6))
    throw carrt::InputError("--height: must be in (0, 10^6] (the terrain's height span)");
  if (!(o.resolution > 0) || o.resolution > o.half_size)
    throw carrt::InputError("--resolution: must be in (0, half-size]");
  if (!(2 * o.half_size / o.resolution + 1 <= 5001))
    throw carrt::InputError(
        "--resolution: too fine for --half-size (more than 5001 grid points along an axis)");
  if (o.obstacles < 0 || o.obstacles > 100)
    throw carrt::InputError("--obstacles: must be in [0, 100]");
  const double L = o.half_size;
  const double b[2][2] = {{-L, L}, {-L, L}};
  const bool work = o.type == "mechanical_work";
  const auto grid = carrt::gaussian_process_grid(o.seed, o.length_scale, o.resolution, b,
                                                 work ? 0.0 : 0.05, work ? o.height : 1.05);
  carrt::kernels::Rng rng(o.seed, 0x5CE7);
  // Start and goal: random, at least a full half-width apart, 1 m from the border.
  double sx, sy, gx, gy;
  do {
    sx = rng.uniform(-L + 1, L - 1);
    sy = rng.uniform(-L + 1, L - 1);
    gx = rng.uniform(-L + 1, L - 1);
    gy = rng.uniform(-L + 1, L - 1);
  } while (std::hypot(gx - sx, gy - sy) < L);
  nlohmann::json obstacles = nlohmann::json::array();
  for (int placed = 0, tries = 0; placed < o.obstacles && tries < 10000; ++tries) {
    const double w = rng.uniform(0.1, 0.27) * L, h = rng.uniform(0.1, 0.27) * L;
    const double cx = rng.uniform(-L + w, L - w), cy = rng.uniform(-L + h, L - h);
    auto clear = [&](double px, double py) {
      return std::abs(px - cx) > w / 2 + 1.5 || std::abs(py - cy) > h / 2 + 1.5;
    };
    if (!clear(sx, sy) || !clear(gx, gy)) continue;
    obstacles.push_back(
        {{"type", "box"}, {"min", {cx - w / 2, cy - h / 2}}, {"max", {cx + w / 2, cy + h / 2}}});
    ++placed;
  }
  std::filesystem::create_directories(o.out_dir);
  const std::string csv = o.name + (work ? "-height.csv" : "-cost.csv");
  carrt::write_grid_csv(std::filesystem::path(o.out_dir) / csv, grid);
  nlohmann::json j;
  j["name"] = o.name;
  j["space"] = {{"type", "plane"}, {"bounds", {{-L, L}, {-L, L}}}};
  j["start"] = {sx, sy};
  j["goal"] = {{"center", {gx, gy}}, {"radius", 1.0}};
  j["obstacles"] = obstacles;
  j["robot"] = {{"type", "unicycle"}, {"speed", 2.0}, {"dt", 0.01}};
  nlohmann::json map = {{"file", csv}, {"bounds", {{-L, L}, {-L, L}}}};
  if (work) {
    j["cost"] = {{"type", "mechanical_work"},
                 {"epsilon", 0.01},
                 {"mass", 9.0},
                 {"mu", 0.001},
                 {"rho", 1.22},
                 {"area", 0.087},
                 {"cd", 0.05},
                 {"speed", 2.0},
                 {"map", map}};
  } else {
    j["cost"] = {{"type", "integral"}, {"epsilon", 0.01}, {"map", map}};
  }
  j["generator"] = {{"tool", "carrt gen"},
                    {"seed", o.seed},
                    {"length_scale", o.length_scale},
                    {"resolution", o.resolution}};
  const auto json_path = std::filesystem::path(o.out_dir) / (o.name + ".json");
  write_text_file(json_path.string(), j.dump(2) + '\n', "--out-dir");
  carrt::load_scenario(json_path);  // what we write must load
  std::printf("%s\n", json_path.string().c_str());
  return 0;
}

// tools/render.py: the source tree's copy (CARRT_RENDER_SCRIPT, fixed at compile
// time) if it still exists, else the installed one next to the executable,
// <exe dir>/../share/carrt/render.py. Empty when neither exists.
std::filesystem::path find_render_script(const char* argv0) {
  namespace fs = std::filesystem;
  std::error_code ec;
#ifdef CARRT_RENDER_SCRIPT
  if (fs::is_regular_file(CARRT_RENDER_SCRIPT, ec)) return CARRT_RENDER_SCRIPT;
#endif
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) exe = fs::absolute(argv0, ec);
  const fs::path installed =
      (exe.parent_path() / ".." / "share" / "carrt" / "render.py").lexically_normal();
  if (fs::is_regular_file(installed, ec)) return installed;
  return {};
}

// Runs `python3 render.py ...` (or $CARRT_PYTHON) without a shell, so no argument
// needs quoting, and returns its exit status: 0 written, 2 bad input, 3 matplotlib missing.
int run_render(const RenderOptions& o, const char* argv0) {
  // matplotlib's rasteriser overflows on a one-line title of ~10^4 characters.
  if (o.has_title && o.title.size() > 500)
    throw carrt::InputError("--title: at most 500 characters");
  const std::filesystem::path script = find_render_script(argv0);
  if (script.empty()) {
    std::fprintf(
        stderr,
        "carrt: error: cannot find render.py (neither %s nor <exe dir>/../share/carrt/render.py)\n",
#ifdef CARRT_RENDER_SCRIPT
        CARRT_RENDER_SCRIPT
#else
        "the source tree"
#endif
    );
    return 1;
  }
  const char* env_python = std::getenv("CARRT_PYTHON");
  const std::string python = env_python && *env_python ? env_python : "python3";
  std::vector<std::string> args = {python, script.string(), o.scenario, o.result, "--out", o.out};
  if (o.has_tree) args.insert(args.end(), {"--tree", o.tree});
  if (o.has_title) args.insert(args.end(), {"--title", o.title});
  if (o.width > 0) args.insert(args.end(), {"--width", std::to_string(o.width)});
  if (o.height > 0) args.insert(args.end(), {"--height", std::to_string(o.height)});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    std::fprintf(stderr, "carrt: error: cannot run %s: %s\n", python.c_str(), std::strerror(rc));
    return 1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      std::fprintf(stderr, "carrt: error: waiting for %s: %s\n", python.c_str(),
                   std::strerror(errno));
      return 1;
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  std::fprintf(stderr, "carrt: error: %s %s was killed by signal %d\n", python.c_str(),
               script.c_str(), WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"carrt: cost-aware sampling-based motion planning (RRT, RRT*, CARRT*)"};
  app.set_version_flag("--version", std::string("carrt ") + carrt::version());
  app.require_subcommand(1);

  PlanOptions po;
  auto* plan = app.add_subcommand("plan", "Plan on a scenario file and write the result JSON");
  plan->add_option("scenario", po.scenario, "Scenario JSON file")->required();
  plan->add_option("--planner", po.planner, "rrt, rrtstar, carrt-w, carrt-m, scerrt or tcerrt")
      ->capture_default_str();
  plan->add_option("--time", po.time, "Wall-clock budget in seconds (> 0)")->capture_default_str();
  plan->add_option("--iterations", po.iterations, "Iteration limit (0: none)")
      ->check(carrt::cli::non_negative_integer());
  plan->add_option("--seed", po.seed, "Random seed")
      ->check(carrt::cli::non_negative_integer())
      ->capture_default_str();
  plan->add_option("--threads", po.threads,
                   "Worker threads growing the trees (0: all cores; with --iterations the result "
                   "does not depend on it)");
  plan->add_option("--max-vertices", po.settings.max_vertices,
                   "Cap on |V_e| (0: none); at the cap iterations only rewire existing vertices")
      ->check(carrt::cli::non_negative_integer());
  plan->add_option("--polish", po.settings.polish,
                   "Share of the budget for refining the best path at the end, in [0, 1) (0: "
                   "off; 2-D scenarios only)")
      ->capture_default_str();
  plan->add_option("--polish-rounds", po.settings.polish_rounds,
                   "At most this many refinement rounds (with --polish)")
      ->check(carrt::cli::non_negative_integer())
      ->capture_default_str();
  plan->add_option("--out", po.out, "Write the result JSON here");
  plan->add_flag("--quiet", po.quiet, "Print nothing on success");
  plan->add_option(
      "--trace", po.trace_file,
      "Write the phases as a Chrome trace-event JSON file (chrome://tracing, ui.perfetto.dev); "
      "bounded: the first 200 iterations, then at doubling strides");
  plan->add_option("--profile-every", po.profile_every,
                   "Add a cumulative profile snapshot every N iterations to the result "
                   "(\"profile_samples\")")
      ->check(carrt::cli::non_negative_integer());
  plan->add_flag(
      "--profile", po.profile,
      "Time the phases: per-phase time, calls and items under \"profile\" in the result");
  plan->add_option("--dump-tree", po.dump_tree,
                   "Write both trees (T and T_e) as JSON here, for `carrt render --tree`");
  plan->add_option("--range", po.settings.range, "Steering range rho")->capture_default_str();
  plan->add_option("--rewire-factor", po.settings.rewire_factor,
                   "gamma / gamma* of Theorem 3 (0: 1.5 for rrtstar, carrt-w, carrt-m in 2-D and "
                   "on the arms; else 1.1)")
      ->capture_default_str();
  plan->add_option("--max-near-radius", po.settings.max_near_radius,
                   "Cap on Near's radius, metres (0: none)")
      ->capture_default_str();
  plan->add_option("--goal-bias", po.settings.goal_bias, "Probability of sampling the goal")
      ->capture_default_str();
  plan->add_option("--goal-shell", po.settings.goal_shell,
                   "Goal samples in the outer shell of this share of the goal radius (0: on the "
                   "boundary, 1: anywhere in the goal region)")
      ->capture_default_str();
  plan->add_option("--ce-threshold", po.settings.ce_threshold, "eta: long-extension distance")
      ->capture_default_str();
  plan->add_option("--ce-primitives", po.settings.ce_primitives, "m: primitives per CE path")
      ->capture_default_str();
  plan->add_option("--ce-samples", po.settings.ce_samples, "N_t: CE samples per iteration")
      ->capture_default_str();
  plan->add_option("--ce-iterations", po.settings.ce_iterations,
                   "N_iter: CE iterations per CE_Extend (0: 10 for carrt-w, 3 for carrt-m)")
      ->capture_default_str();
  plan->add_option("--ce-elite", po.settings.ce_elite, "eta_b: elite fraction by cost")
      ->capture_default_str();
  plan->add_option("--ce-elite-near", po.settings.ce_elite_near,
                   "eta_a: fraction kept by terminal distance")
      ->capture_default_str();
  plan->add_option(
          "--checkpoints", po.settings.checkpoints_s,
          "Record best cost, iterations and tree sizes at these times, seconds (e.g. 0.1,1,10)")
      ->delimiter(',');
  plan->add_option("--ce-sampling-share", po.settings.ce_sampling_share,
                   "scerrt/tcerrt: share of samples from the CE density (p_ce)")
      ->capture_default_str();
  plan->add_option("--ce-sampling-elite", po.settings.ce_sampling_elite,
                   "scerrt/tcerrt: elite share of the archived goal paths")
      ->capture_default_str();
  plan->add_option("--ce-sampling-smoothing", po.settings.ce_sampling_smoothing,
                   "scerrt/tcerrt: smoothing alpha of the refitted density")
      ->capture_default_str();
  plan->add_option("--ce-sampling-min-sigma", po.settings.ce_sampling_min_sigma,
                   "scerrt/tcerrt: floor on the density's std. dev.")
      ->capture_default_str();
  plan->add_option("--ce-sampling-archive", po.settings.ce_sampling_archive,
                   "scerrt/tcerrt: distinct goal paths kept")
      ->capture_default_str();
  plan->add_option("--scerrt-components", po.settings.scerrt_components,
                   "scerrt: mixture components")
      ->capture_default_str();
  plan->add_option("--tcerrt-waypoints", po.settings.tcerrt_waypoints,
                   "tcerrt: waypoints per sampled trajectory")
      ->capture_default_str();

  GenOptions go;
  ReferenceOptions refo;
  auto* reference = app.add_subcommand(
      "reference",
      "Near-optimal reference cost c_ref of a scenario: Dijkstra on a lattice with "
      "exact edge costs, then local refinement of the path");
  reference->add_option("scenario", refo.scenario, "Scenario JSON file")->required();
  reference->add_option("--out", refo.out, "Write the reference result (path, cost) as JSON here");
  reference
      ->add_option("--spacing", refo.settings.spacing,
                   "Lattice spacing (0: the map's grid spacing)")
      ->capture_default_str();
  reference
      ->add_option("--neighbourhood", refo.settings.neighbourhood, "Lattice moves: 8, 16 or 32")
      ->capture_default_str();
  reference
      ->add_option("--refine-rounds", refo.settings.refine_rounds,
                   "Refinement rounds (0: lattice path only)")
      ->capture_default_str();
  reference->add_option("--threads", refo.settings.threads,
                        "Worker threads (0: all cores; the result does not depend on it)");

  auto* gen =
      app.add_subcommand("gen", "Write a Gaussian-process scenario (grid CSV + JSON) from a seed");
  gen->add_option("--seed", go.seed, "Random seed of the map, start, goal and obstacles")
      ->check(carrt::cli::non_negative_integer())
      ->capture_default_str();
  gen->add_option("--name", go.name, "Scenario name (file stem)")->required();
  gen->add_option("--out-dir", go.out_dir, "Output directory")->capture_default_str();
  gen->add_option("--type", go.type, "integral (P1 costmap) or mechanical_work (P2 terrain)")
      ->capture_default_str();
  gen->add_option("--obstacles", go.obstacles, "Number of random boxes")->capture_default_str();
  gen->add_option("--length-scale", go.length_scale, "GP squared-exponential length scale")
      ->capture_default_str();
  gen->add_option("--resolution", go.resolution, "Grid spacing")->capture_default_str();
  gen->add_option("--half-size", go.half_size, "The plane is [-h, h]^2")->capture_default_str();
  gen->add_option("--height", go.height, "Terrain: heights span [0, height]")
      ->capture_default_str();

  RenderOptions ro;
  auto* render = app.add_subcommand(
      "render", "Draw a plan (map, obstacles, path, trees) as PNG or SVG with tools/render.py");
  render->add_option("scenario", ro.scenario, "Scenario JSON file")->required();
  render->add_option("result", ro.result, "Result JSON of `carrt plan --out`")->required();
  render->add_option("--out", ro.out, "Picture to write (.png or .svg)")->required();
  auto* tree_opt =
      render->add_option("--tree", ro.tree, "Trees JSON of `carrt plan --dump-tree` (same run)");
  auto* title_opt =
      render->add_option("--title", ro.title, "Heading line (default: scenario and planner)");
  render->add_option("--width", ro.width, "PNG width in pixels (default 900)");
  render->add_option("--height", ro.height,
                     "PNG height in pixels (default: from the map's aspect ratio)");
  render->footer(
      "Runs python3 (or $CARRT_PYTHON) with matplotlib. Exit code 2: bad or mismatched input.");

  carrt::bench::CliOptions bo;
  auto* bench = app.add_subcommand(
      "bench",
      "Benchmark suite: scenarios x planners x seeds, one solve per job with checkpoints at "
      "every deadline; rows, summary and OMPL logs in --out (docs/benchmarks.md)");
  carrt::bench::add_cli_options(*bench, bo);
  carrt::bench::MpiOptions bmo;
  carrt::bench::add_mpi_cli_options(*bench, bmo);
  bench->footer(
      "Exit codes: 0 done, 2 bad input, 3 stopped early (--stop-after; continue with --resume).");
  // CLI11 2.1 reads an empty value as 0 (numbers) or as "not given" (paths: `--out ''`
  // wrote nothing, without a word). It drops empty list entries (`--deadlines 0.1,,1`)
  // before any check sees them; that one is harmless.
  for (auto* sub : {plan, reference, gen, render, bench})
    for (auto* opt : sub->get_options())
      if (opt->get_type_size() > 0 && opt != title_opt) opt->check(carrt::cli::non_empty());

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*plan) return run_plan(po);
    if (*gen) return run_gen(go);
    if (*reference) return run_reference(refo);
    if (*bench) return carrt::bench::run_bench_cli(bo, bmo, {});
    if (*render) {
      ro.has_tree = tree_opt->count() > 0;
      ro.has_title = title_opt->count() > 0;
      return run_render(ro, argv[0]);
    }
  } catch (const carrt::InputError& e) {
    std::fprintf(stderr, "carrt: error: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // Output directories and paths the user named (gen --out-dir, bench --out ...):
    // the message carries the path and the system's reason.
    std::fprintf(stderr, "carrt: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "carrt: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
