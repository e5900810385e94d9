// Plans an energy-efficient motion of the Nao's right arm (5 joints) built in
// memory: lower the raised arm to a point in front of the body, with a box
// below the goal; CARRT*(W) for a fixed number of iterations (docs/arm.md).
//   arm_planner [ITERATIONS]    (default 1500)
#include <carrt/engine/api.hpp>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  carrt::ArmScenario s;
  s.name = "in-memory-arm";
  s.arms = {carrt::kernels::ArmSide::Right};
  s.start = {-1.3, -1.1, 0.0, 0.4, 0.0};  // radians: RShoulderPitch ... RWristYaw
  s.goal_center = {0.9, -0.15, 0.0, 0.4, 0.0};
  s.goal_radius = 0.1;
  s.obstacles.push_back({{0.15, -0.30, -0.25}, {0.40, 0.10, -0.12}});  // metres, torso frame
  s.energy.model = carrt::kernels::ArmEnergyModel::Abs;  // sum over joints of |tau dq|
  s.energy.epsilon = 0.01;

  carrt::PlannerSettings settings;
  settings.max_iterations = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1500;
  settings.time_limit_s = 60.0;  // the iteration count ends the solve: reproducible
  settings.seed = 1;
  settings.threads = 1;
  settings.ce_threshold = 3.0;  // radians: long CE extensions in joint space
  try {
    const carrt::PlanResult r = carrt::plan(s, carrt::parse_planner_kind("carrt-w"), settings);
    std::printf("carrt %s, carrt-w on %s, %llu iterations\n", carrt::version(), s.name.c_str(),
                static_cast<unsigned long long>(r.stats.iterations));
    if (!r.solved) {
      std::printf("no solution\n");
      return 1;
    }
    const carrt::PathCheck check = carrt::check_path(s, r.path);
    std::printf("energy %.6f J (check %.6f, %s), %zu joint vectors\n", r.cost, check.cost,
                check.valid ? "valid" : check.problem.c_str(), r.path.size());
    for (const auto& q : r.path) {
      for (double v : q) std::printf(" %8.4f", v);
      std::printf("\n");
    }
  } catch (const carrt::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
