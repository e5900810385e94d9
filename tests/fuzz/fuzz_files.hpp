#pragma once
// The fuzz targets' scenario files: a payload "<scenario JSON>\0<grid CSV>" is
// written as s.json and grid.csv (the name the seed corpus's scenarios give
// their grid) so the loader reads them from disk, as `carrt plan` does.
#include <unistd.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>

namespace carrt::fuzz {

/// One directory per fuzzing process (libFuzzer -jobs/-workers run several).
inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() /
                              ("carrt_fuzz_" + std::to_string(static_cast<long long>(::getpid())));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline void write_file(const std::filesystem::path& p, const char* data, std::size_t n) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(n));
}

/// Writes the payload's two parts (no NUL: all of it is the JSON, the grid is
/// empty) and returns the scenario file's path.
inline std::filesystem::path write_scenario_files(const char* payload, std::size_t n) {
  std::size_t split = 0;
  while (split < n && payload[split] != '\0') ++split;
  write_file(work_dir() / "s.json", payload, split);
  const std::size_t csv_at = split < n ? split + 1 : n;
  write_file(work_dir() / "grid.csv", payload + csv_at, n - csv_at);
  return work_dir() / "s.json";
}

}  // namespace carrt::fuzz
