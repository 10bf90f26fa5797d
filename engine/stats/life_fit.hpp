#pragma once
// Parametric fits of a Monte-Carlo life sample: 2-parameter Weibull and lognormal maximum
// likelihood with right censoring, and an at-installation (zero-life) fraction.
//
// Zero lives. A sampled valve can fail before its first flight (its friction alone violates
// Eq. 49 in the starting oil, or it sticks on flight 1): its life is exactly 0. No Weibull or
// lognormal can hold a point mass at 0, so the life is modelled as a mixture:
//   F(t) = p0 + (1 - p0) G(t),   t >= 0,
// with p0 the at-installation failure fraction (estimate k / n, Clopper-Pearson interval) and
// G the Weibull or lognormal fitted to the positive lives (failures with life > 0 and the
// censored samples). The likelihood factorizes, so p0 and G's parameters are estimated
// separately and are asymptotically independent. B-lives of the mixture: B_p = 0 for
// p <= p0, else G's quantile at q = (p - p0) / (1 - p0). With no zero life (k = 0) the model
// is G alone (p0 = 0 exactly, not estimated).
//
// Both families are log-location-scale in y = ln t: Weibull u = ln(eta), b = 1/beta
// (smallest-extreme-value y), lognormal u = mu, b = sigma (normal y); ln G^-1(q) = u + w(q) b
// with w the standard quantile (SEV: ln(-ln(1 - q)), normal: Phi^-1(q)). The log-likelihood
// is concave in (u / b, 1 / b) for both (Burridge 1981; the Weibull's is exp-linear).
//   Weibull MLE: profile on the shape with the closed-form scale, eta^beta = S(beta) / r,
//     S(beta) = sum over all observations (failures and censored) of t^beta, r = failures;
//     Newton on the profile score (Boost newton_raphson_iterate, bracketed).
//   Lognormal MLE: closed form without censoring (mu = mean ln t, sigma^2 = the n-divisor
//     variance); with censoring Newton on (u / b, 1 / b) with step halving.
// Bounds, two-sided at the run's confidence:
//   Fisher: observed information in (u, ln b), inverse = covariance, delta method on the
//     logs of positive quantities: beta, eta, sigma and the B-lives get exp(log +- z se);
//     mu gets mu +- z se. A B-life's variance adds the binomial variance of p0 through q.
//     A mixture B-life's bounds combine G's Fisher half-width with p0's Clopper-Pearson limit
//     carried through q(p0) = (p - p0) / (1 - p0), in quadrature (MOVER, Zou & Donner 2008):
//     ln U = ln x + sqrt((z se_G(q_U))^2 + D_U^2), D_U = ln G^-1(q_U) - ln x, q_U = q(p0_lower),
//     ln L = ln x - sqrt((z se_G(q_L))^2 + D_L^2), D_L = ln x - ln G^-1(q_L), q_L = q(p0_upper),
//     with x = G^-1(q(p0)). Where q is linear enough in p0, D ~ z |d ln x / d p0| sd(p0), the
//     delta method's p0 term; near p0 (q -> 0) D carries p0's interval exactly instead of a
//     linearisation that grows without limit. So: L = 0 for p <= p0_upper; U = G^-1(q_U) (the
//     limit of the rule as p -> p0+) for p0_lower < p <= p0 and 0 for p <= p0_lower. Finite,
//     continuous in p (also across p0 and p0's limits), and each rule is named (FisherRule).
//   Likelihood ratio: {theta : 2 (l_max - l(theta)) <= chi2_1(confidence)}, the profile
//     likelihood root-found (Boost toms748) with the nuisance parameters maximized (Boost
//     brent_find_minima; p0 is profiled too for the B-lives of a mixture). The lower bound of
//     B_p is 0 when the region holds p0 >= p.
// Goodness of fit, of G against the positive lives, over the observed range [0, tau]
// (tau the largest observed time; Type I censoring at H: tau = H):
//   Kolmogorov-Smirnov D = sup_{t <= tau} |F_n(t) - G(t)|, F_n = 1 - Kaplan-Meier (the
//     empirical CDF when all censoring is at the end). p-value: the Dvoretzky-Kiefer-
//     Wolfowitz bound with Massart's constant, min(1, 2 exp(-2 n D^2)), valid for every n for
//     a fully specified G; with G's parameters estimated from the same lives (and a sup over
//     a censored range) the true p-value is smaller, so it is conservative (an upper bound).
//   Anderson-Darling: A^2 = n int_0^{G(tau)} (F_n - z)^2 / (z (1 - z)) dz, integrated exactly
//     piecewise (F_n is a step function of z = G(t)): the usual A^2 without censoring, the
//     right-censored A^2 of Pettitt & Stephens (1976) with Type I censoring. No p-value (the
//     null distribution depends on the censoring and the estimated parameters).
// Not fitted, with the reason: fewer than 2 distinct positive failure lives (including all
// censored), or a non-converged fit. Outputs are finite: never a NaN.
//
// Speed: the Weibull profile needs S(beta) = sum t^beta; each exact evaluation is one pass
// over the distinct lives. The likelihood-ratio searches evaluate it ~10^5 times, so after the
// MLE, S around beta_hat comes from the moments M_k = sum t^beta_hat (ln t - c)^k as a Taylor
// series S(beta_hat + d) = sum_k M_k d^k / k!, with the number of terms set by a strict
// truncation bound (relative 1e-17) on +-9 Fisher standard errors of ln beta; the profile
// searches stay within +-8 (outside the series' reach, or when the lives span so many
// decades that the series would lose precision: exact passes).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/stats/kaplan_meier.hpp"
#include "engine/stats/run_statistics.hpp"

namespace servolife {

enum class LifeFamily { weibull, lognormal };
const char* to_string(LifeFamily f);

struct FitSettings {
  double confidence = 0.90;
  std::vector<double> b_levels{0.01, 0.10, 0.50};
  bool likelihood_ratio = true;  // profile-likelihood bounds (costlier than Fisher)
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
