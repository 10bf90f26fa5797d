#pragma once
// The first error tier: bad input (config, command line). Thrown with full context
// (file, line, key, what was wrong, what is allowed), caught in main, exit code 2.
// Internal invariants are assertions, not InputErrors.
#include <stdexcept>
#include <string>

namespace servolife {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitInputError = 2;

}  // namespace servolife
