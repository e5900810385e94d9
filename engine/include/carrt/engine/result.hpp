#pragma once
// What a solve returns: the best path, its exact cost, the anytime trace and statistics.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "carrt/engine/profile.hpp"
#include "carrt/engine/settings.hpp"

namespace carrt {

/// One strict improvement of the best goal cost during a solve; PlanResult::trace
/// holds them in order (the anytime cost-over-time curve).
struct TraceEntry {
  double t;                  // seconds since the solve started
  std::uint64_t iterations;  // iterations completed when the best cost improved
  double cost;               // the new best cost
};

/// Counters of one solve (the "stats" object of the result JSON,
/// docs/scenario-format.md). For RRT and RRT*, vertices_t == vertices_te and the
/// CE counters are 0.
struct SolveStats {
  std::uint64_t iterations = 0;           // completed iterations of Algorithm 2
  std::uint64_t vertices_t = 0;           // |V|, vertices of T (root included)
  std::uint64_t vertices_te = 0;          // |V_e|, vertices of T_e (a superset of T)
  std::uint64_t ce_extensions = 0;        // CE_Extend calls
  std::uint64_t long_extensions = 0;      // CE_Extend calls that produced a path
  std::uint64_t standard_extensions = 0;  // Steer attempts, fall-backs included
  std::uint64_t speculations_replayed =
      0;  // parallel growth: samples recomputed at commit (Nearest changed)
  std::uint64_t rewire_only_iterations = 0;  // iterations after max_vertices was reached
  // Parallel growth: look-ahead CE_Extends (run during a fragment's insertion)
  // whose outcome the next sample used, and those it did not (another nearest vertex).
  std::uint64_t look_ahead_used = 0;
  std::uint64_t look_ahead_discarded = 0;
  // Parallel growth: insertion points whose edge costs the commit computed in two
  // halves, one on a helper (docs/parallel.md, "Warm helpers").
  std::uint64_t commit_shared = 0;
  // Parallel growth: KD-tree blocks built by a helper instead of the commit
  // (docs/parallel.md, "KD blocks built off the commit").
  std::uint64_t kd_builds_deferred = 0;
  // Threads that grew the trees (1 for a sequential solve). Parallel growth: the
  // planner's task-arena slots that ran any of its work, fewer than `threads`
  // when the task runtime had no worker to spare (docs/parallel.md, "Calling
  // solve() from a oneTBB worker").
  std::uint64_t threads_used = 1;
  double speculate_s = 0.0;  // parallel growth: wall time of the parallel speculation phases
  double commit_s = 0.0;  // parallel growth: wall time of the serial commits (Amdahl's serial part)
  double time_s = 0.0;    // wall-clock solve time, seconds
  // Polish (PlannerSettings::polish > 0, once a path existed): its wall time and
  // the tree's best cost before it (+inf when it did not run).
  double polish_s = 0.0;
  double unpolished_cost = std::numeric_limits<double>::infinity();
};

/// The state of a solve at one of PlannerSettings::checkpoints_s. A checkpoint the
/// solve did not live to see (it stopped earlier, by the iteration limit or the
/// time limit) holds the final state, with `t` the time the solve actually ended.
struct Checkpoint {
  double at;                 // the requested time, seconds
  double t;                  // when it was recorded (>= at unless the solve ended first)
  bool solved;               // a goal path existed
  double cost;               // best goal cost then (0 when !solved)
  std::uint64_t iterations;  // completed iterations
  std::uint64_t vertices_t;
  std::uint64_t vertices_te;
  std::uint64_t ce_extensions;
  std::uint64_t long_extensions;
};

/// The final trees, when PlannerSettings::record_tree is set: vertex positions,
/// parents (kNoParent for the root) and membership of T (the rest is T_e only).
/// Vertex 0 is the root (the start); O(|V_e|) memory. carrt::tree_to_json turns
/// it into the file of `carrt plan --dump-tree`.
struct TreeDump {
  static constexpr std::uint32_t kNoParent = 0xFFFFFFFFu;
  int dim = 0;
  std::vector<double> positions;  // dim values per vertex
  std::vector<std::uint32_t> parent;
  std::vector<std::uint8_t> in_t;
};

/// The outcome of one solve: a plain value, owned by the caller. When !solved,
/// `path` is empty and `cost` is 0 (meaningless); otherwise `path` runs from the
/// start to the cheapest vertex of T_e inside the goal disc (or, with
/// PlannerSettings::polish, the refined path when it is cheaper) and `cost` is
/// its exact cost, in the units of the scenario's cost definition.
struct PlanResult {
  bool solved = false;
  double cost = 0.0;  // exact cost of `path` under the scenario's cost definition
  std::vector<std::vector<double>> path;  // start ... a point inside the goal region
  std::vector<TraceEntry> trace;
  std::vector<Checkpoint> checkpoints;  // one per PlannerSettings::checkpoints_s entry
  SolveStats stats;
  // The settings as the planner ran them: rewire_factor and ce_iterations
  // resolved from 0 to the planner's own values (rewire_factor_for,
  // ce_iterations_for), threads as requested.
  PlannerSettings settings;
  TreeDump tree;                               // empty unless requested
  Profile profile;                             // per-phase totals (profile.enabled)
  std::vector<ProfileSample> profile_samples;  // every profile_every iterations
  PhaseTrace phase_trace;                      // when PlannerSettings::trace
};

}  // namespace carrt
