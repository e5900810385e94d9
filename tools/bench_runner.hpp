#pragma once
// The benchmark runner behind `carrt bench` (docs/benchmarks.md): a suite of
// scenarios x planners x seeds, one solve per (scenario, planner, seed) job with
// checkpoints at every deadline, a journal of finished jobs, and the outputs
// (tidy rows, OMPL-compatible logs, summary tables) built from that journal.
//
// Jobs are pure (job -> rows) and independent, so they can run in any order, on
// any number of workers (or, later, MPI ranks): the final files are produced
// from the journal sorted by job key and do not depend on the completion order.
//
//   carrt::bench::Suite suite = carrt::bench::parse_suite(json, base_dir);
//   carrt::bench::RunOptions opt;  opt.out_dir = "out";  opt.jobs = 2;
//   carrt::bench::run_suite(suite, opt, carrt::bench::default_backends());
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "carrt/engine/arm_scenario.hpp"
#include "carrt/engine/errors.hpp"
#include "carrt/engine/result.hpp"
#include "carrt/engine/scenario.hpp"
#include "carrt/engine/settings.hpp"

namespace CLI {
class App;
}

namespace carrt::bench {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// One scenario of a suite: its file and, optionally, its reference cost.
struct ScenarioSpec {
  std::filesystem::path file;   // absolute, or relative to the working directory
  std::optional<double> c_ref;  // > 0; computed with carrt::reference_solve when absent
};

/// A benchmark suite (docs/benchmarks.md, "Suite file"). A plain value; parse_suite
/// validates it, so every field is usable as is. Units: seconds.
struct Suite {
  std::string name = "suite";
  std::vector<ScenarioSpec> scenarios;
  std::vector<std::string> planners;  // names for parse_planner_kind or a Backend
  std::vector<std::uint64_t> seeds;
  std::vector<double> deadlines;     // strictly increasing, > 0; the largest is each job's budget
  unsigned threads_per_job = 1;      // PlannerSettings::threads of each solve
  std::uint64_t max_iterations = 0;  // 0: none; > 0 bounds every job (tests)
  /// Planner setting overrides: {"*": {...}, "<planner>": {...}}, PlannerSettings
  /// field names (docs/planners.md); "*" applies to all, a planner's own block wins.
  nlohmann::json settings = nlohmann::json::object();

  /// The suite as JSON (the journal header stores it, so a resume can check that
  /// it continues the same sweep). Scenario files are written as given.
  nlohmann::json to_json() const;
};

/// Reads a suite document. Relative scenario paths resolve against `base_dir`.
/// Throws InputError naming the field ("suite field 'deadlines[2]': ..."). Pure.
Suite parse_suite(const nlohmann::json& j, const std::filesystem::path& base_dir);
/// parse_suite on a file (its directory is the base); errors name the file.
Suite load_suite(const std::filesystem::path& file);

/// The identity of a job, ordered by (scenario, planner, seed).
struct JobKey {
  std::string scenario;  // the scenario's name
  std::string planner;
  std::uint64_t seed = 0;
  friend auto operator<=>(const JobKey&, const JobKey&) = default;
  friend bool operator==(const JobKey&, const JobKey&) = default;
  /// "scenario/planner/seed", for messages.
  std::string str() const;
};

/// The state of one job at one deadline (one tidy row, before c_ref is known).
struct DeadlineRow {
  double deadline = 0;  // requested, seconds
  double time = 0;      // when recorded (< deadline when the solve ended earlier)
  bool solved = false;
  double cost = kInf;  // best cost then (+inf when unsolved)
  std::uint64_t iterations = 0;
  std::uint64_t vertices_t = 0;
  std::uint64_t vertices_te = 0;
  std::uint64_t ce_extensions = 0;
  std::uint64_t long_extensions = 0;
};

/// Everything one job produces; what a journal line holds.
struct JobOutput {
  JobKey key;
  std::vector<DeadlineRow> rows;  // one per suite deadline, in order
  std::vector<TraceEntry> trace;  // strict improvements of the best cost
  bool solved = false;            // final state
  double cost =
      kInf;  // final cost (carrt: the planner's, checked with check_path; OMPL: recomputed)
  bool path_valid = false;  // check_path accepted the final path
  double path_length = 0;   // metres (plane) or radians (joint space), Euclidean
  std::uint64_t iterations = 0;
  std::uint64_t vertices_te = 0;
  double time_s = 0;                            // solve time
  std::map<std::string, std::string> settings;  // effective planner settings, for the OMPL log

