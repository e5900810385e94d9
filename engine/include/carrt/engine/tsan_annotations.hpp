#pragma once
// Happens-before annotations for ThreadSanitizer around TBB parallel regions.
// Debian's libtbb is not compiled with -fsanitize=thread, so TSan cannot see that
// everything before tbb::parallel_for happens before each task body and that every
// task body happens before parallel_for returns; it then reports the planner's plain
// reads of data written before the region (and writes read after it) as races. A
// ForkJoin states those two guarantees of TBB, and its TaskBody the hand-over of a
// task's memory from one task to the next; nothing orders two task bodies running
// at once, so real races between them are still reported. Without -fsanitize=thread every member is
// empty and inlined away. See docs/hardening.md.
#if defined(__SANITIZE_THREAD__)
#define CARRT_TSAN_ANNOTATE 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CARRT_TSAN_ANNOTATE 1
#endif
#endif

#include <utility>

#ifdef CARRT_TSAN_ANNOTATE
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace carrt::tsan {

inline void acquire([[maybe_unused]] const void* p) {
#ifdef CARRT_TSAN_ANNOTATE
  __tsan_acquire(const_cast<void*>(p));
#endif
}
inline void release([[maybe_unused]] const void* p) {
#ifdef CARRT_TSAN_ANNOTATE
  __tsan_release(const_cast<void*>(p));
#endif
}

class ForkJoin;

/// A task body that carries the fork edge in its own bytes. TBB copies a body
/// into every task it spawns, and a worker reads that copy (the captures) before
/// the first line of the body runs; an acquire inside the body comes too late for
/// those reads, and ThreadSanitizer then reports them, now and then, as races with
/// the copy (seen in CI, 2026-12-21). So every copy acquires at its source's
/// address first and releases at its own address last, and every call acquires at
/// its own address first: the edges need no capture to find them.
/// TBB also reuses a finished task's memory for a task built by another thread,
/// which TSan cannot see either; so a copy also acquires at its own address before
/// writing it, and a call releases there after its last read of its own bytes.
/// The call then releases the region's join edge. Thread-safe as a TBB body
/// (const calls from any thread); the copies cost nothing without ThreadSanitizer.
template <class F>
class TaskBody {
 public:
  TaskBody(ForkJoin& region, F f) : region_((acquire(this), &region)), f_(std::move(f)) {
    release(this);
  }
  // Also TBB's moves: with no move constructor declared, they take this one.
  TaskBody(const TaskBody& o) : region_(handed(o, this).region_), f_(o.f_) { release(this); }
  TaskBody& operator=(const TaskBody&) = delete;
  ~TaskBody() = default;

  template <class... A>
  void operator()(A&&... a) const;

 private:
  static const TaskBody& handed(const TaskBody& from, const void* to) {
    acquire(to);
    acquire(&from);
    return from;
  }
  ForkJoin* region_;  // first: initialised, through handed(), before f_ is read
  F f_;
};

/// One parallel region's fork and join edges. Construct it before the region,
/// hand every task body through body(), and let it be destroyed after the region
/// has returned: its destructor takes the join edge of every body call. Thread-safe
/// (the annotations only); O(1) per call, nothing at all without ThreadSanitizer.
class ForkJoin {
 public:
  ForkJoin() = default;
  ~ForkJoin() { acquire(&join_); }
  ForkJoin(const ForkJoin&) = delete;
  ForkJoin& operator=(const ForkJoin&) = delete;

  /// `f` as a body for tbb::parallel_for or task_arena::enqueue.
  template <class F>
  auto body(F f) {
#ifdef CARRT_TSAN_ANNOTATE
    return TaskBody<F>(*this, std::move(f));
#else
    return f;
#endif
  }

 private:
  template <class F>
  friend class TaskBody;
  void task_end() const { release(&join_); }
  char join_ = 0;  // an address only: TSan keys its sync objects by address
};

template <class F>
template <class... A>
void TaskBody<F>::operator()(A&&... a) const {
  acquire(this);
  f_(std::forward<A>(a)...);
  ForkJoin* const region = region_;  // the last read of this body's bytes
  release(this);
  region->task_end();
}

}  // namespace carrt::tsan
