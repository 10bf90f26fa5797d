#include "models/failure_mode.hpp"

namespace servolife {

const char* to_string(FailureMode m) {
  switch (m) {
    case FailureMode::erosion:
      return "erosion";
    case FailureMode::clamping:
      return "clamping";
    case FailureMode::none:
      return "none";
  }
  return "none";
}

}  // namespace servolife
