#pragma once
// Parametric fits of a Monte-Carlo life sample: 2-parameter Weibull and lognormal maximum
// likelihood with right censoring, and an at-installation (zero-life) fraction p0: the life
// is the mixture F(t) = p0 + (1 - p0) G(t), G fitted to the positive lives, so B_p = 0 for
// p <= p0, else G's quantile at q = (p - p0) / (1 - p0). Bounds (Fisher with p0 carried by
// MOVER, and likelihood ratio) at the run's confidence, Kolmogorov-Smirnov and
// Anderson-Darling against G; no fit, with the reason, on fewer than 2 distinct positive
// failure lives; outputs always finite. docs/methods.md "Life statistics" gives the
// estimators, the bounds' rules and the tests.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/stats/kaplan_meier.hpp"
#include "engine/stats/life_statistics.hpp"

namespace servolife {

enum class LifeFamily { weibull, lognormal };
const char* to_string(LifeFamily f);

struct FitSettings {
  double confidence = 0.90;
  std::vector<double> b_levels{0.01, 0.10, 0.50};
  bool likelihood_ratio = true;  // profile-likelihood bounds (costlier than Fisher)
  // A one-sided level c in (0.5, 1): each B-life also gets the lower ends of its Fisher and LR
  // intervals at the two-sided level 2c - 1 (p0's Clopper-Pearson limit at 2c - 1 too).
  std::optional<double> one_sided;
};

struct ZeroLifeFraction {
  std::uint64_t count = 0;    // k: lives exactly 0
  std::uint64_t samples = 0;  // n: all samples
  ProportionInterval interval;
};

// A parameter with its Fisher and (optional) likelihood-ratio bounds.
struct ParameterEstimate {
  double value = 0.0;
  double fisher_lower = 0.0;
  double fisher_upper = 0.0;
  std::optional<double> lr_lower;
  std::optional<double> lr_upper;
};

// Which rule made a B-life's Fisher bound (see above).
enum class FisherRule {
  g_fisher,       // no zero life: G's delta-method bound at q = p
  combined,       // G's half-width and p0's Clopper-Pearson limit in quadrature
  g_at_p0_limit,  // upper bound for p0_lower < p <= p0: G's quantile at q(p0_lower)
  zero,           // 0: lower for p <= p0_upper, upper for p <= p0_lower
};
const char* to_string(FisherRule r);

// A B-life of the mixture in flights; bounds nullopt when not found (LR search failed).
struct BLifeEstimate {
  double p = 0.0;
  double value = 0.0;
  double fisher_lower = 0.0;
  double fisher_upper = 0.0;
  FisherRule fisher_lower_rule = FisherRule::g_fisher;
  FisherRule fisher_upper_rule = FisherRule::g_fisher;
  std::optional<double> lr_lower;
  std::optional<double> lr_upper;
  // With FitSettings::one_sided: the one-sided lower bounds at that level.
  std::optional<double> one_sided_level;
  double one_sided_fisher_lower = 0.0;
  FisherRule one_sided_fisher_rule = FisherRule::g_fisher;
  std::optional<double> one_sided_lr_lower;
};

struct DistributionFit {
  LifeFamily family = LifeFamily::weibull;
  bool fitted = false;
  std::string reason;  // why not, when !fitted
  // Log-location-scale parameters of ln t (see above) and the covariance of (u, ln b).
  double location = 0.0;
  double scale = 0.0;
  double var_location = 0.0;
  double var_log_scale = 0.0;
  double cov_location_log_scale = 0.0;
  // Weibull: first = shape beta, second = scale eta (flights); lognormal: mu, sigma.
  ParameterEstimate first;
  ParameterEstimate second;
  double log_likelihood = 0.0;  // of the positive lives under G (density in flights)
  double aic = 0.0;             // 2 * 2 - 2 log_likelihood
  std::vector<BLifeEstimate> b_lives;
  double anderson_darling = 0.0;
  double ks_statistic = 0.0;
  double ks_p_value = 1.0;  // conservative (DKW-Massart bound)
  int iterations = 0;       // Newton iterations of the MLE
};

struct LifeFitReport {
  std::string fitted_on;
  ZeroLifeFraction zero_life;
  DistributionFit weibull;
  DistributionFit lognormal;
  std::optional<LifeFamily> preferred;  // lower AIC of the fitted ones; nullopt if none
};

// G's CDF and quantile for a fitted (u, b) (u, b as in DistributionFit).
double fitted_cdf(LifeFamily f, double location, double scale, double t);
double fitted_quantile(LifeFamily f, double location, double scale, double q);

// Log-likelihood of positive right-censored lives under G(u, b) (density in the lives' unit).
double log_likelihood(LifeFamily f, const RightCensoredLives& positive, double location,
                      double scale);

// One family on the positive lives (every failure time > 0), with the zero-life fraction
// for the mixture B-lives (zero.count = 0: no mixture).
DistributionFit fit_distribution(LifeFamily f, const RightCensoredLives& positive,
                                 const ZeroLifeFraction& zero, const FitSettings& settings);

// Both families and the zero-life fraction: `lives` may contain failures at time 0 (taken by
// value: the zero group is removed in place; std::move a run's lives in).
LifeFitReport fit_lives(RightCensoredLives lives, const FitSettings& settings);

// Histogram of the positive failure lives: equal-width bins from the smallest to the largest,
// width by the Freedman-Diaconis rule 2 IQR n^(-1/3) (the square-root rule when IQR = 0),
// at most max_bins bins.
struct LifeHistogram {
  std::vector<double> edges;
  std::vector<std::uint64_t> counts;
};
LifeHistogram life_histogram(std::span<const TimeCount> positive_failures, int max_bins = 60);

}  // namespace servolife
