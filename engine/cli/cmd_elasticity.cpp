// `servolife elasticity CONFIG`: elasticities of mean life and B10 with respect to every
// uncertain input (at its median) and named config values, and tornado data
// (engine/studies/elasticity.hpp).
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "engine/cli/cli.hpp"
#include "engine/cli/study_command.hpp"
#include "engine/cli/values.hpp"
#include "engine/config/override.hpp"
#include "engine/studies/elasticity.hpp"
#include "engine/util/input_error.hpp"

namespace servolife {

namespace {

struct ElasticityOptions : StudyOptions {
  std::vector<std::string> params;
  bool no_inputs = false;
  double step = 0.05;
  std::string quantiles = "0.1,0.9";
};

std::string num(const nlohmann::json& v, const char* f = "{:.0f}") {
  return v.is_null() ? std::string("-") : fmt::format(fmt::runtime(f), v.get<double>());
}

std::string elasticity_text(const nlohmann::json& j) {
  std::string s = fmt::format(
      "elasticities (h = {}) and tornado ({:.0f} % / {:.0f} % quantiles); base: mean {}, B10 {}\n",
      j["step"].get<double>(), 100.0 * j["quantiles"][0].get<double>(),
      100.0 * j["quantiles"][1].get<double>(), num(j["base"]["mean"]), num(j["base"]["b10"]));
  s += fmt::format("  {:<44} {:>8} {:>8} {:>19} {:>19}\n", "path", "E(mean)", "E(B10)",
                   "mean at low/high", "B10 at low/high");
  for (const auto& r : j["rows"]) {
    const auto& t = r["tornado"];
    s += fmt::format("  {:<44} {:>8} {:>8} {:>19} {:>19}\n", r["path"].get<std::string>(),
                     num(r["elasticity_mean"], "{:.3f}"), num(r["elasticity_b10"], "{:.3f}"),
                     t.is_null() ? "-" : num(t["low"]["mean"]) + " / " + num(t["high"]["mean"]),
                     t.is_null() ? "-" : num(t["low"]["b10"]) + " / " + num(t["high"]["b10"]));
  }
  return s;
}

void run_elasticity_command(const ElasticityOptions& o) {
  ElasticitySettings s;
  s.step = o.step;
  const std::vector<double> q = parse_number_list(o.quantiles, "--quantiles");
  if (q.size() != 2) throw InputError("--quantiles: give two numbers, low,high (e.g. 0.1,0.9)");
  s.q_low = q[0];
  s.q_high = q[1];
  s.uncertain_inputs = !o.no_inputs;
  s.params = o.params;
  run_config_study(o, run_elasticity, s, elasticity_json, elasticity_text);
}

}  // namespace

void register_elasticity_command(CLI::App& app) {
  auto o = std::make_shared<ElasticityOptions>();
  CLI::App* cmd = app.add_subcommand(
      "elasticity",
      "Local sensitivities: elasticities dln(mean, B10)/dln(x) by central differences with "
      "common random numbers, and tornado data (low/high input quantiles)");
  add_study_options(cmd, *o, {"Samples per run", "elasticity.json"});
  add_name_list_option(cmd, "--param", o->params, "PATH[,PATH...]",
                       "Also these numeric config paths (comma-separated)", "none");
  cmd->add_flag("--no-inputs", o->no_inputs, "Only the --param paths, not the uncertain inputs");
  add_number_option(
      cmd, "--step", [o](double v) { o->step = v; }, 0.0, 1.0, true, "0 < h < 1", "-",
      "Relative step h of x (1 ± h)", "0.05");
  cmd->add_option("--quantiles", o->quantiles,
                  with_default("Tornado quantiles low,high, 0 < low < high < 1", "0.1,0.9"))
      ->type_name("LOW,HIGH");
  cmd->callback([o] { run_elasticity_command(*o); });
}

}  // namespace servolife
