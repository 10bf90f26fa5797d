// `servolife threshold CONFIG --param kp|Ff1`: critical values of a degradation parameter
// (paper Eq. 49, Table 3): the critical pilot pressure gain at given clamping frictions, or the
// critical clamping friction at given gains.
#include <iostream>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/cli/cli.hpp"
#include "engine/cli/values.hpp"
#include "engine/config/config.hpp"
#include "engine/deterministic/command_inputs.hpp"
#include "engine/deterministic/model_guard.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/json.hpp"
#include "models/failure_criteria.hpp"

namespace servolife {

namespace {

struct ThresholdOptions {
  std::string config;
  std::string param;
  std::vector<double> frictions;  // [N], with --param kp
  std::vector<double> gains;      // [Pa/m], with --param Ff1
  std::string model = "nonlinear";
  bool json = false;
};

struct Row {
  double at;  // the other parameter's value (friction or gain)
  CriterionValues values;
  double static_value;  // static force balance, steady-state-error criterion
};

CriterionValues solve(const Config& c, const ValveParams& v, const ThresholdOptions& o, double ts0,
                      const Row& row) {
  const auto param = o.param == "kp" ? DegradationParameter::kp : DegradationParameter::Ff1;
  if (o.model == "static") {  // only the steady-state-error criterion has a static form
    CriterionValues cv;
    cv.steady_state_error = row.static_value;
    cv.critical = row.static_value;
    return cv;
  }
  CriticalSearch search;
  search.model = o.model == "linear" ? ValveModel::linear : ValveModel::nonlinear;
  search.reference_settling_time = ts0;
  return critical_values(v, c.demand, c.criteria, c.solver, param, search);
}

std::vector<Row> run_rows(const Config& c, const ThresholdOptions& o) {
  const bool kp = o.param == "kp";
  std::vector<double> at = kp ? o.frictions : o.gains;
  if (at.empty()) at.push_back(kp ? c.valve.Ff1 : c.valve.kp);
  double ts0 = 0.0;  // the healthy valve of the config sets ts0 (Eq. 49)
  if (o.model != "static") {
    const ValveModel m = o.model == "linear" ? ValveModel::linear : ValveModel::nonlinear;
    ts0 = step_response(c.valve, c.demand, c.criteria, c.solver, m).metrics.settling_time;
  }
  std::vector<Row> rows;
  for (double x : at) {
    ValveParams v = c.valve;
    (kp ? v.Ff1 : v.kp) = x;
    Row row{x,
            {},
            kp ? critical_pressure_gain_static(v, c.demand, c.criteria)
               : critical_friction_static(v, c.demand, c.criteria)};
    row.values = solve(c, v, o, ts0, row);
    rows.push_back(row);
  }
  return rows;
}

void check_options(const Config& c, const ThresholdOptions& o) {
  const bool kp = o.param == "kp";
  if (kp && !o.gains.empty()) {
    throw InputError("--gain applies to --param Ff1; with --param kp give --friction");
  }
  if (!kp && !o.frictions.empty()) {
    throw InputError("--friction applies to --param kp; with --param Ff1 give --gain");
  }
  if (o.model == "static" && c.valve.friction != FrictionModel::constant) {
    throw InputError(
        fmt::format("{}: --model static needs valve.spool.friction_model = "
                    "\"constant\" (the static balance is exact only for it)",
                    c.source));
  }
}

std::string interval_text(const ViolationInterval& i) {
  return fmt::format("[{}{:.5g}, {:.5g}{}]", i.from_range_end ? "<=" : "", i.from, i.to,
                     i.to_range_end ? "+" : "");
}

// One line per row and violated criterion: every violation interval of the scan.
void print_intervals(const std::vector<Row>& rows, const ThresholdOptions& o) {
  const bool kp = o.param == "kp";
  const char* unit = kp ? "Pa/m" : "N";
  std::cout << "\nviolation intervals (every band of the scan; '<=' / '+': reaches the range's "
               "end):\n";
  for (const Row& r : rows) {
    const auto& iv = r.values.intervals;
    std::string line;
    for (const auto& [name, list] :
         {std::pair{"settling", &iv.settling}, std::pair{"overshoot", &iv.overshoot},
          std::pair{"ss error", &iv.steady_state_error}}) {
      if (list->empty()) continue;
      std::string cells;
      for (const auto& i : *list) {
        if (!cells.empty()) cells += ' ';
        cells += interval_text(i);
      }
      line += fmt::format("  {}: {}", name, cells);
    }
    std::cout << fmt::format("  {} = {:.5g} {}:{}\n", kp ? "Ff1" : "kp", r.at, kp ? "N" : "Pa/m",
                             line.empty() ? "  none" : line);
  }
  const CriterionValues& v = rows.front().values;
  std::cout << fmt::format(
      "scan: {} points over [{:.5g}, {:.5g}] {} (spacing {:.4g} {}); a violation interval "
      "narrower than the spacing between two scan points, or two edges within one spacing, "
      "can be missed\n",
      v.scan_points, v.scan_lo, v.scan_hi, unit, v.scan_spacing, unit);
}

nlohmann::json intervals_json(const std::vector<ViolationInterval>& list) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& i : list) {
    a.push_back({{"from", i.from},
                 {"to", i.to},
                 {"from_is_range_end", i.from_range_end},
                 {"to_is_range_end", i.to_range_end}});
  }
  return a;
}

