// A check of the ThreadSanitizer job itself (tools/sanitize.sh tsan): a TBB parallel
// region with carrt::tsan::ForkJoin must be clean under tests/tsan.supp, and the same
// region with a deliberate race between task bodies (any argument) must be reported.
// It fails if the suppressions or the annotations ever hide a race in a task body.
// Built by tools/sanitize.sh with -fsanitize=thread only; not part of CTest.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstdio>
#include <vector>

#include "carrt/engine/tsan_annotations.hpp"

int main(int argc, char**) {
  tbb::task_arena arena(2);
  std::vector<double> in(4096, 1.0), out(4096);
  long shared = 0;
  for (int rep = 0; rep < 50; ++rep) {
    {
      carrt::tsan::ForkJoin region;  // its destructor takes the join edge
      const auto part = region.body([&](const auto& r) {
        for (auto i = r.begin(); i != r.end(); ++i) out[i] = in[i] * 2;  // written before
        if (argc > 1) shared += static_cast<long>(r.size());             // the deliberate race
      });
      arena.execute(
          [&] { tbb::parallel_for(tbb::blocked_range<std::size_t>(0, in.size(), 1), part); });
    }
    in[0] = out[1];  // data written by the task bodies, read after the region
  }
  std::printf("%ld %g\n", shared, in[0]);
  return 0;
}
