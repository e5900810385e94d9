#pragma once
// Static KD-trees over consecutive blocks of a node arena's inserted ids, at
// doubling sizes (the logarithmic method), plus a bounded brute-force tail.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <numeric>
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
/// while nobody inserts; knn() and the two-argument radius() share a scratch
/// buffer; with deferred builds, try_build(), build_offered() and offered_size()
/// are safe on any thread at any time, and every other member is the inserting
/// thread's.
template <int D, std::size_t Tail = 256>
class ForestIndex {
  static_assert(Tail > 0);

 public:
  using Point = std::array<double, D>;
  static constexpr std::size_t kTail = Tail;

  explicit ForestIndex(const std::vector<Point>& points) : points_(&points) {}
  ForestIndex(const ForestIndex&) = delete;  // the trees' views point at this object's ids_
  ForestIndex& operator=(const ForestIndex&) = delete;

  /// Adds an id. With merge = false the id stays in the scanned tail even when
  /// the tail is full, deferring the O(n log n) block build (a caller near its
  /// deadline); the next insert with merge = true folds the whole tail in.
  /// Deferral changes no query result, only its speed.
  void insert(std::uint32_t id, bool merge = true) {
    ids_.push_back(id);
    if (!merge || deferred_ || ids_.size() - covered_ < Tail) return;
    const auto [begin, count, merged] = next_block();
    blocks_.resize(blocks_.size() - merged);
    blocks_.push_back(std::make_unique<Block>(*points_, ids_, begin, count));
    covered_ = ids_.size();
  }

  // ---- Deferred builds ------------------------------------------------------
  // A parallel planner's inserts happen in a serial commit while another thread
  // idles, so there the block build can leave the inserting thread: with
  // deferred builds on, insert() never builds; offer_build() copies the
  // positions of the block the next merge would make, any thread may then run
  // try_build() while the index is queried and inserted into (the build reads
  // only that copy), and install_build() puts the built block in place. The
  // ids wait in the scanned tail meanwhile, so every query's answer is the same
  // at every stage; only its speed changes.

  /// Turns deferred builds on or off. Off: a built offer is installed and an
  /// unclaimed one dropped (its ids stay in the tail). Requires that no
  /// try_build() runs.
  void defer_builds(bool on) {
    if (!on && state_.load(std::memory_order_acquire) != kIdle) {
      if (!install_build()) drop_offer();
    }
    deferred_ = on;
  }
  /// Whether offer_build() has a block to offer: deferred, no offer out, a full tail.
  bool build_due() const {
    return deferred_ && state_.load(std::memory_order_relaxed) == kIdle &&
           ids_.size() - covered_ >= Tail;
  }
  /// The next merge's block, its positions copied, for try_build(). Requires build_due().
  void offer_build() {
    const auto [begin, count, merged] = next_block();
    offered_ = std::make_unique<Block>(*points_, ids_, begin, count, Block::kCopy);
    offered_merged_ = merged;
    offered_count_.store(count, std::memory_order_relaxed);
    state_.store(kOffered, std::memory_order_release);
  }
  /// The number of points of the latest offer (any thread).
  std::size_t offered_size() const { return offered_count_.load(std::memory_order_relaxed); }
  /// Whether an offer waits for a builder (any thread).
  bool build_offered() const { return state_.load(std::memory_order_acquire) == kOffered; }
  /// Builds the offered block if no other thread has claimed it (any thread).
  /// True if this call built it.
  bool try_build() {
    int expected = kOffered;
    if (!state_.compare_exchange_strong(expected, kClaimed, std::memory_order_acq_rel))
      return false;
    offered_->tree.buildIndex();
    state_.store(kBuilt, std::memory_order_release);
    return true;
  }
  /// Puts a built offer in place of the blocks it merges; false if there is none.
  /// Nobody may query meanwhile.
  bool install_build() {
    if (state_.load(std::memory_order_acquire) != kBuilt) return false;
    std::unique_ptr<Block> b = std::move(offered_);
    b->adopt(*points_, ids_);
    covered_ = b->view.offset + b->count;
    blocks_.resize(blocks_.size() - offered_merged_);
    blocks_.push_back(std::move(b));
    state_.store(kIdle, std::memory_order_relaxed);
    return true;
  }
  /// Ids in the scanned tail (those not in an installed block).
  std::size_t tail_size() const { return ids_.size() - covered_; }

