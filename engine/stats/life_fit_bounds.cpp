// Likelihood-ratio (profile likelihood) bounds of the life fits and their goodness of fit
// (Kolmogorov-Smirnov, Anderson-Darling); methods in life_fit.hpp.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include "engine/stats/life_fit_detail.hpp"

namespace servolife::detail {

namespace {

namespace bm = boost::math;

constexpr int kBrentBits = 40;
constexpr std::uintmax_t kMaxIterations = 200;

// Maximum of a function on [lo, hi] (Boost Brent; unimodal along every line used here).
double maximize(const std::function<double(double)>& f, double lo, double hi) {
  std::uintmax_t iters = kMaxIterations;
  const auto r =
      bm::tools::brent_find_minima([&](double x) { return -f(x); }, lo, hi, kBrentBits, iters);
  return -r.second;
}

// Converged when the bracket on ln x (or ln b, u) is below 1e-10 absolute plus relative: x to
// 1e-10 relative, also where the centered log is near 0.
struct LogTolerance {
  bool operator()(double a, double b) const {
    return std::abs(a - b) <= 1e-10 * (1.0 + std::min(std::abs(a), std::abs(b)));
  }
};

// Where f crosses `level` going from x0 (f(x0) >= level) in direction dir (+1 / -1): the
// step doubles until f < level, then TOMS 748. nullopt if no crossing within 60 doublings.
std::optional<double> crossing(const std::function<double(double)>& f, double level, double x0,
                               double dir, double step) {
  double inside = x0;
  double outside = x0;
  double f_out = 0.0;
  bool found = false;
  for (int i = 0; i < 60; ++i, step *= 2.0) {
    outside = x0 + dir * step;
    f_out = f(outside) - level;
    if (f_out < 0.0) {
      found = true;
      break;
    }
    inside = outside;
  }
  if (!found) return std::nullopt;
  const double f_in = f(inside) - level;
  if (!(f_in >= 0.0)) return std::nullopt;
  std::uintmax_t iters = kMaxIterations;
  const auto g = [&](double x) { return f(x) - level; };
  const auto r =
      dir > 0 ? bm::tools::toms748_solve(g, inside, outside, f_in, f_out, LogTolerance{}, iters)
              : bm::tools::toms748_solve(g, outside, inside, f_out, f_in, LogTolerance{}, iters);
  return 0.5 * (r.first + r.second);
}

// The profile searches of one fit: l(u, b) of G plus, for a mixture, the binomial l(p0).
class Profiles {
 public:
  Profiles(const ConditionalLikelihood& lik, LifeFamily f, const FitCore& mle,
           const ZeroLifeFraction& zero, double confidence)
      : lik_(lik),
        family_(f),
        mle_(mle),
        k_(static_cast<double>(zero.count)),
        n_(static_cast<double>(zero.samples)) {
    half_chi2_ = 0.5 * bm::quantile(bm::chi_squared_distribution<double>(1.0), confidence);
    const double reach = 8.0 * std::sqrt(mle.var_s);
    gamma_lo_ = std::exp(-reach) / mle.b;
    gamma_hi_ = std::exp(reach) / mle.b;
    if (k_ > 0.0) {
      p0_hat_ = k_ / n_;
      // {p0 : 2 (l_b(p0_hat) - l_b(p0)) <= chi2}: no point of the region lies outside.
      const auto lb = [&](double p0) { return binomial(p0) - binomial(p0_hat_) + half_chi2_; };
      p0_lo_ = region_end(lb, p0_hat_, 0.0);
      p0_hi_ = region_end(lb, p0_hat_, 1.0);
    }
    l_max_ = mle.log_likelihood + (k_ > 0.0 ? binomial(p0_hat_) : 0.0);
  }

  double threshold() const { return l_max_ - half_chi2_; }  // mixture B-lives
  double conditional_threshold() const { return mle_.log_likelihood - half_chi2_; }
  bool mixture() const { return k_ > 0.0; }
  double p0_hat() const { return p0_hat_; }
  double p0_lower() const { return p0_lo_; }
  double p0_upper() const { return p0_hi_; }

  // max over b of l(ln x - w b, b), searched in gamma = 1 / b (concave: u / b is linear).
  double quantile(double lnx, double w) const {
    return maximize([&](double g) { return lik_.value(lnx - w / g, 1.0 / g); }, gamma_lo_,
                    gamma_hi_);
  }

