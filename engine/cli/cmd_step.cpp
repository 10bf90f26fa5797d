// `servolife step CONFIG`: the step response of the valve (paper Fig. 3) and its metrics.
#include <cmath>
#include <iostream>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/cli/cli.hpp"
#include "engine/cli/values.hpp"
#include "engine/config/config.hpp"
#include "engine/deterministic/command_inputs.hpp"
#include "engine/deterministic/figures.hpp"
#include "engine/util/json.hpp"

namespace servolife {

namespace {

struct StepOptions {
  std::string config;
  std::optional<double> current;  // [A]
  std::string model = "nonlinear";
  bool json = false;
  bool csv = false;
};

nlohmann::json metrics_json(const StepMetrics& m) {
  return {{"final_pressure_Pa", m.final_pressure},
          {"rise_time_s", number_or_null(m.rise_time)},
          {"settling_time_s", number_or_null(m.settling_time)},
          {"overshoot", m.overshoot},
          {"steady_state_error", m.steady_state_error}};
}

void print_metrics(const StepMetrics& m, const Demand& d, const std::string& model) {
  const auto time = [](double t) {
    return std::isfinite(t) ? fmt::format("{:.5f} s", t) : std::string("not reached");
  };
  std::cout << fmt::format("step response ({} model): {:.1f} mA, demand {:.3f} MPa\n", model,
                           d.current * 1e3, d.pressure * 1e-6)
            << fmt::format("  final pressure      {:.4f} MPa\n", m.final_pressure * 1e-6)
            << fmt::format("  rise time (10-90%)  {}\n", time(m.rise_time))
            << fmt::format("  settling time       {}\n", time(m.settling_time))
            << fmt::format("  overshoot           {:.3f} %\n", m.overshoot * 100.0)
            << fmt::format("  steady-state error  {:.3f} %\n", m.steady_state_error * 100.0);
}

void run_step(const StepOptions& o) {
  const Config c = load_config(o.config);
  const ValveModel model = o.model == "linear" ? ValveModel::linear : ValveModel::nonlinear;
  const auto [d, r] = nominal_step(c, o.current, model);
  const PrintedSeries printed = decimate(r.series);
  if (o.csv) {
    std::cout << csv_table({"t_s", "Ps_Pa"}, {&printed.series.t, &printed.series.Ps});
    return;
  }
  if (!o.json) {
    print_metrics(r.metrics, d, o.model);
    if (r.horizon > c.solver.horizon) {
      std::cout << fmt::format(
          "  horizon             {:.4g} s (extended from horizon_s = {:.4g} s until steady)\n",
          r.horizon, c.solver.horizon);
    }
    return;
  }
  nlohmann::json j = config_json(c);
  j["model"] = o.model;
  j["current_A"] = d.current;
  j["demand_pressure_Pa"] = d.pressure;
  j.update(metrics_json(r.metrics));
  j["horizon_s"] = r.horizon;
  j["series_stride"] = printed.stride;
  j["series"] = {{"t_s", printed.series.t}, {"Ps_Pa", printed.series.Ps}};
  std::cout << checked_dump(j, "step JSON") << '\n';
}

}  // namespace

void register_step_command(CLI::App& app) {
  auto o = std::make_shared<StepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "step", "Step response of the output pressure and its metrics (paper Fig. 3)");
  cmd->add_option("config", o->config, "TOML config file")->type_name("FILE")->required();
  add_number_option(
      cmd, "--current-mA", [o](double mA) { o->current = mA * 1e-3; }, 0.0, 1000.0, true,
      "0 < current < 1000 mA", "mA", "Step current; the demanded pressure scales with it",
      "demand.current_mA");
  add_choice_option(cmd, "--model", o->model, {"nonlinear", "linear"},
                    "Valve model: nonlinear (Eqs. 1-8, 10) or linear (Eq. 11)", "nonlinear");
  CLI::Option* json = cmd->add_flag("--json", o->json, "Print one JSON document on stdout");
  cmd->add_flag("--csv", o->csv, "Print the series t_s,Ps_Pa as CSV on stdout")->excludes(json);
  cmd->callback([o] { run_step(*o); });
}

}  // namespace servolife
