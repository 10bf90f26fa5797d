// Weibull and lognormal maximum likelihood with right censoring (engine/stats/life_fit): published
// MLEs, the score equations, closed forms, recovery of simulated parameters, Fisher vs
// likelihood-ratio bounds, the zero-life mixture and the "not fitted" cases.
#include <cmath>
#include <vector>

#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <catch2/catch.hpp>

#include "distributions/goodness_of_fit.hpp"
#include "engine/mc/random_streams.hpp"
#include "engine/stats/life_fit.hpp"
#include "engine/stats/life_fit_detail.hpp"

using namespace servolife;

namespace {

// Lieblein & Zelen (1956): millions of revolutions to failure of 23 deep-groove ball bearings
// (as tabulated in Lawless 2003, Statistical Models and Methods for Lifetime Data, 2nd ed.).
const std::vector<double> kBallBearings{17.88, 28.92, 33.00,  41.52,  42.12,  45.60,  48.48, 51.84,
                                        51.96, 54.12, 55.56,  67.80,  68.64,  68.64,  68.88, 84.12,
                                        93.12, 98.64, 105.12, 105.84, 127.92, 128.04, 173.40};

// NIST/SEMATECH e-Handbook of Statistical Methods, section 8.4.1.3 (Weibull analysis of
// censored data): 10 failures [h] and 10 units removed unfailed at 500 h (Type I).
const std::vector<double> kNistFailures{54, 187, 216, 240, 244, 335, 361, 373, 375, 386};
const RightCensoredLives kNist = make_lives(kNistFailures, {{500.0, 10.0}});

FitSettings settings(double confidence = 0.90) {
  FitSettings s;
  s.confidence = confidence;
  return s;
}

const ZeroLifeFraction kNoZero{};

// Simulated lives: `n` draws through `quantile`, Type-I censored at H.
template <class Dist>
RightCensoredLives simulate(const Dist& dist, std::uint64_t n, double H, std::uint64_t seed) {
  std::vector<double> failures;
  double censored = 0.0;
  for (std::uint64_t i = 0; i < n; ++i) {
    SampleRng rng = make_rng(seed, i, Stream::parameters);
    const double t = boost::math::quantile(dist, uniform_open(rng));
    if (t < H) {
      failures.push_back(t);
    } else {
      censored += 1.0;
    }
  }
  return make_lives(
      failures, censored > 0 ? std::vector<TimeCount>{{H, censored}} : std::vector<TimeCount>{});
}

}  // namespace

TEST_CASE("ball bearings: the published Weibull and lognormal MLEs", "[life_fit]") {
  const RightCensoredLives lives = make_lives(kBallBearings);
  const DistributionFit w = fit_distribution(LifeFamily::weibull, lives, kNoZero, settings());
  REQUIRE(w.fitted);
  // Lawless (2003), ball-bearing example: beta = 2.102, alpha = 81.88 (also in Dekking et
  // al., A Modern Introduction to Probability and Statistics, exercise 21.8: 2.102).
  CHECK(w.first.value == Approx(2.102).margin(0.0005));
  CHECK(w.second.value == Approx(81.88).margin(0.005));
  // Independent check (bisection on the profile score, Python): l = -113.6913.
  CHECK(w.log_likelihood == Approx(-113.6913).margin(1e-4));
  const DistributionFit ln = fit_distribution(LifeFamily::lognormal, lives, kNoZero, settings());
  REQUIRE(ln.fitted);
  // Lawless (2003): mu = 4.150, sigma = 0.522 (the n-divisor MLE).
  CHECK(ln.first.value == Approx(4.150).margin(0.0005));
  CHECK(ln.second.value == Approx(0.522).margin(0.0005));
  // B10 of the Weibull, closed form eta (-ln 0.9)^(1/beta).
  const double b10 = w.second.value * std::pow(-std::log(0.9), 1.0 / w.first.value);
  CHECK(w.b_lives[1].value == Approx(b10).epsilon(1e-12));
}

