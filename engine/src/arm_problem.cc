#include "carrt/engine/arm_problem.hpp"

#include <algorithm>

#include "carrt/engine/errors.hpp"
#include "carrt/kernels/rng.hpp"
#include "carrt/kernels/simd.hpp"

namespace carrt {
namespace {

const char* side_name(kernels::ArmSide s) {
  return s == kernels::ArmSide::Right ? "right" : "left";
}
constexpr const char* kCapsuleName[2] = {"upper arm", "forearm"};

}  // namespace

std::array<spatial::Capsule3, 2> arm_capsules(kernels::ArmSide side, const double* q) {
  const kernels::ArmFrames f = kernels::nao_arm_fk(side, q);
  return {spatial::Capsule3{f.origin[0], f.origin[2], kernels::kUpperArmRadius},
          spatial::Capsule3{f.origin[2], f.tip, kernels::kForearmRadius}};
}

// The robot's body (issue 5): torso box centred at (-0.005, 0, 0.02) with
// half-sizes (0.05, 0.07, 0.10), legs box, head sphere.
spatial::Box3 ArmCollisionModel::torso() { return {{-0.055, -0.07, -0.08}, {0.045, 0.07, 0.12}}; }
spatial::Box3 ArmCollisionModel::legs() { return {{-0.06, -0.09, -0.333}, {0.08, 0.09, -0.085}}; }
spatial::Sphere3 ArmCollisionModel::head() { return {{0.0, 0.0, 0.18}, 0.065}; }

ArmCollisionModel::ArmCollisionModel(std::vector<kernels::ArmSide> arms,
                                     std::vector<spatial::Box3> obstacles,
                                     const std::vector<FixedArm>& fixed)
    : arms_(std::move(arms)) {
  boxes_ = {torso(), legs()};
  box_names_ = {"torso", "legs"};
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    boxes_.push_back(obstacles[i]);
    box_names_.push_back("obstacle " + std::to_string(i));
  }
  for (const auto& f : fixed) {
    const auto caps = arm_capsules(f.side, f.q.data());
    for (int c = 0; c < 2; ++c) {
      const auto& cap = caps[static_cast<std::size_t>(c)];
      fixed_caps_.push_back(cap);
      fixed_bounds_.push_back(
          {cap.a.cwiseMin(cap.b).array() - cap.radius, cap.a.cwiseMax(cap.b).array() + cap.radius});
      fixed_names_.push_back(std::string("fixed ") + side_name(f.side) + " " + kCapsuleName[c]);
    }
  }
}

// Calls on_hit(description) at the first contact and returns true; false if free.
// The description is built only on a hit, and only by describe().
template <class OnHit>
bool ArmCollisionModel::scan(const double* q, OnHit&& on_hit) const {
  const std::size_t n = arms_.size();
  std::array<std::array<spatial::Capsule3, 2>, 2> caps;
  for (std::size_t i = 0; i < n; ++i) caps[i] = arm_capsules(arms_[i], q + i * kernels::kArmJoints);
  const spatial::Sphere3 h = head();
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 2; ++c) {
      const auto& cap = caps[i][static_cast<std::size_t>(c)];
      for (std::size_t b = 0; b < boxes_.size(); ++b)
        if (spatial::capsule_hits_box(cap, boxes_[b])) return on_hit(i, c, box_names_[b]);
      if (spatial::capsule_hits_sphere(cap, h)) return on_hit(i, c, std::string("head"));
      for (std::size_t f = 0; f < fixed_caps_.size(); ++f)
        if (spatial::capsule_hits_capsule(cap, fixed_caps_[f]))
          return on_hit(i, c, fixed_names_[f]);
    }
  if (n == 2)
    for (int c = 0; c < 2; ++c)
      for (int d = 0; d < 2; ++d)
        if (spatial::capsule_hits_capsule(caps[0][static_cast<std::size_t>(c)],
                                          caps[1][static_cast<std::size_t>(d)]))
          return on_hit(0, c, std::string(side_name(arms_[1])) + " " + kCapsuleName[d]);
  return false;
}

