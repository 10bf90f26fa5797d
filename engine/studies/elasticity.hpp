#pragma once
// Local, one-at-a-time sensitivities of the life statistics.
//
// Elasticity of a statistic S (mean life, B10) with respect to a value x at its nominal x0:
//   E = ∂ln S / ∂ln x ≈ (ln S(x0 (1 + h)) - ln S(x0 (1 - h))) / (ln(1 + h) - ln(1 - h)),
// a central difference in ln x with common random numbers (the same seed, plan and streams at
// both points; sweep.hpp). For an uncertain input, x0 is its median and the runs fix it at
// x0 (1 ± h) while the other inputs stay random (the statistics are conditional on it); for a
// named config value, x0 is the value in the config. E is null when S is 0 or censored at
// either point (ln S undefined) or x0 = 0. A whole-number key (a class, M: an integer in the
// config) is differenced at whole values: x0 rounded, x± = round(x0 (1 ± h)) but at least one
// step from x0 (a class ±1), and E uses the ln x of the values actually run.
//
// Tornado data (uncertain inputs): the statistics with the input fixed at its q_low and q_high
// quantiles (default 10 % / 90 %; rounded for a whole-number key), against the unconditional
// run. Every point of every row is validated before the first run.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/studies/sweep.hpp"

namespace servolife {

struct ElasticitySettings {
  double step = 0.05;  // h: relative step (0 < h < 1)
  double q_low = 0.10;
  double q_high = 0.90;
  bool uncertain_inputs = true;     // a row for every uncertain input
  std::vector<std::string> params;  // and for these config paths
};

struct StatAt {
  double x = 0.0;
  LifeStatistics stats;
};

struct ElasticityRow {
  std::string path;
  std::string unit;
  bool uncertain = false;  // nominal = median of its distribution, else the config's value
  double nominal = 0.0;
  StatAt minus, plus;  // at x0 (1 - h), x0 (1 + h) (whole values for a whole-number key)
  std::optional<double> mean_elasticity;
  std::optional<double> b10_elasticity;
  std::optional<StatAt> tornado_low, tornado_high;  // uncertain inputs only
};

struct ElasticityStudy {
  ElasticitySettings settings;
  LifeStatistics base;  // the config as given
  std::vector<ElasticityRow> rows;
};

// Throws InputError (bad settings, a path that is not a number in the config, a bad value).
ElasticityStudy run_elasticity(const Config& c, const ElasticitySettings& s, const RunOverrides& o);

// (ln S+ - ln S-) / (ln x+ - ln x-); nullopt when undefined.
std::optional<double> log_slope(double x_minus, double x_plus, std::optional<double> s_minus,
                                std::optional<double> s_plus);

nlohmann::json elasticity_json(const ElasticityStudy& e);

}  // namespace servolife
