#pragma once
// A deterministic command's model computation (step, threshold, life, curves) with the
// models' ModelError turned into an InputError (exit 2) that names the config keys behind it
// with their file:line: the solver tolerances for a step limit, the horizon for a response
// that is not steady, the inputs of the quantity for a non-finite result. Never inf/nan out.
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "engine/config/config.hpp"
#include "models/model_error.hpp"

namespace servolife {

// "path (file:line)" for each dotted key path of the config (the table's line when the key is
// absent, e.g. a default).
std::string key_locations(const Config& c, const std::vector<std::string>& paths);

// The InputError for `e` raised while computing `what` (e.g. "step response"); `inputs` are
// the config keys (or tables) of the quantity, named for a non-finite result.
[[noreturn]] void throw_model_input_error(const Config& c, const ModelError& e,
                                          std::string_view what,
                                          const std::vector<std::string>& inputs);

// Config keys and tables the valve's step response reads.
const std::vector<std::string>& step_response_inputs();

// Runs f(); a ModelError becomes throw_model_input_error(c, e, what, inputs).
template <class F>
decltype(auto) guard_model(const Config& c, std::string_view what,
                           const std::vector<std::string>& inputs, F&& f) {
  try {
    return f();
  } catch (const ModelError& e) {
    throw_model_input_error(c, e, what, inputs);
  }
}

// Throws ModelError(non_finite) naming `quantity` when `value` is not finite.
void require_finite(double value, std::string_view quantity);

}  // namespace servolife