  // Profile of ln B_p (centered) of the mixture, p0 profiled over its admissible range.
  double b_life(double lnx, double p) const {
    if (!mixture()) return quantile(lnx, standard_quantile(family_, p));
    const double top = std::min(p0_hi_, p * (1.0 - 1e-9));
    const auto at = [&](double p0) {
      return binomial(p0) + quantile(lnx, standard_quantile(family_, (p - p0) / (1.0 - p0)));
    };
    if (!(top > p0_lo_)) return at(p0_lo_);
    return maximize(at, p0_lo_, top);
  }

  double log_scale(double s) const { return lik_.max_over_location(std::exp(s)); }

 private:
  double binomial(double p0) const {
    double l = 0.0;
    if (k_ > 0.0) l += k_ * std::log(p0);
    if (n_ > k_) l += (n_ - k_) * std::log1p(-p0);
    return floor_log_likelihood(l);
  }
  // Where f (>= 0 at `inside`) falls below 0 between inside and outside; outside itself if
  // it does not.
  static double region_end(const std::function<double(double)>& f, double inside, double outside) {
    const double fi = f(inside), fo = f(outside);
    if (fo >= 0.0 || inside == outside) return outside;
    const double a = std::min(inside, outside), b = std::max(inside, outside);
    std::uintmax_t iters = kMaxIterations;
    const auto r = bm::tools::toms748_solve(f, a, b, a == inside ? fi : fo, a == inside ? fo : fi,
                                            bm::tools::eps_tolerance<double>(45), iters);
    return 0.5 * (r.first + r.second);
  }