TEST_CASE("NIST censored example: Weibull MLE, log-likelihood and AIC of both", "[life_fit]") {
  const LifeFitReport r = fit_lives(kNist, settings());
  REQUIRE(r.weibull.fitted);
  REQUIRE(r.lognormal.fitted);
  // NIST e-Handbook 8.4.1.3: eta = 606.5280, beta = 1.7208, l = -75.135, AIC 154.27; the
  // lognormal AIC 154.39 (so AIC prefers the Weibull, narrowly). Tolerances: the last digit.
  CHECK(r.weibull.first.value == Approx(1.7208).margin(5e-5));
  CHECK(r.weibull.second.value == Approx(606.528).margin(1e-3));
  CHECK(r.weibull.log_likelihood == Approx(-75.135).margin(5e-4));
  CHECK(r.weibull.aic == Approx(154.27).margin(5e-3));
  CHECK(r.lognormal.aic == Approx(154.39).margin(5e-3));
  REQUIRE(r.preferred);
  CHECK(*r.preferred == LifeFamily::weibull);
  CHECK(r.zero_life.count == 0);
}

TEST_CASE("the score equations vanish at the MLE", "[life_fit]") {
  // Analytic scores written here from the densities (independent of the fit's profile form).
  const auto& f = kNist.failures;
  const double tc = 500.0, nc = 10.0;
  const DistributionFit w = fit_distribution(LifeFamily::weibull, kNist, kNoZero, settings());
  REQUIRE(w.fitted);
  {
    const double beta = w.first.value, eta = w.second.value, r = 10.0;
    double d_eta = -r, d_beta = r / beta;
    const auto add_all = [&](double t, double count) {
      const double x = std::pow(t / eta, beta);
      d_eta += count * x;
      d_beta -= count * x * std::log(t / eta);
    };
    for (const auto& g : f) {
      d_beta += g.count * std::log(g.time / eta);
      add_all(g.time, g.count);
    }
    add_all(tc, nc);
    d_eta *= beta / eta;  // dl/deta = (beta / eta) (-r + sum (t/eta)^beta)
    CHECK(std::abs(d_eta * eta / r) < 1e-8);
    CHECK(std::abs(d_beta * beta / r) < 1e-8);
  }
  const DistributionFit ln = fit_distribution(LifeFamily::lognormal, kNist, kNoZero, settings());
  REQUIRE(ln.fitted);
  {
    const double mu = ln.first.value, sigma = ln.second.value;
    const boost::math::normal_distribution<double> N;
    double d_mu = 0.0, d_sigma = 0.0;
    for (const auto& g : f) {
      const double z = (std::log(g.time) - mu) / sigma;
      d_mu += g.count * z / sigma;
      d_sigma += g.count * (z * z - 1.0) / sigma;
    }
    const double z = (std::log(tc) - mu) / sigma;
    const double h = boost::math::pdf(N, z) / boost::math::cdf(boost::math::complement(N, z));
    d_mu += nc * h / sigma;
    d_sigma += nc * h * z / sigma;
    CHECK(std::abs(d_mu * sigma / 10.0) < 1e-8);
    CHECK(std::abs(d_sigma * sigma / 10.0) < 1e-8);
  }
}

TEST_CASE("censored exponential: at shape 1 the scale is sum t / r", "[life_fit]") {
  // At beta = 1 the Weibull is the exponential: l(eta) = -r ln eta - T / eta, T = sum of all
  // times (failures and censored), maximized at eta = T / r (lambda = r / T), where
  // l = -r ln(T / r) - r.
  double T = 500.0 * 10.0;
  for (double t : kNistFailures) T += t;
  const double r = 10.0, eta = T / r;
  const double l = log_likelihood(LifeFamily::weibull, kNist, std::log(eta), 1.0);
  CHECK(l == Approx(-r * std::log(eta) - r).epsilon(1e-12));
  for (double f : {0.999, 1.001}) {
    CHECK(log_likelihood(LifeFamily::weibull, kNist, std::log(eta * f), 1.0) < l);
  }
}

