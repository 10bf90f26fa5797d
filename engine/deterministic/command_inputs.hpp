#pragma once
// What every deterministic command's document shares: the config it was computed from, and
// the demand at a command-line current.
#include <optional>

#include <nlohmann/json.hpp>

#include "engine/config/config.hpp"
#include "models/valve_params.hpp"

namespace servolife {

// "config" and "config_sha256" of a run, for every JSON document.
nlohmann::json config_json(const Config& c);

// The demand at step current `current` [A]: the config's demand law is linear through the
// origin (Pd = pressure * current / config current; 21 MPa at 60 mA). Empty: the config's.
Demand demand_at(const Demand& config_demand, const std::optional<double>& current);

}  // namespace servolife
