// `servolife replay DIR|CONFIG --sample I`: re-run one Monte-Carlo sample and print its trace
// (sampled inputs, erosion and clamping estimates, per-class states, intervals). With a run
// directory the config, seed, plan and N are the run's (DIR/config.toml, DIR/summary.json).
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/cli/cli.hpp"
#include "engine/cli/values.hpp"
#include "engine/run/run_setup.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/json.hpp"
#include "engine/util/output.hpp"
#include "models/failure_mode.hpp"

namespace servolife {

namespace {

struct ReplayOptions {
  std::string config;  // a config file or a run directory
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
  j["result"] = {{"life_flights", t.result.life},
                 {"mode", to_string(t.result.mode)},
                 {"censored", t.result.censored},
                 {"failure_class", class_name(t.result.failure_class)}};
  return j;
}

namespace fs = std::filesystem;

// A run directory's config and settings: the sample is the one that run drew.
struct ReplaySource {
  Config config;
  RunOverrides overrides;
  std::optional<std::uint64_t> run_samples;  // samples the run evaluated
};

ReplaySource run_directory_source(const ReplayOptions& o) {
  for (const auto& [given, name] :
       {std::pair{o.seed.has_value(), "--seed"}, std::pair{o.samples.has_value(), "--samples"},
        std::pair{o.plan.has_value(), "--plan"}}) {
    if (given) {
      throw InputError(
          fmt::format("replay {}: {} is taken from the run directory ({}/summary.json); drop {}",
                      o.config, name, o.config, name));
    }
  }
  const fs::path dir(o.config);
  const fs::path summary_path = dir / "summary.json";
  const std::string text = read_text_file(summary_path, "run summary");
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) {
      throw InputError(fmt::format("{}: no \"{}\"; not a summary written by servolife run",
                                   summary_path.string(), key));
    }
    return j[key];
  };
  ReplaySource src{load_config((dir / "config.toml").string()), {}, std::nullopt};
  if (field("config_sha256") != src.config.sha256) {
    throw InputError(fmt::format("{}/config.toml is not the config of {} (SHA-256 differs)",
                                 o.config, summary_path.string()));
  }
  try {
    std::string plan = field("plan").get<std::string>();
    if (plan == "latin_hypercube") plan = "lhs";  // summaries written before one spelling
    src.overrides = {field("requested_samples").get<std::uint64_t>(),
                     field("seed").get<std::uint64_t>(), std::nullopt, plan};
    src.run_samples = field("samples").get<std::uint64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: {}; not a summary written by servolife run",
                                 summary_path.string(), e.what()));
  }
  return src;
}

// CONFIG form: the settings of the config and the command line. A point of a Latin hypercube
// over the whole run depends on N: without --samples it would be another valve's.
ReplaySource config_source(const ReplayOptions& o) {
  ReplaySource src{load_config(o.config), {o.samples, o.seed, std::nullopt, o.plan}, std::nullopt};
  const PreparedRun run = prepare_run(src.config, src.overrides);
  if (!o.samples && run.plan->kind() == PlanKind::latin_hypercube &&
      run.settings.stopping.criterion == StopCriterion::fixed_samples) {
    throw InputError(fmt::format(
        "replay {}: plan lhs: a sample's point depends on the run's N; give --samples N (the "
        "run's) or replay the run directory (servolife replay DIR --sample {})",
        o.config, o.sample));
  }
  return src;
}

void run_replay(const ReplayOptions& o) {
  const ReplaySource src = fs::is_directory(o.config) ? run_directory_source(o) : config_source(o);
  if (src.run_samples && o.sample >= *src.run_samples) {
    throw InputError(fmt::format("--sample {} is out of range; allowed: 0 to {} (the run in {})",
                                 o.sample, *src.run_samples - 1, o.config));
  }
  const Config& c = src.config;
  const PreparedRun run = prepare_run(c, src.overrides);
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
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Re-run one Monte-Carlo sample and print its trace; from a run directory (DIR of run "
      "--out) with that run's config, seed, plan and N");
  cmd->add_option("source", o->config,
                  "Run directory (DIR/summary.json, DIR/config.toml) or TOML config file")
      ->type_name("DIR|FILE")
      ->required();
  add_whole_option(
      cmd, "--sample", [o](std::uint64_t v) { o->sample = v; }, 0, UINT64_MAX - 1,
      "0 to 18446744073709551614", "I", "Sample index", "")
      ->required();
  add_seed_option(cmd, o->seed, "CONFIG form: the run's seed");
  add_samples_option(cmd, o->samples,
                     "CONFIG form: the run's N (required for plan lhs: its points depend on N)");
  add_plan_option(cmd, o->plan, "CONFIG form: the run's plan");
  cmd->add_flag("--json", o->json, "Print one JSON document");
  cmd->callback([o] { run_replay(*o); });
}

}  // namespace servolife
