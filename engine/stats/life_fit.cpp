// Weibull and lognormal maximum likelihood with right censoring, Fisher bounds, the zero-life
// mixture and the report of both fits (see life_fit.hpp for the model and the methods).
#include "engine/stats/life_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>

#include "engine/stats/life_fit_detail.hpp"

namespace servolife {

namespace bm = boost::math;

const char* to_string(LifeFamily f) {
  return f == LifeFamily::weibull ? "weibull" : "lognormal";
}

double fitted_cdf(LifeFamily f, double location, double scale, double t) {
  if (t <= 0.0) return 0.0;
  if (f == LifeFamily::weibull) {
    return bm::cdf(bm::weibull_distribution<double>(1.0 / scale, std::exp(location)), t);
  }
  return bm::cdf(bm::lognormal_distribution<double>(location, scale), t);
}

double fitted_quantile(LifeFamily f, double location, double scale, double q) {
  if (q <= 0.0) return 0.0;
  if (f == LifeFamily::weibull) {
    return bm::quantile(bm::weibull_distribution<double>(1.0 / scale, std::exp(location)), q);
  }
  return bm::quantile(bm::lognormal_distribution<double>(location, scale), q);
}

namespace detail {

namespace {

constexpr double kLowLogLikelihood = -1e300;
const double kHalfLog2Pi = 0.5 * std::log(2.0 * std::numbers::pi);

// Normal log-survival ln(1 - Phi(z)) and hazard phi / (1 - Phi), with the z -> inf limits
// (ln ~ -z^2/2, hazard ~ z) where Boost's complement underflows to 0.
struct NormalTail {
  double log_survival;
  double hazard;
};
using NoPromotion = bm::policies::policy<bm::policies::promote_double<false>>;

NormalTail normal_tail(double z) {
  static const bm::normal_distribution<double, NoPromotion> N;
  const double sf = bm::cdf(bm::complement(N, z));
  if (sf > std::numeric_limits<double>::min()) return {std::log(sf), bm::pdf(N, z) / sf};
  return {-0.5 * z * z - std::log(z) - kHalfLog2Pi, z};
}

}  // namespace

double floor_log_likelihood(double l) {
  return std::isnan(l) ? kLowLogLikelihood : std::max(l, kLowLogLikelihood);
}

double LogLives::n() const {
  double s = r;
  for (double w : wc) s += w;
  return s;
}

LogLives log_lives(const RightCensoredLives& positive) {
  LogLives d;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  const auto take = [&](const std::vector<TimeCount>& from, std::vector<double>& y,
                        std::vector<double>& w) {
    y.reserve(from.size());
    w.reserve(from.size());
    for (const auto& g : from) {
      if (!(g.time > 0.0)) throw std::invalid_argument("life fit: times must be > 0");
      y.push_back(std::log(g.time));
      w.push_back(g.count);
      lo = std::min(lo, y.back());
      hi = std::max(hi, y.back());
    }
  };
  take(positive.failures, d.yf, d.wf);
  take(positive.censored, d.yc, d.wc);
  d.center = 0.5 * (lo + hi);
  d.half_range = 0.5 * (hi - lo);
  for (double& y : d.yc) y -= d.center;
  for (std::size_t i = 0; i < d.yf.size(); ++i) {
    d.yf[i] -= d.center;
    d.r += d.wf[i];
    d.A += d.wf[i] * d.yf[i];
  }
  if (d.r > 0.0) {
    const double mean = d.A / d.r;
    for (std::size_t i = 0; i < d.yf.size(); ++i) {
      d.Q += d.wf[i] * (d.yf[i] - mean) * (d.yf[i] - mean);
    }
  }
  return d;
}

double standard_quantile(LifeFamily f, double q) {
  if (f == LifeFamily::weibull) return std::log(-std::log1p(-q));  // SEV: ln(-ln(1 - q))
  return bm::quantile(bm::normal_distribution<double>(), q);
}

double standard_quantile_slope(LifeFamily f, double q) {
  if (f == LifeFamily::weibull) return 1.0 / ((1.0 - q) * -std::log1p(-q));
  const bm::normal_distribution<double> N;
  return 1.0 / bm::pdf(N, bm::quantile(N, q));
}

namespace {

// Covariance of (u, s = ln b) from the Hessian H of l in (alpha, gamma) = (u / b, 1 / b) at
// the MLE (the gradient vanishes there, so the Hessian transforms as J^T H J).
void set_covariance(const Eigen::Matrix2d& H, double u, double b, FitCore& out) {
  Eigen::Matrix2d J;
  J << 1.0 / b, -u / b, 0.0, -1.0 / b;
  const Eigen::Matrix2d info = -(J.transpose() * H * J);
  const Eigen::Matrix2d cov = info.inverse();
  out.var_u = cov(0, 0);
  out.var_s = cov(1, 1);
  out.cov_us = cov(0, 1);
}

bool finite_covariance(const FitCore& c) {
  return std::isfinite(c.var_u) && std::isfinite(c.var_s) && std::isfinite(c.cov_us) &&
         c.var_u > 0.0 && c.var_s > 0.0;
}

// ---- Weibull -------------------------------------------------------------------------------

// ln S(beta) and the weighted means of y and y^2 under the weights t^beta, over all
// observations; terms scaled by exp(-beta Y) so that none overflows.
struct WeibullSums {
  double log_s;
  double m1;
  double m2;
};

WeibullSums weibull_sums(const LogLives& d, double beta) {
  const double Y = d.half_range;
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  const auto add = [&](const std::vector<double>& y, const std::vector<double>& w) {
    constexpr std::size_t kBlock = 4096;  // blocked sums: rounding grows with the block, not n
    for (std::size_t i0 = 0; i0 < y.size(); i0 += kBlock) {
      double b0 = 0.0, b1 = 0.0, b2 = 0.0;
      const std::size_t i1 = std::min(y.size(), i0 + kBlock);
      for (std::size_t i = i0; i < i1; ++i) {
        const double e = w[i] * std::exp(beta * (y[i] - Y));
        b0 += e;
        b1 += e * y[i];
        b2 += e * y[i] * y[i];
      }
      s0 += b0;
      s1 += b1;
      s2 += b2;
    }
  };
  add(d.yf, d.wf);
  add(d.yc, d.wc);
  return {beta * Y + std::log(s0), s1 / s0, s2 / s0};
}

// The profile score in beta, r / beta + A - r m1 (eta^beta = S / r substituted), and its
// derivative -r / beta^2 - r (m2 - m1^2).
std::pair<double, double> weibull_profile_score(const LogLives& d, double beta) {
  const WeibullSums s = weibull_sums(d, beta);
  return {d.r / beta + d.A - d.r * s.m1, -d.r / (beta * beta) - d.r * (s.m2 - s.m1 * s.m1)};
}

}  // namespace

bool weibull_mle(const LogLives& d, FitCore& out, std::string& reason) {
  // Bracket the root of the decreasing profile score (+inf at 0+) from Menon's estimate
  // pi / (sqrt 6 sd(ln t)), which is also Newton's start.
  const double start = std::clamp(std::numbers::pi / std::sqrt(6.0 * d.Q / d.r), 1e-3, 1e3);
  const bool root_above = weibull_profile_score(d, start).first > 0.0;
  double lo = start, hi = start;
  double& moving = root_above ? hi : lo;
  for (int i = 0;; ++i) {
    if (i > 60) return reason = "Weibull shape diverges (no bracket)", false;
    moving = root_above ? moving * 2.0 : moving * 0.5;
    if ((weibull_profile_score(d, moving).first > 0.0) != root_above) break;
  }
  std::uintmax_t iters = 200;
  const double beta = bm::tools::newton_raphson_iterate(
      [&](double x) { return weibull_profile_score(d, x); }, start, lo, hi,
      std::numeric_limits<double>::digits - 4, iters);
  if (iters >= 200 || !(beta > 0.0))
    return reason = "Weibull Newton iteration did not converge", false;
  const WeibullSums s = weibull_sums(d, beta);
  out.b = 1.0 / beta;
  out.u = (s.log_s - std::log(d.r)) / beta;  // eta^beta = S / r
  out.iterations = static_cast<int>(iters);
  // l = r ln beta - r beta u + (beta - 1) A - S e^(-beta u) - r c, with S e^(-beta u) = r.
  out.log_likelihood =
      d.r * std::log(beta) - d.r * beta * out.u + (beta - 1.0) * d.A - d.r - d.r * d.center;
  // Hessian in (alpha, beta) = (beta u, beta): [[-r, r m1], [r m1, -r/beta^2 - r m2]].
  Eigen::Matrix2d H;
  H << -d.r, d.r * s.m1, d.r * s.m1, -d.r / (beta * beta) - d.r * s.m2;
  set_covariance(H, out.u, out.b, out);
  if (!finite_covariance(out)) return reason = "Weibull information matrix is singular", false;
  return true;
}

namespace {

// ---- Lognormal -----------------------------------------------------------------------------

// l in (alpha, gamma) = (mu / sigma, 1 / sigma), its gradient and Hessian (concave).
struct LognormalPoint {
  double l;
  Eigen::Vector2d g;
  Eigen::Matrix2d H;
};

LognormalPoint lognormal_point(const LogLives& d, double alpha, double gamma) {
  const double B = d.Q + d.A * d.A / d.r;  // sum w y^2
  LognormalPoint p;
  p.l = d.r * std::log(gamma) -
        0.5 * (gamma * gamma * B - 2.0 * alpha * gamma * d.A + alpha * alpha * d.r) -
        d.r * kHalfLog2Pi - (d.A + d.r * d.center);
  p.g << gamma * d.A - alpha * d.r, d.r / gamma - (gamma * B - alpha * d.A);
  p.H << -d.r, d.A, d.A, -d.r / (gamma * gamma) - B;
  for (std::size_t i = 0; i < d.yc.size(); ++i) {
    const double y = d.yc[i], w = d.wc[i];
    const double z = gamma * y - alpha;
    const NormalTail t = normal_tail(z);
    const double dh = t.hazard * (t.hazard - z);  // h'(z), in (0, 1)
    p.l += w * t.log_survival;
    p.g(0) += w * t.hazard;
    p.g(1) -= w * t.hazard * y;
    p.H(0, 0) -= w * dh;
    p.H(0, 1) += w * dh * y;
    p.H(1, 1) -= w * dh * y * y;
  }
  p.H(1, 0) = p.H(0, 1);
  return p;
}

}  // namespace

bool lognormal_mle(const LogLives& d, FitCore& out, std::string& reason) {
  // Uncensored closed form (the n-divisor variance); the start of Newton otherwise.
  double alpha = (d.A / d.r) / std::sqrt(d.Q / d.r);
  double gamma = 1.0 / std::sqrt(d.Q / d.r);
  LognormalPoint p = lognormal_point(d, alpha, gamma);
  int it = 0;
  for (; !d.yc.empty(); ++it) {
    if (it > 200) return reason = "lognormal Newton iteration did not converge", false;
    const Eigen::Vector2d step = -p.H.ldlt().solve(p.g);
    double t = 1.0;
    LognormalPoint next;
    for (int h = 0;; ++h, t *= 0.5) {  // step halving keeps gamma > 0 and l increasing
      if (h > 60) return reason = "lognormal line search failed", false;
      if (gamma + t * step(1) <= 0.0) continue;
      next = lognormal_point(d, alpha + t * step(0), gamma + t * step(1));
      if (next.l >= p.l - 1e-12 * std::abs(p.l)) break;
    }
    alpha += t * step(0);
    gamma += t * step(1);
    p = next;
    if (std::abs(t * step(0)) <= 1e-14 * (1.0 + std::abs(alpha)) &&
        std::abs(t * step(1)) <= 1e-14 * gamma) {
      break;
    }
  }
  out.b = 1.0 / gamma;
  out.u = alpha / gamma;
  out.log_likelihood = p.l;
  out.iterations = it;
  set_covariance(p.H, out.u, out.b, out);
  if (!finite_covariance(out)) return reason = "lognormal information matrix is singular", false;
  return true;
}

namespace {

// ---- Log-likelihood evaluators for the profile searches -------------------------------------

class WeibullLikelihood final : public ConditionalLikelihood {
 public:
  WeibullLikelihood(const LogLives& d, const FitCore& mle) : d_(d), beta_hat_(1.0 / mle.b) {
    // Taylor moments of S around beta_hat on +-9 Fisher standard errors of ln beta (the
    // profile searches stay within +-8: their window's edges are inside the series' reach).
    const double se = std::sqrt(mle.var_s);
    reach_ = beta_hat_ * (std::exp(9.0 * se) - 1.0);
    const double x = reach_ * d.half_range;  // |d y| <= x on the window
    if (x > 4.0) return;                     // too wide: exact passes
    int K = 1;
    for (double bound = x * x * std::exp(2.0 * x) / 2.0; bound > 1e-17 && K < 80; ++K) {
      bound *= x / (K + 2);
    }
    coeffs_.assign(static_cast<std::size_t>(K) + 1, 0.0);
    const double Y = d.half_range;
    const auto add = [&](const std::vector<double>& y, const std::vector<double>& w) {
      for (std::size_t i = 0; i < y.size(); ++i) {
        double term = w[i] * std::exp(beta_hat_ * (y[i] - Y));
        for (double& c : coeffs_) {
          c += term;
          term *= y[i];
        }
      }
    };
    add(d.yf, d.wf);
    add(d.yc, d.wc);
    double factorial = 1.0;
    for (std::size_t k = 1; k < coeffs_.size(); ++k)
      coeffs_[k] /= (factorial *= static_cast<double>(k));
  }

