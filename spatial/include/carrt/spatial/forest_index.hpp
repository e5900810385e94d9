#pragma once
// Static KD-trees over consecutive blocks of a node arena's inserted ids, at
// doubling sizes (the logarithmic method), plus a bounded brute-force tail.
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "carrt/spatial/index_support.hpp"

namespace carrt::spatial {

/// nanoflann static KDTreeSingleIndexAdaptor trees over blocks of Tail * 2^j
/// consecutive inserted ids and a linear scan over the last < Tail ids. A full
/// tail becomes a block, merging with equal-sized blocks like a binary counter,
/// so each id is built into at most log2(n / Tail) + 1 trees (O(n log^2 n)
/// work in all, the large trees rarely) and a query visits at most that many
/// trees, largest first so a nearest query prunes the small ones against a
/// tight bound, plus fewer than Tail scanned points.
/// Points must not move once inserted.
/// Threading: insert() is a write; nearest() and the radius() overload with a
/// caller-owned scratch buffer are const and safe from several threads at once
/// while nobody inserts; knn() and the two-argument radius() share a scratch buffer.
template <int D, std::size_t Tail = 256>
class ForestIndex {
  static_assert(Tail > 0);

 public:
  using Point = std::array<double, D>;

  explicit ForestIndex(const std::vector<Point>& points) : points_(&points) {}
  ForestIndex(const ForestIndex&) = delete;  // the trees' views point at this object's ids_
  ForestIndex& operator=(const ForestIndex&) = delete;

  /// Adds an id. With merge = false the id stays in the scanned tail even when
  /// the tail is full, deferring the O(n log n) block build (a caller near its
  /// deadline); the next insert with merge = true folds the whole tail in.
  /// Deferral changes no query result, only its speed.
  void insert(std::uint32_t id, bool merge = true) {
    ids_.push_back(id);
    if (!merge || ids_.size() - covered_ < Tail) return;
    std::size_t begin = covered_, count = ids_.size() - covered_;
    while (!blocks_.empty() && blocks_.back()->count <= count) {
      begin = blocks_.back()->view.offset;
      count += blocks_.back()->count;
      blocks_.pop_back();
    }
    blocks_.push_back(std::make_unique<Block>(*points_, ids_, begin, count));
    covered_ = ids_.size();
  }

  std::size_t size() const { return ids_.size(); }
  const std::vector<std::uint32_t>& ids() const { return ids_; }

  /// The id of the nearest point (ties: whichever is found first).
  /// Requires size() > 0. O(log^2 n + Tail) expected.
  std::uint32_t nearest(const double* q) const {
    detail::NearestResult rs;
    for (const auto& b : blocks_) {
      rs.offset = b->view.offset;
      b->tree.findNeighbors(rs, q, nanoflann::SearchParams());
    }
    rs.offset = 0;
    for (std::size_t i = covered_; i < ids_.size(); ++i) rs.addPoint(distance2(q, i), i);
    return ids_[rs.best];
  }

  /// The k nearest ids, ordered by (distance, id).
  void knn(const double* q, std::size_t k, std::vector<std::uint32_t>& out) const {
    knn_.k = std::min(k, ids_.size());
    knn_.best.clear();
    out.clear();
    if (knn_.k == 0) return;  // KnnResult::worstDist reads best.back() once full
    for (const auto& b : blocks_) {
      knn_.offset = b->view.offset;
      b->tree.findNeighbors(knn_, q, nanoflann::SearchParams());
    }
    knn_.offset = 0;
    for (std::size_t i = covered_; i < ids_.size(); ++i) knn_.addPoint(distance2(q, i), i);
    for (auto& m : knn_.best) m.first = ids_[m.first];
    detail::emit_sorted(knn_.best, out);
  }

  /// All ids within Euclidean distance r (strictly), ordered by (distance, id).
  void radius(const double* q, double r, std::vector<std::uint32_t>& out) const {
    radius(q, r, out, matches_);
  }

  /// As radius() above with a caller-owned scratch buffer, so concurrent
  /// queries (no concurrent insert) are safe. On return scratch[i] holds
  /// (out[i], its squared distance), so a caller can keep the distances.
  void radius(const double* q, double r, std::vector<std::uint32_t>& out,
              std::vector<detail::Match>& scratch) const {
    scratch.clear();
    detail::RadiusResult rs;
    rs.r2 = r * r;
    rs.out = &scratch;
    for (const auto& b : blocks_) {
      rs.offset = b->view.offset;
      b->tree.findNeighbors(rs, q, nanoflann::SearchParams(32, 0.0f, false));
    }
    rs.offset = 0;
    for (std::size_t i = covered_; i < ids_.size(); ++i) rs.addPoint(distance2(q, i), i);
    for (auto& m : scratch) m.first = ids_[m.first];
    detail::emit_sorted(scratch, out);
  }

 private:
  static constexpr std::size_t kLeafSize = 16;
  using View = detail::ArenaView<D>;
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<detail::ArenaL2<D>, View, D>;

  /// One static tree; heap-allocated so the tree's reference to `view` stays valid.
  struct Block {
    Block(const std::vector<Point>& points, const std::vector<std::uint32_t>& ids,
          std::size_t begin, std::size_t n)
        : count(n),
          view{&points, &ids, begin, &count},
          tree(D, view, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {}
    std::size_t count;
    View view;
    Tree tree;
  };

  double distance2(const double* q, std::size_t pos) const {
    return detail::squared_distance<D>(q, (*points_)[ids_[pos]]);
  }

  const std::vector<Point>* points_;
  std::vector<std::uint32_t> ids_;
  std::size_t covered_ = 0;                     // ids_[0, covered_) are in blocks_
  std::vector<std::unique_ptr<Block>> blocks_;  // by position, so by non-increasing size
  mutable std::vector<detail::Match> matches_;
  mutable detail::KnnResult knn_;
};

}  // namespace carrt::spatial