void print_rows(const std::vector<Row>& rows, const ThresholdOptions& o) {
  const bool kp = o.param == "kp";
  const bool dynamic = o.model != "static";  // the static path has no settling or overshoot
  const auto cell = [](const std::optional<double>& x) {
    return x ? fmt::format("{:.5g}", *x) : std::string("never");
  };
  const auto dyn_cell = [&](const std::optional<double>& x) {
    return dynamic ? cell(x) : std::string("n/a");
  };
  std::cout << fmt::format(
      "critical {} ({} model; Eq. 49: settling > alpha_s*ts0, overshoot > "
      "beta_sigma, steady-state error > gamma_E)\n",
      kp ? "pilot pressure gain kp [Pa/m]" : "clamping friction Ff1 [N]", o.model);
  std::cout << fmt::format("{:>12}  {:>11}  {:>11}  {:>11}  {:>11}  {:>11}\n",
                           kp ? "Ff1 [N]" : "kp [Pa/m]", "settling", "overshoot", "ss error",
                           "critical", "static");
  for (const Row& r : rows) {
    std::cout << fmt::format("{:>12.5g}  {:>11}  {:>11}  {:>11}  {:>11}  {:>11.5g}\n", r.at,
                             dyn_cell(r.values.settling), dyn_cell(r.values.overshoot),
                             cell(r.values.steady_state_error), cell(r.values.critical),
                             r.static_value);
  }
}

void run_threshold(const ThresholdOptions& o) {
  const Config c = load_config(o.config);
  check_options(c, o);
  const std::vector<Row> rows = guard_model(c, "threshold (step responses of Eq. 49)",
                                            step_response_inputs(), [&] { return run_rows(c, o); });
  const bool dynamic = o.model != "static";
  if (!o.json) {
    print_rows(rows, o);
    if (dynamic) print_intervals(rows, o);
    return;
  }
  const bool kp = o.param == "kp";
  nlohmann::json j = config_json(c);
  j["param"] = o.param;
  j["model"] = o.model;
  j["results"] = nlohmann::json::array();
  for (const Row& r : rows) {
    nlohmann::json e;
    e[kp ? "friction_N" : "gain_Pa_per_m"] = r.at;
    e["criteria"] = {{"settling", number_or_null(r.values.settling)},
                     {"overshoot", number_or_null(r.values.overshoot)},
                     {"steady_state_error", number_or_null(r.values.steady_state_error)}};
    e["critical_value"] = number_or_null(r.values.critical);
    if (dynamic) {
      const auto& iv = r.values.intervals;
      e["violation_intervals"] = {{"settling", intervals_json(iv.settling)},
                                  {"overshoot", intervals_json(iv.overshoot)},
                                  {"steady_state_error", intervals_json(iv.steady_state_error)}};
      e["scan"] = {{"from", r.values.scan_lo},
                   {"to", r.values.scan_hi},
                   {"points", r.values.scan_points},
                   {"spacing", r.values.scan_spacing},
                   {"can_miss",
                    "a violation interval narrower than the spacing that lies between two scan "
                    "points, and two interval edges within one spacing"}};
    } else {
      e["violation_intervals"] = nullptr;
      e["scan"] = nullptr;
    }
    e["static_critical_value"] = r.static_value;
    j["results"].push_back(e);
  }
  std::cout << checked_dump(j, "threshold JSON") << '\n';
}

}  // namespace

void register_threshold_command(CLI::App& app) {
  auto o = std::make_shared<ThresholdOptions>();
  CLI::App* cmd = app.add_subcommand(
      "threshold", "Critical value of a degradation parameter (paper Eq. 49, Table 3)");
  cmd->add_option("config", o->config, "TOML config file")->type_name("FILE")->required();
  add_choice_option(cmd, "--param", o->param, {"kp", "Ff1"},
                    "Degradation parameter: kp (pilot pressure gain, falling) or Ff1 (clamping "
                    "friction, rising)",
                    "")
      ->required();
  add_number_list_option(
      cmd, "--friction", [o](std::vector<double> v) { o->frictions = std::move(v); }, 0.0, 1e300,
      ">= 0", "N", "With --param kp: comma-separated clamping frictions Ff1",
      "the config's clamping friction");
  add_number_list_option(
      cmd, "--gain", [o](std::vector<double> v) { o->gains = std::move(v); }, 1e-300, 1e300, "> 0",
      "Pa/m", "With --param Ff1: comma-separated pilot pressure gains kp", "the config's kp");
  add_choice_option(cmd, "--model", o->model, {"nonlinear", "linear", "static"},
                    "nonlinear (simulated, all criteria), linear (Eq. 11) or static (force "
                    "balance, steady-state-error criterion only; settling and overshoot null)",
                    "nonlinear");
  cmd->add_flag("--json", o->json, "Print one JSON document on stdout");
  cmd->callback([o] { run_threshold(*o); });
}

}  // namespace servolife
