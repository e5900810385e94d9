#pragma once
// Pieces shared by the point indices over a node arena: the nanoflann include,
// the exact squared distance and the canonical (distance, id) result order.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
// nanoflann 1.4.3 trips GCC's -Wmaybe-uninitialized inside its own bounding-box code.
// Clang has no such warning and would warn about the unknown name.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>
#pragma GCC diagnostic pop
#else
#include <nanoflann.hpp>
#endif
#include <utility>
#include <vector>

namespace carrt::spatial::detail {

/// Summed in dimension order with (q - p)^2 terms, exactly as nanoflann's
/// L2_Simple_Adaptor does, so a brute-force scan and a tree agree bit for bit
/// on every distance and hence on which points fall inside a radius.
template <int D>
inline double squared_distance(const double* q, const std::array<double, D>& p) {
  double s = 0;
  for (int k = 0; k < D; ++k) {
    const double diff = q[k] - p[k];
    s += diff * diff;
  }
  return s;
}

/// (position in the index's id list, or arena id once mapped; squared
/// distance), so tree results and scanned results share one buffer.
using Match = std::pair<std::size_t, double>;

/// The canonical order: results must not depend on a tree's internal layout.
/// A function object rather than a function so std::sort inlines it.
struct Closer {
  bool operator()(const Match& a, const Match& b) const {
    return a.second < b.second || (a.second == b.second && a.first < b.first);
  }
};
inline constexpr Closer closer{};

/// Near sets of up to this many points are sorted by insertion. A 2-D Near set
/// with the rewire factor 1.5 holds about 80 points after 30 000 vertices.
inline constexpr std::size_t kInsertionSortMax = 160;

/// Sorts `matches` (whose .first already holds arena ids) canonically and
/// writes the ids to `out`. A Near set holds a few dozen points, where an
/// insertion sort beats std::sort (BM_NearOrder_*: 1.6-1.9x at 43 points,
/// about 1.4x at 83, 1.2x at 160, level at 10 and near 256; std::sort's
/// mispredicted comparisons cost more than insertion's moves up to there);
/// the comparison is the same, so is the order.
inline void emit_sorted(std::vector<Match>& matches, std::vector<std::uint32_t>& out) {
  if (matches.size() <= kInsertionSortMax) {
    for (std::size_t i = 1; i < matches.size(); ++i) {
      const Match x = matches[i];
      std::size_t j = i;
      for (; j > 0 && closer(x, matches[j - 1]); --j) matches[j] = matches[j - 1];
      matches[j] = x;
    }
  } else {
    std::sort(matches.begin(), matches.end(), closer);
  }
  out.clear();
  for (const auto& m : matches) out.push_back(static_cast<std::uint32_t>(m.first));
}

/// nanoflann dataset view of a run of the ids inserted so far: position i is
/// the arena point points[ids[offset + i]], read in place, never copied.
/// `count` says how many positions the tree may see (all ids for an
/// incremental tree, the built prefix or one block for a static one).
template <int D>
struct ArenaView {
  const std::vector<std::array<double, D>>* points;
  const std::vector<std::uint32_t>* ids;
  std::size_t offset;
  const std::size_t* count;
  const std::array<double, D>& point(std::size_t i) const { return (*points)[(*ids)[offset + i]]; }
  std::size_t kdtree_get_point_count() const { return *count; }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return point(i)[dim]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};

/// nanoflann's L2_Simple_Adaptor with the point fetched once and the loop
/// over a compile-time D: GCC does not inline L2_Simple_Adaptor::evalMetric
/// into the recursive search, and that out-of-line call was the largest single
/// cost in a profile of the queries. Distances are squared_distance's, so
/// trees and scans agree bit for bit.
template <int D>
struct ArenaL2 {
  using ElementType = double;
  using DistanceType = double;
  const ArenaView<D>& view;
  explicit ArenaL2(const ArenaView<D>& v) : view(v) {}
  [[gnu::always_inline]] double evalMetric(const double* q, std::size_t pos, std::size_t) const {
    return squared_distance<D>(q, view.point(pos));
  }
  [[gnu::always_inline]] double accum_dist(double a, double b, std::size_t) const {
    return (a - b) * (a - b);
  }
};

/// nanoflann result sets that add a block's offset to the tree-local
/// positions, so several trees (and a scanned tail) fill one answer, each tree
/// pruning against the bound the earlier ones left from its root on.
struct NearestResult {
  using IndexType = std::size_t;  // the dynamic adaptor casts positions to it
  using DistanceType = double;
  std::size_t offset = 0;
  std::size_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  double worstDist() const { return best_d2; }
  bool full() const { return true; }
  bool addPoint(double d2, std::size_t pos) {
    if (d2 < best_d2) {
      best_d2 = d2;
      best = offset + pos;
    }
    return true;
  }
};

/// The k closest (position, squared distance) pairs seen so far, closest first.
struct KnnResult {
  using IndexType = std::size_t;  // the dynamic adaptor casts positions to it
  using DistanceType = double;
  std::size_t offset = 0;
  std::size_t k = 0;
  std::vector<Match> best;  // (position, squared distance)
  double worstDist() const {
    return best.size() < k ? std::numeric_limits<double>::infinity() : best.back().second;
  }
  bool full() const { return best.size() == k; }
  bool addPoint(double d2, std::size_t pos) {
    if (!(d2 < worstDist())) return true;
    if (best.size() == k) best.pop_back();
    auto at = best.end();
    while (at != best.begin() && (at - 1)->second > d2) --at;
    best.insert(at, Match{offset + pos, d2});
    return true;
  }
};

/// Everything strictly inside the radius, as (position, squared distance).
struct RadiusResult {
  using IndexType = std::size_t;  // the dynamic adaptor casts positions to it
  using DistanceType = double;
  std::size_t offset = 0;
  double r2 = 0;
  std::vector<Match>* out = nullptr;
  double worstDist() const { return r2; }
  bool full() const { return true; }
  bool addPoint(double d2, std::size_t pos) {
    if (d2 < r2) out->emplace_back(offset + pos, d2);
    return true;
  }
};

}  // namespace carrt::spatial::detail
