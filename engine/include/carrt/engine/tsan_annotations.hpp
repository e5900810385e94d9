#pragma once
// Happens-before annotations for ThreadSanitizer around TBB parallel regions.
// Debian's libtbb is not compiled with -fsanitize=thread, so TSan cannot see that
// everything before tbb::parallel_for happens before each task body and that every
// task body happens before parallel_for returns; it then reports the planner's plain
// reads of data written before the region (and writes read after it) as races. A
// ForkJoin states exactly those two guarantees of TBB and nothing more, so real races
// between task bodies are still reported. Without -fsanitize=thread every member is
// empty and inlined away. See docs/hardening.md.
#if defined(__SANITIZE_THREAD__)
#define CARRT_TSAN_ANNOTATE 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CARRT_TSAN_ANNOTATE 1
#endif
#endif

#ifdef CARRT_TSAN_ANNOTATE
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace carrt::tsan {

/// One parallel region's fork and join edges. Construct it before the region,
/// call task_begin() first and task_end() last in every task body, and let it be
/// destroyed after the region has returned. Thread-safe (the annotations only);
/// O(1) per call, nothing at all without ThreadSanitizer.
class ForkJoin {
 public:
  ForkJoin() { release(&fork_); }
  ~ForkJoin() { acquire(&join_); }
  ForkJoin(const ForkJoin&) = delete;
  ForkJoin& operator=(const ForkJoin&) = delete;

  void task_begin() { acquire(&fork_); }
  void task_end() { release(&join_); }

 private:
  static void acquire([[maybe_unused]] void* p) {
#ifdef CARRT_TSAN_ANNOTATE
    __tsan_acquire(p);
#endif
  }
  static void release([[maybe_unused]] void* p) {
#ifdef CARRT_TSAN_ANNOTATE
    __tsan_release(p);
#endif
  }
  char fork_ = 0;  // addresses only: TSan keys its sync objects by address
  char join_ = 0;
};

}  // namespace carrt::tsan
