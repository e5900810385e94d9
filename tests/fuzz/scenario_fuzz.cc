// libFuzzer target for the scenario loader (docs/hardening.md).
//
// Input layout: the first byte selects the path, the rest is the payload.
//   even: the payload is a grid CSV, read from memory with read_grid_csv(std::istream&).
//   odd:  the payload is "<scenario JSON>\0<grid CSV>": both are written to this
//         process's temporary directory (s.json, grid.csv) and read with
//         load_any_scenario (what `carrt plan` calls), so the JSON parser, both
//         scenario kinds' loaders (2-D and Nao arms), the file checks and
//         read_grid_csv(path) all run on fuzzed bytes. The seed corpus
//         (tests/fuzz/corpus/) names its grid "grid.csv".
// carrt::InputError is the expected outcome of bad input; anything else that
// escapes (another exception, a crash, a sanitizer report, a leak, a timeout) is a
// finding. An accepted scenario must also satisfy the loader's own contract.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <variant>

#include "carrt/engine/arm_scenario.hpp"
#include "carrt/engine/errors.hpp"
#include "carrt/engine/scenario.hpp"
#include "fuzz_files.hpp"

namespace {

// The loader promises a grid it returns is consistent; a silent violation is a bug.
void check_grid(const carrt::kernels::Grid2& g) {
  if (g.rows < 2 || g.cols < 2 || g.values.size() != g.rows * g.cols) std::abort();
  if (g.values.size() > carrt::kMaxGridCells) std::abort();
  for (double v : g.values)
    if (!std::isfinite(v) || std::fabs(v) > carrt::kMaxMagnitude) std::abort();
}

void check_scenario(const carrt::PlaneScenario& s) {
  if (!s.map) std::abort();
  check_grid(*s.map);
  for (int k = 0; k < 2; ++k)
    if (!(s.lo[k] < s.hi[k]) || !std::isfinite(s.hi[k] - s.lo[k])) std::abort();
  if (!(s.goal_radius > 0) || !std::isfinite(s.goal_radius)) std::abort();
  if (s.obstacles.boxes.size() + s.obstacles.circles.size() > carrt::kMaxObstacles) std::abort();
  try {
    s.validate();
  } catch (const carrt::InputError&) {
    std::abort();  // load_scenario returned a scenario that its own validation rejects
  }
}

void check_scenario(const carrt::ArmScenario& s) {
  try {
    s.validate();
  } catch (const carrt::InputError&) {
    std::abort();  // the arm loader returned a scenario that its own validation rejects
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const char* payload = reinterpret_cast<const char*>(data + 1);
  const std::size_t n = size - 1;
  try {
    if ((data[0] & 1) == 0) {
      std::istringstream in(std::string(payload, n));
      const double bounds[2][2] = {{0.0, 1.0}, {0.0, 1.0}};
      check_grid(carrt::read_grid_csv(in, bounds, "fuzz.csv"));
    } else {
      std::visit([](const auto& sc) { check_scenario(sc); },
                 carrt::load_any_scenario(carrt::fuzz::write_scenario_files(payload, n)));
    }
  } catch (const carrt::InputError&) {
    // The documented outcome of bad input.
  }
  return 0;
}
