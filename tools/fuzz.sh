#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/) with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer in build-fuzz/ and runs each for a bounded time
# (docs/hardening.md):
#   scenario_fuzz  the scenario loader, including the CSV grid reader;
#   plan_fuzz      the six planners, iteration-bounded, on fuzzed scenarios the
#                  loader accepts, every reported path checked.
#   tools/fuzz.sh [SECONDS [TARGET...]]   default 60 s each, both targets
# The seed corpus tests/fuzz/corpus/ is copied into build-fuzz/corpus/ (scenario_fuzz)
# and, its scenario inputs, into build-fuzz/plan-corpus/ (plan_fuzz), which the runs
# grow; tests/fuzz/corpus/ itself is never written. A crash, leak, sanitizer report,
# uncaught exception other than carrt::InputError, a reported path that does not
# check or an input slower than 10 s ends the run with a non-zero status and leaves
# the input in build-fuzz/artifacts/.
# Time: about 2-3 minutes to build on 2 cores the first time, then SECONDS per target.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds="${1:-60}"
shift || true
targets=("$@")
[ "${#targets[@]}" -eq 0 ] && targets=(scenario_fuzz plan_fuzz)
"$root/tools/install-deps.sh" clang-14 libclang-rt-14-dev
build="${CARRT_FUZZ_BUILD_DIR:-$root/build-fuzz}"
cxx=$(command -v clang++-14 || command -v clang++)
generator=()
command -v ninja >/dev/null 2>&1 && [ ! -f "$build/CMakeCache.txt" ] && generator=(-G Ninja)
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="" \
  -DCARRT_FUZZ=ON -DCARRT_NATIVE=OFF -DCARRT_BUILD_TESTS=OFF -DCARRT_BUILD_BENCHMARKS=OFF >/dev/null
for t in "${targets[@]}"; do cmake --build "$build" --parallel "$(nproc)" --target "$t"; done
mkdir -p "$build/corpus" "$build/plan-corpus" "$build/artifacts"
cp -n "$root"/tests/fuzz/corpus/* "$build/corpus/"
cp -n "$root"/tests/fuzz/corpus/json-* "$build/plan-corpus/"
cd "$build"
for t in "${targets[@]}"; do
  corpus="$build/corpus"
  [ "$t" = plan_fuzz ] && corpus="$build/plan-corpus"
  echo "== $t for $seconds s (corpus $corpus)"
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
    "./tests/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -dict="$root/tests/fuzz/scenario.dict" -artifact_prefix="$build/artifacts/" -print_final_stats=1 \
    "$corpus"
done
