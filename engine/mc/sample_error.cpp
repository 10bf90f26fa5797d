#include "engine/mc/sample_error.hpp"

#include <fmt/format.h>

namespace servolife {

SampleError::SampleError(std::uint64_t s, std::uint64_t i, const std::string& what)
    : std::runtime_error(what), seed(s), index(i) {}

std::string sample_failure_message(const SampleError& e, std::string_view config) {
  return fmt::format(
      "sample {} (seed {}) failed: {}\n  replay it with: servolife replay {} --sample {} "
      "--seed {}",
      e.index, e.seed, e.what(), config, e.index, e.seed);
}

}  // namespace servolife
