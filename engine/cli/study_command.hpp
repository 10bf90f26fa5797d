#pragma once
// What the study commands (run, sobol, sweep, elasticity, require) share: one options struct
// and one registration (CONFIG --samples --seed --threads --plan --json --out --progress), and
// for the one-at-a-time studies (sweep, elasticity, require) one way to run and write them.
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/run/run_setup.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace servolife {

struct Config;

struct StudyOptions {
  std::string config;
  std::optional<std::uint64_t> samples;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;
  std::optional<std::string> plan;
  bool json = false;
  std::string out;
  bool progress = false;
  std::string command;   // set by add_study_options: the command's name, e.g. "sweep"
  std::string out_file;  // set by add_study_options: the document, e.g. "sweep.json"

  RunOverrides overrides() const { return {samples, seed, threads, plan}; }
};

struct StudyOptionText {
  StudyOptionText(std::string samples, std::string out)
      : samples_help(std::move(samples)), out_file(std::move(out)) {}
  std::string samples_help;  // what N counts, e.g. "Samples per point"
  std::string out_file;      // the document written into --out DIR, e.g. "sweep.json"
  std::string samples_default = "monte_carlo.samples";
  std::vector<std::string> plans = {"monte_carlo", "lhs", "sobol"};
  std::string plan_default = "monte_carlo.plan";
  std::string config_help = "TOML config file";
  bool config_required = true;
  std::string out_help;  // default: "Directory for OUT_FILE"
};

void add_study_options(CLI::App* cmd, StudyOptions& o, const StudyOptionText& text);

// The study's document written to --out DIR/<out_file> and printed (--json: the document,
// otherwise `text`): engine/studies/study_output.hpp.
void emit_study(const StudyOptions& o, const nlohmann::json& document, const std::string& text);

// A one-at-a-time study of o.config: the config loaded, --out checked before the first run,
// progress on stderr; the document is study_header + what `study` returns + its timing, and
// `text` its readable form.
void run_config_study(
    const StudyOptions& o,
    const std::function<nlohmann::json(const Config&, const RunOverrides&)>& study,
    const std::function<std::string(const nlohmann::json&)>& text);

// The same for a study that is one function of the config and its settings: the document is
// to_json(study(config, settings, overrides)).
template <class Settings, class Result>
void run_config_study(const StudyOptions& o,
                      Result (*study)(const Config&, const Settings&, const RunOverrides&),
                      const Settings& settings, nlohmann::json (*to_json)(const Result&),
                      std::string (*text)(const nlohmann::json&)) {
  run_config_study(
      o, [&](const Config& c, const RunOverrides& ro) { return to_json(study(c, settings, ro)); },
      text);
}

}  // namespace servolife
