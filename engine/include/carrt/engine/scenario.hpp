#pragma once
// Scenario files (docs/scenario-format.md): the in-memory form and the loader.
#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "carrt/kernels/grid.hpp"
#include "carrt/kernels/segment_cost.hpp"
#include "carrt/kernels/unicycle.hpp"
#include "carrt/spatial/collision2d.hpp"

namespace carrt {

enum class CostType { Integral, MechanicalWork };

/// A 2-D planning problem as data: the plane, start, goal disk, obstacles, the
/// robot's motion model and the cost definition. Everything the planners need
/// can be built from it; `validate()` enforces the contract. Threading:
/// immutable once built; the map is shared and read-only.
struct PlaneScenario {
  std::string name = "unnamed";
  double lo[2] = {0, 0};
  double hi[2] = {1, 1};
  std::array<double, 2> start{};
  std::array<double, 2> goal_center{};
  double goal_radius = 1.0;
  spatial::Obstacles2 obstacles;
  kernels::UnicycleParams robot;
  CostType cost_type = CostType::Integral;
  double epsilon = 0.01;
  kernels::MechanicalWorkParams work;           // used when cost_type == MechanicalWork
  std::shared_ptr<const kernels::Grid2> map;    // cost map or height map

  /// Throws InputError naming the problem (bounds, start/goal placement, map values).
  void validate() const;
};

/// Reads and validates a scenario file; grid files are resolved relative to it.
/// Throws InputError on any problem, naming the file and field.
PlaneScenario load_scenario(const std::filesystem::path& file);

/// Builds a scenario from parsed JSON (base_dir resolves relative grid paths).
PlaneScenario scenario_from_json(const nlohmann::json& j, const std::filesystem::path& base_dir);

/// Reads a CSV grid: rows of equal length, finite numbers only. Throws InputError.
kernels::Grid2 read_grid_csv(const std::filesystem::path& file, const double bounds[2][2]);
void write_grid_csv(const std::filesystem::path& file, const kernels::Grid2& grid);

/// A smooth random field from a Gaussian process with a squared-exponential
/// kernel, sampled exactly on the grid (the kernel is separable, so the
/// sample is L_y Z L_x^T with Cholesky factors of the two 1-D kernels), then
/// rescaled to [lo, hi]. Same seed, same map on every machine.
kernels::Grid2 gaussian_process_grid(std::uint64_t seed, double length_scale, double resolution,
                                     const double bounds[2][2], double lo = 0.05, double hi = 1.05);

}  // namespace carrt