bool ArmCollisionModel::collides(const double* q) const {
  return scan(q, [](std::size_t, int, const std::string&) { return true; });
}

std::string ArmCollisionModel::describe(const double* q) const {
  std::string out;
  scan(q, [&](std::size_t arm, int c, const std::string& what) {
    out = std::string(side_name(arms_[arm])) + " " + kCapsuleName[c] + " meets the " + what;
    return true;
  });
  return out;
}

bool ArmCollisionModel::motion_free_scalar(const double* a, const double* b, std::size_t n) const {
  const std::size_t dim = arms_.size() * kernels::kArmJoints;
  std::array<double, 2 * kernels::kArmJoints> q{};
  for (std::size_t k = 1; k < n; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(n);
    for (std::size_t j = 0; j < dim; ++j) q[j] = a[j] + t * (b[j] - a[j]);
    if (collides(q.data())) return false;
  }
  return true;
}

namespace {

using kernels::simd::Batch;
using kernels::simd::Mask;

// Axis-aligned bounds of a capsule per lane, grown by its radius and the margin.
struct LaneBox {
  Batch lo[3] = {Batch(0.0), Batch(0.0), Batch(0.0)};
  Batch hi[3] = {Batch(0.0), Batch(0.0), Batch(0.0)};
};

LaneBox lane_box(const Batch* p, const Batch* q, double grow) {
  LaneBox b;
  for (int r = 0; r < 3; ++r) {
    b.lo[r] = xsimd::min(p[r], q[r]) - Batch(grow);
    b.hi[r] = xsimd::max(p[r], q[r]) + Batch(grow);
  }
  return b;
}

Mask overlaps(const LaneBox& c, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Mask m = (c.lo[0] <= Batch(hi[0])) & (Batch(lo[0]) <= c.hi[0]);
  m = m & (c.lo[1] <= Batch(hi[1])) & (Batch(lo[1]) <= c.hi[1]);
  return m & (c.lo[2] <= Batch(hi[2])) & (Batch(lo[2]) <= c.hi[2]);
}

Mask overlaps(const LaneBox& c, const LaneBox& d) {
  Mask m = (c.lo[0] <= d.hi[0]) & (d.lo[0] <= c.hi[0]);
  m = m & (c.lo[1] <= d.hi[1]) & (d.lo[1] <= c.hi[1]);
  return m & (c.lo[2] <= d.hi[2]) & (d.lo[2] <= c.hi[2]);
}

}  // namespace

bool ArmCollisionModel::motion_free(const double* a, const double* b, std::size_t n) const {
  constexpr std::size_t kLanes = kernels::simd::kLanes;
  const std::size_t arms = arms_.size();
  const std::size_t dim = arms * kernels::kArmJoints;
  const spatial::Sphere3 h = head();
  const Eigen::Vector3d head_lo = h.center.array() - h.radius,
                        head_hi = h.center.array() + h.radius;
  constexpr double kRadius[2] = {kernels::kUpperArmRadius, kernels::kForearmRadius};
  for (std::size_t k0 = 1; k0 < n; k0 += kLanes) {
    // Lanes past the last interior point repeat it (their answer is ignored).
    alignas(64) double tl[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l)
      tl[l] = static_cast<double>(std::min(k0 + l, n - 1)) / static_cast<double>(n);
    const Batch t = Batch::load_aligned(tl);
    std::array<std::array<LaneBox, 2>, 2> caps;
    for (std::size_t i = 0; i < arms; ++i) {
      Batch q[kernels::kArmJoints] = {Batch(0.0), Batch(0.0), Batch(0.0), Batch(0.0), Batch(0.0)};
      for (int j = 0; j < kernels::kArmJoints; ++j) {
        const std::size_t k = i * kernels::kArmJoints + static_cast<std::size_t>(j);
        q[j] = Batch(a[k]) + t * Batch(b[k] - a[k]);
      }
      const auto pts = kernels::nao_arm_points(arms_[i], q);
      caps[i][0] = lane_box(pts.shoulder, pts.elbow, kRadius[0] + kBatchMargin);
      caps[i][1] = lane_box(pts.elbow, pts.tip, kRadius[1] + kBatchMargin);
    }
    Mask near(false);
    for (std::size_t i = 0; i < arms; ++i)
      for (const auto& c : caps[i]) {
        for (const auto& box : boxes_) near = near | overlaps(c, box.min, box.max);
        near = near | overlaps(c, head_lo, head_hi);
        for (const auto& f : fixed_bounds_) near = near | overlaps(c, f.min, f.max);
      }
    if (arms == 2)
      for (const auto& c : caps[0])
        for (const auto& d : caps[1]) near = near | overlaps(c, d);
    if (!xsimd::any(near)) continue;
    // The exact test, in order, for the lanes the boxes could not clear: the
    // configuration is computed exactly as motion_free_scalar computes it.
    bool bits[kLanes];
    near.store_unaligned(bits);
    std::array<double, 2 * kernels::kArmJoints> q{};
    for (std::size_t l = 0; l < kLanes && k0 + l < n; ++l) {
      if (!bits[l]) continue;
      const double tk = static_cast<double>(k0 + l) / static_cast<double>(n);
      for (std::size_t j = 0; j < dim; ++j) q[j] = a[j] + tk * (b[j] - a[j]);
      if (collides(q.data())) return false;
    }
  }
  return true;
}

