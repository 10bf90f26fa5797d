#pragma once
// Sweeps of the life statistics against one numeric config path, and the pieces the other
// one-at-a-time studies (elasticity, requirement inversion) share: a full life run at a config
// with overrides, and the JSON of its statistics.
//
// Common random numbers: every run uses the same seed, sample count and plan, and an override
// never changes the plan's dimensions (an uncertain input is fixed, not removed), so sample i
// has the same plan point for the other inputs and the same particle/trajectory streams in
// every run: differences between points come from the swept value, not from resampling.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/config/override.hpp"
#include "engine/run/run_setup.hpp"

namespace servolife {

struct LifeRun {
  RunResult result;
  LifeStatistics stats;  // at monte_carlo.confidence, B1/B10/B50
};

// A full Monte-Carlo life run of `c` (through run_samples). Throws InputError.
LifeRun run_life(const Config& c, const RunOverrides& o);

// summary.json's "life" object (mean with its interval, sd, se, b1/b10/b50 {value, lower,
// upper, censored}, ...) with `samples` and `failure_modes` {erosion, clamping {count, share,
// lower, upper}, censored {count, share}} added.
nlohmann::json life_stats_json(const LifeStatistics& s);

struct SweepPoint {
  double value = 0.0;
  LifeStatistics stats;
};

// The life statistics at each value of `path` (apply_overrides, then run_life).
std::vector<SweepPoint> run_sweep(const Config& base, const std::string& path,
                                  const std::vector<double>& values, const RunOverrides& o);

// Metadata shared by the study documents: servolife_version, command, config, config_sha256,
// seed, plan, samples, confidence, horizon_flights.
nlohmann::json study_header(const Config& c, const RunOverrides& o, const std::string& command);

// The unit of `path` when it is an uncertain-input key ("" otherwise).
std::string unit_of(const std::string& path);

}  // namespace servolife
