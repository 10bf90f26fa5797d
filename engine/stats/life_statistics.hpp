#pragma once
// Statistics of a run's accumulated lives, distribution-free wherever possible: B_p the order
// statistic X_(k), k = ceil(n p), with binomial rank bounds (coverage >= the confidence for
// any continuous life distribution), null ("censored") beyond the Type I horizon H; R(N) with
// Clopper-Pearson bounds; the mean of min(life, H) with a normal interval. Past the
// exact-storage cap the same estimators run on the quantile sketch, bounds outward over the
// bins' extents. life_quantile() is the one B-life estimator (life.b*, the convergence trace,
// the progress line, the B10 stopping rule). docs/methods.md "Life statistics".
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "engine/stats/accumulator.hpp"

namespace servolife {

// Ranks of a distribution-free interval for the p-quantile from n ordered values (1-based).
struct OrderStatisticRanks {
  std::uint64_t point = 0;  // ceil(n p), at least 1
  std::uint64_t lower = 0;  // 0: no lower bound (X_(0) = 0)
  std::uint64_t upper = 0;  // n + 1: no upper bound
  double coverage = 0.0;    // exact P(l <= B <= u - 1) for a continuous distribution
  bool operator==(const OrderStatisticRanks&) const = default;
};
OrderStatisticRanks quantile_ranks(std::uint64_t n, double p, double confidence);

struct ProportionInterval {
  double estimate = 0.0;
  double lower = 0.0;
  double upper = 1.0;
};
// Clopper-Pearson two-sided interval for a binomial proportion (successes out of trials).
ProportionInterval clopper_pearson(std::uint64_t trials, std::uint64_t successes,
                                   double confidence);

struct LifeQuantile {
  double p = 0.0;
  std::optional<double> value;  // nullopt: beyond the horizon ("censored") or no samples
  std::optional<double> lower;  // nullopt: the data give no lower bound (only 0)
  std::optional<double> upper;  // nullopt: beyond the horizon or no upper bound
  bool censored = false;        // the estimate lies beyond the horizon
  bool upper_censored = false;  // the upper bound lies beyond the horizon
  OrderStatisticRanks ranks;
  bool from_sketch = false;  // values from the sketch (relative error < sketch width)
  // With a one-sided level c (StatisticsSettings::one_sided): X_(l) with l the lower rank of the
  // two-sided 2c - 1 interval, i.e. P(X_(l) > B_p) <= 1 - c. nullopt lower: only 0.
  std::optional<double> one_sided_level;
  std::optional<double> one_sided_lower;
  bool operator==(const LifeQuantile&) const = default;
};

struct ReliabilityPoint {
  double flights = 0.0;
  double failures = 0.0;             // failures with life <= flights (sketch: interpolated)
  std::uint64_t failures_lower = 0;  // exact bracket of that count (equal when exact)
  std::uint64_t failures_upper = 0;
  std::optional<ProportionInterval> reliability;  // nullopt beyond the horizon
  // With a one-sided level c: the one-sided Clopper-Pearson lower bound on R (nullopt beyond
  // the horizon or without a one-sided level).
  std::optional<double> one_sided_lower;
};

struct ModeShare {
  FailureMode mode = FailureMode::none;
  std::uint64_t count = 0;
  ProportionInterval share;  // of all samples
};

struct StatisticsSettings {
  double confidence = 0.90;  // two-sided level of every interval
  std::vector<double> b_levels{0.01, 0.10, 0.50};
  std::vector<double> reliability_grid;  // flights
  // The user's questions (docs/running.md "summary.json"): R(N) at these flights (beyond the
  // horizon: not estimable, reliability nullopt), and a one-sided level c in (0.5, 1) adding
  // one-sided lower bounds to every B-life and to R at mission_flights.
  std::vector<double> mission_flights;
  std::optional<double> one_sided;
};

// The two-sided level whose lower bound is the one-sided bound at level c: 2c - 1 (c in
// (0.5, 1); std::invalid_argument otherwise).
double two_sided_equivalent(double one_sided);

struct LifeStatistics {
  std::uint64_t samples = 0;
  std::uint64_t failures = 0;
  std::uint64_t censored = 0;
  double horizon = 0.0;
  double confidence = 0.0;
  double mean = 0.0;  // of min(life, H)
  double sd = 0.0;
  double se = 0.0;
  double mean_lower = 0.0;
  double mean_upper = 0.0;
  bool mean_restricted = false;        // something censored: the mean is a lower bound of E[life]
  bool exact_quantiles = true;         // false: quantiles and R(N) from the sketch
  double sketch_relative_width = 0.0;  // the sketch's stated accuracy (when !exact_quantiles)
  std::vector<LifeQuantile> b_lives;
  std::vector<ReliabilityPoint> reliability;
  std::vector<ReliabilityPoint> at;    // at settings.mission_flights, in their order
  std::vector<double> b_levels_asked;  // the levels the user chose (of b_lives), in their order
  std::optional<double> one_sided;
  std::array<ModeShare, 2> modes{};  // erosion, clamping
};

// The B-life of level p in s (p must be one of s's levels: std::logic_error otherwise).
const LifeQuantile& b_life_at(const LifeStatistics& s, double p);

// Full statistics (sorts a copy of the stored lives when exact).
LifeStatistics compute_statistics(const Accumulator& acc, const StatisticsSettings& settings = {});

// The B-life of level p of the samples accumulated so far, with its distribution-free bounds:
// the exact order statistics while every failure life is stored (the zero lives included;
// found through the sketch's bins and a selection among the stored lives of one bin, O(n), no
// sort), the sketch's values and extents past the exact-storage cap (from_sketch). The one
// estimator of life.b*, the convergence trace, run's progress line and the B10 stopping rule.
LifeQuantile life_quantile(const Accumulator& acc, double p, double confidence);

// Quantile from the accumulator's sketch only (for comparisons and benchmarks).
LifeQuantile sketch_quantile(const Accumulator& acc, double p, double confidence);

// Quantile from sorted failure lives (ascending), n samples in all (the rest censored at H).
LifeQuantile sorted_quantile(std::span<const double> sorted_failures, std::uint64_t n,
                             double horizon, double p, double confidence);

// One point of the convergence trace (mean with its interval, B10 with its bounds).
struct TracePoint {
  std::uint64_t samples = 0;
  double mean = 0.0;
  double se = 0.0;
  double mean_lower = 0.0;
  double mean_upper = 0.0;
  LifeQuantile b10;
  bool operator==(const TracePoint&) const = default;
};
TracePoint trace_point(const Accumulator& acc, double confidence);

// Normal two-sided critical value z_{(1+confidence)/2} (boost::math::normal).
double normal_critical_value(double confidence);

}  // namespace servolife