template <int D, kernels::ArmEnergyModel M>
ArmProblem<D, M> make_arm_problem(const ArmScenario& s) {
  if (s.dim() != static_cast<std::size_t>(D) || s.start.size() != s.dim() ||
      s.goal_center.size() != s.dim())
    throw InputError("arm scenario '" + s.name + "': expected " + std::to_string(D) +
                     " joint angles");
  if (s.energy.model != M) throw InputError("arm scenario '" + s.name + "': energy model mismatch");
  ArmProblem<D, M> p{};
  for (std::size_t a = 0; a < s.arms.size(); ++a) {
    const auto lim = kernels::nao_arm_limits(s.arms[a]);
    for (int j = 0; j < kernels::kArmJoints; ++j) {
      p.lo[a * kernels::kArmJoints + static_cast<std::size_t>(j)] =
          lim.lo[static_cast<std::size_t>(j)];
      p.hi[a * kernels::kArmJoints + static_cast<std::size_t>(j)] =
          lim.hi[static_cast<std::size_t>(j)];
    }
    p.objective.sides[a] = s.arms[a];
  }
  for (int k = 0; k < D; ++k) {
    p.start[static_cast<std::size_t>(k)] = s.start[static_cast<std::size_t>(k)];
    p.goal_center[static_cast<std::size_t>(k)] = s.goal_center[static_cast<std::size_t>(k)];
  }
  p.goal_radius = s.goal_radius;
  p.objective.params = s.energy;
  p.collision = ArmCollisionModel(s.arms, s.obstacles, s.fixed_arms);
  p.collision_step = s.collision_step;
  // Free volume for the radius of Theorem 3: the limit box times the free share of
  // a fixed sample (stream 0xA53 of seed 0), so every run sees the same value.
  double box = 1;
  for (int k = 0; k < D; ++k) box *= p.hi[k] - p.lo[k];
  kernels::Rng rng(0, 0xA53);
  constexpr int kSamples = 4096;
  int free = 0;
  std::array<double, D> q;
  for (int i = 0; i < kSamples; ++i) {
    for (int k = 0; k < D; ++k) q[static_cast<std::size_t>(k)] = rng.uniform(p.lo[k], p.hi[k]);
    free += p.collision.collides(q.data()) ? 0 : 1;
  }
  p.free_volume_value = box * std::max(free, 1) / kSamples;
  return p;
}

template ArmProblem<5, kernels::ArmEnergyModel::Abs> make_arm_problem(const ArmScenario&);
template ArmProblem<5, kernels::ArmEnergyModel::MechanicalWork> make_arm_problem(
    const ArmScenario&);
template ArmProblem<10, kernels::ArmEnergyModel::Abs> make_arm_problem(const ArmScenario&);
template ArmProblem<10, kernels::ArmEnergyModel::MechanicalWork> make_arm_problem(
    const ArmScenario&);

}  // namespace carrt
