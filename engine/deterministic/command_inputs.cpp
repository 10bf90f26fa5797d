#include "engine/deterministic/command_inputs.hpp"

namespace servolife {

nlohmann::json config_json(const Config& c) {
  return {{"config", c.source}, {"config_sha256", c.sha256}};
}

Demand demand_at(const Demand& config_demand, const std::optional<double>& current) {
  if (!current) return config_demand;
  return {*current, config_demand.pressure * *current / config_demand.current};
}

}  // namespace servolife
