// libFuzzer target for the planners on fuzzed scenarios (docs/hardening.md).
//
// Where scenario_fuzz asks "does the loader accept only what it can honour?",
// this one asks what a research user running millions of plans needs: does
// every planner, on every scenario the loader accepts, return without a crash
// or a hang, and is every path it reports valid and its cost the scenario's
// exact cost of that path (check_path within 1 %)?
//
// Input layout: byte 0 picks the run, the rest is "<scenario JSON>\0<grid CSV>"
// as in scenario_fuzz's odd branch (its json-* seeds are seeds here too).
//   bits 0-2: the planner (rrt, rrtstar, carrt-w, carrt-m, scerrt, tcerrt;
//             6 and 7 wrap; on arm scenarios, which take rrt, rrtstar and carrt-w,
//             modulo 3)
//   bit 3:    two worker threads instead of one
//   bit 4:    polish the best path (2-D scenarios only)
//   bits 5-7: the seed
// Every solve is bounded by iterations (and small CE settings), so an input
// always runs the same work; the time limit is only a backstop that libFuzzer's
// -timeout would report long before.
// carrt::InputError is the expected outcome of bad input; anything else that
// escapes, a crash, a sanitizer report, a leak, a timeout or a reported path
// that does not check is a finding.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <variant>

#include "carrt/engine/api.hpp"
#include "carrt/engine/arm_scenario.hpp"
#include "carrt/engine/errors.hpp"
#include "carrt/engine/scenario.hpp"
#include "carrt/engine/settings.hpp"
#include "fuzz_files.hpp"

namespace {

carrt::PlannerSettings settings_for(std::uint8_t run, bool arm) {
  carrt::PlannerSettings s;
  s.max_iterations = 120;
  s.time_limit_s = 5.0;
  s.seed = 1 + (run >> 5);
  s.threads = (run & 8) ? 2 : 1;
  // Long extensions still run CE_Extend's every step, on fewer samples.
  s.ce_samples = 20;
  s.ce_iterations = 3;
  if (!arm && (run & 16)) {
    s.polish = 0.5;
    s.polish_rounds = 3;
  }
  return s;
}

carrt::PlannerKind kind_for(std::uint8_t run, bool arm) {
  static constexpr carrt::PlannerKind kAll[] = {
      carrt::PlannerKind::Rrt,    carrt::PlannerKind::RrtStar, carrt::PlannerKind::CarrtW,
      carrt::PlannerKind::CarrtM, carrt::PlannerKind::Scerrt,  carrt::PlannerKind::Tcerrt};
  const unsigned pick = run & 7u;
  return arm ? kAll[pick % 3] : kAll[pick % 6];
}

// What every plan must satisfy: a solved result's path checks under the
// scenario, and its reported cost is that path's exact cost.
void check_result(const carrt::Scenario& sc, const carrt::PlanResult& r) {
  if (!r.solved) {
    if (!r.path.empty()) std::abort();  // an unsolved result reports no path
    return;
  }
  if (!std::isfinite(r.cost)) std::abort();
  const carrt::PathCheck pc = carrt::check_path(sc, r.path);
  if (!pc.valid) std::abort();
  if (!std::isfinite(pc.cost)) std::abort();
  const double tol = 0.01 * std::max(std::fabs(pc.cost), std::fabs(r.cost)) + 1e-9;
  if (std::fabs(pc.cost - r.cost) > tol) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t run = data[0];
  const char* payload = reinterpret_cast<const char*>(data + 1);
  const std::size_t n = size - 1;
  try {
    const carrt::Scenario sc =
        carrt::load_any_scenario(carrt::fuzz::write_scenario_files(payload, n));
    const bool arm = std::holds_alternative<carrt::ArmScenario>(sc);
    const carrt::PlanResult r = carrt::plan(sc, kind_for(run, arm), settings_for(run, arm));
    check_result(sc, r);
  } catch (const carrt::InputError&) {
    // The documented outcome of bad input (scenario or settings).
  }
  return 0;
}