TEST_CASE("Type-I censored simulated samples recover their parameters", "[life_fit]") {
  // 20,000 lives; tolerance 4 Fisher standard errors (a failure probability ~6e-5 per check).
  const boost::math::weibull_distribution<double> W(1.5, 1000.0);
  const RightCensoredLives wl = simulate(W, 20000, 1200.0, 11);  // ~27 % censored
  const DistributionFit w = fit_distribution(LifeFamily::weibull, wl, kNoZero, settings());
  REQUIRE(w.fitted);
  CHECK(std::abs(std::log(w.first.value / 1.5)) < 4.0 * std::sqrt(w.var_log_scale));
  CHECK(std::abs(std::log(w.second.value / 1000.0)) < 4.0 * std::sqrt(w.var_location));
  const boost::math::lognormal_distribution<double> L(7.0, 0.8);
  const RightCensoredLives ll = simulate(L, 20000, 1500.0, 12);  // ~20 % censored
  const DistributionFit ln = fit_distribution(LifeFamily::lognormal, ll, kNoZero, settings());
  REQUIRE(ln.fitted);
  CHECK(std::abs(ln.first.value - 7.0) < 4.0 * std::sqrt(ln.var_location));
  CHECK(std::abs(std::log(ln.second.value / 0.8)) < 4.0 * std::sqrt(ln.var_log_scale));
  // The right family wins by AIC on each.
  CHECK(fit_distribution(LifeFamily::lognormal, wl, kNoZero, settings()).aic > w.aic);
  CHECK(fit_distribution(LifeFamily::weibull, ll, kNoZero, settings()).aic > ln.aic);
}

TEST_CASE("Fisher and likelihood-ratio bounds agree on a large sample", "[life_fit]") {
  // Both are first-order equivalent: on 20,000 lives their bounds differ by O(1/n) of the
  // estimate; 0.5 % relative is far below the intervals' half-widths of ~2 %.
  const boost::math::weibull_distribution<double> W(1.5, 1000.0);
  const RightCensoredLives lives = simulate(W, 20000, 1200.0, 21);
  const DistributionFit w = fit_distribution(LifeFamily::weibull, lives, kNoZero, settings());
  REQUIRE(w.fitted);
  // The LR searches evaluate sum t^beta through a Taylor series around beta_hat; at the shape
  // bounds the exactly evaluated profile (closed-form scale) is on the chi2_1(0.90)/2 =
  // 1.352772 contour.
  for (const auto& beta : {w.first.lr_lower, w.first.lr_upper}) {
    REQUIRE(beta.has_value());
    double s = 0.0;
    for (const auto* groups : {&lives.failures, &lives.censored}) {
      for (const auto& g : *groups) s += g.count * std::pow(g.time, *beta);
    }
    const double eta = std::pow(s / lives.failure_count(), 1.0 / *beta);
    const double l = log_likelihood(LifeFamily::weibull, lives, std::log(eta), 1.0 / *beta);
    CHECK(l == Approx(w.log_likelihood - 1.352771727047702).margin(1e-5));
  }
  const auto close = [](double fisher, const std::optional<double>& lr) {
    REQUIRE(lr.has_value());
    CHECK(*lr == Approx(fisher).epsilon(0.005));
  };
  for (const auto* e : {&w.first, &w.second}) {
    close(e->fisher_lower, e->lr_lower);
    close(e->fisher_upper, e->lr_upper);
    CHECK(e->fisher_lower < e->value);
    CHECK(e->value < e->fisher_upper);
  }
  for (const auto& b : w.b_lives) {
    close(b.fisher_lower, b.lr_lower);
    close(b.fisher_upper, b.lr_upper);
  }
  const boost::math::lognormal_distribution<double> L(7.0, 0.8);
  const DistributionFit ln =
      fit_distribution(LifeFamily::lognormal, simulate(L, 20000, 1500.0, 22), kNoZero, settings());
  REQUIRE(ln.fitted);
  for (const auto& b : ln.b_lives) {
    close(b.fisher_lower, b.lr_lower);
    close(b.fisher_upper, b.lr_upper);
  }
}

