#pragma once
// Publication of the best solution so far to readers on other threads that
// never wait for the solver (and that the solver never waits for).
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace carrt {

/// The best goal path of a running (or finished) solve at one moment: the
/// path from the start to a vertex in the goal region and its exact cost,
/// copied out of the tree in one piece, so it is never torn.
struct BestSolution {
  double cost = 0.0;                      // exact cost of `path`
  std::vector<std::vector<double>> path;  // start ... a point inside the goal region
  double t = 0.0;                         // seconds since the solve started
  std::uint64_t iterations = 0;           // the 1-based iteration that produced it
};

/// Single-writer, many-reader board of immutable values (read-copy-update with
/// two reader counters, a quiescent-state scheme).
///
/// The writer publishes a new heap value with one atomic exchange; readers copy
/// the current value. A reader registers on the counter of the current epoch
/// parity, loads the pointer, copies, and deregisters: a few atomic operations
/// and a copy, no lock, no spinning on the writer. (It retries registration
/// only if the writer advanced the epoch between two loads, which needs writer
/// progress: lock-free.) A replaced value is freed by the writer once every
/// reader that registered in the epoch of its replacement, or earlier, has
/// deregistered; the writer tests that with one load per publish and never
/// waits either: while readers linger, replaced values just wait on a list.
/// std::atomic<std::shared_ptr> would be simpler but libstdc++ 12 implements it
/// with a lock.
///
/// Threading: publish() from one thread at a time; read() from any number of
/// threads concurrently with publish(). The board must outlive its readers' calls.
template <class T>
class SnapshotBoard {
 public:
  SnapshotBoard() = default;
  SnapshotBoard(const SnapshotBoard&) = delete;
  SnapshotBoard& operator=(const SnapshotBoard&) = delete;
  ~SnapshotBoard() { std::unique_ptr<T>(current_.load()).reset(); }

  /// Makes `value` the current one. Writer only; O(1) plus freeing old values.
  void publish(T value) {
    auto fresh = std::make_unique<T>(std::move(value));
    T* old = current_.exchange(fresh.release(), std::memory_order_seq_cst);
    if (old) retired_.push_back({std::unique_ptr<T>(old), epoch_});
    reclaim();
  }

  /// A copy of the current value, or nothing before the first publish.
  /// Any thread, lock-free; O(copy of T).
  std::optional<T> read() const {
    unsigned parity;
    for (;;) {
      parity = phase_.load(std::memory_order_seq_cst);
      readers_[parity].fetch_add(1, std::memory_order_seq_cst);
      if (phase_.load(std::memory_order_seq_cst) == parity) break;
      readers_[parity].fetch_sub(1, std::memory_order_seq_cst);
    }
    struct Leave {
      std::atomic<std::uint64_t>& counter;
      ~Leave() { counter.fetch_sub(1, std::memory_order_seq_cst); }
    } leave{readers_[parity]};
    const T* p = current_.load(std::memory_order_seq_cst);
    if (!p) return std::nullopt;
    return *p;
  }

  /// Values replaced but not yet freed (bounded unless a reader stalls). Writer only.
  std::size_t retired() const { return retired_.size(); }

 private:
  // Readers that registered in epoch E - 1 are counted on readers_[(E - 1) & 1]
  // (registration precedes the flip to E). When that counter reads zero in epoch
  // E, they are all gone, and by induction so are all earlier ones; a reader can
  // only hold a value replaced in its own epoch or later, so values replaced in
  // epochs <= E - 1 are unreachable. Then the epoch advances.
  void reclaim() {
    const unsigned previous = static_cast<unsigned>((epoch_ + 1) & 1);
    if (readers_[previous].load(std::memory_order_seq_cst) != 0) return;
    std::size_t keep = 0;
    for (auto& r : retired_)
      if (r.epoch >= epoch_) retired_[keep++] = std::move(r);
    retired_.resize(keep);
    ++epoch_;
    phase_.store(static_cast<unsigned>(epoch_ & 1), std::memory_order_seq_cst);
  }

  struct Retired {
    std::unique_ptr<T> value;
    std::uint64_t epoch;
  };
  std::atomic<T*> current_{nullptr};
  std::atomic<unsigned> phase_{0};
  mutable std::atomic<std::uint64_t> readers_[2]{};
  std::uint64_t epoch_ = 0;       // writer only
  std::vector<Retired> retired_;  // writer only
};

}  // namespace carrt
