#pragma once
// What a solve returns: the best path, its exact cost, the anytime trace and statistics.
#include <cstdint>
#include <string>
#include <vector>

namespace carrt {

struct TraceEntry {
  double t;                  // seconds since the solve started
  std::uint64_t iterations;  // iterations completed when the best cost improved
  double cost;               // the new best cost
};

struct SolveStats {
  std::uint64_t iterations = 0;
  std::uint64_t vertices_t = 0;
  std::uint64_t vertices_te = 0;
  std::uint64_t ce_extensions = 0;       // CE_Extend calls
  std::uint64_t long_extensions = 0;     // CE_Extend calls that produced a path
  std::uint64_t standard_extensions = 0;
  double time_s = 0.0;
};

/// The final trees, when PlannerSettings::record_tree is set: vertex positions,
/// parents (kNoParent for the root) and membership of T (the rest is T_e only).
struct TreeDump {
  static constexpr std::uint32_t kNoParent = 0xFFFFFFFFu;
  int dim = 0;
  std::vector<double> positions;  // dim values per vertex
  std::vector<std::uint32_t> parent;
  std::vector<std::uint8_t> in_t;
};

struct PlanResult {
  bool solved = false;
  double cost = 0.0;  // exact cost of `path` under the scenario's cost definition
  std::vector<std::vector<double>> path;  // start ... a point inside the goal region
  std::vector<TraceEntry> trace;
  SolveStats stats;
  TreeDump tree;  // empty unless requested
};

}  // namespace carrt
