// The table of cross-field conditions (engine/config/model_conditions.hpp): each row refused
// with its one message by each path that evaluates it — the fixed config (validate), the
// corners of an uncertain input's range (validate_sampled_inputs) and a sample of the life
// evaluator (SampleError) — and its keys are config keys.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "config_support.hpp"
#include "engine/config/config.hpp"
#include "engine/config/derived_params.hpp"
#include "engine/config/model_conditions.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "engine/mc/sample_error.hpp"
#include "engine/run/life_evaluator.hpp"
#include "models/filter_cake.hpp"

using namespace servolife;
using servolife::test::override_error;
using servolife::test::replace;

namespace {

std::string shipped_text(const std::string& name) {
  std::ifstream in(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/" + name);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with `path` uncertain, uniform on [lo, hi] (unless it is uncertain already).
std::string with_uncertain(const std::string& text, const std::string& path, double lo, double hi) {
  if (text.find(fmt::format("path = \"{}\"", path)) != std::string::npos) return text;
  return text + fmt::format(
                    "\n[[uncertainty.parameter]]\npath = \"{}\"\ndist = \"uniform\"\n"
                    "lower = {}\nupper = {}\n",
                    path, lo, hi);
}

// The SampleError message of one sample of a life evaluator whose only uncertain input is
// `path`, fixed at `value` (built directly, so that no corner check refuses it first).
std::string sample_error(const Config& c, const std::string& path, double value) {
  const std::vector<UncertainInput> inputs = {
      {find_input(path), ParameterDistribution::fixed(value)}};
  REQUIRE(inputs.front().definition != nullptr);
  const LifeEvaluator ev(nominal_sample_model(c, inputs), inputs, {64, 64});
  const std::vector<double> u = {0.5};
  try {
    ev.trace(1, 3, u);
  } catch (const SampleError& e) {
    return e.what();
  }
  return "";
}

// The specific resistance of the filter cake at which Eq. 46's deposition flow vanishes for
// clearance h (the saturated-cake flow scales as 1/α).
double critical_resistance(ClampingParams p, double h) {
  p.clearance = h;
  return p.cake_specific_resistance * cake_saturation_flow(p) / initial_leakage(p);
}

struct Case {
  const char* name;
  std::string base;     // config text whose fixed values hold every row
  std::string key;      // the key the fixed config's error names
  std::string input;    // the uncertain input (a config key too) that breaks the row
  double lo, hi;        // its valid uniform range in the corner test
  double bad;           // the value that breaks the row
  std::string message;  // a part of the row's one message, as each path prints it
  // When `input` is uncertain in `base`: the text edit that fixes it at `bad` instead.
  std::string from = "", to = "";
};

std::vector<Case> cases() {
  const std::string base = test::baseline_text();
  const std::string uq = shipped_text("uq-baseline.toml");
  const std::string long_horizon =
      replace(base, "horizon_flights = 1.0e6", "horizon_flights = 2.0e6");
  // A cake resistance between the critical ones of h = 1 µm and h = 3 µm: held by the
  // baseline's clearance, broken by a sampled 1 µm.
  const ClampingParams p = load_config_string(base, "base.toml").clamping.params;
  const double alpha_1 = critical_resistance(p, 1e-6);
  const double alpha_3 = critical_resistance(p, 3e-6);
  REQUIRE(alpha_1 > 4.0 * alpha_3);
  const std::string cake_base =
      replace(base, "specific_resistance = 1.0e13",
              fmt::format("specific_resistance = {:.6e}", std::sqrt(alpha_1 * alpha_3)));
  const std::string eq32_base = replace(base, "model = \"curve\"", "model = \"eq32\"");
  return {
      {"intervals", long_horizon, "life.trajectory.horizon_flights",
       "life.trajectory.flights_per_interval", 900, 1100, 1,
       "horizon_flights / flights_per_interval = 2000000 / 1 = 2e+06 intervals; at most 1e+06 "
       "allowed"},
      {"start class at most max_class", base, "life.trajectory.max_class",
       "life.trajectory.start_class", 1.6, 2.4, 9,
       "start class 9 is above max_class 8; allowed: start_class <= max_class"},
      {"p_up + p_down", uq, "life.trajectory.p_down", "life.trajectory.p_down", 0.1, 0.2, 0.7,
       "p_up + p_down = 1.05 exceeds 1 (p_up = 0.35, p_down = 0.7); allowed: p_up + p_down <= 1"},
      {"start class at least min_class", uq, "life.trajectory.min_class",
       "life.trajectory.start_class", 4.5, 7.5, 3,
       "start class 3 is below min_class 4; allowed: min_class <= start_class", "start_class = 6",
       "start_class = 3"},
      {"eccentricity below clearance", base, "clamping.geometry.eccentricity_um",
       "clamping.geometry.eccentricity_um", 0.5, 0.7, 3.0,
       "eccentricity e1 = 3 µm must be below the clearance h = 3 µm (the local gap"},
      {"crushing strain", base, "clamping.materials.crushing_stress_GPa",
       "clamping.materials.crushing_stress_GPa", 1.1, 1.3, 7.0,
       "(σ = 7 GPa, HB1 = 5.5 GPa, HB2 = 6.5 GPa) must be below 1 (Eq. 37 divides by 1 - s)"},
      {"receiver spacing", eq32_base, "pilot_gain.eq32.e0_mm", "pilot_gain.eq32.e0_mm", 0.13, 0.15,
       0.3,
       "receiver spacing e0 = 0.3 mm must lie in (max(0, B - c), B) = (0, 0.293) mm and at or "
       "beyond the maximum of Eq. 32"},
      {"Ka above Km", base, "valve.torque_motor.Ka", "valve.torque_motor.Ka", 39, 41, 10,
       "Ka = 10 N·m/rad must exceed Km = 15 N·m/rad (Eq. 2: the armature is statically "
       "unstable otherwise)"},
      {"supply above return", base, "valve.flow.Ph", "valve.flow.Pr", 0.4e6, 0.6e6, 25e6,
       "supply pressure Ph = 21000000 Pa must exceed the return pressure Pr = 25000000 Pa"},
      {"stroke above overlap", base, "valve.spool.stroke", "valve.flow.x0", 4e-6, 6e-6, 3e-4,
       "spool stroke 0.0002 m must exceed the overlap x0 = 0.0003 m (Eq. 8"},
      {"interception efficiency", base, "clamping.flow.system_flow_L_min",
       "clamping.flow.system_flow_L_min", 0.9, 1.1, 1e-4,
       "exceeds 1 (Eq. 42): the system flow Qsys = 0.0001 L/min must be at least half the "
       "clearance leakage"},
      {"cake deposition flow", cake_base, "clamping.filter_cake.specific_resistance",
       "clamping.geometry.clearance_um", 2.9, 3.1, 1.0,
       "m³/s must be below the clearance leakage q0 = "},
      {"jet pressures", base, "erosion.jet.outlet_pressure_MPa", "erosion.jet.inlet_pressure_MPa",
       20, 22, 0.1,
       "jet outlet pressure pout = 0.5 MPa must be below the inlet pressure pi = 0.1 MPa"},
  };
}

}  // namespace

TEST_CASE("each condition is refused with its one message by every path", "[conditions]") {
  for (const Case& k : cases()) {
    SECTION(k.name) {
      const Config fixed = load_config_string(k.base, "base.toml");
      // The fixed config: the error names the row's key.
      const std::string reader = k.from.empty() ? override_error(fixed, k.input, k.bad)
                                                : test::error_of(replace(k.base, k.from, k.to));
      CHECK_THAT(reader,
                 Catch::Contains(fmt::format("key '{}': ", k.key)) && Catch::Contains(k.message));
      // The corners of the uncertain input's range (here a fixed value).
      const Config uncertain =
          load_config_string(with_uncertain(k.base, k.input, k.lo, k.hi), "uq.toml");
      const std::string corner = override_error(uncertain, k.input, k.bad);
      CHECK_THAT(corner, Catch::Contains("key 'uncertainty.parameter.dist': a sampled valve is "
                                         "invalid: with \"" +
                                         k.input + "\" = ") &&
                             Catch::Contains(k.message));
      // One sample of the life evaluator.
      CHECK_THAT(sample_error(fixed, k.input, k.bad),
                 Catch::Contains("sampled inputs are invalid: ") && Catch::Contains(k.message));
    }
  }
}

TEST_CASE("conditions of fixed values only are refused at their key", "[conditions]") {
  const Config base = load_config_string(test::baseline_text(), "base.toml");
  CHECK_THAT(override_error(base, "demand.pressure_MPa", 30.0),
             Catch::Contains("key 'demand.pressure_MPa': demanded pressure 30 MPa exceeds the "
                             "supply pressure Ph = 21 MPa"));
  // The linear model's Routh condition (step commands only) blames kc or kq by its cause.
  CHECK_THAT(test::error_of(replace(test::baseline_text(), "kq = 0.2606", "kq = 50.0")),
             Catch::Contains("key 'valve.linear.kq': the linear valve model (Eqs. 11-12"));
  // No sample is checked against a row of the step commands alone.
  const auto& rows = model_conditions();
  const ConditionMask all = conditions_of(resolve_uncertain_inputs(
      load_config_string(shipped_text("uq-baseline.toml"), "uq.toml").uncertainty));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].sampled) CHECK(((all >> i) & 1U) == 0);
  }
}