  nlohmann::json to_json() const;
  /// Throws InputError naming the field when `j` is not a job record.
  static JobOutput from_json(const nlohmann::json& j);
};

/// A scenario loaded once for all its jobs (read-only, shared by workers): a
/// plane scenario (P1, P2) or a Nao arm scenario (P3). c_ref stays +inf (unknown)
/// for an arm scenario unless the suite gives one: the reference solver is 2-D.
struct PreparedScenario {
  std::string name;
  std::filesystem::path file;
  Scenario scenario;
  double c_ref = kInf;
};

/// Runs one job. Must be thread-safe and must not depend on other jobs.
using JobFn = std::function<JobOutput(const PreparedScenario&, const Suite&, const JobKey&)>;

/// A set of planner names served by one job function (the carrt planners, or
/// the OMPL planners of carrt_ompl).
struct Backend {
  std::vector<std::string> planners;
  JobFn run;
};

/// The carrt planners: any name parse_planner_kind accepts (so planners added
/// to it later work without changes here), also as "<name>+polish".
JobFn carrt_job_fn();
/// A carrt planner label: a parse_planner_kind name, or that name followed by
/// "+polish" (the planner with PlannerSettings::polish, a separate row set so
/// one suite compares both). Throws InputError for anything else.
struct CarrtLabel {
  PlannerKind kind;
  bool polish;
};
CarrtLabel parse_carrt_label(const std::string& label);
/// Whether `label` names a polished planner: "<planner>+polish" (carrt's or a
/// backend's, e.g. carrt_ompl's "ompl-rrtstar+polish").
inline constexpr std::string_view kPolishSuffix = "+polish";
bool is_polish_label(const std::string& label);
/// The planner name of a polish label ("carrt-w+polish" -> "carrt-w").
std::string polish_base(const std::string& label);
/// The polish share of a "+polish" label whose settings do not set one.
inline constexpr double kDefaultPolishShare = 0.2;
/// PlannerSettings from the suite's overrides for `planner` (the "*" block, then
/// the planner's own). Throws InputError naming "settings.<block>.<field>".
PlannerSettings planner_settings(const Suite& suite, const std::string& planner);

/// One carrt job: a solve with time_limit = the largest deadline and
/// checkpoints_s = the deadlines, seed and threads from the suite; the final
/// path is re-costed with check_path. A "+polish" label runs one solve per
/// deadline instead (each polishes at the end of its own budget), every path
/// re-costed.
JobOutput run_carrt_job(const PreparedScenario& s, const Suite& suite, const JobKey& key);

/// Every job of the suite in key order. `names[i]` is the name of scenario i.
std::vector<JobKey> suite_jobs(const Suite& suite, const std::vector<std::string>& names);

// ---- journal -------------------------------------------------------------------

/// What a journal file holds: its header and the finished jobs, first record of
/// each key kept (a duplicate is dropped), in file order.
struct JournalContents {
  nlohmann::json header;
  std::vector<JobOutput> jobs;
  std::uintmax_t good_bytes = 0;  // length of the file up to the last complete line
};

/// Reads `file`; a torn last line (a job killed while writing) is ignored, a
/// malformed line elsewhere is an InputError naming the line.
JournalContents read_journal(const std::filesystem::path& file);

/// Appends one JSON line per finished job with a single write(2) on an O_APPEND
/// descriptor, so a killed process leaves whole lines. Thread-safe.
class Journal {
 public:
  /// Creates `file` with `header` as its first line, or (append = true) opens an
  /// existing journal, cutting a torn last line off first.
  Journal(const std::filesystem::path& file, const nlohmann::json& header, bool append,
          std::uintmax_t good_bytes = 0);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  void append(const JobOutput& job);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---- statistics ----------------------------------------------------------------

/// Quantile q in [0, 1] of `v` by linear interpolation between order statistics
/// (numpy's default); +inf values (unsolved runs) sort last. NaN for an empty v.
double quantile(std::vector<double> v, double q);

/// One line of summary.csv: a (scenario, planner, deadline) over seeds.
struct SummaryRow {
  std::string scenario, planner;
  double deadline = 0;
  double c_ref = kInf;
  std::size_t runs = 0, solved = 0;
  double cost_median = kInf, cost_q1 = kInf, cost_q3 = kInf;  // unsolved counted as +inf
  double gap_median = kInf, gap_q1 = kInf, gap_q3 = kInf;
  double cost_mean = kInf, cost_std = kInf;  // over the solved runs only
  // Per (scenario, planner), repeated on each deadline's row: median over runs of
  // the time to the first solution and to within 5 % / 1 % of c_ref (+inf if
  // not reached; from the anytime trace), and how many runs reached it.
  double t_first = kInf, t_5pct = kInf, t_1pct = kInf;
  std::size_t n_first = 0, n_5pct = 0, n_1pct = 0;
};

/// Summary rows in (scenario, planner, deadline) order from job outputs (any
/// order) and c_ref by scenario name.
std::vector<SummaryRow> summarize(const std::vector<JobOutput>& jobs,
                                  const std::map<std::string, double>& c_ref);

// ---- outputs -------------------------------------------------------------------

/// Writes rows.csv, rows.json, traces.csv, summary.csv, summary.md and
/// ompl/<scenario>.log into `out_dir` from the jobs (sorted by key first).
/// `header` is the journal header (host, start time, suite).
void write_outputs(const std::filesystem::path& out_dir, const nlohmann::json& header,
                   std::vector<JobOutput> jobs, const std::map<std::string, double>& c_ref,
                   const std::vector<PreparedScenario>& scenarios);

/// The OMPL 1.5 benchmark log (ompl::tools::Benchmark::saveResultsToStream's
/// format) of one scenario's jobs, sorted by key.
std::string ompl_log(const PreparedScenario& scenario, const nlohmann::json& header,
                     const std::vector<const JobOutput*>& jobs);

// ---- running -------------------------------------------------------------------

/// Planner name -> job function: a backend's if one names it, else the carrt
/// planners (any name parse_planner_kind accepts). Throws InputError naming
/// "planners[i]" for an unknown name, before any job runs.
std::map<std::string, JobFn> job_functions(const Suite& suite,
                                           const std::vector<Backend>& backends);
/// Loads every scenario of the suite once. Throws InputError for a scenario that
/// does not load, or two scenarios with the same name (names key the jobs and files).
std::vector<PreparedScenario> prepare_scenarios(const Suite& suite);
/// c_ref of every scenario (sets PreparedScenario::c_ref too): the suite's value,
/// else `out_dir`/c_ref.json when it holds one for the same file, else
/// reference_solve with `threads` workers, written back to that cache.
std::map<std::string, double> resolve_c_ref(const Suite& suite,
                                            std::vector<PreparedScenario>& scenarios,
                                            const std::filesystem::path& out_dir, unsigned threads);
/// The suite's planners resolved to job functions and its scenarios loaded once
/// (names unique), as run_suite runs them; an MPI worker rank runs jobs with it.
struct PreparedSuite {
  std::map<std::string, JobFn> fn_of;       // planner name -> job function
  std::vector<PreparedScenario> scenarios;  // suite order; c_ref not resolved (+inf)
  std::vector<std::string> names;           // names[i] of scenarios[i]
  /// Runs one job of the suite (thread-safe, as the job functions are).
  JobOutput run(const Suite& suite, const JobKey& key) const;
};

/// Throws InputError for a planner no backend and no carrt planner knows, an
/// unreadable scenario, or two scenarios with one name.
PreparedSuite prepare_suite(const Suite& suite, const std::vector<Backend>& backends);

/// Replaces run_suite's local oneTBB loop (the MPI master, bench_mpi.hpp): runs at
/// most `n_run` of `todo` (key order), with `run` for a job run in this process
/// (thread-safe) and `record` for every finished job (journal and progress; call
/// it from one thread at a time). Returns how many jobs were recorded.
using JobLoop = std::function<std::size_t(const std::vector<JobKey>& todo, std::size_t n_run,
                                          const std::function<JobOutput(const JobKey&)>& run,
                                          const std::function<void(const JobOutput&)>& record)>;

struct RunOptions {
  std::filesystem::path out_dir;
  unsigned jobs = 0;           // parallel jobs; 0: all cores
  bool resume = false;         // continue the journal in out_dir
  bool progress = true;        // progress bar on stderr
  std::size_t stop_after = 0;  // > 0: stop after this many new jobs (exit code 3), as if killed
  JobLoop loop;                // empty: oneTBB over `jobs` local workers
};

struct RunReport {
  std::size_t total = 0, skipped = 0, ran = 0;
  bool complete = false;  // every job is in the journal and the outputs were written
  double wall_s = 0;
};

/// Resolves c_ref (suite, then out_dir/c_ref.json, else reference_solve, cached
/// there), runs every job not yet in the journal over `jobs` workers, and writes
/// the outputs when all are done. Throws InputError for a bad suite, an unknown
/// planner, an existing journal without `resume`, or a journal of another suite.
RunReport run_suite(const Suite& suite, const RunOptions& options,
                    const std::vector<Backend>& backends);

// ---- command line --------------------------------------------------------------

struct CliOptions {
  std::string suite_file;
  bool quick = false, full = false;
  std::vector<std::string> scenarios, planners;
  std::uint64_t seeds = 0;  // 0: from the suite
  std::vector<double> deadlines;
  unsigned threads_per_job = 0;  // 0: from the suite
  std::uint64_t iterations = 0;
  std::string scenario_dir;
  RunOptions run;
  bool no_progress = false;
};

/// Adds the options of `carrt bench` to `sub` (shared by carrt and carrt_ompl).
void add_cli_options(CLI::App& sub, CliOptions& o);
/// The suite the options describe: a preset or a suite file, then flag
/// overrides. Planners a preset names but no backend knows (scerrt, tcerrt on a
/// build without them) are dropped with a note on stderr.
Suite suite_from_cli(const CliOptions& o, const std::vector<Backend>& backends);
/// Runs `carrt bench`: 0 done, 3 stopped early (--stop-after). Throws InputError.
int run_cli(const CliOptions& o, const std::vector<Backend>& backends);
/// The end-of-sweep report shared by the local and the MPI runs: a line on stdout
/// and 0 when complete, the --resume hint on stderr and 3 when stopped early.
/// `where` follows the job counts ("" or " on 4 MPI ranks").
int report_end(const RunReport& r, const std::filesystem::path& out_dir, const std::string& where);

/// The preset suites over scenario_dir (the source tree's scenarios/ by default).
Suite quick_suite(const std::filesystem::path& scenario_dir);
Suite full_suite(const std::filesystem::path& scenario_dir);

}  // namespace carrt::bench
