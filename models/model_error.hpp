#pragma once
// A model that cannot give a valid result for its inputs: not a bug (no assert), but not a
// number either. The engine turns it into an InputError naming the config keys behind `kind`
// (engine/deterministic/model_guard.hpp), so the user sees exit 2 and which input to change.
#include <cstdio>
#include <stdexcept>
#include <string>

namespace servolife {

enum class ModelFailure {
  solver_steps,   // the integrator hit its step limit: the tolerances cannot be met
  horizon,        // the step response is not steady within the longest allowed horizon
  series_length,  // horizon / output step exceeds the longest series (kMaxSeriesSamples)
  non_finite,     // a model output overflowed or is undefined (inf/nan)
};

// A number for a model's message, "%.6g".
inline std::string model_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

class ModelError : public std::runtime_error {
 public:
  ModelError(ModelFailure kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  ModelFailure kind() const { return kind_; }

 private:
  ModelFailure kind_;
};

}  // namespace servolife
