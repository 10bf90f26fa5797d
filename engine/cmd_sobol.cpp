// `servolife sobol CONFIG`: Sobol first-order and total indices of a life output (or of an
// analytic test model's output) for every uncertain input; engine/sobol.hpp has the method.
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/analytic_models.hpp"
#include "engine/cli.hpp"
#include "engine/cli_values.hpp"
#include "engine/input_error.hpp"
#include "engine/json_util.hpp"
#include "engine/output.hpp"
#include "engine/run_setup.hpp"
#include "engine/sobol.hpp"
#include "engine/study_output.hpp"
#include "engine/toml_limits.hpp"
#include "engine/version.hpp"

namespace servolife {

namespace {

struct SobolOptions {
  std::string config;
  std::uint64_t base = 4096;
  std::uint32_t bootstrap = 500;
  std::string output = "life";
  std::string plan = "sobol";
  std::optional<int> threads;
  std::optional<std::uint64_t> seed;
  bool json = false;
  std::string out;
};

struct InputInfo {
  std::string name, unit, distribution;
};

// What the command runs: the model, its inputs and the settings from the config.
struct SobolTarget {
  std::string model = "life";
  std::string sha256;
  std::optional<AnalyticConfig> analytic;
  std::unique_ptr<AnalyticEvaluator> analytic_evaluator;
  std::optional<PreparedRun> life;
  std::vector<InputInfo> inputs;
  std::optional<ExactIndices> exact;
  const BatchEvaluator* evaluator = nullptr;
};

SobolTarget make_target(const SobolOptions& o, SobolSettings& s) {
  SobolTarget t;
  const std::string text = read_config_file(o.config);
  t.analytic = read_analytic_config(text, o.config);
  if (t.analytic) {
    const AnalyticConfig& a = *t.analytic;
    t.model = a.kind == AnalyticKind::ishigami ? "ishigami" : "linear";
    t.sha256 = a.sha256;
    s.config_sha256 = a.sha256;
    for (const auto& in : a.inputs) t.inputs.push_back({in.name, "-", describe(in.distribution)});
    t.exact = exact_indices(a);
    t.analytic_evaluator = std::make_unique<AnalyticEvaluator>(a);
    t.evaluator = t.analytic_evaluator.get();
    s.seed = o.seed.value_or(a.monte_carlo.seed);
    s.batch_size = a.monte_carlo.batch_size;
    s.confidence = a.monte_carlo.confidence;
    s.output_offset = t.analytic_evaluator->offset();
    if (s.output == SobolOutput::log_life) {
      throw InputError(
          "--output log_life: an analytic model's output may be negative; use life "
          "(the model output y) or b10_indicator");
    }
    return t;
  }
  const Config c = load_config_string(text, o.config);
  check_study_output_dir(o.out);  // before the first run
  t.sha256 = c.sha256;
  s.config_sha256 = c.sha256;
  t.life = prepare_run(c, {std::nullopt, o.seed, o.threads, std::nullopt});
  for (const auto& in : t.life->inputs) {
    t.inputs.push_back({std::string(in.definition->path), std::string(in.definition->unit),
                        describe(in.distribution)});
  }
  t.evaluator = t.life->evaluator.get();
  s.seed = t.life->mc.seed;
  s.batch_size = t.life->mc.batch_size;
  s.confidence = t.life->mc.confidence;
  s.horizon = c.life.trajectory.horizon;
  if (t.inputs.empty()) {
    throw InputError(
        fmt::format("{} has no [[uncertainty.parameter]]: Sobol indices need at "
                    "least one uncertain input",
                    o.config));
  }
  return t;
}

SobolSettings settings_of(const SobolOptions& o) {
  SobolSettings s;
  if (o.base < 2 || o.base > (std::uint64_t{1} << 24)) {
    throw InputError(
        fmt::format("--base {} is out of range; allowed: 2 to 16777216 (a power of "
                    "2 balances the Sobol plan best)",
                    o.base));
  }
  if (o.bootstrap > 100000) {
    throw InputError(
        fmt::format("--bootstrap {} is out of range; allowed: 0 to 100000", o.bootstrap));
  }
  const auto output = sobol_output_from(o.output);
  if (!output) {
    throw InputError(fmt::format(
        "--output \"{}\" is not an output; allowed: life, log_life, b10_indicator", o.output));
  }
  s.output = *output;
  if (o.plan == "sobol") {
    s.plan = PlanKind::sobol;
  } else if (o.plan == "mc" || o.plan == "monte_carlo") {
    s.plan = PlanKind::monte_carlo;
  } else {
    throw InputError(
        fmt::format("--plan \"{}\" is not a plan for the A|B matrix; allowed: "
                    "sobol, mc",
                    o.plan));
  }
  s.base = o.base;
  s.bootstrap = o.bootstrap;
  s.threads = o.threads.value_or(0);
  return s;
}

nlohmann::json interval_json(const std::optional<SobolInterval>& i, bool lower) {
  return i ? nlohmann::json(lower ? i->lower : i->upper) : nlohmann::json(nullptr);
}

nlohmann::json result_json(const SobolOptions& o, const SobolTarget& t, const SobolSettings& s,
                           const SobolResult& r) {
  nlohmann::json inputs = nlohmann::json::array();
  double sum_first = 0.0;
  for (std::size_t i = 0; i < t.inputs.size(); ++i) {
    const SobolIndex& x = r.indices[i];
    nlohmann::json j = {{"path", t.inputs[i].name},
                        {"unit", t.inputs[i].unit},
                        {"distribution", t.inputs[i].distribution},
                        {"S1", number_or_null(x.first)},
                        {"S1_lower", interval_json(x.first_ci, true)},
                        {"S1_upper", interval_json(x.first_ci, false)},
                        {"ST", number_or_null(x.total)},
                        {"ST_lower", interval_json(x.total_ci, true)},
                        {"ST_upper", interval_json(x.total_ci, false)}};
    if (t.exact) {
      j["exact_S1"] = t.exact->first[i];
      j["exact_ST"] = t.exact->total[i];
    }
    sum_first += x.first.value_or(0.0);
    inputs.push_back(std::move(j));
  }
  return {{"servolife_version", kVersion},
          {"command", "sobol"},
          {"config", o.config},
          {"config_sha256", t.sha256},
          {"model", t.model},
          {"output", std::string(to_string(s.output))},
          {"seed", s.seed},
          {"plan", std::string(to_string(s.plan))},
          {"base_samples", s.base},
          {"evaluations", r.evaluations},
          {"bootstrap", s.bootstrap},
          {"bootstrap_used", r.bootstrap_used},
          {"confidence", s.confidence},
          {"horizon_flights", number_or_null(s.horizon)},
          {"b10_threshold", number_or_null(r.b10_threshold)},
          {"output_mean", number_or_null(r.mean)},
          {"output_variance", number_or_null(r.variance)},
          {"sum_S1", sum_first},
          {"streams",
           {{"S1", number_or_null(r.streams.first)},
            {"S1_lower", interval_json(r.streams.first_ci, true)},
            {"S1_upper", interval_json(r.streams.first_ci, false)}}},
          {"inputs", inputs},
          {"timing", {{"seconds", r.elapsed_s}, {"threads", r.threads}}}};
}

std::string fmt_opt(const nlohmann::json& v) {
  return v.is_null() ? std::string("   -  ") : fmt::format("{:6.3f}", v.get<double>());
}

std::string result_text(const nlohmann::json& j) {
  std::string s = fmt::format(
      "Sobol indices of {} ({} model; {} base rows, {} evaluations, plan {}, seed {})\n",
      j["model"] == "life" || j["output"] != "life" ? j["output"].get<std::string>() : "y",
      j["model"].get<std::string>(), j["base_samples"].get<int>(),
      j["evaluations"].get<std::uint64_t>(), j["plan"].get<std::string>(),
      j["seed"].get<std::uint64_t>());
  s += fmt::format("{:.0f} % bootstrap percentile intervals ({} replicates)\n",
                   100.0 * j["confidence"].get<double>(), j["bootstrap"].get<int>());
  s += fmt::format("  {:<44} {:>6} {:>17} {:>6} {:>17}\n", "input", "S1", "interval", "ST",
                   "interval");
  for (const auto& in : j["inputs"]) {
    s += fmt::format("  {:<44} {} [{}, {}] {} [{}, {}]", in["path"].get<std::string>(),
                     fmt_opt(in["S1"]), fmt_opt(in["S1_lower"]), fmt_opt(in["S1_upper"]),
                     fmt_opt(in["ST"]), fmt_opt(in["ST_lower"]), fmt_opt(in["ST_upper"]));
    if (in.contains("exact_S1")) {
      s += fmt::format("  exact {:.4f} / {:.4f}", in["exact_S1"].get<double>(),
                       in["exact_ST"].get<double>());
    }
    s += '\n';
  }
  const auto& w = j["streams"];
  s += fmt::format("  {:<44} {} [{}, {}]   (random streams: particles, history, sticking)\n",
                   "streams (first order)", fmt_opt(w["S1"]), fmt_opt(w["S1_lower"]),
                   fmt_opt(w["S1_upper"]));
  s += fmt::format("sum S1 = {:.3f}; time {:.2f} s on {} threads\n", j["sum_S1"].get<double>(),
                   j["timing"]["seconds"].get<double>(), j["timing"]["threads"].get<int>());
  return s;
}

void run_sobol(const SobolOptions& o) {
  SobolSettings s = settings_of(o);
  const SobolTarget t = make_target(o, s);
  SobolResult r;
  try {
    r = sobol_analysis(*t.evaluator, s);
  } catch (const SampleError& e) {
    throw InputError(
        fmt::format("sobol: base row {} (seed {}) failed: {}", e.index, e.seed, e.what()));
  }
  const nlohmann::json j = result_json(o, t, s, r);
  emit_study_result(j, {o.out, "sobol.json", o.json}, result_text(j));
}

}  // namespace

void register_sobol_command(CLI::App& app) {
  auto o = std::make_shared<SobolOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sobol",
      "Global sensitivity: Sobol first-order and total indices (Saltelli design, bootstrap "
      "intervals) of life, log-life or the B10 failure indicator");
  cmd->add_option("config", o->config, "TOML config file (life model or [analytic])")->required();
  cmd->add_option("--base", o->base, "Base rows N (N (d + 2) evaluations; default 4096)");
  cmd->add_option("--bootstrap", o->bootstrap, "Bootstrap replicates (default 500; 0: none)");
  cmd->add_option("--output", o->output, "life | log_life | b10_indicator (default life)");
  cmd->add_option("--plan", o->plan, "Plan of the A|B matrix: sobol (default) or mc");
  add_threads_option(cmd, o->threads);
  add_seed_option(cmd, o->seed, "Seed (overrides monte_carlo.seed)");
  cmd->add_flag("--json", o->json, "Print sobol.json on stdout");
  cmd->add_option("--out", o->out, "Directory for sobol.json");
  cmd->callback([o] { run_sobol(*o); });
}

}  // namespace servolife
