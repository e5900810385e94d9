#pragma once
// Planner settings: a plain struct with the defaults of the paper's Table I.
// Parameter names follow OMPL where one exists (range, rewire_factor, goal_bias).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace carrt {

/// The planners of docs/planners.md, all run by carrt::Planner: RRT, RRT*,
/// CARRT*(W) (cross-entropy extensions with waypoint primitives), CARRT*(M)
/// (unicycle motion primitives) and the baselines SCERRT* and TCERRT* (RRT*
/// with cross-entropy sampling in state space / trajectory space).
enum class PlannerKind { Rrt, RrtStar, CarrtW, CarrtM, Scerrt, Tcerrt };

/// "rrt", "rrtstar", "carrt-w", "carrt-m", "scerrt", "tcerrt". Throws InputError for anything else.
/// Case-sensitive. Thread-safe (no state); O(1).
PlannerKind parse_planner_kind(std::string_view name);
/// The CLI name of `kind`, the inverse of parse_planner_kind. The view refers to
/// static storage. Thread-safe; O(1).
std::string_view planner_name(PlannerKind kind);

/// The most worker threads a setting may ask for. More than the machine's cores
/// only oversubscribes it (oneTBB runs at most its own limit at once), and
/// Debian 12's oneTBB (2021.8) crashes tearing down an arena of 100 000 slots
/// (65 536 work), so larger requests are refused as input errors.
inline constexpr unsigned kMaxThreads = 1024;
/// The rule every thread-count error states, after the option or setting it names.
inline constexpr const char* kMaxThreadsRule = "must be <= 1024 (0: all cores)";

/// Everything a solve needs besides the problem: stopping criteria, seed, worker
/// threads and the RRT* / CARRT* parameters (docs/planners.md lists them all).
/// Units: seconds (time_limit_s), metres (range, ce_threshold), radians and
/// rad/s (u_max, ce_heading_sigma); the CE shares are fractions in (0, 1].
/// A plain value type: copy it freely; reading one object from several threads
/// is safe. plan() and Planner validate it, so calling validate() is optional.
struct PlannerSettings {
  // Stopping: whichever comes first. time_limit_s <= 0 is invalid.
  double time_limit_s = 1.0;
  std::uint64_t max_iterations = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t seed = 1;
  // Workers growing the trees (and evaluating CE samples); 0 = all cores; <= kMaxThreads.
  unsigned threads = 0;
  bool record_tree = false;  // copy both trees into PlanResult::tree
  // Per-phase time / calls / items in PlanResult::profile. Off by default: its clock
  // reads cost 3-5 % of a CARRT* solve and ~20 % of RRT's tiny iterations
  // (docs/performance.md); build with -DCARRT_PROFILING=OFF to compile it out.
  bool profile = false;
  std::uint64_t profile_every = 0;  // > 0: a cumulative snapshot every this many iterations
  bool trace = false;               // record phase begin/end events (bounded, see docs)
  std::uint64_t trace_full_iterations = 200;  // traced in full; later ones at doubling strides
  // Times (seconds since the solve started, increasing, each > 0) at which the
  // solve records a Checkpoint (best cost, iterations, tree sizes) in
  // PlanResult::checkpoints: one run gives the state at every deadline of a benchmark.
  std::vector<double> checkpoints_s;
  // Memory bound: once |V_e| reaches max_vertices (root included) no vertex is
  // added; iterations then only rewire existing vertices (0 = unlimited).
  std::uint64_t max_vertices = 0;
  // Parallel growth: samples speculated per round against the frozen trees
  // (0: adaptive, up to 16 per worker). Results do not depend on it (docs/parallel.md).
  unsigned round_samples = 0;
  // Polish (2-D scenarios only, off by default: the paper's planners do not
  // have it). With polish = f > 0 the trees grow for the first (1 - f) of the
  // time budget, or past it until a first solution; then the best path is
  // locally refined under the exact cost (the reference solver's refinement:
  // shortcuts, subdivision, pattern search) until the deadline or
  // polish_rounds rounds. The reported path is the better of the two; the
  // trees do not change. An iteration-limited solve polishes after its last
  // iteration, so with time to spare it stays deterministic.
  double polish = 0.0;
  unsigned polish_rounds = 50;

  // RRT* (OMPL names)
  double range = 1.0;        // rho: steering range / extension unit
  double rewire_factor = 0;  // gamma / gamma* of Theorem 3; 0: rewire_factor_for
  double goal_bias = 0.05;   // probability of sampling the goal disk
  // Where a goal-biased sample lands: uniformly (by volume) in the shell between
  // (1 - goal_shell) * radius and the radius. 0 (the default): on the goal
  // region's boundary, where the cheapest path enters it; 1: anywhere in the
  // region, as OMPL's GoalSampleableRegion does (carrt's default before
  // 2026-12-25). A full disc crowds it with a twentieth of all vertices, whose
  // Near sets then cost a quarter to a half of a solve (docs/planners.md).
  double goal_shell = 0.0;
  double max_near_radius = 0;  // cap on Near's radius, metres (0: none)

