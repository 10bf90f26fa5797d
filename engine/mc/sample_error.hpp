#pragma once
// A failure inside one sample's evaluation, with the (seed, index) that reproduces it.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace servolife {

// A failure inside one sample (invalid sampled inputs, a model that cannot be evaluated).
class SampleError : public std::runtime_error {
 public:
  SampleError(std::uint64_t seed, std::uint64_t index, const std::string& what);
  std::uint64_t seed;
  std::uint64_t index;
};

// "sample I (seed S) failed: WHAT" and the replay command for it (config: the path to name).
std::string sample_failure_message(const SampleError& e, std::string_view config);

}  // namespace servolife
