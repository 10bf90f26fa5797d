// Reproduction of the paper's Table 3 (Sec. 5.3) through configs/paper-table3.toml:
// sticking force, critical pressure gain, critical erosion length, single-class life, and the
// service life along the documented trajectory. Tolerances are the issue's: 2 % on the
// physical quantities, 1 % on the lives.
#include <catch2/catch.hpp>

#include "engine/config/config.hpp"
#include "engine/config/model_setup.hpp"
#include "models/class_life.hpp"

using namespace servolife;

namespace {
const std::string kConfig = std::string(SERVOLIFE_SOURCE_DIR) + "/configs/paper-table3.toml";

struct Table3Row {
  int class_code;
  double sticking_force;          // N
  double critical_pressure_gain;  // Pa/m
  double critical_length;         // m
  double life;                    // flights
};
// Paper Table 3.
constexpr Table3Row kTable3[] = {
    {6, 7.29, 4.45e10, 0.0624e-3, 24191},
    {7, 14.57, 4.71e10, 0.0515e-3, 9982},
    {8, 29.17, 5.25e10, 0.0395e-3, 3814},
};
}  // namespace

TEST_CASE("Table 3 per class: force, kp_crit, Le,crit within 2 %, life within 1 %", "[table3]") {
  const Config c = load_config(kConfig);
  const DegradationModel m = degradation_model(c);
  for (const auto& row : kTable3) {
    INFO("class " << row.class_code);
    const ClassLevel l = evaluate_class_level(m, row.class_code);
    CHECK(l.sticking_force == Approx(row.sticking_force).epsilon(0.02));
    CHECK(l.critical_pressure_gain == Approx(row.critical_pressure_gain).epsilon(0.02));
    CHECK(l.critical_erosion_length == Approx(row.critical_length).epsilon(0.02));
    CHECK(l.life == Approx(row.life).epsilon(0.01));
    CHECK(l.limiting_mode == FailureMode::erosion);
    CHECK_FALSE(l.sticks);
  }
}

TEST_CASE("Table 3 service life along the documented trajectory", "[table3]") {
  // Trajectory (spec section 8 reading): class 2 when new, +1 class per 1000 flights, capped
  // at class 8. Classes 2-7 give 6000 flights and about 10.2 µm of wear; class 8 then erodes
  // the remaining ~29.4 µm of its 39.5 µm critical length at ~10.35 µm per 1000 flights:
  // about 2840 more flights: 8839 by hand with Table 3's numbers; servolife's own chain gives
  // 8857 (`servolife life configs/paper-table3.toml`). Paper: 8812.
  const Config c = load_config(kConfig);
  const ServiceLife s = deterministic_service_life(degradation_model(c), c.life.trajectory);
  CHECK_FALSE(s.censored);
  CHECK(s.mode == FailureMode::erosion);
  CHECK(s.failure_class == 8);
  CHECK(s.flights == Approx(8839).epsilon(0.005));  // the hand value of this reading
  CHECK(s.flights == Approx(8857).epsilon(0.001));  // servolife's value (regression)
  CHECK(s.flights == Approx(8812).epsilon(0.01));   // the paper's figure, 1 % band
}

TEST_CASE("Eq. 50's wear per flight is T0 E/rho", "[table3]") {
  // Fig. 24: T0 = 20 min of erosion per flight; rho = 1070 kg/m³ (the config's wear_density).
  const DegradationModel m = degradation_model(load_config(kConfig));
  REQUIRE(m.erosion_time_per_flight == Approx(1200.0).epsilon(1e-12));
  CHECK(wear_per_flight(m, 1e-9) == Approx(1200.0 * 1e-9 / 1070.0).epsilon(1e-15));
  const ClassLevel l = evaluate_class_level(m, 7);
  CHECK(l.erosion_per_flight == wear_per_flight(m, l.erosion_rate));
}
