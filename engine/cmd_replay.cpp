// `servolife replay CONFIG --sample I [--seed S]`: re-run one Monte-Carlo sample and print
// its trace (sampled inputs, erosion and clamping estimates, per-class states, intervals).
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/cli.hpp"
#include "engine/cli_values.hpp"
#include "engine/input_error.hpp"
#include "engine/json_util.hpp"
#include "engine/run_setup.hpp"

namespace servolife {

namespace {

struct ReplayOptions {
  std::string config;
  std::uint64_t sample = 0;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint64_t> samples;
  std::optional<std::string> plan;
  bool json = false;
};

nlohmann::json trace_json(const SampleTrace& t) {
  nlohmann::json j;
  j["inputs"] = nlohmann::json::object();
  for (const auto& [path, v] : t.inputs) j["inputs"][path] = v;
  j["erosion_rate_per_mass_flow"] = t.erosion_rate_per_mass_flow;
  j["clamping_moments"] = t.clamping_moments;
  j["classes"] = nlohmann::json::array();
  for (const auto& [code, c] : t.classes) {
    j["classes"].push_back({{"class", class_name(code)},
                            {"mean_friction_N", c.mean_friction},
                            {"sd_friction_N", c.sd_friction},
                            {"sticking_probability_per_flight", c.sticking_probability},
                            {"critical_pressure_gain_Pa_per_m", c.critical_pressure_gain},
                            {"critical_erosion_length_m", c.critical_erosion_length},
                            {"erosion_rate_kg_per_m2_s", c.erosion_rate},
                            {"erosion_per_flight_m", c.erosion_per_flight}});
  }
  j["intervals"] = nlohmann::json::array();
  for (const auto& [code, first] : t.intervals) {
    j["intervals"].push_back(
        {{"class", class_name(code)},
         {"first_sticking_flight", std::isfinite(first) ? nlohmann::json(first) : nullptr}});
  }
  const char* mode = t.result.mode == FailureMode::erosion    ? "erosion"
                     : t.result.mode == FailureMode::clamping ? "clamping"
                                                              : "none";
  j["result"] = {{"life_flights", t.result.life},
                 {"mode", mode},
                 {"censored", t.result.censored},
                 {"failure_class", class_name(t.result.failure_class)}};
  return j;
}

void run_replay(const ReplayOptions& o) {
  const Config c = load_config(o.config);
  const PreparedRun run = prepare_run(c, {o.samples, o.seed, std::nullopt, o.plan});
  const std::vector<double> u = run.plan->point(run.settings.seed, o.sample);
  SampleTrace t;
  try {
    t = run.evaluator->trace(run.settings.seed, o.sample, u);
  } catch (const SampleError& e) {
    throw InputError(fmt::format("sample {} (seed {}) failed: {}", e.index, e.seed, e.what()));
  }
  nlohmann::json j = trace_json(t);
  j["sample"] = o.sample;
  j["seed"] = run.settings.seed;
  j["plan"] = run.meta.plan;
  if (o.json) {
    std::cout << checked_dump(j, "replay JSON") << '\n';
  } else {
    std::cout << fmt::format("sample {} (seed {}, plan {})\n", o.sample, run.settings.seed,
                             run.meta.plan)
              << checked_dump(j, "replay JSON") << '\n';
  }
}

}  // namespace

void register_replay_command(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand("replay", "Re-run one Monte-Carlo sample and print its trace");
  cmd->add_option("config", o->config, "TOML config file")->required();
  cmd->add_option_function<std::string>(
         "--sample",
         [o](const std::string& v) {
           o->sample =
               parse_whole_option("--sample", v, 0, UINT64_MAX - 1, "0 to 18446744073709551614");
         },
         "Sample index")
      ->required();
  add_seed_option(cmd, o->seed, "Seed (default: monte_carlo.seed)");
  add_samples_option(cmd, o->samples, "The run's N (needed for an LHS plan: points depend on N)");
  cmd->add_option("--plan", o->plan, "The run's plan: mc, lhs or sobol");
  cmd->add_flag("--json", o->json, "Print one JSON document");
  cmd->callback([o] { run_replay(*o); });
}

}  // namespace servolife