TEST_CASE("likelihood-ratio bounds sit on the chi-square contour", "[life_fit]") {
  // At the LR bounds of the Weibull shape, the profile log-likelihood (scale at its
  // closed-form optimum) is l_max - chi2_1(0.90)/2 = l_max - 1.35277 (chi-square quantile).
  const RightCensoredLives lives = make_lives(kBallBearings);
  const DistributionFit w = fit_distribution(LifeFamily::weibull, lives, kNoZero, settings());
  REQUIRE(w.first.lr_lower);
  REQUIRE(w.first.lr_upper);
  for (double beta : {*w.first.lr_lower, *w.first.lr_upper}) {
    double s = 0.0;
    for (double t : kBallBearings) s += std::pow(t, beta);
    const double eta = std::pow(s / 23.0, 1.0 / beta);
    const double l = log_likelihood(LifeFamily::weibull, lives, std::log(eta), 1.0 / beta);
    CHECK(l == Approx(w.log_likelihood - 1.352771727047702).margin(1e-6));
  }
  // LR intervals of a small sample are asymmetric and wider on the far side.
  CHECK(*w.first.lr_upper - w.first.value > w.first.value - *w.first.lr_lower);
}

TEST_CASE("Fisher coverage of the Weibull shape on small samples", "[life_fit]") {
  // 400 samples of 40 exponential lives (beta = 1): the 90 % Fisher interval of beta must
  // cover 1 in 0.90 +- 3 binomial sd (0.045) of the cases; the MLE's small-sample bias
  // (beta_hat ~ 3 % high at n = 40) costs a little coverage, so the band is one-sided wide.
  const boost::math::weibull_distribution<double> E(1.0, 100.0);
  FitSettings s = settings();
  s.likelihood_ratio = false;
  int covered = 0;
  for (std::uint64_t rep = 0; rep < 400; ++rep) {
    const DistributionFit w =
        fit_distribution(LifeFamily::weibull, simulate(E, 40, 1e9, 1000 + rep), kNoZero, s);
    REQUIRE(w.fitted);
    covered += w.first.fisher_lower <= 1.0 && 1.0 <= w.first.fisher_upper;
  }
  CHECK(covered / 400.0 > 0.84);
  CHECK(covered / 400.0 < 0.95);
}

TEST_CASE("zero lives: the at-installation mixture", "[life_fit]") {
  // 10 zero lives with the NIST data: n = 30, p0 = 1/3 (90 % Clopper-Pearson [0.193, 0.495],
  // binomial LR interval about [0.20, 0.48]). B-lives: 0 for p <= p0, else G's quantile at
  // (p - p0) / (1 - p0); G's fit is unchanged by the zeros (the likelihood factorizes).
  RightCensoredLives lives = kNist;
  lives.failures.insert(lives.failures.begin(), {0.0, 10.0});
  FitSettings s = settings();
  s.b_levels = {0.10, 0.40, 0.80};
  const LifeFitReport r = fit_lives(lives, s);
  CHECK(r.zero_life.count == 10);
  CHECK(r.zero_life.samples == 30);
  CHECK(r.zero_life.interval.estimate == Approx(1.0 / 3.0).epsilon(1e-12));
  REQUIRE(r.weibull.fitted);
  CHECK(r.weibull.first.value == Approx(1.7208).margin(5e-5));
  const auto& b10 = r.weibull.b_lives[0];
  CHECK(b10.value == 0.0);
  CHECK(b10.fisher_lower == 0.0);
  CHECK(b10.lr_lower == 0.0);
  CHECK(b10.lr_upper.value_or(-1.0) == 0.0);  // p0's LR interval lies above 0.10
  CHECK(b10.fisher_upper == 0.0);             // 0.10 is below p0's Clopper-Pearson interval
  const auto quantile_at = [&](double p) {
    const double q = (p - 1.0 / 3.0) / (1.0 - 1.0 / 3.0);
    return fitted_quantile(LifeFamily::weibull, r.weibull.location, r.weibull.scale, q);
  };
  const auto& b40 = r.weibull.b_lives[1];
  CHECK(b40.value == Approx(quantile_at(0.4)).epsilon(1e-12));
  CHECK(b40.fisher_lower == 0.0);  // 0.4 is inside p0's intervals: B40 = 0 is admissible
  CHECK(b40.lr_lower == 0.0);
  REQUIRE(b40.lr_upper);
  CHECK(*b40.lr_upper > b40.value);
  CHECK(b40.fisher_upper > b40.value);
  const auto& b80 = r.weibull.b_lives[2];
  CHECK(b80.value == Approx(quantile_at(0.8)).epsilon(1e-12));
  REQUIRE(b80.lr_lower);
  REQUIRE(b80.lr_upper);
  CHECK(0.0 < *b80.lr_lower);
  CHECK(*b80.lr_lower < b80.value);
  CHECK(b80.value < *b80.lr_upper);
  CHECK(0.0 < b80.fisher_lower);
  CHECK(b80.fisher_lower < b80.value);
}

