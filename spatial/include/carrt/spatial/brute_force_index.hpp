#pragma once
// Linear-scan point index: the reference the KD-trees are tested and
// benchmarked against.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "carrt/spatial/index_support.hpp"

namespace carrt::spatial {

/// Brute-force index over the arena points `points[id]` for the ids inserted
/// so far; every query scans all of them. Points must not move once inserted.
/// Threading: not thread-safe (queries share a scratch buffer); one writer and no concurrent
/// readers.
template <int D>
class BruteForceIndex {
 public:
  using Point = std::array<double, D>;

  explicit BruteForceIndex(const std::vector<Point>& points) : points_(&points) {}
  BruteForceIndex(const BruteForceIndex&) = delete;
  BruteForceIndex& operator=(const BruteForceIndex&) = delete;

  void insert(std::uint32_t id) { ids_.push_back(id); }

  std::size_t size() const { return ids_.size(); }
  const std::vector<std::uint32_t>& ids() const { return ids_; }

  /// The id of the nearest point (ties: smallest id). Requires size() > 0. O(n).
  std::uint32_t nearest(const double* q) const {
    std::uint32_t best = ids_[0];
    double best_d2 = detail::squared_distance<D>(q, (*points_)[best]);
    for (std::size_t i = 1; i < ids_.size(); ++i) {
      const std::uint32_t id = ids_[i];
      const double d2 = detail::squared_distance<D>(q, (*points_)[id]);
      if (d2 < best_d2 || (d2 == best_d2 && id < best)) {
        best = id;
        best_d2 = d2;
      }
    }
    return best;
  }

  /// The k nearest ids, ordered by (distance, id).
  void knn(const double* q, std::size_t k, std::vector<std::uint32_t>& out) const {
    fill_all(q);
    k = std::min(k, matches_.size());
    std::partial_sort(matches_.begin(), matches_.begin() + static_cast<std::ptrdiff_t>(k),
                      matches_.end(), detail::closer);
    matches_.resize(k);
    detail::emit_sorted(matches_, out);
  }

  /// All ids within Euclidean distance r (strictly), ordered by (distance, id).
  void radius(const double* q, double r, std::vector<std::uint32_t>& out) const {
    const double r2 = r * r;
    matches_.clear();
    for (const std::uint32_t id : ids_) {
      const double d2 = detail::squared_distance<D>(q, (*points_)[id]);
      if (d2 < r2) matches_.emplace_back(id, d2);
    }
    detail::emit_sorted(matches_, out);
  }

 private:
  void fill_all(const double* q) const {
    matches_.clear();
    for (const std::uint32_t id : ids_)
      matches_.emplace_back(id, detail::squared_distance<D>(q, (*points_)[id]));
  }

  const std::vector<Point>* points_;
  std::vector<std::uint32_t> ids_;
  mutable std::vector<detail::Match> matches_;
};

}  // namespace carrt::spatial
