// `servolife sensitivity CONFIG`: trajectory sensitivities of the output pressure of the linear
// model to the parameters of Eq. 17 (paper Eqs. 13-22, Fig. 6).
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
#include "engine/util/input_error.hpp"
#include "engine/util/json.hpp"
#include "models/trajectory_sensitivity.hpp"

namespace servolife {

namespace {

struct SensitivityOptions {
  std::string config;
  std::vector<std::string> params{"kp", "Ff"};  // Fig. 6: lambda_7 and lambda_15
  std::optional<double> current;                // [A]
  bool json = false;
  bool csv = false;
};

std::string allowed_names() {
  std::string s;
  for (auto n : kLinearParamNames) s += (s.empty() ? "" : ", ") + std::string(n);
  return s + ", all";
}

std::vector<int> parse_params(const std::vector<std::string>& names) {
  std::vector<int> idx;
  for (const auto& n : names) {
    if (n == "all") {
      for (int i = 0; i < kLinearParamCount; ++i) idx.push_back(i);
      continue;
    }
    const auto i = sensitivity_param_index(n);
    if (!i) {
      throw InputError(
          fmt::format("--param \"{}\" is not a parameter; allowed: {}", n, allowed_names()));
    }
    idx.push_back(*i);
  }
  return idx;
}

void print_summary(const SensitivitySeries& s, const std::vector<double>& steady) {
  std::cout << "trajectory sensitivity dPs/d(alpha_i) of the linear model (Eqs. 13-22)\n";
  std::cout << fmt::format("{:>6}  {:>14}  {:>14}  {:>14}\n", "param", "max |lambda|", "at t [s]",
                           "steady");
  for (std::size_t j = 0; j < s.params.size(); ++j) {
    std::size_t at = 0;
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (std::abs(s.dPs[j][i]) > std::abs(s.dPs[j][at])) at = i;
    }
    std::cout << fmt::format("{:>6}  {:>14.5e}  {:>14.4f}  {:>14.5e}\n",
                             kLinearParamNames[s.params[j]], s.dPs[j][at], s.t[at], steady[j]);
  }
}

void run_sensitivity(const SensitivityOptions& o) {
  const Config c = load_config(o.config);
  const std::vector<int> params = parse_params(o.params);
  const double ic = o.current.value_or(c.demand.current);
  const SensitivitySeries s = trajectory_sensitivity(c.valve, ic, c.solver, params);
  std::vector<double> steady;
  for (int p : params) steady.push_back(steady_sensitivity(c.valve, ic, p));
  // The printed series are thinned as step's (at most kMaxPrintedSamples points: a 100 s
  // horizon once printed 104 MB of JSON); the summary's maxima use every sample.
  const PrintedIndices shown = printed_indices(s.t.size());
  std::vector<std::vector<double>> columns{printed(s.t, shown), printed(s.Ps, shown)};
  for (const auto& d : s.dPs) columns.push_back(printed(d, shown));
  if (o.csv) {
    std::vector<std::string> header{"t_s", "Ps_Pa"};
    for (int p : params) header.push_back("dPs_d" + std::string(kLinearParamNames[p]));
    std::vector<const std::vector<double>*> cols;
    for (const auto& column : columns) cols.push_back(&column);
    std::cout << csv_table(header, cols);
    return;
  }
  if (!o.json) {
    print_summary(s, steady);
    return;
  }
  nlohmann::json j = config_json(c);
  j["model"] = "linear";
  j["current_A"] = ic;
  j["params"] = nlohmann::json::array();
  j["steady_state"] = nlohmann::json::object();
  nlohmann::json lambdas = nlohmann::json::object();
  for (std::size_t k = 0; k < params.size(); ++k) {
    const std::string name(kLinearParamNames[params[k]]);
    j["params"].push_back(name);
    j["steady_state"][name] = steady[k];
    lambdas[name] = columns[2 + k];
  }
  j["series_stride"] = shown.stride;
  j["series"] = {{"t_s", columns[0]}, {"Ps_Pa", columns[1]}, {"dPs_dparam", lambdas}};
  std::cout << checked_dump(j, "sensitivity JSON") << '\n';
}

}  // namespace

void register_sensitivity_command(CLI::App& app) {
  auto o = std::make_shared<SensitivityOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sensitivity",
      "Trajectory sensitivities of the output pressure to the parameters of Eq. 17 (Fig. 6)");
  cmd->add_option("config", o->config, "TOML config file")->type_name("FILE")->required();
  add_name_list_option(cmd, "--param", o->params, "NAME[,NAME...]",
                       "Comma-separated parameters: " + allowed_names(), "kp,Ff");
  add_number_option(
      cmd, "--current-mA", [o](double mA) { o->current = mA * 1e-3; }, 0.0, 1000.0, true,
      "0 < current < 1000 mA", "mA", "Step current", "demand.current_mA");
  CLI::Option* json = cmd->add_flag("--json", o->json, "Print one JSON document on stdout");
  cmd->add_flag("--csv", o->csv, "Print t_s,Ps_Pa,dPs_d<param>... as CSV on stdout")
      ->excludes(json);
  cmd->callback([o] { run_sensitivity(*o); });
}

}  // namespace servolife
