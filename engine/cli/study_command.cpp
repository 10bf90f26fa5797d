#include "engine/cli/study_command.hpp"

#include <chrono>
#include <cstdio>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "engine/cli/values.hpp"
#include "engine/config/config.hpp"
#include "engine/studies/study_output.hpp"
#include "engine/studies/sweep.hpp"
#include "engine/util/progress.hpp"

namespace servolife {

void add_study_options(CLI::App* cmd, StudyOptions& o, const StudyOptionText& text) {
  o.command = cmd->get_name();
  o.out_file = text.out_file;
  CLI::Option* config = cmd->add_option("config", o.config, text.config_help)->type_name("FILE");
  if (text.config_required) config->required();
  add_samples_option(cmd, o.samples, text.samples_help, text.samples_default);
  add_seed_option(cmd, o.seed, "Seed");
  add_threads_option(cmd, o.threads);
  add_plan_option(cmd, o.plan, "Sampling plan", text.plans, text.plan_default);
  cmd->add_flag("--json", o.json, fmt::format("Print {} on stdout", text.out_file));
  const std::string out_help =
      text.out_help.empty() ? fmt::format("Directory for {}", text.out_file) : text.out_help;
  cmd->add_option("--out", o.out, with_default(out_help, "none: nothing written"))
      ->type_name("DIR");
  cmd->add_flag("--progress", o.progress, "Show progress on stderr even when it is not a terminal");
}

void emit_study(const StudyOptions& o, const nlohmann::json& document, const std::string& text) {
  emit_study_result(document, {o.out, o.out_file, o.json}, text);
}

void run_config_study(
    const StudyOptions& o,
    const std::function<nlohmann::json(const Config&, const RunOverrides&)>& study,
    const std::function<std::string(const nlohmann::json&)>& text) {
  const auto t0 = std::chrono::steady_clock::now();
  const Config c = load_config(o.config);
  check_study_output_dir(o.out);  // before the first run
  RunOverrides ro = o.overrides();
  nlohmann::json j = study_header(c, ro, o.command);
  StudyProgress progress(o.command, stderr, o.progress);
  ro.progress = &progress;
  j.update(study(c, ro));
  progress.done();
  j["timing"] = timing_since(t0);
  emit_study(o, j, text(j));
}

}  // namespace servolife
