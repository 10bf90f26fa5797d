// Extreme but valid configs: the baseline with values at (or next to) the edges of their
// allowed ranges. Each must run through `life`, `run` and `step` with exit code 0 and finite
// JSON (the output guard, engine/util/json.hpp, turns a NaN/Inf into an internal error with
// exit code 1, so exit 0 means every number written was finite).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using servolife::test::kBaseline;
using servolife::test::read_file;
using servolife::test::run;
using servolife::test::temp_path;

namespace {

using Edits = std::vector<std::pair<std::string, std::string>>;

// The baseline with the first `key = value` line of each edit given the new value (the
// line's comment is kept).
std::string edited_baseline(const Edits& edits) {
  std::string text = read_file(kBaseline);
  for (const auto& [key, value] : edits) {
    std::size_t start = 0;
    bool done = false;
    while (!done && start < text.size()) {
      const std::size_t end = std::min(text.find('\n', start), text.size());
      const std::string line = text.substr(start, end - start);
      const std::size_t eq = line.find('=');
      const bool match = line.rfind(key, 0) == 0 && eq != std::string::npos &&
                         line.find_first_not_of(' ', key.size()) == eq;
      if (match) {
        const std::size_t hash = line.find('#', eq);
        const std::string comment = hash == std::string::npos ? "" : "  " + line.substr(hash);
        text.replace(start, end - start, line.substr(0, eq + 1) + " " + value + comment);
        done = true;
      }
      start = end + 1;
    }
    REQUIRE(done);
  }
  return text;
}

nlohmann::json run_json(const std::string& args) {
  const auto r = run(args);
  INFO("servolife " << args << "\nstderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  // Exit 0 is the finiteness check: the output guard (json_util) refuses a NaN or Inf with an
  // internal error, so a parsed document has none.
  return nlohmann::json::parse(r.out);
}

struct Extreme {
  std::string name;
  Edits edits;
};

const std::vector<Extreme> kExtremes = {
    {"eccentricity 0 (centred spool)", {{"eccentricity_um", "0.0"}}},
    {"eccentricity just below the clearance", {{"eccentricity_um", "2.999"}}},
    {"particle aspect ratio 1", {{"aspect_ratio", "1.0"}}},
    {"particle aspect ratio 100", {{"aspect_ratio", "100.0"}}},
    {"discharge coefficient 1", {{"Cv", "1.0"}}},
    {"jet coefficients 1", {{"velocity_coefficient", "1.0"}, {"contraction_coefficient", "1.0"}}},
    {"deflector offset +1 mm (jet misses the boss)", {{"deflector_offset_mm", "1.0"}}},
    {"deflector offset -1 mm", {{"deflector_offset_mm", "-1.0"}}},
    {"no rebounds", {{"max_rebounds", "0"}}},
    {"20 rebounds", {{"max_rebounds", "20"}}},
    {"velocity exponent near 10", {{"b", "9.99"}}},
    {"velocity exponent near 0", {{"b", "0.01"}}},
    {"Rosin-Rammler spread near 20", {{"spread", "19.9"}}},
    {"Rosin-Rammler spread 0.05", {{"spread", "0.05"}}},
    {"particles far below the impaction cut-off", {{"characteristic_diameter_um", "0.001"}}},
    {"particles of 1 cm", {{"characteristic_diameter_um", "10000.0"}}},
    {"no clamping (k = 0)", {{"coefficient", "0.0"}}},
    {"erosion coefficient 1e-300", {{"C", "1e-300"}}},
    {"erosion coefficient 1 (the range's top)", {{"C", "1.0"}}},
    {"modified-lognormal B 99.9", {{"B", "99.9"}}},
    {"modified-lognormal B 0.001", {{"B", "0.001"}}},
    {"steady-state error limit 0.999", {{"steady_state_error_max", "0.999"}}},
    {"steady-state error limit 1e-6", {{"steady_state_error_max", "1e-6"}}},
    {"cake void fraction 0", {{"void_fraction", "0.0"}}},
    {"cake void fraction 0.999", {{"void_fraction", "0.999"}}},
    {"horizon of one flight", {{"horizon_flights", "1.0"}}},
    {"horizon 1e9 flights (1e6 intervals)", {{"horizon_flights", "1e9"}}},
    {"one flight per interval", {{"flights_per_interval", "1"}}},
    {"1e12 flights per interval", {{"flights_per_interval", "1e12"}}},
    {"Fmax 1e-9 N", {{"max_friction_N", "1e-9"}}},
    {"Fmax 1e12 N", {{"max_friction_N", "1e12"}}},
    {"wear density 1 (the range's bottom)", {{"wear_density", "1.0"}}},
    {"wear density 1e5 (the range's top)", {{"wear_density", "1e5"}}},
    {"class 000 throughout", {{"class", "\"000\""}, {"start_class", "\"000\""}}},
    {"class 12 throughout", {{"class", "12"}, {"start_class", "12"}, {"max_class", "12"}}},
    {"current 1000 mA", {{"current_mA", "1000.0"}}},
    {"demand 1 Pa", {{"pressure_MPa", "1e-6"}}},
    {"diameter step 10 um", {{"diameter_step_um", "10.0"}}},
    {"diameter step 0.01 um", {{"diameter_step_um", "0.01"}}},
    {"continuous diameter sum", {{"diameter_sum", "\"continuous\""}}},
    {"Coulomb friction", {{"friction_model", "\"coulomb\""}}},
    {"printed kc sign", {{"kc_sign", "\"printed\""}}},
    {"system flow 1e6 L/min", {{"system_flow_L_min", "1e6"}}},
    {"cake resistance 1e30 m/kg", {{"specific_resistance", "1e30"}}},
};

}  // namespace

TEST_CASE("extreme but valid configs run through life, run and step with finite output") {
  for (const auto& e : kExtremes) {
    DYNAMIC_SECTION(e.name) {
      const auto path = temp_path("extreme.toml");
      {
        std::ofstream out(path);
        out << edited_baseline(e.edits);
      }
      const std::string config = path.string();  // temp paths hold no space or quote
      const auto life = run_json("life " + config + " --json");
      const auto mc = run_json("run " + config + " --samples 64 --json");
      run_json("step " + config + " --json");
      // The Monte-Carlo mean lies within [0, horizon] whatever the inputs.
      CHECK(mc["life"]["mean"].get<double>() >= 0.0);
      CHECK(mc["life"]["mean"].get<double>() <= mc["horizon_flights"].get<double>());
      CHECK(life["service_life"]["flights"].get<double>() >= 0.0);
      std::filesystem::remove(path);
    }
  }
}

TEST_CASE("without erosion or clamping a class never fails: life null, mode none") {
  // The jet misses the boss at a 1 mm offset (Fig. 14 falls to 0 beyond ~0.11 mm) and k = 0
  // removes the clamping force: nothing wears and nothing sticks, so the single-class life is
  // infinite, written as null (JSON has no infinity), and the service life is censored.
  const auto path = temp_path("never.toml");
  {
    std::ofstream out(path);
    out << edited_baseline({{"deflector_offset_mm", "1.0"}, {"coefficient", "0.0"}});
  }
  const auto life = run_json("life " + path.string() + " --json");
  for (const auto& level : life["levels"]) {
    CHECK(level["erosion_rate_kg_per_m2_s"].get<double>() == 0.0);
    CHECK(level["sticking_force_N"].get<double>() == 0.0);
    CHECK(level["life_flights"].is_null());
    CHECK(level["limiting_mode"] == "none");
  }
  CHECK(life["service_life"]["censored"].get<bool>());
  std::filesystem::remove(path);
}
