#include "carrt/spatial/collision3d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace carrt::spatial {

double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd == 0 ? 0.0 : std::clamp((p - a).dot(d) / dd, 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

double segment_segment_distance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  constexpr double tiny = 1e-30;
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= tiny && e <= tiny) return r.norm();
  if (a <= tiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= tiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double den = a * e - b * b;  // >= 0; 0 for parallel segments
      s = den > tiny ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

double segment_box_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box3& box) {
  const Eigen::Vector3d d = b - a;
  double cuts[8] = {0.0, 1.0};
  int n = 2;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) continue;
    for (const double bound : {box.min[k], box.max[k]}) {
      const double t = (bound - a[k]) / d[k];
      if (t > 0 && t < 1) cuts[n++] = t;
    }
  }
  std::sort(cuts, cuts + n);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i + 1 < n; ++i) {
    const double t0 = cuts[i], t1 = cuts[i + 1], tm = 0.5 * (t0 + t1);
    // On this piece each coordinate stays on one side of the box (or inside its
    // slab), so f(t) = qa t^2 + qb t + qc.
    double qa = 0, qb = 0, qc = 0;
    for (int k = 0; k < 3; ++k) {
      const double pk = a[k] + tm * d[k];
      double bound;
      if (pk < box.min[k])
        bound = box.min[k];
      else if (pk > box.max[k])
        bound = box.max[k];
      else
        continue;
      const double off = a[k] - bound;
      qa += d[k] * d[k];
      qb += 2 * d[k] * off;
      qc += off * off;
    }
    auto f = [&](double t) { return std::max(0.0, (qa * t + qb) * t + qc); };
    best = std::min({best, f(t0), f(t1)});
    if (qa > 0) best = std::min(best, f(std::clamp(-qb / (2 * qa), t0, t1)));
  }
  return std::sqrt(best);
}

}  // namespace carrt::spatial
