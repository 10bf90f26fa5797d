#include "engine/mc/stopping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/stats/life_statistics.hpp"

namespace servolife {

std::string_view to_string(StopCriterion c) {
  switch (c) {
    case StopCriterion::fixed_samples:
      return "fixed_samples";
    case StopCriterion::mean_relative_se:
      return "mean_relative_se";
    case StopCriterion::b10_relative_half_width:
      return "b10_relative_half_width";
  }
  return "unknown";
}

std::string_view to_string(StopReason r) {
  switch (r) {
    case StopReason::samples_reached:
      return "samples_reached";
    case StopReason::target_met:
      return "target_met";
    case StopReason::max_samples:
      return "max_samples";
    case StopReason::wall_time:
      return "wall_time";
    case StopReason::interrupted:
      return "interrupted";
  }
  return "unknown";
}

bool reproducible(StopReason r) {
  return r != StopReason::wall_time && r != StopReason::interrupted;
}

StoppingRule StoppingRule::fixed(std::uint64_t n) {
  StoppingRule r;
  r.criterion = StopCriterion::fixed_samples;
  r.samples = n;
  return r;
}

StoppingRule StoppingRule::mean_se(double target, std::uint64_t max_samples) {
  StoppingRule r;
  r.criterion = StopCriterion::mean_relative_se;
  r.target = target;
  r.samples = max_samples;
  return r;
}

StoppingRule StoppingRule::b10_half_width(double target, std::uint64_t max_samples,
                                          double confidence) {
  StoppingRule r;
  r.criterion = StopCriterion::b10_relative_half_width;
  r.target = target;
  r.samples = max_samples;
  r.confidence = confidence;
  return r;
}

void check_rule(const StoppingRule& rule) {
  if (rule.samples == 0) throw std::invalid_argument("stopping rule: samples must be >= 1");
  if (rule.criterion == StopCriterion::fixed_samples) return;
  if (!(rule.target > 0.0 && std::isfinite(rule.target))) {
    throw std::invalid_argument("stopping rule: target must be > 0");
  }
  if (!(rule.confidence > 0.0 && rule.confidence < 1.0)) {
    throw std::invalid_argument("stopping rule: confidence must be in (0, 1)");
  }
  if (!(rule.check_growth >= 1.0)) {
    throw std::invalid_argument("stopping rule: check_growth must be >= 1");
  }
}

double achieved_precision(const StoppingRule& rule, const Accumulator& acc) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  switch (rule.criterion) {
    case StopCriterion::fixed_samples:
      return std::numeric_limits<double>::quiet_NaN();
    case StopCriterion::mean_relative_se: {
      const Moments& m = acc.moments();
      if (m.n < 2 || !(m.mean > 0.0)) return kInf;
      return m.standard_error() / m.mean;
    }
    case StopCriterion::b10_relative_half_width: {
      // life.b10's estimator and bounds; undefined (never met) when B10 is 0 (more than 10 %
      // zero lives: no relative width), censored, or its upper bound lies beyond the horizon.
      const LifeQuantile q = life_quantile(acc, 0.10, rule.confidence);
      if (!q.value || !q.upper || !(*q.value > 0.0)) return kInf;
      const double lower = q.lower.value_or(0.0);
      return 0.5 * (*q.upper - lower) / *q.value;
    }
  }
  return kInf;
}

std::optional<StopReason> check_stopping(const StoppingRule& rule, const Accumulator& acc) {
  const std::uint64_t n = acc.count();
  if (rule.criterion == StopCriterion::fixed_samples) {
    if (n >= rule.samples) return StopReason::samples_reached;
    return std::nullopt;
  }
  if (n >= rule.min_samples && achieved_precision(rule, acc) <= rule.target) {
    return StopReason::target_met;
  }
  if (n >= rule.samples) return StopReason::max_samples;
  return std::nullopt;
}

StoppingMonitor::StoppingMonitor(StoppingRule rule, std::uint64_t next_check)
    : rule_(rule), next_check_(next_check) {
  check_rule(rule_);
}

std::optional<StopReason> StoppingMonitor::after_batch(const Accumulator& acc) {
  const std::uint64_t n = acc.count();
  if (rule_.criterion == StopCriterion::fixed_samples || n >= rule_.samples) {
    return check_stopping(rule_, acc);  // the last batch: always decide on the target
  }
  if (n < rule_.min_samples || n < next_check_) return std::nullopt;
  const double growth =
      rule_.criterion == StopCriterion::b10_relative_half_width ? rule_.check_growth : 1.0;
  next_check_ =
      std::max(n + 1, static_cast<std::uint64_t>(std::ceil(static_cast<double>(n) * growth)));
  return check_stopping(rule_, acc);
}

}  // namespace servolife