TEST_CASE("goodness of fit: Anderson-Darling and KS on complete data", "[life_fit]") {
  const RightCensoredLives lives = make_lives(kBallBearings);
  const DistributionFit w = fit_distribution(LifeFamily::weibull, lives, kNoZero, settings());
  REQUIRE(w.fitted);
  const auto F = [&](double t) { return fitted_cdf(LifeFamily::weibull, w.location, w.scale, t); };
  // The textbook computing formula A^2 = -n - (1/n) sum (2i - 1)[ln z_i + ln(1 - z_{n+1-i})]
  // (Stephens 1974) and distributions/goodness_of_fit's KS statistic.
  const auto n = static_cast<double>(kBallBearings.size());
  double s = 0.0;
  for (std::size_t i = 0; i < kBallBearings.size(); ++i) {
    const double zi = F(kBallBearings[i]);
    const double zr = F(kBallBearings[kBallBearings.size() - 1 - i]);
    s += (2.0 * static_cast<double>(i) + 1.0) * (std::log(zi) + std::log1p(-zr));
  }
  CHECK(w.anderson_darling == Approx(-n - s / n).epsilon(1e-9));
  CHECK(w.ks_statistic == Approx(ks_statistic(kBallBearings, F)).epsilon(1e-12));
  CHECK(w.ks_p_value ==
        Approx(std::min(1.0, 2.0 * std::exp(-2.0 * n * w.ks_statistic * w.ks_statistic)))
            .epsilon(1e-12));
  CHECK(w.anderson_darling < 1.0);  // a good fit (the 5 % point of Stephens' table is 0.757)
}

TEST_CASE("no fit possible: a clear reason, never a NaN", "[life_fit]") {
  const auto check_not = [](const RightCensoredLives& lives, const std::string& why) {
    const LifeFitReport r = fit_lives(lives, settings());
    CHECK_FALSE(r.weibull.fitted);
    CHECK_FALSE(r.lognormal.fitted);
    CHECK_THAT(r.weibull.reason, Catch::Contains(why));
    CHECK_FALSE(r.preferred.has_value());
    CHECK(std::isfinite(r.zero_life.interval.lower));
  };
  check_not(make_lives({}, {{100.0, 50.0}}), "no failure");
  check_not(make_lives({5.0, 5.0, 5.0}, {{100.0, 50.0}}), "only 1 distinct");
  check_not(make_lives({0.0, 0.0}, {{100.0, 5.0}}), "no failure");
}

TEST_CASE("histogram of the positive failure lives", "[life_fit]") {
  // 23 lives, IQR = x(18) - x(6) = 98.64 - 45.60 (ranks ceil(23 q)): FD width
  // 2 * 53.04 / 23^(1/3) = 37.33, so ceil(155.52 / 37.33) = 5 bins.
  const LifeHistogram h = life_histogram(make_lives(kBallBearings).failures);
  REQUIRE(h.counts.size() == 5);
  CHECK(h.edges.front() == 17.88);
  CHECK(h.edges.back() == 173.40);
  std::uint64_t total = 0;
  for (auto c : h.counts) total += c;
  CHECK(total == 23);
  // Equal bins of 31.104 from 17.88: counted by hand from the table.
  CHECK(h.counts == std::vector<std::uint64_t>{7, 8, 5, 2, 1});
}

