// `servolife life CONFIG`: the deterministic life per class (paper Table 3) and the service
// life along the config's contamination trajectory.
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/cli/cli.hpp"
#include "engine/config/config.hpp"
#include "engine/config/model_setup.hpp"
#include "engine/deterministic/model_guard.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/json.hpp"

namespace servolife {

namespace {

struct LifeOptions {
  std::string config;
  bool json = false;
};

nlohmann::json level_json(const ClassLevel& c) {
  return {{"class", class_name(c.class_code)},
          {"particles_per_m3", c.particles_per_m3},
          {"sticking_force_N", c.sticking_force},
          {"critical_pressure_gain_Pa_per_m", c.critical_pressure_gain},
          // Infinite when no loss of gain can fail the valve (kp_crit <= 0): null.
          {"critical_erosion_length_m", number_or_null(c.critical_erosion_length)},
          {"erosion_rate_kg_per_m2_s", c.erosion_rate},
          {"erosion_per_flight_m", c.erosion_per_flight},
          // Infinite when nothing wears and nothing sticks at this class (limiting_mode
          // "none"): null, as JSON has no infinity.
          {"life_flights", number_or_null(c.life)},
          {"limiting_mode", to_string(c.limiting_mode)}};
}

void print_table(const std::vector<ClassLevel>& levels, const ServiceLife& s,
                 const TrajectoryParams& t) {
  std::cout << fmt::format("{:>5}  {:>10}  {:>12}  {:>11}  {:>12}  {:>10}  {}\n", "class",
                           "Ff1 [N]", "kp_crit", "Le,crit", "E [kg/m²s]", "life", "limit");
  for (const auto& c : levels) {
    const std::string life = std::isfinite(c.life) ? fmt::format("{:.0f}", c.life) : "never";
    std::cout << fmt::format("{:>5}  {:>10.2f}  {:>12.4e}  {:>8.4f} mm  {:>12.3e}  {:>10}  {}\n",
                             class_name(c.class_code), c.sticking_force, c.critical_pressure_gain,
                             c.critical_erosion_length * 1e3, c.erosion_rate, life,
                             to_string(c.limiting_mode));
  }
  std::cout << fmt::format("\ntrajectory: {}\nservice life: {:.0f} flights ({}{}, class {})\n",
                           describe_trajectory(t), s.flights,
                           s.censored ? "censored at the horizon" : "limited by ",
                           s.censored ? "" : to_string(s.mode), class_name(s.failure_class));
}

// Every number of a class level and of the service life is finite (a life or a critical
// length may be +inf by design: nothing wears, no gain loss fails; never NaN). Each quantity
// names the config inputs it is computed from.
void check_life_finite(const Config& c, const std::vector<ClassLevel>& levels,
                       const ServiceLife& s) {
  const std::vector<std::string> valve = {"valve", "demand", "criteria"};
  const auto check = [&](double x, bool inf_ok, const std::string& what,
                         std::vector<std::string> inputs) {
    if (std::isnan(x) || (!inf_ok && std::isinf(x))) {
      throw_model_input_error(
          c, ModelError(ModelFailure::non_finite, fmt::format("{} is {}", what, model_number(x))),
          "life", inputs);
    }
  };
  for (const ClassLevel& l : levels) {
    const std::string cls = "class " + class_name(l.class_code);
    check(l.sticking_force, false, "the sticking force Ff1 (Eqs. 47-48) of " + cls,
          {"clamping", "mission"});
    check(l.critical_pressure_gain, false, "kp_crit (Eq. 49) of " + cls,
          {"valve", "demand", "criteria", "clamping"});
    check(l.critical_erosion_length, true, "the critical erosion length of " + cls,
          {"pilot_gain", "valve.jet_amplifier.kp", "clamping"});
    check(l.erosion_rate, false, "the erosion rate (Eq. 29) of " + cls, {"erosion"});
    check(l.erosion_per_flight, false, "the erosion per flight T0*E/rho (Eq. 50) of " + cls,
          {"erosion", "life.wear_density", "mission"});
    check(l.life, true, "the life (Eq. 50) of " + cls,
          {"erosion", "life.wear_density", "pilot_gain", "clamping", "life.max_friction_N"});
  }
  check(s.flights, false, "the service life", {"life", "erosion", "clamping", "pilot_gain"});
  check(s.erosion_length, false, "the accumulated erosion length",
        {"erosion", "life.wear_density", "mission", "life.trajectory"});
}

void run_life(const LifeOptions& o) {
  const Config c = load_config(o.config);
  if (c.life.trajectory.kind == TrajectoryKind::markov) {
    throw InputError(fmt::format(
        "{}: key 'life.trajectory.kind': \"markov\" is random; `servolife life` needs a "
        "deterministic trajectory (\"progressive\" or \"list\"); use `servolife run` for Markov "
        "trajectories",
        c.source));
  }
  const DegradationModel m = degradation_model(c);
  std::vector<ClassLevel> levels;
  for (int code : c.life.report_classes) levels.push_back(evaluate_class_level(m, code));
  const ServiceLife s = deterministic_service_life(m, c.life.trajectory);
  check_life_finite(c, levels, s);
  if (!o.json) {
    print_table(levels, s, c.life.trajectory);
    return;
  }
  nlohmann::json j;
  j["config"] = c.source;
  j["config_sha256"] = c.sha256;
  j["levels"] = nlohmann::json::array();
  for (const auto& l : levels) j["levels"].push_back(level_json(l));
  j["service_life_flights"] = s.flights;
  j["service_life"] = {{"flights", s.flights},
                       {"limiting_mode", to_string(s.mode)},
                       {"censored", s.censored},
                       {"failure_class", class_name(s.failure_class)},
                       {"erosion_length_m", s.erosion_length}};
  j["trajectory"] = describe_trajectory(c.life.trajectory);
  std::cout << checked_dump(j, "life JSON") << '\n';
}

}  // namespace

void register_life_command(CLI::App& app) {
  auto opts = std::make_shared<LifeOptions>();
  CLI::App* cmd =
      app.add_subcommand("life",
                         "Deterministic life per contamination class (paper Table 3) and along the "
                         "config's trajectory");
  cmd->add_option("config", opts->config, "TOML config file")->type_name("FILE")->required();
  cmd->add_flag("--json", opts->json, "Print one JSON document on stdout");
  cmd->callback([opts] { run_life(*opts); });
}

}  // namespace servolife
