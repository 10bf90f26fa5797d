#include "engine/config/model_setup.hpp"

#include "models/mission.hpp"

namespace servolife {

DegradationModel degradation_model(const Config& c) {
  DegradationModel m{};
  m.valve = c.valve;
  m.demand = c.demand;
  m.criteria = c.criteria;
  m.clamping = c.clamping.params;
  m.clamping_particles = c.clamping.particles;
  m.erosion = c.erosion;
  m.gain = c.gain;
  m.erosion_time_per_flight = erosion_time_per_flight(c.mission);
  m.static_time = longest_static_phase(c.mission);
  m.max_friction = c.life.max_friction;
  m.wear_density = c.life.wear_density;
  return m;
}

}  // namespace servolife
