// `servolife sobol CONFIG`: Sobol first-order and total indices of a life output (or of an
// analytic test model's output) for every uncertain input; engine/studies/sobol.hpp has the method.
#include <bit>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/cli/cli.hpp"
#include "engine/cli/study_command.hpp"
#include "engine/cli/values.hpp"
#include "engine/run/analytic_models.hpp"
#include "engine/run/run_setup.hpp"
#include "engine/studies/sobol.hpp"
#include "engine/studies/study_output.hpp"
#include "engine/toml/limits.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/json.hpp"
#include "engine/util/output.hpp"
#include "engine/util/progress.hpp"
#include "engine/util/version.hpp"

namespace servolife {

namespace {

constexpr std::uint64_t kDefaultBaseRows = 4096;

struct SobolOptions : StudyOptions {
  std::uint32_t bootstrap = 500;
  std::string output = "life";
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
  // The config's evaluator and settings; the A|B matrix is this command's own plan.
  t.life = prepare_run(c, {std::nullopt, o.seed, o.threads, "monte_carlo"});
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
  const std::uint64_t base = o.samples.value_or(kDefaultBaseRows);
  s.plan = o.plan.value_or("sobol") == "sobol" ? PlanKind::sobol : PlanKind::monte_carlo;
  if (base < 2 || base > (std::uint64_t{1} << 24)) {
    throw InputError(fmt::format("--samples {} is out of range; allowed: 2 to 16777216", base));
  }
  // The Sobol A|B matrix is balanced only over 2^m rows.
  if (s.plan == PlanKind::sobol && (base & (base - 1)) != 0) {
    throw InputError(fmt::format(
        "--samples {} with --plan sobol: a Sobol plan needs a power of two base rows; allowed: "
        "2^m, e.g. {} or {} (or --plan monte_carlo)",
        base, std::uint64_t{1} << (63 - std::countl_zero(base)),
        std::uint64_t{1} << (64 - std::countl_zero(base))));
  }
  const auto output = sobol_output_from(o.output);
  if (!output) {
    throw InputError(fmt::format(
        "--output \"{}\" is not an output; allowed: life, log_life, b10_indicator", o.output));
  }
  s.output = *output;
  s.base = base;
  s.bootstrap = o.bootstrap;
  s.threads = o.threads.value_or(0);
  return s;
}

nlohmann::json interval_json(const std::optional<SobolInterval>& i, bool lower) {
  return i ? nlohmann::json(lower ? i->lower : i->upper) : nlohmann::json(nullptr);
}

// KEY, KEY_lower, KEY_upper of one index into j.
void put_index(nlohmann::json& j, const std::string& key, const std::optional<double>& v,
               const std::optional<SobolInterval>& ci) {
  j[key] = number_or_null(v);
  j[key + "_lower"] = interval_json(ci, true);
  j[key + "_upper"] = interval_json(ci, false);
}

nlohmann::json result_json(const SobolOptions& o, const SobolTarget& t, const SobolSettings& s,
                           const SobolResult& r) {
  nlohmann::json inputs = nlohmann::json::array();
  double sum_first = 0.0;
  for (std::size_t i = 0; i < t.inputs.size(); ++i) {
    const SobolIndex& x = r.indices[i];
    nlohmann::json j = {{"path", t.inputs[i].name},
                        {"unit", t.inputs[i].unit},
                        {"distribution", t.inputs[i].distribution}};
    put_index(j, "S1", x.first, x.first_ci);
    put_index(j, "ST", x.total, x.total_ci);
    put_index(j, "S1_fixed_history", x.fixed_history, x.fixed_history_ci);
    if (t.exact) {
      j["exact_S1"] = t.exact->first[i];
      j["exact_ST"] = t.exact->total[i];
      j["exact_S1_fixed_history"] = t.exact->fixed_history[i];
    }
    sum_first += x.first.value_or(0.0);
    inputs.push_back(std::move(j));
  }
  nlohmann::json streams = nlohmann::json::object();
  put_index(streams, "S1", r.streams.first, r.streams.first_ci);
  put_index(streams, "ST", r.streams.total, r.streams.total_ci);
  if (t.exact) {
    streams["exact_S1"] = t.exact->streams_first;
    streams["exact_ST"] = t.exact->streams_total;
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
          {"streams", streams},
          {"inputs", inputs},
          {"timing", {{"seconds", r.elapsed_s}, {"threads", r.threads}}}};
}

std::string fmt_opt(const nlohmann::json& v) {
  return v.is_null() ? std::string("   -  ") : fmt::format("{:6.3f}", v.get<double>());
}

std::string index_text(const nlohmann::json& j, const std::string& key) {
  return fmt::format("{} [{}, {}]", fmt_opt(j[key]), fmt_opt(j[key + "_lower"]),
                     fmt_opt(j[key + "_upper"]));
}

std::string result_text(const nlohmann::json& j) {
  std::string s = fmt::format(
      "Sobol indices of {} ({} model; {} base rows, {} evaluations, plan {}, seed {})\n",
      j["model"] == "life" || j["output"] != "life" ? j["output"].get<std::string>() : "y",
      j["model"].get<std::string>(), j["base_samples"].get<int>(),
      j["evaluations"].get<std::uint64_t>(), j["plan"].get<std::string>(),
      j["seed"].get<std::uint64_t>());
  s += fmt::format(
      "{:.0f} % bootstrap percentile intervals ({} replicates); S1, ST classical (the random "
      "history W an input of its own), S1|W at a fixed history (S1 + S1W)\n",
      100.0 * j["confidence"].get<double>(), j["bootstrap"].get<int>());
  s += fmt::format("  {:<44} {:>6} {:>17} {:>6} {:>17} {:>6} {:>17}\n", "input", "S1", "interval",
                   "ST", "interval", "S1|W", "interval");
  for (const auto& in : j["inputs"]) {
    s += fmt::format("  {:<44} {} {} {}", in["path"].get<std::string>(), index_text(in, "S1"),
                     index_text(in, "ST"), index_text(in, "S1_fixed_history"));
    if (in.contains("exact_S1")) {
      s += fmt::format("  exact {:.4f} / {:.4f} / {:.4f}", in["exact_S1"].get<double>(),
                       in["exact_ST"].get<double>(), in["exact_S1_fixed_history"].get<double>());
    }
    s += '\n';
  }
  const auto& w = j["streams"];
  s += fmt::format("  {:<44} {} {}", "random history W (streams)", index_text(w, "S1"),
                   index_text(w, "ST"));
  if (w.contains("exact_S1")) {
    s += fmt::format("  exact {:.4f} / {:.4f}", w["exact_S1"].get<double>(),
                     w["exact_ST"].get<double>());
  }
  s += fmt::format("\nsum S1 = {:.3f}; time {:.2f} s on {} threads\n", j["sum_S1"].get<double>(),
                   j["timing"]["seconds"].get<double>(), j["timing"]["threads"].get<int>());
  return s;
}

void run_sobol(const SobolOptions& o) {
  SobolSettings s = settings_of(o);
  const SobolTarget t = make_target(o, s);
  StudyProgress progress(o.command, stderr, o.progress);
  progress.set_statistics(false);  // the mean of the A, B and AB rows together means nothing
  progress.begin_run();
  s.progress = &progress;
  SobolResult r;
  try {
    r = sobol_analysis(*t.evaluator, s);
  } catch (const SampleError& e) {
    // The B rows' intrinsic randomness is keyed kSobolHistoryOffset + j (engine/studies/sobol.hpp).
    const bool b_history = e.index >= kSobolHistoryOffset;
    throw InputError(fmt::format("sobol: base row {}{} (seed {}) failed: {}",
                                 b_history ? e.index - kSobolHistoryOffset : e.index,
                                 b_history ? " with the B rows' random history" : "", e.seed,
                                 e.what()));
  }
  progress.done();
  const nlohmann::json j = result_json(o, t, s, r);
  emit_study(o, j, result_text(j));
}

}  // namespace

void register_sobol_command(CLI::App& app) {
  auto o = std::make_shared<SobolOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sobol",
      "Global sensitivity: Sobol first-order and total indices (Saltelli design, bootstrap "
      "intervals) of life, log-life or the B10 failure indicator");
  StudyOptionText text(
      "Base rows N of the A|B matrix (N (d + 3) evaluations); with --plan sobol a power of two",
      "sobol.json");
  text.samples_default = std::to_string(kDefaultBaseRows);
  text.plans = {"sobol", "monte_carlo"};
  text.plan_default = "sobol";
  text.config_help = "TOML config file (life model or [analytic])";
  add_study_options(cmd, *o, text);
  add_whole_option(
      cmd, "--bootstrap", [o](std::uint64_t v) { o->bootstrap = static_cast<std::uint32_t>(v); }, 0,
      100000, "0 to 100000", "B", "Bootstrap replicates, 0: no intervals", "500");
  add_choice_option(cmd, "--output", o->output, {"life", "log_life", "b10_indicator"},
                    "Output whose variance is decomposed", "life");
  cmd->callback([o] { run_sobol(*o); });
}

}  // namespace servolife