  std::size_t size() const { return ids_.size(); }
  /// Heap bytes held, estimated: the id list, the blocks (nanoflann's index list
  /// and node pool, kBlockBytesPerPoint) and an offer's copied positions.
  /// The inserting thread only.
  std::size_t bytes() const {
    std::size_t b = ids_.capacity() * sizeof(std::uint32_t) + covered_ * kBlockBytesPerPoint +
                    matches_.capacity() * sizeof(detail::Match);
    if (offered_)
      b += offered_->count * (sizeof(Point) + sizeof(std::uint32_t) + kBlockBytesPerPoint);
    return b;
  }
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
  // A built block's index list (4 B a point) and node pool (about two nodes of
  // ~40 B per leaf of kLeafSize points), rounded up.
  static constexpr std::size_t kBlockBytesPerPoint = 12;
  using View = detail::ArenaView<D>;
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<detail::ArenaL2<D>, View, D>;

  /// One static tree; heap-allocated so the tree's reference to `view` stays valid.
  struct Block {
    Block(const std::vector<Point>& points, const std::vector<std::uint32_t>& ids,
          std::size_t begin, std::size_t n)
        : count(n),
          view{&points, &ids, begin, &count},
          tree(D, view, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {}
    /// Unbuilt, over a copy of its positions in the same order (own_ids is
    /// 0, 1, ...), so the tree built from it equals the one built in place.
    enum CopyTag { kCopy };
    Block(const std::vector<Point>& points, const std::vector<std::uint32_t>& ids,
          std::size_t begin, std::size_t n, CopyTag)
        : count(n),
          own_points(gather(points, ids, begin, n)),
          own_ids(iota(n)),
          view{&own_points, &own_ids, 0, &count},
          tree(D, view,
               nanoflann::KDTreeSingleIndexAdaptorParams(
                   kLeafSize, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex)),
          begin_(begin) {}
    /// A built copy-block reads the live arrays from now on (the same points).
    void adopt(const std::vector<Point>& points, const std::vector<std::uint32_t>& ids) {
      view = View{&points, &ids, begin_, &count};
      std::vector<Point>().swap(own_points);
      std::vector<std::uint32_t>().swap(own_ids);
    }
    static std::vector<Point> gather(const std::vector<Point>& points,
                                     const std::vector<std::uint32_t>& ids, std::size_t begin,
                                     std::size_t n) {
      std::vector<Point> out(n);
      for (std::size_t i = 0; i < n; ++i) out[i] = points[ids[begin + i]];
      return out;
    }
    static std::vector<std::uint32_t> iota(std::size_t n) {
      std::vector<std::uint32_t> out(n);
      std::iota(out.begin(), out.end(), std::uint32_t{0});
      return out;
    }
    std::size_t count;
    std::vector<Point> own_points;
    std::vector<std::uint32_t> own_ids;
    View view;
    Tree tree;
    std::size_t begin_ = 0;
  };

  struct NextBlock {
    std::size_t begin, count, merged;  // ids_[begin, begin + count), replacing `merged` blocks
  };
  /// The block a merge now would make: the tail and the trailing blocks not larger.
  NextBlock next_block() const {
    std::size_t begin = covered_, count = ids_.size() - covered_, merged = 0;
    for (auto it = blocks_.rbegin(); it != blocks_.rend() && (*it)->count <= count; ++it) {
      begin = (*it)->view.offset;
      count += (*it)->count;
      ++merged;
    }
    return {begin, count, merged};
  }

  static constexpr int kIdle = 0, kOffered = 1, kClaimed = 2, kBuilt = 3;
  /// Without a claim (after the spinners are joined, or on the inserting thread).
  void drop_offer() {
    int expected = kOffered;
    if (state_.compare_exchange_strong(expected, kIdle, std::memory_order_acq_rel))
      offered_.reset();
  }

  double distance2(const double* q, std::size_t pos) const {
    return detail::squared_distance<D>(q, (*points_)[ids_[pos]]);
  }

  const std::vector<Point>* points_;
  std::vector<std::uint32_t> ids_;
  std::size_t covered_ = 0;                     // ids_[0, covered_) are in blocks_
  std::vector<std::unique_ptr<Block>> blocks_;  // by position, so by non-increasing size
  bool deferred_ = false;
  std::unique_ptr<Block> offered_;  // written before state_ says kOffered, read by its claimer
  std::size_t offered_merged_ = 0;
  std::atomic<int> state_{kIdle};
  std::atomic<std::size_t> offered_count_{0};
  mutable std::vector<detail::Match> matches_;
  mutable detail::KnnResult knn_;
};

}  // namespace carrt::spatial