  // CARRT* (Table I)
  double ce_threshold = 6.0;   // eta: long extension when ||x_nearest - x_rand|| > eta
  unsigned ce_primitives = 6;  // m
  double ce_elite_near = 0.3;  // eta_a: share kept by terminal distance (motion primitives)
  double ce_elite = 0.1;       // eta_b: share kept by cost
  unsigned ce_samples = 100;   // N_t
  unsigned ce_iterations = 0;  // N_iter (not fixed by the paper); 0: ce_iterations_for
  double ce_init_sigma = 0.5;  // waypoints: initial std. dev. = this * ||x_rand - x_nearest||
  double ce_min_sigma = 1e-3;  // floor on every refitted std. dev.
  double u_max = 1.5707963267948966;  // motion primitives: |angular velocity| bound, rad/s
  double ce_heading_sigma = 1.0;  // motion primitives: initial std. dev. of the start heading, rad

  // SCERRT* / TCERRT* (cross-entropy sampling once a solution exists; docs/planners.md)
  double ce_sampling_share = 0.5;      // p_ce: share of samples drawn from the CE density
  double ce_sampling_elite = 0.3;      // share of the archived goal paths that form the elite
  double ce_sampling_smoothing = 0.7;  // alpha: mu <- alpha mu_new + (1 - alpha) mu_old
  double ce_sampling_min_sigma = 1.0;  // floor on every std. dev., m; also the same-route distance
  unsigned ce_sampling_archive = 10;   // distinct goal paths kept (cheapest first)
  unsigned scerrt_components = 8;      // SCERRT*: mixture components (arc-length bins)
  unsigned tcerrt_waypoints = 10;      // TCERRT*: waypoints per sampled trajectory

  /// Throws InputError naming the first invalid parameter for planner `kind`
  /// (the rules are in docs/planners.md; eta > rho binds the CARRT* planners
  /// only, the ones that read eta). Thread-safe (const, no state); O(1).
  void validate(PlannerKind kind) const;
  /// The rules of every planner at once: valid here is valid for each kind.
  void validate() const;
};

/// One tunable PlannerSettings field by its name, for whoever reads or writes
/// settings by name (benchmark suites, result files). Values pass as double:
/// every integer field is exact below 2^53.
struct SettingField {
  const char* name;
  bool integer;
  void (*set)(PlannerSettings&, double);
  double (*get)(const PlannerSettings&);
};

/// The fields that shape a solve besides its limits, seed, threads and
/// diagnostics: RRT*, CARRT* and SCERRT*/TCERRT* parameters, max_vertices and
/// the polish. Static storage; thread-safe.
std::span<const SettingField> setting_fields();

/// How far from the goal centre a goal-biased sample lies in a `dim`-D goal ball
/// of `radius`, for u uniform in [0, 1): uniform by volume in the shell from
/// (1 - goal_shell) to 1 of the radius, and a hair inside the boundary, so that
/// the goal test's rounding cannot put a boundary sample outside. The planners
/// and the OMPL side by side both sample this way. Thread-safe; O(1).
inline double goal_sample_radius(double radius, double goal_shell, double u, int dim) {
  const double inner = std::pow(1.0 - goal_shell, static_cast<double>(dim));
  const double r = radius * std::pow(inner + (1.0 - inner) * u, 1.0 / dim);
  return std::min(r, radius * (1.0 - 1e-12));
}

/// N_iter of CARRT*(W) when PlannerSettings::ce_iterations is 0.
inline constexpr unsigned kCeIterationsWaypoints = 10;
/// N_iter of CARRT*(M) when PlannerSettings::ce_iterations is 0. Each iteration
/// rolls out N_t unicycle trajectories, so ten delay its first solutions; on
/// held-out and shared scenarios three halved its median gap at 0.1 s and
/// changed nothing at 0.5-1 s (docs/results.md, "Parameter study").
inline constexpr unsigned kCeIterationsMotion = 3;

/// rewire_factor of RRT*, CARRT*(W) and CARRT*(M) (planners whose samples are
/// spread over the space) in state spaces of up to kRewireFactorSpreadMaxDim
/// dimensions when PlannerSettings::rewire_factor is 0. A Near set holds about
/// rewire_factor^d log n vertices, so 1.5 costs 2.25x the candidates per
/// iteration in the plane, 7.6x in one arm's 5-D joint space and 58x in two
/// arms' 10-D one; it lowered these planners' median costs at 1 s on every
/// held-out and shared costmap and terrain, and on most at 0.2-0.5 s; on one arm
/// at 3 s on all 11 shipped and held-out scenarios, at 1 s on 9-10; on two arms
/// at 3 and 10 s on all 11 (8 held-out, 3 shipped), with rrtstar's first
/// solutions 2-5x later (docs/results.md, "The rewiring radius", "Two arms").
inline constexpr double kRewireFactorSpread = 1.5;
/// The largest state-space dimension kRewireFactorSpread is the default in: the
/// plane, one arm and two arms, the spaces it was measured in.
inline constexpr std::size_t kRewireFactorSpreadMaxDim = 10;
/// rewire_factor otherwise when it is 0: OMPL's default. SCERRT* and TCERRT* already
/// concentrate their samples (and so their Near sets) around the best paths, and 1.5
/// made their medians higher on 13 of the 15 shared scenarios at 1 s.
inline constexpr double kRewireFactorOther = 1.1;

/// The rewire_factor `kind` runs with in a `dimension`-D state space: `settings`'
/// own, or the default above when that is 0. Thread-safe; O(1).
double rewire_factor_for(const PlannerSettings& settings, PlannerKind kind, std::size_t dimension);

/// The CE iterations per CE_Extend that `kind` runs with `settings`: its
/// ce_iterations, or the planner's own default (above) when that is 0.
/// Thread-safe; O(1).
unsigned ce_iterations_for(const PlannerSettings& settings, PlannerKind kind);

}  // namespace carrt