  double log_s(double beta) const {
    const double delta = beta - beta_hat_;
    if (!coeffs_.empty() && std::abs(delta) <= reach_) {
      double p = 0.0;  // Horner
      for (auto it = coeffs_.rbegin(); it != coeffs_.rend(); ++it) p = p * delta + *it;
      if (p > 0.0) return beta_hat_ * d_.half_range + std::log(p);
    }
    return weibull_sums(d_, beta).log_s;
  }

  double value(double u, double b) const override {
    const double beta = 1.0 / b;
    const double l = d_.r * std::log(beta) - d_.r * beta * u + (beta - 1.0) * d_.A -
                     std::exp(log_s(beta) - beta * u) - d_.r * d_.center;
    return floor_log_likelihood(l);
  }

  double max_over_location(double b) const override {
    const double beta = 1.0 / b;
    const double u = (log_s(beta) - std::log(d_.r)) / beta;  // eta^beta = S / r
    return value(u, b);
  }

 private:
  const LogLives& d_;
  double beta_hat_;
  double reach_ = 0.0;
  std::vector<double> coeffs_;  // M_k / k!
};

class LognormalLikelihood final : public ConditionalLikelihood {
 public:
  LognormalLikelihood(const LogLives& d, const FitCore& mle)
      : d_(d), u_hat_(mle.u), u_reach_(15.0 * std::sqrt(mle.var_u)) {}

