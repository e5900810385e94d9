#pragma once
// Incremental KD-tree over a subset of a node arena: nanoflann's dynamic
// adaptor (the logarithmic method: static trees of sizes 1, 2, 4, ...).
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "carrt/spatial/index_support.hpp"

namespace carrt::spatial {

/// Incremental KD-tree (nanoflann's KDTreeSingleIndexDynamicAdaptor) over the
/// arena points `points[id]` for the ids inserted so far. An insert merges
/// trees like a binary counter (O(log^2 n) amortised); a query visits every
/// non-empty tree. Points must not move once inserted (the arena only appends).
/// Threading: not thread-safe (queries share scratch buffers); one writer and no concurrent
/// readers.
template <int D>
class DynamicIndex {
 public:
  using Point = std::array<double, D>;

  explicit DynamicIndex(const std::vector<Point>& points) : view_{&points, &ids_, 0, &count_} {
    tree_ = std::make_unique<Tree>(D, view_, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  }
  DynamicIndex(const DynamicIndex&) = delete;  // the tree holds a reference to view_
  DynamicIndex& operator=(const DynamicIndex&) = delete;

  void insert(std::uint32_t id) {
    ids_.push_back(id);
    count_ = ids_.size();
    const auto k = static_cast<std::uint32_t>(count_ - 1);
    tree_->addPoints(k, k);
  }

  std::size_t size() const { return ids_.size(); }
  const std::vector<std::uint32_t>& ids() const { return ids_; }

  /// The id of the nearest point (ties: whichever the trees report first).
  /// Requires size() > 0. O(log^2 n) expected.
  std::uint32_t nearest(const double* q) const {
    detail::NearestResult rs;
    tree_->findNeighbors(rs, q, nanoflann::SearchParams());
    return ids_[rs.best];
  }

  /// The k nearest ids, ordered by (distance, id).
  void knn(const double* q, std::size_t k, std::vector<std::uint32_t>& out) const {
    knn_.k = std::min(k, ids_.size());
    knn_.best.clear();
    out.clear();
    if (knn_.k == 0) return;  // KnnResult::worstDist reads best.back() once full
    tree_->findNeighbors(knn_, q, nanoflann::SearchParams());
    for (auto& m : knn_.best) m.first = ids_[m.first];
    detail::emit_sorted(knn_.best, out);
  }

  /// All ids within Euclidean distance r (strictly), ordered by (distance, id)
  /// so callers see the same order whatever the trees' internal layout.
  void radius(const double* q, double r, std::vector<std::uint32_t>& out) const {
    matches_.clear();
    detail::RadiusResult rs;
    rs.r2 = r * r;
    rs.out = &matches_;
    tree_->findNeighbors(rs, q, nanoflann::SearchParams(32, 0.0f, false));
    for (auto& m : matches_) m.first = ids_[m.first];
    detail::emit_sorted(matches_, out);
  }

 private:
  static constexpr std::size_t kLeafSize = 16;
  using View = detail::ArenaView<D>;
  using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<detail::ArenaL2<D>, View, D>;

  std::vector<std::uint32_t> ids_;
  std::size_t count_ = 0;
  View view_;
  std::unique_ptr<Tree> tree_;
  mutable std::vector<detail::Match> matches_;
  mutable detail::KnnResult knn_;
};

}  // namespace carrt::spatial
