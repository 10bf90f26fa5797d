// `servolife curves CONFIG erosion|clamping|gain [--vs ...]`: the data behind the paper's
// Figs. 10, 14-17 and 21-23, computed by servolife's models from the config.
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "distributions/cleanliness.hpp"
#include "engine/cli/cli.hpp"
#include "engine/cli/values.hpp"
#include "engine/config/config.hpp"
#include "engine/config/model_setup.hpp"
#include "engine/deterministic/command_inputs.hpp"
#include "engine/deterministic/figures.hpp"
#include "engine/deterministic/model_guard.hpp"
#include "engine/util/json.hpp"

namespace servolife {

namespace {

struct CurvesOptions {
  std::string config;
  std::string model;
  std::string vs;
  bool json = false;
  bool csv = false;
};

void run_curves(const CurvesOptions& o) {
  const std::string vs = o.vs.empty() ? curve_kinds(o.model).front() : o.vs;
  const Config cfg = load_config(o.config);
  const DegradationModel m = degradation_model(cfg);
  const int cls = cfg.contamination.class_code;
  const Curve c = degradation_curve(m, cls, o.model, vs);
  guard_model(cfg, "curves " + o.model + " --vs " + vs,
              {o.model == "erosion"    ? "erosion"
               : o.model == "clamping" ? "clamping"
                                       : "pilot_gain"},
              [&] {
                for (std::size_t i = 0; i < c.y.size(); ++i) {
                  require_finite(c.y[i], fmt::format("{} at {} = {}", c.y_label, c.x_label,
                                                     model_number(c.x[i])));
                }
              });
  if (o.json) {
    nlohmann::json j = config_json(cfg);
    j["curve"] = o.model;
    j["vs"] = vs;
    j["figure"] = c.figure;
    j["class"] = class_name(cls);
    j["x_label"] = c.x_label;
    j["y_label"] = c.y_label;
    j["x"] = c.x;
    j["y"] = c.y;
    std::cout << checked_dump(j, "curves JSON") << '\n';
  } else if (o.csv) {
    std::cout << csv_table({c.x_label, c.y_label}, {&c.x, &c.y});
  } else {
    std::cout << fmt::format("{} — {} vs {} (class {})\n{:>28}  {}\n", c.figure, o.model, vs,
                             class_name(cls), c.x_label, c.y_label);
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      std::cout << fmt::format("{:>28.6g}  {:.6g}\n", c.x[i], c.y[i]);
    }
  }
}

}  // namespace

void register_curves_command(CLI::App& app) {
  auto o = std::make_shared<CurvesOptions>();
  CLI::App* cmd = app.add_subcommand(
      "curves",
      "Data behind the paper's figures: erosion (Figs. 14-17), clamping (Figs. 21-23), "
      "gain (Fig. 10)");
  cmd->add_option("config", o->config, "TOML config file")->type_name("FILE")->required();
  add_choice_option(cmd, "model", o->model, {"erosion", "clamping", "gain"}, "The curve", "")
      ->required();
  cmd->add_option("--vs", o->vs,
                  with_default("erosion: offset|diameter|concentration|class; clamping: "
                               "diameter|concentration|class; gain: spacing|erosion-length",
                               "the model's first"))
      ->type_name("AXIS");
  auto* json = cmd->add_flag("--json", o->json, "Print one JSON document");
  cmd->add_flag("--csv", o->csv, "Print CSV")->excludes(json);
  cmd->callback([o] { run_curves(*o); });
}

}  // namespace servolife
