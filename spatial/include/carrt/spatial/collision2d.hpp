#pragma once
// Exact 2-D collision primitives: closed axis-aligned boxes and closed discs
// against points and straight segments.
#include <vector>

namespace carrt::spatial {

struct Box2 {
  double min[2];
  double max[2];
};

struct Circle2 {
  double center[2];
  double radius;
};

bool point_in_box(const Box2& b, double x, double y);
bool point_in_circle(const Circle2& c, double x, double y);
/// True when the closed segment a-b meets the closed box (Liang-Barsky clipping).
bool segment_hits_box(const Box2& b, const double a[2], const double e[2]);
/// True when the closed segment a-b meets the closed disc.
bool segment_hits_circle(const Circle2& c, const double a[2], const double e[2]);

/// The obstacles of a planar scenario. Threading: immutable after set-up, safe
/// for concurrent readers.
struct Obstacles2 {
  std::vector<Box2> boxes;
  std::vector<Circle2> circles;

  bool empty() const { return boxes.empty() && circles.empty(); }
  bool contains(double x, double y) const;
  bool segment_hits(const double a[2], const double b[2]) const;
};

}  // namespace carrt::spatial
