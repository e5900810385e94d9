#pragma once
// Nearest / k-nearest / radius search over a subset of a node arena's points,
// growing one point at a time, without copying the points.
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
// nanoflann 1.4.3 trips GCC's -Wmaybe-uninitialized inside its own bounding-box code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>
#pragma GCC diagnostic pop
#include <utility>
#include <vector>

namespace carrt::spatial {

/// Incremental KD-tree (nanoflann's logarithmic-rebuild dynamic index) over
/// the arena points `points[id]` for the ids inserted so far. Points must not
/// move once inserted (the arena only appends). Threading: not thread-safe;
/// one writer and no concurrent readers.
template <int D>
class KdIndex {
 public:
  using Point = std::array<double, D>;

  explicit KdIndex(const std::vector<Point>& points) : adaptor_{&points, &ids_} {
    tree_ = std::make_unique<Tree>(D, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  }

  void insert(std::uint32_t id) {
    ids_.push_back(id);
    const auto k = static_cast<std::uint32_t>(ids_.size() - 1);
    tree_->addPoints(k, k);
  }

  std::size_t size() const { return ids_.size(); }
  const std::vector<std::uint32_t>& ids() const { return ids_; }

  /// The id of the nearest point (ties: smallest squared distance found first).
  /// Requires size() > 0. O(log^2 n) expected.
  std::uint32_t nearest(const double* q) const {
    std::size_t idx = 0;
    double d2 = 0;
    nanoflann::KNNResultSet<double, std::size_t> rs(1);
    rs.init(&idx, &d2);
    tree_->findNeighbors(rs, q, nanoflann::SearchParams());
    return ids_[idx];
  }

  /// The k nearest ids, closest first.
  void knn(const double* q, std::size_t k, std::vector<std::uint32_t>& out) const {
    k = std::min(k, ids_.size());
    std::vector<std::size_t> idx(k);
    std::vector<double> d2(k);
    nanoflann::KNNResultSet<double, std::size_t> rs(k);
    rs.init(idx.data(), d2.data());
    tree_->findNeighbors(rs, q, nanoflann::SearchParams());
    out.clear();
    for (std::size_t i = 0; i < rs.size(); ++i) out.push_back(ids_[idx[i]]);
  }

  /// All ids within Euclidean distance r (strictly), ordered by (distance, id)
  /// so callers see the same order whatever the tree's internal layout.
  void radius(const double* q, double r, std::vector<std::uint32_t>& out) const {
    matches_.clear();
    nanoflann::RadiusResultSet<double, std::size_t> rs(r * r, matches_);
    tree_->findNeighbors(rs, q, nanoflann::SearchParams(32, 0.0f, false));
    for (auto& m : matches_) m.first = ids_[m.first];
    std::sort(matches_.begin(), matches_.end(), [](const auto& a, const auto& b) {
      return a.second < b.second || (a.second == b.second && a.first < b.first);
    });
    out.clear();
    for (const auto& m : matches_) out.push_back(static_cast<std::uint32_t>(m.first));
  }

 private:
  struct Adaptor {
    const std::vector<Point>* points;
    const std::vector<std::uint32_t>* ids;
    std::size_t kdtree_get_point_count() const { return ids->size(); }
    double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[(*ids)[i]][dim]; }
    template <class Bbox>
    bool kdtree_get_bbox(Bbox&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<
      nanoflann::L2_Simple_Adaptor<double, Adaptor>, Adaptor, D>;

  std::vector<std::uint32_t> ids_;
  Adaptor adaptor_;
  std::unique_ptr<Tree> tree_;
  mutable std::vector<std::pair<std::size_t, double>> matches_;
};

}  // namespace carrt::spatial