TEST_CASE("likelihood-ratio coverage of B10 and the shape on small censored samples",
          "[life_fit]") {
  // 400 samples of 60 Weibull(beta 1.5, eta 1000) lives, Type-I censored at 1200 h (~27 %
  // censored): the 90 % likelihood-ratio intervals must cover the true B10 =
  // eta (-ln 0.9)^(1/beta) and beta in 0.90 +- 3 binomial sd (0.045) of the cases. (LR
  // intervals are known to hold their level at such n, unlike Fisher's on the shape.)
  const double beta = 1.5, eta = 1000.0;
  const double b10 = eta * std::pow(-std::log(0.9), 1.0 / beta);
  const boost::math::weibull_distribution<double> W(beta, eta);
  int b10_covered = 0, shape_covered = 0;
  constexpr int kReps = 400;
  for (std::uint64_t rep = 0; rep < kReps; ++rep) {
    const DistributionFit w = fit_distribution(
        LifeFamily::weibull, simulate(W, 60, 1200.0, 5000 + rep), kNoZero, settings());
    REQUIRE(w.fitted);
    const BLifeEstimate& b = w.b_lives[1];
    REQUIRE(b.p == 0.10);
    REQUIRE(b.lr_lower.has_value());
    REQUIRE(b.lr_upper.has_value());
    b10_covered += *b.lr_lower <= b10 && b10 <= *b.lr_upper;
    REQUIRE(w.first.lr_lower.has_value());
    REQUIRE(w.first.lr_upper.has_value());
    shape_covered += *w.first.lr_lower <= beta && beta <= *w.first.lr_upper;
  }
  INFO("B10 covered " << b10_covered << ", shape covered " << shape_covered << " of 400");
  CHECK(std::abs(b10_covered / double(kReps) - 0.90) < 0.045);
  CHECK(std::abs(shape_covered / double(kReps) - 0.90) < 0.045);
}

namespace {

// G's quantile written out (independent of detail::standard_quantile): Weibull
// eta (-ln(1 - q))^(1/beta), lognormal exp(mu + sigma Phi^-1(q)).
double g_quantile(LifeFamily f, double u, double b, double q) {
  if (f == LifeFamily::weibull) return std::exp(u) * std::pow(-std::log1p(-q), b);
  return std::exp(u + b * boost::math::quantile(boost::math::normal_distribution<>(), q));
}

// dw/dq written out: Weibull w = ln(-ln(1 - q)), lognormal w = Phi^-1(q).
double g_slope(LifeFamily f, double q) {
  if (f == LifeFamily::weibull) return 1.0 / ((1.0 - q) * -std::log1p(-q));
  const boost::math::normal_distribution<> N;
  return 1.0 / boost::math::pdf(N, boost::math::quantile(N, q));
}

detail::FitCore core(double u, double b, double var_u, double var_s, double cov) {
  detail::FitCore c;
  c.u = u;
  c.b = b;
  c.var_u = var_u;
  c.var_s = var_s;
  c.cov_us = cov;
  return c;
}

}  // namespace

TEST_CASE("mixture Fisher bounds with G known are p0's Clopper-Pearson interval through q",
          "[life_fit]") {
  // G's covariance 0: the only uncertainty is p0's, so B_p's interval is exactly
  // [G^-1(q(p0_upper)), G^-1(q(p0_lower))] with q(p0) = (p - p0) / (1 - p0), 0 where q <= 0
  // (an analytic case: q is monotone in p0). p0 = 210 / 2000, 90 % CP about [0.094, 0.117].
  const double z = normal_critical_value(0.90);
  const ZeroLifeFraction zero{210, 2000, clopper_pearson(2000, 210, 0.90)};
  const double p0 = 0.105, lo = zero.interval.lower, hi = zero.interval.upper;
  for (const LifeFamily f : {LifeFamily::weibull, LifeFamily::lognormal}) {
    const double u = std::log(1000.0), b = 1.0 / 1.5;
    const detail::FitCore c = core(u, b, 0.0, 0.0, 0.0);
    for (double p : {0.05, 0.09, 0.1, 0.105, 0.106, 0.11, 0.12, 0.15, 0.3, 0.5, 0.9}) {
      INFO(to_string(f) << " p " << p);
      const BLifeEstimate e = detail::fisher_b_life(f, c, 0.0, zero, p, z);
      const auto q = [&](double p0v) { return (p - p0v) / (1.0 - p0v); };
      const double upper = q(lo) > 0.0 ? g_quantile(f, u, b, q(lo)) : 0.0;
      const double lower = q(hi) > 0.0 ? g_quantile(f, u, b, q(hi)) : 0.0;
      CHECK(e.fisher_upper == Approx(upper).epsilon(1e-12));
      CHECK(e.fisher_lower == Approx(lower).epsilon(1e-12));
      CHECK(e.value == Approx(p > p0 ? g_quantile(f, u, b, q(p0)) : 0.0).epsilon(1e-12));
      CHECK(e.fisher_upper_rule == (p <= lo   ? FisherRule::zero
                                    : p <= p0 ? FisherRule::g_at_p0_limit
                                              : FisherRule::combined));
      CHECK(e.fisher_lower_rule == (p <= hi ? FisherRule::zero : FisherRule::combined));
    }
  }
}

