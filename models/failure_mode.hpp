#pragma once
// What ended a life: the walk of models/life.hpp, a Monte-Carlo sample, the accumulator's mode
// counts. A vocabulary header with no dependency, includable from every folder
// (cmake/check_layering.cmake). The values are written to checkpoints and MPI messages:
// never renumber.
#include <cstdint>

namespace servolife {

enum class FailureMode : std::uint8_t { erosion = 0, clamping = 1, none = 2 /* censored */ };

// "erosion", "clamping", "none": the mode's name in samples.csv, summary and replay JSON.
const char* to_string(FailureMode m);

}  // namespace servolife
