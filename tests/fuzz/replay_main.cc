// Replays saved inputs through a fuzz target's LLVMFuzzerTestOneInput without
// libFuzzer, so the ordinary (GCC) test build and the sanitizer builds run the
// seed corpus and every past finding on each CTest run (docs/hardening.md).
//
//   <target>_replay [--sweep-runs] PATH...
// A PATH is a file or a directory (its regular files, in name order). With
// --sweep-runs each input is also replayed with its first byte replaced by
// 0..31: for plan_fuzz that is every planner, one and two threads, with and
// without polishing, on seed 1. A finding aborts the process, as under
// libFuzzer; an exception that escapes the target is reported with the input's
// name and exit status 1.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::filesystem::path> inputs_of(const std::filesystem::path& p) {
  std::vector<std::filesystem::path> out;
  if (std::filesystem::is_directory(p)) {
    for (const auto& e : std::filesystem::directory_iterator(p))
      if (e.is_regular_file()) out.push_back(e.path());
    std::sort(out.begin(), out.end());
  } else {
    out.push_back(p);
  }
  return out;
}

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void run_one(const std::vector<std::uint8_t>& bytes) {
  LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
}

}  // namespace

int main(int argc, char** argv) {
  bool sweep = false;
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--sweep-runs") {
      sweep = true;
      continue;
    }
    if (!std::filesystem::exists(a)) {
      std::fprintf(stderr, "replay: no such input: %s\n", argv[i]);
      return 2;
    }
    for (auto& f : inputs_of(a)) files.push_back(std::move(f));
  }
  if (files.empty()) {
    std::fprintf(stderr, "replay: no inputs (usage: replay [--sweep-runs] PATH...)\n");
    return 2;
  }
  std::size_t runs = 0;
  for (const auto& f : files) {
    try {
      std::vector<std::uint8_t> bytes = read_bytes(f);
      run_one(bytes);
      ++runs;
      if (sweep && !bytes.empty()) {
        for (std::uint8_t run = 0; run < 32; ++run) {
          bytes[0] = run;
          run_one(bytes);
          ++runs;
        }
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "replay: %s: uncaught exception: %s\n", f.c_str(), e.what());
      return 1;
    }
  }
  std::printf("replay: %zu inputs, %zu runs, no finding\n", files.size(), runs);
  // libFuzzer leaves the targets' scratch directory behind; a test run should not.
  std::error_code ignored;
  std::filesystem::remove_all(carrt::fuzz::work_dir(), ignored);
  return 0;
}