  const ConditionalLikelihood& lik_;
  LifeFamily family_;
  FitCore mle_;
  double k_, n_;
  double half_chi2_ = 0.0;
  double gamma_lo_ = 0.0, gamma_hi_ = 0.0;
  double p0_hat_ = 0.0, p0_lo_ = 0.0, p0_hi_ = 0.0;
  double l_max_ = 0.0;
};

std::optional<double> exp_or_null(const std::optional<double>& x) {
  if (!x) return std::nullopt;
  return std::exp(*x);
}

void parameter_bounds(const Profiles& P, LifeFamily f, const FitCore& mle, double center,
                      DistributionFit& fit) {
  // G's parameters: p0 factorizes out of the likelihood, so the region is that of G alone.
  const double level = P.conditional_threshold();
  const double su = std::sqrt(mle.var_u), ss = std::sqrt(mle.var_s);
  // The location u is the quantile with w = 0 (eta is the 63.2 % Weibull quantile, mu the
  // lognormal median), b profiled out; the log-scale s with u profiled out.
  const auto loc = [&](double u) { return P.quantile(u, 0.0); };
  const auto u_lo = crossing(loc, level, mle.u, -1.0, su);
  const auto u_hi = crossing(loc, level, mle.u, +1.0, su);
  const auto scale = [&](double s) { return P.log_scale(s); };
  const auto s_lo = crossing(scale, level, std::log(mle.b), -1.0, ss);
  const auto s_hi = crossing(scale, level, std::log(mle.b), +1.0, ss);
  const auto shift = [&](const std::optional<double>& u) -> std::optional<double> {
    if (!u) return std::nullopt;
    return *u + center;
  };
  if (f == LifeFamily::weibull) {
    // beta = 1 / b: the bounds swap.
    const auto inv = [](const std::optional<double>& s) -> std::optional<double> {
      if (!s) return std::nullopt;
      return std::exp(-*s);
    };
    fit.first.lr_lower = inv(s_hi);
    fit.first.lr_upper = inv(s_lo);
    fit.second.lr_lower = exp_or_null(shift(u_lo));
    fit.second.lr_upper = exp_or_null(shift(u_hi));
  } else {
    fit.first.lr_lower = shift(u_lo);
    fit.first.lr_upper = shift(u_hi);
    fit.second.lr_lower = exp_or_null(s_lo);
    fit.second.lr_upper = exp_or_null(s_hi);
  }
}

void b_life_bounds(const Profiles& P, LifeFamily f, const FitCore& mle, double center,
                   BLifeEstimate& e) {
  const double level = P.threshold();
  const auto prof = [&](double lnx) { return P.b_life(lnx, e.p); };
  const double step = std::max(mle.b * 0.25, 1e-6);
  if (!P.mixture() || e.p > P.p0_hat()) {
    const double lnx = std::log(e.value) - center;
    e.lr_upper = exp_or_null(crossing(prof, level, lnx, +1.0, step));
    if (P.mixture() && e.p <= P.p0_upper()) {
      e.lr_lower = 0.0;  // the region holds p0 >= p: B_p = 0
    } else {
      const auto lo = crossing(prof, level, lnx, -1.0, step);
      if (lo) e.lr_lower = std::exp(*lo + center);
    }
    if (e.lr_upper) e.lr_upper = *e.lr_upper * std::exp(center);
    return;
  }
  // B_p = 0 at the MLE (p <= p0_hat): lower bound 0; the upper bound is the largest x whose
  // profile reaches the threshold, searched upwards from a small x inside the region.
  e.lr_lower = 0.0;
  if (e.p <= P.p0_lower()) {
    e.lr_upper = 0.0;
    return;
  }
  double lnx = mle.u + standard_quantile(f, 1e-6 * e.p) * mle.b;
  for (int i = 0; i < 40 && prof(lnx) < level; ++i) lnx -= 2.0 * mle.b;
  if (prof(lnx) < level) return;  // not found: null
  const auto hi = crossing(prof, level, lnx, +1.0, step);
  if (hi) e.lr_upper = std::exp(*hi + center);
}

}  // namespace

void likelihood_ratio_bounds(const ConditionalLikelihood& lik, const LogLives& d,
                             const FitCore& mle, const ZeroLifeFraction& zero, double confidence,
                             DistributionFit& fit) {
  const Profiles P(lik, fit.family, mle, zero, confidence);
  parameter_bounds(P, fit.family, mle, d.center, fit);
  for (auto& e : fit.b_lives) b_life_bounds(P, fit.family, mle, d.center, e);
}

namespace {

// Boost's default evaluates double special functions in long double; double is accurate
// to a few ulp and several times faster on millions of lives.
using NoPromotion = bm::policies::policy<bm::policies::promote_double<false>>;

// G(t), ln G(t) and ln(1 - G(t)) with the tails computed directly (no 1 - (1 - x) loss).
struct CdfPoint {
  double z;
  double log_z;
  double log_1mz;
};

CdfPoint cdf_point(LifeFamily f, double u, double b, double t) {
  constexpr double kTiny = std::numeric_limits<double>::min();
  if (f == LifeFamily::weibull) {
    const double h = std::exp((std::log(t) - u) / b);  // (t / eta)^beta
    const double z = -std::expm1(-h);
    return {z, std::log(std::max(z, kTiny)), -h};
  }
  const bm::lognormal_distribution<double, NoPromotion> G(u, b);
  const double z = bm::cdf(G, t);
  const double s = bm::cdf(bm::complement(G, t));
  return {z, std::log(std::max(z, kTiny)), std::log(std::max(s, kTiny))};
}

// int_a^b (c - z)^2 / (z (1 - z)) dz = c^2 ln(b / a) + (1 - c)^2 ln((1 - a) / (1 - b)) - (b - a)
// (partial fractions); the c = 0 and c = 1 terms vanish even where their logarithm diverges.
double anderson_darling_segment(double c, const CdfPoint& a, const CdfPoint& b) {
  double s = -(b.z - a.z);
  if (c > 0.0) s += c * c * (b.log_z - a.log_z);
  if (c < 1.0) s += (1.0 - c) * (1.0 - c) * (a.log_1mz - b.log_1mz);
  return s;
}

}  // namespace

void goodness_of_fit(const RightCensoredLives& positive, double n, DistributionFit& fit) {
  const double u = fit.location, b = fit.scale;
  double D = 0.0;
  double A2 = 0.0;
  double F_before = 0.0;  // F_n just before the current step
  CdfPoint prev{0.0, -std::numeric_limits<double>::infinity(), 0.0};
  // The Kaplan-Meier steps streamed, not stored (a run has up to millions).
  const double last_time = for_each_kaplan_meier_step(positive, [&](const KaplanMeierStep& s) {
    const CdfPoint at = cdf_point(fit.family, u, b, s.time);
    A2 += anderson_darling_segment(F_before, prev, at);
    const double F_after = 1.0 - s.reliability;
    D = std::max({D, std::abs(F_after - at.z), std::abs(F_before - at.z)});
    F_before = F_after;
    prev = at;
  });
  // The last segment, to the largest observed time tau (a censoring time), or to z = 1 when
  // every unit failed (F_n = 1 is then known beyond the last failure).
  const bool complete = !positive.failures.empty() && F_before == 1.0;
  const CdfPoint end = complete ? CdfPoint{1.0, 0.0, -std::numeric_limits<double>::infinity()}
                                : cdf_point(fit.family, u, b, last_time);
  if (end.z > prev.z) A2 += anderson_darling_segment(F_before, prev, end);
  D = std::max(D, std::abs(F_before - end.z));
  fit.anderson_darling = std::max(0.0, n * A2);
  fit.ks_statistic = D;
  // Dvoretzky-Kiefer-Wolfowitz with Massart's constant: P(D >= d) <= 2 exp(-2 n d^2).
  fit.ks_p_value = std::min(1.0, 2.0 * std::exp(-2.0 * n * D * D));
}

}  // namespace servolife::detail
