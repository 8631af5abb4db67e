// Error types thrown at library boundaries. InputError means "the user gave us something
// we cannot use" (missing file, bad key, corrupt image) and maps to exit code 2 in tools/.
#pragma once

#include <stdexcept>
#include <string>

namespace abslam {

// Bad input from outside the program: a file, a key, a flag. The message names the
// offending item and what was expected.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

// Throws InputError with the message when the condition fails.
void Require(bool condition, const std::string& message);

}  // namespace abslam
