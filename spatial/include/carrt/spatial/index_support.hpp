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

#include "carrt/kernels/simd.hpp"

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

/// Near sets of up to this many points are sorted by insertion, up to
/// kRankSortMax by ranks, beyond by buckets. A 2-D Near set with the rewire
/// factor 1.5 holds about 80 points after 30 000 vertices.
inline constexpr std::size_t kInsertionSortMax = 16;
inline constexpr std::size_t kRankSortMax = 256;

/// Insertion sort by closer of [first, last).
inline void insertion_sort(Match* first, Match* last) {
  for (Match* i = first + (first != last); i < last; ++i) {
    const Match x = *i;
    Match* j = i;
    for (; j > first && closer(x, *(j - 1)); --j) *j = *(j - 1);
    *j = x;
  }
}
inline void insertion_sort(std::vector<Match>& matches) {
  insertion_sort(matches.data(), matches.data() + matches.size());
}

/// Sorts by closer through ranks: element i goes to the number of distances
/// below its own, counted without a branch over a copy of the distances, a
/// batch of elements per instruction. Equal distances (rare in a Near set,
/// possible: +0 and -0, or two points placed symmetrically) would share a rank;
/// such a set is detected and sorted by insertion instead, so the order is
/// closer's either way. n <= kRankSortMax.
inline void rank_sort(std::vector<Match>& matches) {
  using kernels::simd::Batch;
  constexpr std::size_t kLanes = kernels::simd::kLanes;
  constexpr std::size_t kUnroll = 4;  // independent sums: the add is not one long chain
  const std::size_t n = matches.size();
  const std::size_t padded = (n + kUnroll - 1) / kUnroll * kUnroll;
  alignas(64) std::array<double, kRankSortMax + kLanes + kUnroll> d;
  std::array<Match, kRankSortMax> copy;
  for (std::size_t i = 0; i < n; ++i) {
    d[i] = matches[i].second;
    copy[i] = matches[i];
  }
  // Padding counts below nothing finite; lanes past n are never written out.
  for (std::size_t i = n; i < padded + kLanes; ++i) d[i] = std::numeric_limits<double>::infinity();
  std::array<bool, kRankSortMax> taken{};
  const Batch one(1.0), zero(0.0);
  for (std::size_t b = 0; b < n; b += kLanes) {
    const Batch mine = Batch::load_aligned(d.data() + b);
    std::array<Batch, kUnroll> below;
    below.fill(zero);
    for (std::size_t j = 0; j < padded; j += kUnroll)
      for (std::size_t u = 0; u < kUnroll; ++u)
        below[u] += xsimd::select(Batch(d[j + u]) < mine, one, zero);
    alignas(64) std::array<double, kLanes> rank;
    ((below[0] + below[1]) + (below[2] + below[3])).store_aligned(rank.data());
    for (std::size_t k = 0; k < kLanes && b + k < n; ++k) {
      const auto r = static_cast<std::size_t>(rank[k]);
      if (taken[r]) {  // a tie: two elements with the same count below
        for (std::size_t i = 0; i < n; ++i) matches[i] = copy[i];
        insertion_sort(matches);
        return;
      }
      taken[r] = true;
      matches[r] = copy[b + k];
    }
  }
}

/// Sorts by closer through buckets of the squared distance, about four points
/// each, then insertion within a bucket. The bucket is floor(d2 * scale),
/// monotone in d2, so a smaller distance is never in a later bucket and
/// sorting within buckets gives closer's order. Points uniform in a ball of
/// the plane have uniform squared distances, so the buckets stay even; the
/// large sets come from dense clusters (the goal region, which goal-biased
/// samples fill), which stay spread too. `bucket_of` is scratch. The scatter
/// goes to a fresh buffer: distributing in place by swaps, which needs no
/// allocation, measured 1.7x slower (BM_NearOrderUntied_Buckets, 512 points:
/// 11.2 against 6.4-6.8 us, one run on 2026-12-24).
inline void bucket_sort(std::vector<Match>& matches, std::vector<std::uint32_t>& bucket_of) {
  const std::size_t n = matches.size();
  double top = 0;
  for (const auto& m : matches) top = std::max(top, m.second);
  const std::size_t buckets = n / 4 + 1;
  // An infinite (or zero) top puts every point in bucket 0: slow, still right.
  const double scale = top > 0 && top < std::numeric_limits<double>::infinity()
                           ? static_cast<double>(buckets) / top
                           : 0.0;
  std::vector<std::uint32_t> end(buckets + 1, 0);
  bucket_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = matches[i].second * scale;  // NaN (inf * 0) goes last, not to a cast
    const std::size_t b =
        x < static_cast<double>(buckets) ? (x > 0 ? static_cast<std::size_t>(x) : 0) : buckets - 1;
    bucket_of[i] = static_cast<std::uint32_t>(b);
    ++end[b + 1];
  }
  for (std::size_t b = 1; b <= buckets; ++b) end[b] += end[b - 1];  // end[b]: bucket b's start
  std::vector<Match> sorted(n);
  for (std::size_t i = 0; i < n; ++i) sorted[end[bucket_of[i]]++] = matches[i];
  // Now end[b] is bucket b's end, and end[b - 1] (0 for b = 0) its start.
  for (std::size_t b = 0, start = 0; b < buckets; start = end[b], ++b)
    insertion_sort(sorted.data() + start, sorted.data() + end[b]);
  matches.swap(sorted);
}

/// Sorts `matches` (whose .first already holds arena ids) canonically and
/// writes the ids to `out`. A Near set holds a few dozen points, where
/// counting ranks beats insertion and std::sort, and a handful, where
/// insertion wins; around the goal it holds hundreds, where buckets win
/// (BM_NearOrder*). The comparison is the same, so is the order.
inline void emit_sorted(std::vector<Match>& matches, std::vector<std::uint32_t>& out) {
  if (matches.size() <= kInsertionSortMax)
    insertion_sort(matches);
  else if (matches.size() <= kRankSortMax)
    rank_sort(matches);
  else
    bucket_sort(matches, out);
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
