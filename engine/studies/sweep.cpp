#include "engine/studies/sweep.hpp"

#include <cmath>

#include "engine/config/uncertain_inputs.hpp"
#include "engine/run/summary.hpp"
#include "engine/util/version.hpp"

namespace servolife {

LifeRun run_life(const Config& c, const RunOverrides& o) {
  const PreparedRun run = prepare_run(c, o);
  if (o.progress) o.progress->begin_run();
  LifeRun r{execute_run_distributed(run, o.progress), {}};
  r.stats = run_statistics(r.result, run.mc.confidence);
  return r;
}

nlohmann::json life_stats_json(const LifeStatistics& s) {
  nlohmann::json j = life_json(s);  // summary.json's "life" and "failure_modes" blocks
  j["samples"] = s.samples;
  j["failure_modes"] = failure_modes_json(s);
  return j;
}

std::vector<SweepPoint> run_sweep(const Config& base, const std::string& path,
                                  const std::vector<double>& values, const RunOverrides& o) {
  // Validate every value before the first run: a bad one fails fast, nothing is written.
  std::vector<Config> configs;
  for (double v : values) {
    const ConfigOverride ov{path, v};
    configs.push_back(apply_overrides(base, {&ov, 1}));
  }
  std::vector<SweepPoint> points;
  if (o.progress) o.progress->set_runs(values.size(), true);
  for (std::size_t k = 0; k < values.size(); ++k) {
    points.push_back({values[k], run_life(configs[k], o).stats});
  }
  return points;
}

nlohmann::json study_header(const Config& c, const RunOverrides& o, const std::string& command) {
  const PreparedRun run = prepare_run(c, o);  // the settings the runs use (cheap: no samples)
  return {{"servolife_version", kVersion},
          {"command", command},
          {"config", c.source},
          {"config_sha256", c.sha256},
          {"seed", run.mc.seed},
          {"plan", run.meta.plan},
          {"samples", run.mc.samples},
          {"confidence", run.mc.confidence},
          {"horizon_flights", c.life.trajectory.horizon}};
}

std::string unit_of(const std::string& path) {
  const InputDefinition* d = find_input(path);
  return d != nullptr ? std::string(d->unit) : std::string();
}

}  // namespace servolife
