#pragma once
// Static KD-tree over a subset of a node arena, rebuilt at geometric sizes,
// plus a brute-force tail of the ids inserted since the last rebuild.
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "carrt/spatial/index_support.hpp"

namespace carrt::spatial {

/// nanoflann's static KDTreeSingleIndexAdaptor over the first `built` ids
/// inserted, and a linear scan over the rest (the tail). The tree is rebuilt
/// over all ids once the tail exceeds max(MinTail, built / TailDivisor), so
/// the built sizes grow geometrically and all rebuilds together cost
/// O(TailDivisor * n log n); the price is a tail of up to n / TailDivisor
/// points that every query scans, which at n = 1e5 in the plane costs more
/// than the tree (bench/kdtree_bench.cc; ForestIndex bounds the tail instead).
/// Points must not move once inserted.
/// Threading: not thread-safe (queries share a scratch buffer); one writer and no concurrent
/// readers.
template <int D, std::size_t MinTail = 64, std::size_t TailDivisor = 16>
class RebuildIndex {
  static_assert(TailDivisor > 0);

 public:
  using Point = std::array<double, D>;

  explicit RebuildIndex(const std::vector<Point>& points)
      : points_(&points), view_{&points, &ids_, 0, &built_} {
    tree_ = std::make_unique<Tree>(
        D, view_,
        nanoflann::KDTreeSingleIndexAdaptorParams(
            kLeafSize, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex));
  }
  RebuildIndex(const RebuildIndex&) = delete;  // the tree holds a reference to view_
  RebuildIndex& operator=(const RebuildIndex&) = delete;

  void insert(std::uint32_t id) {
    ids_.push_back(id);
    if (ids_.size() - built_ > std::max(MinTail, built_ / TailDivisor)) flush();
  }

  /// Moves the tail into the tree now (one O(n log n) build). With
  /// MinTail = SIZE_MAX inserts never rebuild, so insert-all-then-flush gives
  /// a plain static index.
  void flush() {
    if (built_ == ids_.size()) return;
    built_ = ids_.size();
    tree_->buildIndex();
  }

  std::size_t size() const { return ids_.size(); }
  const std::vector<std::uint32_t>& ids() const { return ids_; }
  /// How many of the ids are in the tree (the rest are scanned).
  std::size_t built_size() const { return built_; }

  /// The id of the nearest point (ties: whichever is found first).
  /// Requires size() > 0. O(log n + tail) expected.
  std::uint32_t nearest(const double* q) const {
    // The tail first, so the tree prunes against its best from the root on.
    detail::NearestResult rs;
    for (std::size_t i = built_; i < ids_.size(); ++i) rs.addPoint(distance2(q, i), i);
    if (built_ > 0) tree_->findNeighbors(rs, q, nanoflann::SearchParams());
    return ids_[rs.best];
  }

  /// The k nearest ids, ordered by (distance, id).
  void knn(const double* q, std::size_t k, std::vector<std::uint32_t>& out) const {
    knn_.k = std::min(k, ids_.size());
    knn_.best.clear();
    out.clear();
    if (knn_.k == 0) return;  // KnnResult::worstDist reads best.back() once full
    for (std::size_t i = built_; i < ids_.size(); ++i) knn_.addPoint(distance2(q, i), i);
    if (built_ > 0) tree_->findNeighbors(knn_, q, nanoflann::SearchParams());
    for (auto& m : knn_.best) m.first = ids_[m.first];
    detail::emit_sorted(knn_.best, out);
  }

  /// All ids within Euclidean distance r (strictly), ordered by (distance, id).
  void radius(const double* q, double r, std::vector<std::uint32_t>& out) const {
    matches_.clear();
    detail::RadiusResult rs;
    rs.r2 = r * r;
    rs.out = &matches_;
    if (built_ > 0) tree_->findNeighbors(rs, q, nanoflann::SearchParams(32, 0.0f, false));
    for (std::size_t i = built_; i < ids_.size(); ++i) rs.addPoint(distance2(q, i), i);
    for (auto& m : matches_) m.first = ids_[m.first];
    detail::emit_sorted(matches_, out);
  }

 private:
  static constexpr std::size_t kLeafSize = 16;
  using View = detail::ArenaView<D>;
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<detail::ArenaL2<D>, View, D>;

  double distance2(const double* q, std::size_t pos) const {
    return detail::squared_distance<D>(q, (*points_)[ids_[pos]]);
  }

  const std::vector<Point>* points_;
  std::vector<std::uint32_t> ids_;
  std::size_t built_ = 0;
  View view_;
  std::unique_ptr<Tree> tree_;
  mutable std::vector<detail::Match> matches_;
  mutable detail::KnnResult knn_;
};

}  // namespace carrt::spatial