TEST_CASE("mixture Fisher bounds match the delta method where it is linear", "[life_fit]") {
  // n = 10^6, p0 = 0.1 (sd 3e-4): at p = 0.5 the delta method's variance of ln B_p,
  // Var_G + (b w'(q) dq/dp0)^2 p0 (1 - p0) / n with dq/dp0 = -(1 - p) / (1 - p0)^2, is exact
  // to O(sd). G's covariance is chosen so that the p0 term is at least half of G's, so a p0
  // term off by 30 % moves the half-width by > 5 %: the check is to 1 %.
  const double z = normal_critical_value(0.90);
  const ZeroLifeFraction zero{100000, 1000000, clopper_pearson(1000000, 100000, 0.90)};
  const double p0 = 0.1, n = 1e6;
  for (const LifeFamily f : {LifeFamily::weibull, LifeFamily::lognormal}) {
    const double u = std::log(1000.0), b = 1.0 / 1.5;
    const detail::FitCore c = core(u, b, 1e-7, 1e-7, 2e-8);
    for (double p : {0.3, 0.5}) {
      INFO(to_string(f) << " p " << p);
      const double q = (p - p0) / (1.0 - p0);
      const double w = f == LifeFamily::weibull ? std::log(-std::log1p(-q))
                                                : std::log(g_quantile(f, 0.0, 1.0, q));
      const double g = w * b;
      const double var_g = 1e-7 + 2.0 * g * 2e-8 + g * g * 1e-7;
      const double slope = b * g_slope(f, q) * (-(1.0 - p) / ((1.0 - p0) * (1.0 - p0)));
      const double var_p0 = slope * slope * p0 * (1.0 - p0) / n;
      CHECK(var_p0 > 0.5 * var_g);
      const double half = z * std::sqrt(var_g + var_p0);
      const double x = g_quantile(f, u, b, q);
      const BLifeEstimate e = detail::fisher_b_life(f, c, 0.0, zero, p, z);
      CHECK(e.value == Approx(x).epsilon(1e-12));
      CHECK(std::log(e.fisher_upper / x) == Approx(half).epsilon(0.01));
      CHECK(std::log(x / e.fisher_lower) == Approx(half).epsilon(0.01));
      CHECK(e.fisher_upper_rule == FisherRule::combined);
      CHECK(e.fisher_lower_rule == FisherRule::combined);
    }
  }
}

