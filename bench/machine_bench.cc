// The machine under the parallel benchmarks: how long one cache line takes to
// travel from one core to another and back. On these virtual machines it depends
// on where the host puts the two vCPUs, it changes between sittings (and within
// one), and the two-thread planner's speed changes with it, while one-thread
// solves (and tools/speedup.py's core checks, which share nothing) do not
// (docs/performance.md). tools/speedup.py --round-trip runs it next to each
// scenario's solves.
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

namespace {

std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

/// Pins the calling thread to one CPU while it lives, then restores its mask.
class PinnedTo {
 public:
  explicit PinnedTo(int cpu) {
    pthread_getaffinity_np(pthread_self(), sizeof old_, &old_);
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    pthread_setaffinity_np(pthread_self(), sizeof one, &one);
  }
  ~PinnedTo() { pthread_setaffinity_np(pthread_self(), sizeof old_, &old_); }
  PinnedTo(const PinnedTo&) = delete;
  PinnedTo& operator=(const PinnedTo&) = delete;

 private:
  cpu_set_t old_{};
};

constexpr std::uint64_t kStop = ~std::uint64_t{0};

/// A partner pinned to the second CPU answers every odd value of `ball` with
/// the next even one; this thread, pinned to the first, serves. One round trip
/// = the line going there and back, the latency the planner's fork, join and
/// hand-over of results pay.
void BM_CrossCoreRoundTrip(benchmark::State& state) {
  const std::vector<int> cpus = allowed_cpus();
  if (cpus.size() < 2) {
    state.SkipWithError("needs two CPUs in the affinity mask");
    return;
  }
  // Shared with the partner's task by ownership: if the partner never starts
  // (below) this function returns without it, and a late start must not find
  // the state gone.
  struct Court {
    alignas(64) std::atomic<std::uint64_t> ball{0};
    alignas(64) std::atomic<bool> partner_done{false};
  };
  const auto court = std::make_shared<Court>();
  tbb::task_arena partner(1, 0);  // a oneTBB worker, not this thread
  partner.enqueue([court, cpu = cpus[1]] {
    {
      const PinnedTo pin(cpu);
      std::uint64_t seen = 0;
      for (;;) {
        const std::uint64_t v = court->ball.load(std::memory_order_acquire);
        if (v == kStop) break;
        if (v != seen && (v & 1) != 0) {
          seen = v + 1;
          court->ball.store(seen, std::memory_order_release);
        }
      }
    }
    court->partner_done.store(true, std::memory_order_release);
  });
  const PinnedTo pin(cpus[0]);
  std::uint64_t next = 1;
  // One round trip; `patient`: give up after 5 s (only the first, which waits
  // for the partner to start, checks the clock).
  auto serve = [&](bool patient) {
    court->ball.store(next, std::memory_order_release);
    const auto t0 = patient ? std::chrono::steady_clock::now()
                            : std::chrono::steady_clock::time_point{};  // no clock in a timed trip
    while (court->ball.load(std::memory_order_acquire) != next + 1)
      if (patient && std::chrono::steady_clock::now() - t0 > std::chrono::seconds(5)) return false;
    next += 2;
    return true;
  };
  if (!serve(true)) {
    court->ball.store(kStop, std::memory_order_release);
    state.SkipWithError("the partner thread did not start");
    return;
  }
  constexpr int kTrips = 1000;
  double ns = 0;
  std::int64_t trips = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kTrips; ++i) serve(false);
    ns += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    trips += kTrips;
  }
  court->ball.store(kStop, std::memory_order_release);
  while (!court->partner_done.load(std::memory_order_acquire)) {
  }
  state.SetItemsProcessed(trips);
  state.counters["round_trip_ns"] = ns / static_cast<double>(trips);
}
BENCHMARK(BM_CrossCoreRoundTrip)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
