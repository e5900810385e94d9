#pragma once
// A uniform-grid broad phase over items with axis-aligned bounding boxes: each
// cell lists the items whose box meets it. The obstacle queries of spatial/
// (ObstacleIndex2: points and segments) and of the rollout kernels
// (PlanarFeasibility: points, per SIMD lane) both use it, so the two agree on
// which obstacles a point can touch.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace carrt::kernels {

/// Threading: immutable after construction; safe for concurrent readers.
class CellLists2 {
 public:
  /// Below this many items the lists save less than they cost: callers scan.
  static constexpr std::size_t kGridFrom = 32;
  /// Item box: {x_min, x_max, y_min, y_max}.
  using Bounds = std::array<double, 4>;

  /// Inactive (no cells): callers scan all items.
  CellLists2() = default;
  /// About one cell per item over the items' common bounding box, split by its
  /// aspect ratio, at most 1024 a side; O(items + cells). Stays inactive below
  /// `from` items, and when big overlapping boxes would be listed in most cells
  /// (the lists would take memory and save little).
  explicit CellLists2(const std::vector<Bounds>& items, std::size_t from = kGridFrom);

  bool active() const { return n_[0] > 0; }
  std::size_t cells(int axis) const { return n_[axis]; }
  double lo(int axis) const { return lo_[axis]; }
  double hi(int axis) const { return hi_[axis]; }
  double cell_size(int axis) const { return h_[axis]; }
  /// 1 / cell_size, or 0 where the cells have no width.
  double inv_cell_size(int axis) const { return inv_h_[axis]; }
  /// Whether (x, y) is in the common bounding box (outside it, no item is met).
  bool covers(double x, double y) const {
    return x >= lo_[0] && x <= hi_[0] && y >= lo_[1] && y <= hi_[1];
  }
  /// The cell index along `axis`, clamped to the grid. Monotone in v (a rounded
  /// subtraction and product, then floor), so a point in an item's box falls in
  /// a cell the item is listed in.
  std::size_t cell(int axis, double v) const;
  /// The items listed in cell (i, j) (i along x).
  std::span<const std::uint32_t> items(std::size_t i, std::size_t j) const {
    const std::size_t c = j * n_[0] + i;
    return {ids_.data() + first_[c], ids_.data() + first_[c + 1]};
  }
  /// The items listed in the cell that holds (x, y); call only where covers(x, y).
  std::span<const std::uint32_t> items_at(double x, double y) const {
    return items(cell(0, x), cell(1, y));
  }

 private:
  std::size_t n_[2] = {0, 0};  // cells per axis; 0: inactive
  double lo_[2] = {0, 0}, hi_[2] = {0, 0}, inv_h_[2] = {0, 0}, h_[2] = {0, 0};
  std::vector<std::uint32_t> first_;  // cell c's items: ids_[first_[c] .. first_[c + 1])
  std::vector<std::uint32_t> ids_;
};

/// The box around a closed disc, padded so that a point the rounded disc test
/// (dx² + dy² ≤ r², in double) accepts can never lie outside it.
CellLists2::Bounds padded_disc_bounds(double cx, double cy, double r);

}  // namespace carrt::kernels
