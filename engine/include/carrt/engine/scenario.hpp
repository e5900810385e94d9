#pragma once
// Scenario files (docs/scenario-format.md): the in-memory form and the loader.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "carrt/kernels/grid.hpp"
#include "carrt/kernels/segment_cost.hpp"
#include "carrt/kernels/unicycle.hpp"
#include "carrt/spatial/collision2d.hpp"

namespace carrt {

/// The cost definition (docs/scenario-format.md): Integral is problem P1,
/// J = integral of C ds + epsilon * length over a cost map; MechanicalWork is P2,
/// the positive mechanical work (joules) of eqs. 6-8 over a height map.
enum class CostType { Integral, MechanicalWork };

/// A 2-D planning problem as data: the plane, start, goal disk, obstacles, the
/// robot's motion model and the cost definition. Everything the planners need
/// can be built from it; `validate()` enforces the contract. Threading:
/// immutable once built; the map is shared and read-only.
/// Units: metres, seconds, radians; the map is a cost per metre (Integral) or a
/// height in metres (MechanicalWork), edge-clamped outside its own bounds.
struct PlaneScenario {
  std::string name = "unnamed";  // copied to the result's "scenario"
  double lo[2] = {0, 0};         // space bounds: [lo[0], hi[0]] x [lo[1], hi[1]]
  double hi[2] = {1, 1};
  std::array<double, 2> start{};        // inside the bounds, outside every obstacle
  std::array<double, 2> goal_center{};  // goal disc ||p - goal_center|| <= goal_radius
  double goal_radius = 1.0;
  spatial::Obstacles2 obstacles;  // closed boxes and discs
  kernels::UnicycleParams robot;  // speed (m/s) and dt (s) of the CARRT*(M) rollouts
  CostType cost_type = CostType::Integral;
  double epsilon = 0.01;                      // length regulariser, cost per metre
  kernels::MechanicalWorkParams work;         // used when cost_type == MechanicalWork
  std::shared_ptr<const kernels::Grid2> map;  // cost map or height map
  /// The map's CE ranking copy (kernels::make_rank_grid), made by the loader so
  /// that a solve does not rebuild it inside its budget: on a virtual machine
  /// writing the fresh pages of a 301 x 301 map's copy took ~1.6 ms of every
  /// solve (docs/performance.md). Used only while `rank_of` is `map`; otherwise
  /// each problem builds its own. prepare_rank_map() sets both.
  std::shared_ptr<const kernels::RankGrid2> rank_map;
  std::shared_ptr<const kernels::Grid2> rank_of;
  double rank_step = 0.0;  // kernels::ranking_step of rank_of (integral costs rank with it)
  kernels::IntegralEdgeBound edge_bound;  // of rank_of (integral costs bound their edges with it)

  /// Throws InputError naming the problem (bounds, start/goal placement, map values).
  /// O(obstacles + map cells); thread-safe (const).
  void validate() const;
  /// Builds rank_map for the current map (O(map cells)), for scenarios built in
  /// code that are solved more than once.
  void prepare_rank_map();
};

/// Reads and validates a scenario file; grid files are resolved relative to it.
/// Throws InputError on any problem, naming the file and field.
/// Thread-safe (no shared state); O(file size), plus O(R^3 + C^3 + R C (R + C))
/// for a "gp" map of R x C grid points.
PlaneScenario load_scenario(const std::filesystem::path& file);

/// Reads and parses a scenario file without interpreting it, under the same size
/// limit and with the same errors as load_scenario ("cannot be read", "larger than
/// the limit", "malformed JSON"), each naming the file. Thread-safe; O(file size).
nlohmann::json read_scenario_json(const std::filesystem::path& file);

/// Builds a scenario from parsed JSON (base_dir resolves relative grid paths).
/// Same checks and errors as load_scenario, without the file-name prefix.
PlaneScenario scenario_from_json(const nlohmann::json& j, const std::filesystem::path& base_dir);

/// Reads a CSV grid: rows of equal length, finite numbers only. Throws InputError.
/// Row 0 is y = bounds[1][0] (docs/scenario-format.md, "Grid CSV convention").
/// Thread-safe; O(file size).
kernels::Grid2 read_grid_csv(const std::filesystem::path& file, const double bounds[2][2]);
/// The same reader on an open stream; `name` stands for the file in error messages
/// ("grid file '<name>': ..."). Reads at most kMaxGridFileBytes, so a stream
/// without end (a device, a pipe) cannot exhaust memory. Thread-safe for distinct
/// streams; O(bytes read).
kernels::Grid2 read_grid_csv(std::istream& in, const double bounds[2][2], const std::string& name);
/// Writes `grid` in the same convention, 6 significant digits per value. Throws
/// InputError when the file cannot be written. O(rows x cols).
void write_grid_csv(const std::filesystem::path& file, const kernels::Grid2& grid);

/// A smooth random field from a Gaussian process with a squared-exponential
/// kernel, sampled exactly on the grid (the kernel is separable, so the
/// sample is L_y Z L_x^T with Cholesky factors of the two 1-D kernels), then
/// rescaled to [lo, hi]. Same seed, same map on every machine.
kernels::Grid2 gaussian_process_grid(std::uint64_t seed, double length_scale, double resolution,
                                     const double bounds[2][2], double lo = 0.05, double hi = 1.05);

/// Resource limits of the loader (docs/scenario-format.md, "Limits"): hostile
/// input is refused with an InputError naming the limit instead of exhausting
/// memory or time. kMaxMagnitude bounds every number of a scenario and every map
/// value, so that path costs (products of map values, lengths and physical
/// constants summed over a path) stay far from double overflow.
inline constexpr std::size_t kMaxGridCells = 25'000'000;  // values of one grid (file or gp)
inline constexpr std::size_t kMaxGpAxisPoints = 2001;     // grid points per axis of a "gp" map
inline constexpr std::uint64_t kMaxGridFileBytes = 1ull << 30;   // bytes read from one grid file
inline constexpr std::size_t kMaxScenarioFileBytes = 64u << 20;  // bytes of one scenario JSON file
inline constexpr std::size_t kMaxObstacles = 10'000;             // boxes + circles
inline constexpr double kMaxMagnitude = 1e15;                    // |number| in a scenario or map
// space.bounds' diagonal over the map's smallest cell: exact edge costs visit every
// cell a segment crosses (the shipped maps: ~420; a 5001-point map over its space: ~7100).
inline constexpr double kMaxCellsAcross = 1e5;
// The shortest side of space.bounds and the smallest goal.radius: distances are
// compared as squares, which below ~1e-154 underflow to 0 (a 1e-200 m space
// "reached" its goal at the start, with an empty path).
inline constexpr double kMinLength = 1e-100;

}  // namespace carrt
