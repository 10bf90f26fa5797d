// `servolife sweep CONFIG --param PATH --values v1,v2,...`: the life statistics against one
// numeric config path, with common random numbers (engine/studies/sweep.hpp).
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "engine/cli/cli.hpp"
#include "engine/cli/study_command.hpp"
#include "engine/cli/values.hpp"
#include "engine/studies/sweep.hpp"
#include "engine/util/input_error.hpp"

namespace servolife {

namespace {

struct SweepOptions : StudyOptions {
  std::string param;
  std::string values;
};

std::string opt_text(const std::optional<double>& v) {
  return v ? fmt::format("{:.0f}", *v) : std::string("-");
}

std::string sweep_text(const std::string& param, const std::vector<SweepPoint>& points) {
  const std::size_t width = std::max<std::size_t>(12, param.size());
  std::string s =
      fmt::format("{:>{}} {:>8} {:>20} {:>8} {:>20} {:>8} {:>7} {:>7}\n", param, width, "mean",
                  "B10 [interval]", "B1", "B50 [interval]", "erosion", "clamp", "censor");
  for (const auto& p : points) {
    const LifeStatistics& st = p.stats;
    const LifeQuantile& b10 = b_life_at(st, 0.10);
    const LifeQuantile& b50 = b_life_at(st, 0.50);
    const double n = static_cast<double>(std::max<std::uint64_t>(st.samples, 1));
    s += fmt::format(
        "{:>{}} {:>8.0f} {:>20} {:>8} {:>20} {:>7.1f}% {:>6.1f}% {:>6.1f}%\n",
        fmt::format("{}", p.value), width, st.mean,
        fmt::format("{} [{}, {}]", opt_text(b10.value), opt_text(b10.lower), opt_text(b10.upper)),
        opt_text(b_life_at(st, 0.01).value),
        fmt::format("{} [{}, {}]", opt_text(b50.value), opt_text(b50.lower), opt_text(b50.upper)),
        100.0 * st.modes[0].share.estimate, 100.0 * st.modes[1].share.estimate,
        100.0 * static_cast<double>(st.censored) / n);
  }
  return s;
}

void run_sweep_command(const SweepOptions& o) {
  const std::vector<double> values = parse_number_list(o.values, "--values");
  std::vector<SweepPoint> points;
  const auto sweep = [&](const Config& c, const RunOverrides& ro) {
    points = run_sweep(c, o.param, values, ro);
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& p : points) {
      nlohmann::json pj = life_stats_json(p.stats);
      pj["value"] = p.value;
      arr.push_back(std::move(pj));
    }
    nlohmann::json j;
    j["param"] = o.param;
    j["unit"] = unit_of(o.param);
    j["uncertain"] = find_uncertain(c, o.param) != nullptr;
    j["points"] = std::move(arr);
    return j;
  };
  const auto text = [&](const nlohmann::json& j) {
    return fmt::format("sweep of {} ({} samples per point, seed {}; {:.0f} % intervals)\n", o.param,
                       j["samples"].get<std::uint64_t>(), j["seed"].get<std::uint64_t>(),
                       100.0 * j["confidence"].get<double>()) +
           sweep_text(o.param, points);
  };
  run_config_study(o, sweep, text);
}

}  // namespace

void register_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Life statistics (mean, B1/B10/B50, failure modes) against one numeric config path, with "
      "common random numbers");
  add_study_options(cmd, *o, {"Samples per point", "sweep.json"});
  cmd->add_option("--param", o->param,
                  with_default("Dotted config path, e.g. life.trajectory.start_class (an "
                               "uncertain input is fixed at each value)",
                               ""))
      ->type_name("PATH")
      ->required();
  cmd->add_option("--values", o->values,
                  with_default("Comma-separated values in the key's unit", ""))
      ->type_name("LIST [key's unit]")
      ->required();
  cmd->callback([o] { run_sweep_command(*o); });
}

}  // namespace servolife
