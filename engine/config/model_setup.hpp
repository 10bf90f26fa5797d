#pragma once
// From the validated config to the plain parameter structs the models take.
#include "engine/config/config.hpp"
#include "models/class_life.hpp"

namespace servolife {

DegradationModel degradation_model(const Config& c);

}  // namespace servolife
