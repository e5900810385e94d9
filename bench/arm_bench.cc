// Nao arm kernels (docs/arm.md): forward kinematics with gravity torques, the
// energy of one joint-space edge (abs and mw models) and the configuration
// collision check of the dual-arm hand-over scenario, all per call on one thread.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <vector>

#include "carrt/engine/arm_problem.hpp"
#include "carrt/kernels/nao_arm.hpp"
#include "carrt/kernels/rng.hpp"

namespace {

using namespace carrt;
using kernels::ArmEnergyModel;
using kernels::ArmSide;

std::vector<std::array<double, 10>> random_states(std::size_t n) {
  kernels::Rng rng(5);
  const auto r = kernels::nao_arm_limits(ArmSide::Right),
             l = kernels::nao_arm_limits(ArmSide::Left);
  std::vector<std::array<double, 10>> out(n);
  for (auto& q : out)
    for (std::size_t j = 0; j < 5; ++j) {
      q[j] = rng.uniform(r.lo[j], r.hi[j]);
      q[5 + j] = rng.uniform(l.lo[j], l.hi[j]);
    }
  return out;
}

void BM_ArmTorques(benchmark::State& state) {
  const auto qs = random_states(256);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kernels::nao_arm_torques(ArmSide::Right, qs[i++ & 255].data()));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ArmTorques);

using EdgeEnergy = double (*)(const ArmSide*, std::size_t, const double*, const double*,
                              const kernels::ArmEnergyParams&);

// One 10-D edge of joint-space length 0.5 rad (25 steps of 0.02 rad per arm),
// by the batched kernel and by its scalar reference (compare the two in one run).
template <ArmEnergyModel M, EdgeEnergy Energy>
void BM_ArmEdgeEnergy(benchmark::State& state) {
  const auto qs = random_states(256);
  std::vector<std::array<double, 10>> to(qs.size());
  for (std::size_t k = 0; k < qs.size(); ++k) {
    double d = 0;
    for (std::size_t j = 0; j < 10; ++j)
      d += (qs[(k + 1) & 255][j] - qs[k][j]) * (qs[(k + 1) & 255][j] - qs[k][j]);
    for (std::size_t j = 0; j < 10; ++j)
      to[k][j] = qs[k][j] + (qs[(k + 1) & 255][j] - qs[k][j]) * 0.5 / std::sqrt(d);
  }
  const ArmSide sides[2] = {ArmSide::Right, ArmSide::Left};
  kernels::ArmEnergyParams p;
  p.model = M;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 255;
    benchmark::DoNotOptimize(Energy(sides, 2, qs[k].data(), to[k].data(), p));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ArmEdgeEnergy<ArmEnergyModel::Abs, kernels::arm_edge_energy>)
    ->Name("BM_ArmEdgeEnergy/abs");
BENCHMARK(BM_ArmEdgeEnergy<ArmEnergyModel::MechanicalWork, kernels::arm_edge_energy>)
    ->Name("BM_ArmEdgeEnergy/mw");
BENCHMARK(BM_ArmEdgeEnergy<ArmEnergyModel::Abs, kernels::arm_edge_energy_reference>)
    ->Name("BM_ArmEdgeEnergyReference/abs");
BENCHMARK(BM_ArmEdgeEnergy<ArmEnergyModel::MechanicalWork, kernels::arm_edge_energy_reference>)
    ->Name("BM_ArmEdgeEnergyReference/mw");

void BM_ArmCollision(benchmark::State& state) {
  const std::vector<spatial::Box3> boxes = {{{0.12, -0.30, -0.02}, {0.40, 0.30, 0.0}},
                                            {{0.10, -0.13, 0.0}, {0.30, -0.085, 0.07}}};
  const ArmCollisionModel model({ArmSide::Right, ArmSide::Left}, boxes, {});
  const auto qs = random_states(256);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(model.collides(qs[i++ & 255].data()));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ArmCollision);

// One dual-arm edge check (ArmProblem::segment_valid's interior points) of
// joint-space length 0.5 rad cut into 25 steps, in the hand-over scene: the
// scalar reference (one configuration at a time) against the batched check (one
// configuration per SIMD lane, bounding boxes first). Arg 0 scalar, 1 batched.
void BM_ArmMotionFree(benchmark::State& state) {
  const std::vector<spatial::Box3> boxes = {{{0.12, -0.30, -0.02}, {0.40, 0.30, 0.0}},
                                            {{0.10, -0.13, 0.0}, {0.30, -0.085, 0.07}}};
  const ArmCollisionModel model({ArmSide::Right, ArmSide::Left}, boxes, {});
  // Free start configurations only: the planners check edges from tree vertices.
  std::vector<std::array<double, 10>> from, to;
  for (const auto& q : random_states(4096)) {
    if (model.collides(q.data())) continue;
    from.push_back(q);
    if (from.size() == 256) break;
  }
  kernels::Rng rng(6);
  for (const auto& q : from) {
    std::array<double, 10> d, b;
    double len = 0;
    for (std::size_t j = 0; j < 10; ++j) len += (d[j] = rng.uniform(-1.0, 1.0)) * d[j];
    for (std::size_t j = 0; j < 10; ++j) b[j] = q[j] + 0.5 * d[j] / std::sqrt(len);
    to.push_back(b);
  }
  const bool batched = state.range(0) == 1;
  std::size_t i = 0, n_free = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % from.size();
    const bool f = batched ? model.motion_free(from[k].data(), to[k].data(), 25)
                           : model.motion_free_scalar(from[k].data(), to[k].data(), 25);
    n_free += f ? 1 : 0;
    benchmark::DoNotOptimize(f);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["free_share"] =
      static_cast<double>(n_free) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ArmMotionFree)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