  double value(double u, double b) const override {
    const double mean = d_.A / d_.r;
    double l = -d_.r * std::log(b) - d_.r * kHalfLog2Pi - (d_.A + d_.r * d_.center) -
               (d_.Q + d_.r * (mean - u) * (mean - u)) / (2.0 * b * b);
    for (std::size_t i = 0; i < d_.yc.size(); ++i) {
      l += d_.wc[i] * normal_tail((d_.yc[i] - u) / b).log_survival;
    }
    return floor_log_likelihood(l);
  }

  double max_over_location(double b) const override {
    if (d_.yc.empty()) return value(d_.A / d_.r, b);  // mu = mean ln t for any sigma
    std::uintmax_t iters = 200;
    const auto r = bm::tools::brent_find_minima([&](double u) { return -value(u, b); },
                                                u_hat_ - u_reach_, u_hat_ + u_reach_, 40, iters);
    return -r.second;
  }

 private:
  const LogLives& d_;
  double u_hat_;
  double u_reach_;
};

}  // namespace

std::unique_ptr<ConditionalLikelihood> make_likelihood(LifeFamily f, const LogLives& d,
                                                       const FitCore& mle) {
  if (f == LifeFamily::weibull) return std::make_unique<WeibullLikelihood>(d, mle);
  return std::make_unique<LognormalLikelihood>(d, mle);
}

}  // namespace detail

double log_likelihood(LifeFamily f, const RightCensoredLives& positive, double location,
                      double scale) {
  const detail::LogLives d = detail::log_lives(positive);
  detail::FitCore at;  // the evaluators only need the MLE for their search windows
  at.u = location - d.center;
  at.b = scale;
  at.var_u = at.var_s = 1e300;  // no Taylor window: exact sums
  return detail::make_likelihood(f, d, at)->value(location - d.center, scale);
}

namespace {

// Fisher bounds of the parameters: exp(ln +- z se) for the positive ones, mu +- z se.
void fisher_parameters(LifeFamily f, const detail::FitCore& c, double center, double z,
                       DistributionFit& fit) {
  const double u = c.u + center;
  const double su = std::sqrt(c.var_u), ss = std::sqrt(c.var_s);
  if (f == LifeFamily::weibull) {
    const double beta = 1.0 / c.b, eta = std::exp(u);
    fit.first = {beta, beta * std::exp(-z * ss), beta * std::exp(z * ss), {}, {}};
    fit.second = {eta, eta * std::exp(-z * su), eta * std::exp(z * su), {}, {}};
  } else {
    fit.first = {u, u - z * su, u + z * su, {}, {}};
    fit.second = {c.b, c.b * std::exp(-z * ss), c.b * std::exp(z * ss), {}, {}};
  }
}

// ln G^-1(q) and G's Fisher standard error of it: d ln x / d(u, s) = (1, w b).
struct LogQuantile {
  double value;
  double se;
};
LogQuantile log_quantile(LifeFamily f, const detail::FitCore& c, double center, double q) {
  const double w = detail::standard_quantile(f, q);
  const double g = w * c.b;
  const double var = c.var_u + 2.0 * g * c.cov_us + g * g * c.var_s;
  return {c.u + center + g, std::sqrt(std::max(var, 0.0))};
}

}  // namespace

const char* to_string(FisherRule r) {
  switch (r) {
    case FisherRule::g_fisher:
      return "g_fisher";
    case FisherRule::combined:
      return "combined";
    case FisherRule::g_at_p0_limit:
      return "g_at_p0_limit";
    case FisherRule::zero:
      return "zero";
  }
  return "unknown";
}

namespace detail {

BLifeEstimate fisher_b_life(LifeFamily f, const FitCore& c, double center,
                            const ZeroLifeFraction& zero, double p, double z) {
  BLifeEstimate e;
  e.p = p;
  if (zero.count == 0) {
    const LogQuantile x = log_quantile(f, c, center, p);
    e.value = std::exp(x.value);
    e.fisher_lower = std::exp(x.value - z * x.se);
    e.fisher_upper = std::exp(x.value + z * x.se);
    return e;
  }
  const ProportionInterval& p0 = zero.interval;
  const auto q_of = [&](double p0v) { return (p - p0v) / (1.0 - p0v); };
  const double q = q_of(p0.estimate), q_upper = q_of(p0.lower), q_lower = q_of(p0.upper);
  // p0's share of each bound: its Clopper-Pearson limit carried through q (squared, beside
  // G's (z se)^2).
  const auto p0_term = [](double d) { return d * d; };
  if (q_upper <= 0.0) {
    e.fisher_upper_rule = FisherRule::zero;
  } else {
    const LogQuantile at = log_quantile(f, c, center, q_upper);
    if (q <= 0.0) {
      e.fisher_upper = std::exp(at.value);
      e.fisher_upper_rule = FisherRule::g_at_p0_limit;
    } else {
      const double lnx = log_quantile(f, c, center, q).value;
      const double d = at.value - lnx;
      e.fisher_upper = std::exp(lnx + std::sqrt(z * z * at.se * at.se + p0_term(d)));
      e.fisher_upper_rule = FisherRule::combined;
    }
  }
  if (q > 0.0) e.value = std::exp(log_quantile(f, c, center, q).value);
  if (q_lower <= 0.0) {
    e.fisher_lower_rule = FisherRule::zero;
  } else {
    const LogQuantile at = log_quantile(f, c, center, q_lower);
    const double lnx = log_quantile(f, c, center, q).value;
    const double d = lnx - at.value;
    e.fisher_lower = std::exp(lnx - std::sqrt(z * z * at.se * at.se + p0_term(d)));
    e.fisher_lower_rule = FisherRule::combined;
  }
  return e;
}

}  // namespace detail

DistributionFit fit_distribution(LifeFamily f, const RightCensoredLives& positive,
                                 const ZeroLifeFraction& zero, const FitSettings& settings) {
  DistributionFit fit;
  fit.family = f;
  const std::size_t distinct = positive.failures.size();
  if (distinct < 2) {
    fit.reason = distinct == 0 ? "no failure with a positive life (all censored or zero)"
                               : "only 1 distinct positive failure life";
    return fit;
  }
  const detail::LogLives d = detail::log_lives(positive);
  detail::FitCore core;
  const bool ok = f == LifeFamily::weibull ? detail::weibull_mle(d, core, fit.reason)
                                           : detail::lognormal_mle(d, core, fit.reason);
  if (!ok) return fit;
  fit.fitted = true;
  fit.location = core.u + d.center;
  fit.scale = core.b;
  fit.var_location = core.var_u;
  fit.var_log_scale = core.var_s;
  fit.cov_location_log_scale = core.cov_us;
  fit.log_likelihood = core.log_likelihood;
  fit.aic = 2.0 * 2.0 - 2.0 * core.log_likelihood;
  fit.iterations = core.iterations;
  const double z = normal_critical_value(settings.confidence);
  fisher_parameters(f, core, d.center, z, fit);
  for (double p : settings.b_levels)
    fit.b_lives.push_back(detail::fisher_b_life(f, core, d.center, zero, p, z));
  std::unique_ptr<detail::ConditionalLikelihood> lik;
  if (settings.likelihood_ratio) {
    lik = detail::make_likelihood(f, d, core);
    detail::likelihood_ratio_bounds(*lik, d, core, zero, settings.confidence, fit);
  }
  if (settings.one_sided) {
    // The one-sided bound at c is the lower end of the two-sided 2c - 1 interval.
    const double level = two_sided_equivalent(*settings.one_sided);
    ZeroLifeFraction zero_side = zero;
    if (zero.count > 0) zero_side.interval = clopper_pearson(zero.samples, zero.count, level);
    DistributionFit side = fit;
    side.b_lives.clear();
    const double z_side = normal_critical_value(level);
    for (double p : settings.b_levels)
      side.b_lives.push_back(detail::fisher_b_life(f, core, d.center, zero_side, p, z_side));
    if (lik) detail::likelihood_ratio_bounds(*lik, d, core, zero_side, level, side);
    for (std::size_t i = 0; i < fit.b_lives.size(); ++i) {
      BLifeEstimate& e = fit.b_lives[i];
      e.one_sided_level = settings.one_sided;
      e.one_sided_fisher_lower = side.b_lives[i].fisher_lower;
      e.one_sided_fisher_rule = side.b_lives[i].fisher_lower_rule;
      e.one_sided_lr_lower = side.b_lives[i].lr_lower;
    }
  }
  detail::goodness_of_fit(positive, d.n(), fit);
  return fit;
}

LifeFitReport fit_lives(RightCensoredLives lives, const FitSettings& settings) {
  LifeFitReport report;
  const double n = lives.total();
  // Times are ascending and distinct: a zero time can only be the first group. Removed in
  // place, so `lives` becomes the positive lives without a copy (a run has millions).
  const auto zero_group = [](std::vector<TimeCount>& v) {
    const double count = !v.empty() && v.front().time == 0.0 ? v.front().count : 0.0;
    if (count > 0.0) v.erase(v.begin());
    return count;
  };
  const double zero = zero_group(lives.failures);
  zero_group(lives.censored);
  const RightCensoredLives& positive = lives;
  report.zero_life.count = static_cast<std::uint64_t>(std::llround(zero));
  report.zero_life.samples = static_cast<std::uint64_t>(std::llround(n));
  report.zero_life.interval =
      report.zero_life.samples > 0
          ? clopper_pearson(report.zero_life.samples, report.zero_life.count, settings.confidence)
          : ProportionInterval{0.0, 0.0, 1.0};
  report.fitted_on = fmt::format(
      "{:.0f} failures with life > 0 and {:.0f} censored samples (G, maximum likelihood); {} "
      "zero-life failures as an at-installation fraction p0",
      positive.failure_count(), positive.censored_count(), report.zero_life.count);
  report.weibull = fit_distribution(LifeFamily::weibull, positive, report.zero_life, settings);
  report.lognormal = fit_distribution(LifeFamily::lognormal, positive, report.zero_life, settings);
  if (report.weibull.fitted && report.lognormal.fitted) {
    report.preferred =
        report.weibull.aic <= report.lognormal.aic ? LifeFamily::weibull : LifeFamily::lognormal;
  } else if (report.weibull.fitted) {
    report.preferred = LifeFamily::weibull;
  } else if (report.lognormal.fitted) {
    report.preferred = LifeFamily::lognormal;
  }
  return report;
}

LifeHistogram life_histogram(std::span<const TimeCount> positive_failures, int max_bins) {
  LifeHistogram h;
  if (positive_failures.empty()) return h;
  double n = 0.0;
  for (const auto& g : positive_failures) n += g.count;
  // Order statistic at cumulative rank ceil(n q) (the inverse empirical CDF).
  const auto at_rank = [&](double q) {
    const double k = std::max(1.0, std::ceil(n * q));
    double cum = 0.0;
    for (const auto& g : positive_failures) {
      if ((cum += g.count) >= k) return g.time;
    }
    return positive_failures.back().time;
  };
  const double lo = positive_failures.front().time, hi = positive_failures.back().time;
  const double iqr = at_rank(0.75) - at_rank(0.25);
  const double width = 2.0 * iqr * std::cbrt(1.0 / n);  // Freedman-Diaconis
  double bins = width > 0.0 ? std::ceil((hi - lo) / width) : std::ceil(std::sqrt(n));
  bins = std::clamp(bins, 1.0, static_cast<double>(max_bins));
  const auto k = static_cast<std::size_t>(bins);
  const double left = hi > lo ? lo : lo - 0.5, right = hi > lo ? hi : lo + 0.5;
  for (std::size_t i = 0; i <= k; ++i) {
    h.edges.push_back(i == k ? right : left + (right - left) * static_cast<double>(i) / bins);
  }
  h.counts.assign(k, 0);
  for (const auto& g : positive_failures) {
    const double pos = (g.time - left) / (right - left) * bins;
    const auto b = std::min(k - 1, static_cast<std::size_t>(std::max(0.0, pos)));
    h.counts[b] += static_cast<std::uint64_t>(std::llround(g.count));
  }
  return h;
}

}  // namespace servolife
