// `servolife require CONFIG --b10 N --param PATH --range lo,hi`: the boundary value of PATH
// that still meets a B-life target at a confidence level (engine/studies/requirement.hpp).
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "engine/cli/cli.hpp"
#include "engine/cli/study_command.hpp"
#include "engine/cli/values.hpp"
#include "engine/studies/requirement.hpp"
#include "engine/util/input_error.hpp"

namespace servolife {

namespace {

struct RequireOptions : StudyOptions {
  double target = 0.0;
  double b_level = 0.10;
  double confidence = 0.90;
  std::string param;
  std::string range;
  std::string search = "auto";
  double tolerance = 0.0;
};

std::string point_text(const char* label, const nlohmann::json& p) {
  if (p.is_null()) return fmt::format("  {}: -\n", label);
  return fmt::format("  {}: {} -> lower bound {:.0f} flights (estimate {}), mean {:.0f}\n", label,
                     p["value"].get<double>(), p["bound"].get<double>(),
                     p["b_life"].is_null() ? std::string("censored")
                                           : fmt::format("{:.0f}", p["b_life"].get<double>()),
                     p["stats"]["mean"].get<double>());
}

std::string require_text(const nlohmann::json& j) {
  std::string s = fmt::format(
      "requirement: B{:g} >= {:g} flights at {:.0f} % confidence, varying {} over [{}, {}] ({})\n",
      100.0 * j["b_level"].get<double>(), j["target_flights"].get<double>(),
      100.0 * j["requirement_confidence"].get<double>(), j["param"].get<std::string>(),
      j["range"][0].get<double>(), j["range"][1].get<double>(), j["search"].get<std::string>());
  s += fmt::format("  status: {}{}\n", j["status"].get<std::string>(),
                   j["monotone"].get<bool>() ? "" : " (NOT monotone: see violations)");
  s += point_text("boundary value (meets)", j["at_value"]);
  s += point_text("neighbour (fails)", j["failing_neighbour"]);
  s += fmt::format("  {} runs\n", j["evaluations"].size());
  return s;
}

void run_require_command(const RequireOptions& o) {
  RequirementSettings s;
  s.path = o.param;
  s.target = o.target;
  s.b_level = o.b_level;
  s.confidence = o.confidence;
  const std::vector<double> r = parse_number_list(o.range, "--range");
  if (r.size() != 2) throw InputError("--range: give two numbers, lo,hi (e.g. 4,10)");
  s.lo = r[0];
  s.hi = r[1];
  if (o.search == "integer") {
    s.integer = true;
  } else if (o.search == "continuous") {
    s.integer = false;
  }
  s.tolerance = o.tolerance;
  run_config_study(o, invert_requirement, s, requirement_json, require_text);
}

}  // namespace

void register_require_command(CLI::App& app) {
  auto o = std::make_shared<RequireOptions>();
  CLI::App* cmd = app.add_subcommand(
      "require",
      "Requirement inversion: the boundary value of a config path that still meets a B-life "
      "target at a confidence level (common random numbers)");
  add_study_options(cmd, *o, {"Samples per run", "require.json"});
  add_number_option(
      cmd, "--b10", [o](double v) { o->target = v; }, 0.0, 1e300, false, "0 to 1e300", "flights",
      "B-life target (of level --b-level)", "")
      ->required();
  add_number_option(
      cmd, "--b-level", [o](double v) { o->b_level = v; }, 0.0, 1.0, true, "0 < p < 1", "-",
      "Level p of the B-life (0.10: B10)", "0.10");
  add_number_option(
      cmd, "--confidence", [o](double v) { o->confidence = v; }, 0.5, 1.0, true, "0.5 < c < 1", "-",
      "One-sided confidence of the lower bound", "0.9");
  cmd->add_option(
         "--param", o->param,
         with_default("Dotted config path to search, e.g. life.trajectory.start_class", ""))
      ->type_name("PATH")
      ->required();
  cmd->add_option("--range", o->range, with_default("Search range lo,hi in the key's unit", ""))
      ->type_name("LO,HI [key's unit]")
      ->required();
  add_choice_option(cmd, "--search", o->search, {"auto", "integer", "continuous"},
                    "auto: integer when the config's value is a TOML integer", "auto");
  add_number_option(
      cmd, "--tolerance", [o](double v) { o->tolerance = v; }, 0.0, 1e300, true, "> 0",
      "key's unit", "Continuous search: bracket width", "(hi - lo) / 1000");
  cmd->callback([o] { run_require_command(*o); });
}

}  // namespace servolife