TEST_CASE("mixture Fisher bounds are finite, monotone in p and continuous across p0",
          "[life_fit]") {
  // A 2000-sample-like fit (p0 = 0.105, G's covariance of that size): every bound on a fine
  // grid of p is finite and non-decreasing in p; at p0 and at p0's limits the bounds join.
  const double z = normal_critical_value(0.90);
  const ZeroLifeFraction zero{210, 2000, clopper_pearson(2000, 210, 0.90)};
  const double p0 = 0.105;
  for (const LifeFamily f : {LifeFamily::weibull, LifeFamily::lognormal}) {
    INFO(to_string(f));
    const detail::FitCore c = core(std::log(17000.0), 0.8, 6e-4, 5e-4, 1e-4);
    double last_lower = 0.0, last_upper = 0.0;
    for (int k = 1; k < 1000; ++k) {
      const double p = k / 1000.0;
      const BLifeEstimate e = detail::fisher_b_life(f, c, 0.0, zero, p, z);
      INFO("p " << p << " [" << e.fisher_lower << ", " << e.fisher_upper << "]");
      REQUIRE(std::isfinite(e.fisher_upper));
      REQUIRE(e.fisher_lower <= e.value);
      REQUIRE(e.value <= e.fisher_upper);
      REQUIRE(e.fisher_lower >= last_lower);
      REQUIRE(e.fisher_upper >= last_upper);
      last_lower = e.fisher_lower;
      last_upper = e.fisher_upper;
    }
    // Across p0 the upper bound joins G^-1(q(p0_lower)) (the combined rule's limit, slowly:
    // the gap falls like 1 / ln(1 / (p - p0))).
    const BLifeEstimate below = detail::fisher_b_life(f, c, 0.0, zero, p0 - 1e-9, z);
    const BLifeEstimate above = detail::fisher_b_life(f, c, 0.0, zero, p0 + 1e-9, z);
    CHECK(above.fisher_upper == Approx(below.fisher_upper).epsilon(2e-3));
    CHECK(above.fisher_lower == 0.0);
    // At p0's limits a bound leaves 0 continuously (G^-1(q) -> 0 as q -> 0).
    const double eps = 1e-12, scale = std::exp(c.u);
    CHECK(detail::fisher_b_life(f, c, 0.0, zero, zero.interval.lower, z).fisher_upper == 0.0);
    CHECK(detail::fisher_b_life(f, c, 0.0, zero, zero.interval.lower + eps, z).fisher_upper <
          0.01 * scale);
    CHECK(detail::fisher_b_life(f, c, 0.0, zero, zero.interval.upper, z).fisher_lower == 0.0);
    CHECK(detail::fisher_b_life(f, c, 0.0, zero, zero.interval.upper + eps, z).fisher_lower <
          0.01 * scale);
  }
}

TEST_CASE("mixture Fisher bounds near p0: coverage by parametric simulation", "[life_fit]") {
  // 400 simulated runs of n = 2000 from a known mixture, p0 = 0.10 and G = Weibull(beta 1.2,
  // eta 17,000): zero lives ~ Bin(n, p0), the others from G. Each 90 % bound must cover the
  // true B_p = G^-1((p - p0) / (1 - p0)) one-sidedly in >= 95 % - 3 binomial sd (0.011) of the
  // runs, at levels just above p0 (inside its Clopper-Pearson interval, where the delta method
  // gave ~1e9 flights) and far from it; and the upper bound is not so wide that it never
  // misses (<= 99.5 %; measured 95-97.5 %).
  const boost::math::weibull_distribution<double> G(1.2, 17000.0);
  const double p0 = 0.10;
  const std::vector<double> levels{0.102, 0.105, 0.11, 0.12, 0.15, 0.3};
  FitSettings s = settings();
  s.likelihood_ratio = false;
  s.b_levels = levels;
  std::vector<int> upper_ok(levels.size()), lower_ok(levels.size());
  constexpr int kRuns = 400;
  for (int rep = 0; rep < kRuns; ++rep) {
    std::vector<double> positive;
    std::uint64_t zeros = 0;
    for (std::uint64_t i = 0; i < 2000; ++i) {
      SampleRng rng = make_rng(5000 + rep, i, Stream::parameters);
      if (uniform_open(rng) < p0) {
        ++zeros;
      } else {
        positive.push_back(boost::math::quantile(G, uniform_open(rng)));
      }
    }
    const ZeroLifeFraction zero{zeros, 2000, clopper_pearson(2000, zeros, 0.90)};
    const DistributionFit w = fit_distribution(LifeFamily::weibull, make_lives(positive), zero, s);
    REQUIRE(w.fitted);
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const double truth = boost::math::quantile(G, (levels[k] - p0) / (1.0 - p0));
      REQUIRE(std::isfinite(w.b_lives[k].fisher_upper));
      upper_ok[k] += truth <= w.b_lives[k].fisher_upper;
      lower_ok[k] += w.b_lives[k].fisher_lower <= truth;
    }
  }
  for (std::size_t k = 0; k < levels.size(); ++k) {
    INFO("p " << levels[k] << " upper covers " << upper_ok[k] << ", lower " << lower_ok[k]);
    CHECK(upper_ok[k] >= 0.917 * kRuns);
    CHECK(lower_ok[k] >= 0.917 * kRuns);
    CHECK(upper_ok[k] <= 0.995 * kRuns);
  }
}
