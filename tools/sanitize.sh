#!/usr/bin/env bash
# The test suite under sanitizers (docs/hardening.md).
#   tools/sanitize.sh [asan|tsan|all]      default all
# asan: build-asan/, the whole suite (tests and benchmark smoke runs) built with
#       -fsanitize=address,undefined -fno-sanitize-recover=undefined, then every CTest
#       except install_and_consume (it builds examples/ against the installed static
#       libraries without the sanitizer runtime, which cannot link). The `carrt bench
#       --mpi` tests (bench_mpi_*, carrt_ompl_mpi) run in a second pass with leak detection off: Open
#       MPI allocates for the life of the process in MPI_Init and in components it
#       dlopens and unloads, which LeakSanitizer reports and no suppression can name
#       (the frames are "<unknown module>"); ASan's other checks and UBSan stay on.
# tsan: build-tsan/, -fsanitize=thread, the tests whose planners run worker threads:
#       Determinism.* and every Parallel* suite in every test binary that has them, and
#       all of profile_test (CE evaluation on worker tracks, threads = 2). Reports inside
#       Debian's uninstrumented oneTBB are suppressed by tests/tsan.supp, nothing else.
# Compiler: $CXX or g++. Time from scratch, measured on the shared 2-core machine with a
# load average near 10 (other jobs): asan 55 min wall (17 CPU-min; ctest alone 21 min),
# tsan 15 min wall (2.5 CPU-min to build, 1.5 min to run); on an idle 2-core CI machine
# expect about 20 and 5 min. The longest single CTest under ASan is planner_bench_smoke
# (about 3 min); every test keeps its own --timeout 900.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
what="${1:-all}"
case "$what" in asan|tsan|all) ;; *) echo "usage: tools/sanitize.sh [asan|tsan|all]" >&2; exit 2 ;; esac
"$root/tools/install-deps.sh"
cxx="${CXX:-g++}"
jobs="$(nproc)"

configure() {  # configure BUILD_DIR FLAGS
  local generator=()
  command -v ninja >/dev/null 2>&1 && [ ! -f "$1/CMakeCache.txt" ] && generator=(-G Ninja)
  # RelWithDebInfo with our own flags: -O1 keeps the sanitizers fast enough and the
  # stack traces readable. Portable build: the SIMD and scalar paths are what they
  # test, not the instruction set.
  cmake -S "$root" -B "$1" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_CXX_FLAGS="-O1 -g -fno-omit-frame-pointer $2" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="" \
    -DCARRT_NATIVE=OFF >/dev/null
}

if [ "$what" = asan ] || [ "$what" = all ]; then
  build="$root/build-asan"
  configure "$build" "-fsanitize=address,undefined -fno-sanitize-recover=undefined"
  cmake --build "$build" --parallel "$jobs"
  echo "== carrt test suite under AddressSanitizer + UndefinedBehaviorSanitizer ($build)"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$build" --output-on-failure --parallel "$jobs" --timeout 900 -E '^(install_and_consume|bench_mpi_.*|carrt_ompl_mpi)$'
  # Not grep -q: it exits at the first match, ctest then dies of SIGPIPE and, under
  # pipefail, the condition is false and the pass is skipped without a word.
  if ctest --test-dir "$build" -N -R '^(bench_mpi_.*|carrt_ompl_mpi)$' | grep 'Test *#' >/dev/null; then
    echo "== carrt bench --mpi tests under ASan + UBSan, leak detection off (Open MPI's own allocations)"
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir "$build" --output-on-failure --timeout 900 -R '^(bench_mpi_.*|carrt_ompl_mpi)$'
  fi
fi

if [ "$what" = tsan ] || [ "$what" = all ]; then
  build="$root/build-tsan"
  configure "$build" "-fsanitize=thread"
  targets=(planner_test profile_test polish_test kd_index_test)
  # Test binaries added later (e.g. parallel_test) are picked up from tests/CMakeLists.txt.
  for t in $(sed -n 's/^carrt_add_test(\([a-z_]*parallel[a-z_]*\) .*/\1/p' "$root/tests/CMakeLists.txt"); do
    targets+=("$t")
  done
  for t in "${targets[@]}"; do cmake --build "$build" --parallel "$jobs" --target "$t"; done
  echo "== threaded planner tests under ThreadSanitizer ($build)"
  export TSAN_OPTIONS="suppressions=$root/tests/tsan.supp halt_on_error=1 second_deadlock_stack=1 history_size=4"
  # The job checks itself first: the suppressions and annotations must leave a clean
  # region clean and still report a race between task bodies (tests/tsan_selfcheck.cc).
  "$cxx" -std=c++20 -O1 -g -fsanitize=thread -I"$root/engine/include" "$root/tests/tsan_selfcheck.cc" \
    -o "$build/tsan_selfcheck" -ltbb
  setarch "$(uname -m)" -R "$build/tsan_selfcheck" >/dev/null
  if setarch "$(uname -m)" -R "$build/tsan_selfcheck" racy >"$build/tsan_selfcheck.log" 2>&1; then
    echo "tools/sanitize.sh: ThreadSanitizer missed the deliberate race of tests/tsan_selfcheck.cc" >&2
    exit 1
  fi
  grep -q "tsan_selfcheck.cc" "$build/tsan_selfcheck.log"
  for t in "${targets[@]}"; do
    filter='Determinism.*:Parallel*:*/Parallel*'
    [ "$t" = profile_test ] && filter='*'
    [ "$t" = kd_index_test ] && filter='ForestIndexDeferred.*'
    echo "-- $t --gtest_filter=$filter"
    # setarch -R: ThreadSanitizer needs its fixed memory layout, which a kernel with many
    # bits of mmap randomization can break ("unexpected memory mapping").
    setarch "$(uname -m)" -R "$build/tests/$t" --gtest_filter="$filter" --gtest_brief=1
  done
fi
