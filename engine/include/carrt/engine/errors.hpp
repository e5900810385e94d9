#pragma once
#include <stdexcept>
#include <string>

namespace carrt {

/// Bad user input (scenario, grid file, settings). The message names the
/// offending file or field; the CLI turns it into exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace carrt
