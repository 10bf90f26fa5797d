#pragma once
// Internals shared by life_fit.cpp (MLE, Fisher) and life_fit_bounds.cpp (likelihood-ratio
// bounds, goodness of fit). Coordinates: y = ln t - center, u = ln(eta) - center or
// mu - center, b = 1/beta or sigma (see life_fit.hpp).
#include <memory>
#include <vector>

#include "engine/stats/life_fit.hpp"

namespace servolife::detail {

// Positive right-censored lives in centered log-time, with the failures' sufficient sums.
struct LogLives {
  double center = 0.0;      // c
  double half_range = 0.0;  // Y: every |y| <= Y
  std::vector<double> yf, wf;
  std::vector<double> yc, wc;
  double r = 0.0;  // sum wf (failures)
  double A = 0.0;  // sum wf yf
  double Q = 0.0;  // sum wf (yf - A / r)^2
  double n() const;
};
LogLives log_lives(const RightCensoredLives& positive);

// The MLE of G in centered coordinates, with the covariance of (u, ln b).
struct FitCore {
  double u = 0.0;
  double b = 0.0;
  double log_likelihood = 0.0;
  double var_u = 0.0;
  double var_s = 0.0;  // s = ln b
  double cov_us = 0.0;
  int iterations = 0;
};

// l(u, b) of G for the positive lives (true value: all constants included), always finite
// (floored far from the data), and its maximum over u at fixed b.
class ConditionalLikelihood {
 public:
  virtual ~ConditionalLikelihood() = default;
  virtual double value(double u, double b) const = 0;
  virtual double max_over_location(double b) const = 0;
};

// The MLEs: false and a reason when there is none (needs >= 2 distinct failure times).
bool weibull_mle(const LogLives& d, FitCore& out, std::string& reason);
bool lognormal_mle(const LogLives& d, FitCore& out, std::string& reason);
std::unique_ptr<ConditionalLikelihood> make_likelihood(LifeFamily f, const LogLives& d,
                                                       const FitCore& mle);

// Standard quantile w(q) of ln t's location-scale family and its derivative dw/dq.
double standard_quantile(LifeFamily f, double q);
double standard_quantile_slope(LifeFamily f, double q);

// Likelihood-ratio bounds of the parameters and B-lives, filled into `fit` (which holds the
// MLE, the Fisher bounds and value of each B-life).
void likelihood_ratio_bounds(const ConditionalLikelihood& lik, const LogLives& d,
                             const FitCore& mle, const ZeroLifeFraction& zero, double confidence,
                             DistributionFit& fit);

// A mixture B-life at level p with its Fisher bounds (life_fit.hpp), z the normal critical
// value; `center` adds back the centering of c.u.
BLifeEstimate fisher_b_life(LifeFamily f, const FitCore& c, double center,
                            const ZeroLifeFraction& zero, double p, double z);

// Kolmogorov-Smirnov and Anderson-Darling of G against the positive lives' Kaplan-Meier
// (F_n = 1 - R, its steps streamed).
void goodness_of_fit(const RightCensoredLives& positive, double n, DistributionFit& fit);

// A value that is finite: -inf and NaN become a very low log-likelihood.
double floor_log_likelihood(double l);

}  // namespace servolife::detail
