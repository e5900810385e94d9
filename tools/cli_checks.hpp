#pragma once
// Option checks shared by the carrt subcommands.
#include <CLI/CLI.hpp>
#include <string>

namespace carrt::cli {

/// For unsigned integer options: CLI11 2.1 converts "-1" to 2^64 - 1 and an
/// empty value to 0 without a word, so `--seed -1` ran seed 18446744073709551615
/// and `--iterations -1` had no limit. A type error (exit code 2) instead.
inline CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        if (value.empty()) return "an empty value is not a number";
        if (value.find_first_not_of("0123456789") != std::string::npos)
          return "'" + value + "' is not a non-negative integer";
        return "";
      },
      "UINT");
}

/// For every option that takes a value (each entry of a list option).
inline CLI::Validator non_empty() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        return value.empty() ? "an empty value is not allowed" : "";
      },
      "");
}

}  // namespace carrt::cli
