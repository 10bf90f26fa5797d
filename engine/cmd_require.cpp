// `servolife require CONFIG --b10 N --vary PATH --range lo,hi`: the boundary value of PATH
// that still meets a B-life target at a confidence level (engine/requirement.hpp).
#include <chrono>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "engine/cli.hpp"
#include "engine/cli_values.hpp"
#include "engine/input_error.hpp"
#include "engine/requirement.hpp"
#include "engine/study_output.hpp"

namespace servolife {

namespace {

struct RequireOptions {
  std::string config;
  double target = 0.0;
  double b_level = 0.10;
  double confidence = 0.90;
  std::string vary;
  std::string range;
  std::string search = "auto";
  double tolerance = 0.0;
  std::optional<std::uint64_t> samples;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;
  std::optional<std::string> plan;
  bool json = false;
  std::string out;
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
      100.0 * j["requirement_confidence"].get<double>(), j["vary"].get<std::string>(),
      j["range"][0].get<double>(), j["range"][1].get<double>(), j["search"].get<std::string>());
  s += fmt::format("  status: {}{}\n", j["status"].get<std::string>(),
                   j["monotone"].get<bool>() ? "" : " (NOT monotone: see violations)");
  s += point_text("boundary value (meets)", j["at_value"]);
  s += point_text("neighbour (fails)", j["failing_neighbour"]);
  s += fmt::format("  {} runs\n", j["evaluations"].size());
  return s;
}

void run_require_command(const RequireOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  RequirementSettings s;
  s.path = o.vary;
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
  } else if (o.search != "auto") {
    throw InputError(fmt::format(
        "--search \"{}\" is not a search; allowed: auto, integer, continuous", o.search));
  }
  s.tolerance = o.tolerance;
  const Config c = load_config(o.config);
  check_study_output_dir(o.out);  // before the first run
  const RunOverrides ro{o.samples, o.seed, o.threads, o.plan};
  nlohmann::json j = study_header(c, ro, "require");
  j.update(requirement_json(invert_requirement(c, s, ro)));
  j["timing"] = timing_since(t0);
  emit_study_result(j, {o.out, "require.json", o.json}, require_text(j));
}

}  // namespace

void register_require_command(CLI::App& app) {
  auto o = std::make_shared<RequireOptions>();
  CLI::App* cmd = app.add_subcommand(
      "require",
      "Requirement inversion: the boundary value of a config path that still meets a B-life "
      "target at a confidence level (common random numbers)");
  cmd->add_option("config", o->config, "TOML config file")->required();
  cmd->add_option("--b10", o->target, "B-life target [flights] (of level --b-level)")->required();
  cmd->add_option("--b-level", o->b_level, "Level p of the B-life (default 0.10: B10)");
  cmd->add_option("--confidence", o->confidence,
                  "One-sided confidence of the lower bound (default 0.9)");
  cmd->add_option("--vary", o->vary,
                  "Dotted config path to search, e.g. life.trajectory.start_class")
      ->required();
  cmd->add_option("--range", o->range, "Search range lo,hi in the key's unit")->required();
  cmd->add_option("--search", o->search,
                  "auto (integer when the config's value is a TOML integer), integer, continuous");
  cmd->add_option("--tolerance", o->tolerance,
                  "Continuous: bracket width in the key's unit (default (hi - lo) / 1000)");
  add_samples_option(cmd, o->samples, "Samples per run (overrides monte_carlo.samples)");
  add_seed_option(cmd, o->seed, "Seed (overrides monte_carlo.seed)");
  add_threads_option(cmd, o->threads);
  cmd->add_option("--plan", o->plan, "Sampling plan: mc, lhs or sobol");
  cmd->add_flag("--json", o->json, "Print require.json on stdout");
  cmd->add_option("--out", o->out, "Directory for require.json");
  cmd->callback([o] { run_require_command(*o); });
}

}  // namespace servolife