TEST_CASE("the condition table names config keys", "[conditions]") {
  std::set<std::string> known;
  for (const char* name : {"baseline.toml", "uq-baseline.toml"}) {
    std::vector<KeyDoc> docs;
    load_config_recording(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/" + name, &docs);
    for (const KeyDoc& d : docs) known.insert(d.path);
  }
  for (const InputDefinition& d : input_definitions()) known.insert(std::string(d.path));
  REQUIRE(known.count("life.trajectory.p_down") == 1);  // the Markov keys were read
  const SampleModel m{};
  for (const ModelCondition& row : model_conditions()) {
    CHECK(known.count(std::string(row.key(m))) == 1);
    for (const std::string_view key : row.keys) {
      INFO(key);
      CHECK(known.count(std::string(key)) == 1);
    }
  }
}

TEST_CASE("a row that reads a derived key involves its primaries", "[conditions]") {
  // A sampled primary re-derives the value per sample (nominal_sample_model), so the row must
  // be checked at that primary's corners and on its samples.
  for (const ModelCondition& row : model_conditions()) {
    const auto involves = [&](std::string_view k) {
      return std::find(row.keys.begin(), row.keys.end(), k) != row.keys.end();
    };
    for (const DerivedDefinition& d : derived_definitions()) {
      if (!involves(d.path)) continue;
      for (const std::string_view p : d.primaries) {
        INFO(d.path << " <- " << p);
        CHECK(involves(p));
      }
    }
  }
}
