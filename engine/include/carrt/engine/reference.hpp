#pragma once
// The near-optimal reference solver: a deterministic upper bound c_ref on the
// optimal cost of a 2-D scenario, with its path, that benchmarks report their
// gap against ((cost - c_ref) / c_ref).
//
//   carrt::PlaneScenario s = carrt::load_scenario("scenarios/p1-s1.json");
//   carrt::ReferenceResult r = carrt::reference_solve(s, {});
//   // r.cost is the exact cost of r.path (+inf and an empty path if unreachable)
#include <cstddef>
#include <limits>
#include <vector>

#include "carrt/engine/scenario.hpp"

namespace carrt {

struct ReferenceSettings {
  /// Lattice spacing in metres; 0 means the map's grid spacing, min(hx, hy)
  /// (0.1 on the shared scenarios). Finer lattices cost quadratically more.
  double spacing = 0.0;
  /// 8, 16 or 32: the lattice moves (dx, dy) with gcd(|dx|, |dy|) = 1 and
  /// max(|dx|, |dy|) <= 1, 2 or 3. More moves = fewer direction artefacts.
  int neighbourhood = 32;
  /// Maximum number of refinement rounds (shortcut, subdivide, pattern search);
  /// the shared P1 maps converge in a few, P2 terrains may use all 50 (200 gain
  /// < 0.02 %). 0 returns the lattice path unrefined.
  int refine_rounds = 50;
  /// oneTBB worker threads; 0 = the machine's default. The result does not
  /// depend on it.
  unsigned threads = 0;

  /// Throws InputError naming the offending setting.
  void validate() const;
};

struct ReferenceResult {
  /// Exact cost of `path` under the scenario's cost (as check_path computes it);
  /// +inf when no lattice path reaches the goal.
  double cost = std::numeric_limits<double>::infinity();
  /// From the start (exactly) to a point inside the goal disc; empty when unreachable.
  std::vector<std::vector<double>> path;
  /// Exact cost of the lattice (Dijkstra) path before refinement; +inf when unreachable.
  double lattice_cost = std::numeric_limits<double>::infinity();
  /// Number of lattice points (valid or not) of the search grid.
  std::size_t lattice_nodes = 0;
  /// Wall-clock seconds of the whole solve.
  double time_s = 0.0;
};

/// Dijkstra on a lattice anchored at the start (exact edge costs from
/// motion_cost in the direction of travel, edges checked exactly against
/// bounds and obstacles; the goal is the first settled node in the goal disc),
/// then local refinement of the polyline: shortcuts and corner cuts,
/// subdivision, and pattern search moving single vertices and hat-shaped
/// stretches of the path, the last vertex anywhere in the goal disc. Never
/// worse than the lattice path. Deterministic: the same scenario and settings
/// give the same path bit for bit, whatever the thread count. An unreachable
/// goal is not an error: the result has cost +inf and an empty path
/// ("unreachable" at the lattice's resolution: a passage narrower than the
/// spacing may be missed). Throws InputError for an invalid scenario or
/// settings, or a lattice of more than 2.5e7 points.
ReferenceResult reference_solve(const PlaneScenario& scenario,
                                const ReferenceSettings& settings = {});

}  // namespace carrt
