#pragma once
// Exact 2-D collision primitives: closed axis-aligned boxes and closed discs
// against points and straight segments.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "carrt/kernels/cell_lists.hpp"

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

/// Obstacles2 behind a uniform-grid broad phase (kernels::CellLists2): each
/// cell lists the obstacles whose (slightly padded) bounding box meets it, and a
/// query tests only the obstacles of the cells it touches, with the same exact
/// predicates, so every answer equals Obstacles2's (tests compare them on random
/// scenes). A segment walks the cells along its longer axis, one column (or row)
/// at a time, with a cell of margin across it for rounding. Below kGridFrom
/// obstacles it scans them all, which is faster there.
/// Threading: immutable after construction; safe for concurrent readers.
class ObstacleIndex2 {
 public:
  static constexpr std::size_t kGridFrom = kernels::CellLists2::kGridFrom;
  ObstacleIndex2() = default;
  explicit ObstacleIndex2(Obstacles2 obstacles);
  const Obstacles2& obstacles() const { return o_; }
  bool empty() const { return o_.empty(); }
  bool contains(double x, double y) const;
  bool segment_hits(const double a[2], const double b[2]) const;

 private:
  /// True when one of cell (i, j)'s obstacles passes box_test (a box) or circle_test (a disc).
  template <class BoxTest, class CircleTest>
  bool any_in_cell(std::size_t i, std::size_t j, BoxTest&& box_test,
                   CircleTest&& circle_test) const;
  bool cell_hits(std::size_t i, std::size_t j, const double a[2], const double b[2]) const;
  Obstacles2 o_;
  kernels::CellLists2 grid_;  // item ids: < boxes.size(): a box, else a circle
};

}  // namespace carrt::spatial
