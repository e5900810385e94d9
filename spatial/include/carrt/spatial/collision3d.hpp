#pragma once
// Exact 3-D distances between segments, points and axis-aligned boxes, and the
// capsule tests built on them (the Nao arms, docs/arm.md).
#include <Eigen/Core>

namespace carrt::spatial {

/// A closed axis-aligned box [min, max] in metres.
struct Box3 {
  Eigen::Vector3d min, max;
};

/// A closed sphere.
struct Sphere3 {
  Eigen::Vector3d center;
  double radius;
};

/// A capsule: all points within `radius` of the segment a-b.
struct Capsule3 {
  Eigen::Vector3d a, b;
  double radius;
};

/// Distance from point p to segment a-b (a == b allowed). O(1), thread-safe.
double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b);

/// Distance between segments p1-q1 and p2-q2 (degenerate segments allowed):
/// the minimiser of the clamped normal equations (Ericson, Real-Time Collision
/// Detection, 5.1.9). O(1), thread-safe.
double segment_segment_distance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                const Eigen::Vector3d& p2, const Eigen::Vector3d& q2);

/// Exact distance from segment a-b to a box (0 when they meet). The squared
/// distance is a quadratic in the segment parameter between the parameters where
/// a coordinate crosses one of the box's face planes (at most 6), so each of the
/// at most 7 pieces is minimised in closed form. O(1), thread-safe.
double segment_box_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box3& box);

/// True when the bounding box of capsule c, grown by margin, meets the box [lo, hi] (closed).
inline bool capsule_boxes_overlap(const Capsule3& c, const Eigen::Vector3d& lo,
                                  const Eigen::Vector3d& hi, double margin) {
  const Eigen::Vector3d cmin = c.a.cwiseMin(c.b).array() - (c.radius + margin);
  const Eigen::Vector3d cmax = c.a.cwiseMax(c.b).array() + (c.radius + margin);
  return (cmin.array() <= hi.array()).all() && (lo.array() <= cmax.array()).all();
}

/// Closed intersection tests (touching counts as a hit). A bounding-box test
/// first skips the exact distance for far-apart pairs (most of them, in the arm
/// checks). O(1), thread-safe.
inline bool capsule_hits_box(const Capsule3& c, const Box3& box) {
  return capsule_boxes_overlap(c, box.min, box.max, 0.0) &&
         segment_box_distance(c.a, c.b, box) <= c.radius;
}
inline bool capsule_hits_sphere(const Capsule3& c, const Sphere3& s) {
  return point_segment_distance(s.center, c.a, c.b) <= c.radius + s.radius;
}
inline bool capsule_hits_capsule(const Capsule3& c, const Capsule3& d) {
  return capsule_boxes_overlap(c, d.a.cwiseMin(d.b), d.a.cwiseMax(d.b), d.radius) &&
         segment_segment_distance(c.a, c.b, d.a, d.b) <= c.radius + d.radius;
}

}  // namespace carrt::spatial
