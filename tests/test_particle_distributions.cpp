// Particle-size distributions: Rosin-Rammler (Eqs. 27-28) and the modified lognormal
// (Eq. 44). Expected values come from closed forms, independent numerical quadrature
// (Boost Gauss-Kronrod), the paper's Table 2 and the spec's section 5.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_01.hpp>
#include <catch2/catch.hpp>

#include "distributions/cleanliness.hpp"
#include "distributions/goodness_of_fit.hpp"
#include "distributions/modified_lognormal.hpp"
#include "distributions/rosin_rammler.hpp"
#include "distributions/rosin_rammler_strata.hpp"

using namespace servolife;

namespace {
const RosinRammler kPaperRR{44e-6, 1.52};  // paper Sec. 5.1: dbar = 44 µm, n = 1.52
constexpr std::size_t kKsSamples = 10000;
constexpr double kAlpha = 0.01;

// Integral of f over [a, b] in t = ln d (smooth for these densities), rel. tol 1e-12.
template <class F>
double integrate_log(F f, double a, double b) {
  auto g = [&](double t) {
    const double d = std::exp(t);
    return f(d) * d;
  };
  return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(g, std::log(a), std::log(b),
                                                                       20, 1e-12);
}

std::vector<double> uniforms(std::size_t n, std::uint64_t seed) {
  boost::random::mt19937_64 eng(seed);
  boost::random::uniform_01<double> u01;
  std::vector<double> u(n);
  for (auto& v : u) v = u01(eng);
  return u;
}
}  // namespace

TEST_CASE("RR mass fraction is e^-1 at dbar and the quantile inverts Eq. 27", "[rr]") {
  // Eq. 27 at d = dbar: exp(-1^n) = e^-1 exactly (pow(1, n) == 1 in IEEE).
  CHECK(mass_fraction_larger(kPaperRR, 44e-6) == std::exp(-1.0));
  // The mass median: dbar (ln 2)^(1/n) = 44 µm * exp(ln(0.6931)/1.52) = 34.57 µm (hand calc).
  CHECK(mass_quantile(kPaperRR, 0.5) == Approx(44e-6 * std::pow(std::log(2.0), 1 / 1.52)));
  CHECK(mass_quantile(kPaperRR, 0.5) == Approx(34.57e-6).epsilon(1e-3));
  for (double u : {1e-9, 0.01, 0.3, 1.0 - std::exp(-1.0), 0.9, 0.999999}) {
    const double d = mass_quantile(kPaperRR, u);
    CHECK(mass_fraction_larger(kPaperRR, d) == Approx(1.0 - u).epsilon(1e-12));
  }
}

TEST_CASE("RR log-quantiles of the strata are the log of the scalar quantile", "[rr]") {
  // ln dbar + r(u)/n (r = ln(-ln(1 - u)), Kahan's log1p, no exp) against ln(mass_quantile)
  // (glibc log1p, log, exp, log), an independent evaluation of the same formula: they agree
  // to a few ulp of their terms, so to ~8 (|ln dbar| + arg) eps absolute with
  // arg = |ln(-ln(1-u))|/n; allowed 8x that. 2^-39 and 2^-85: the first stratum's smallest
  // u = 2^-33/N for N = 64 and below any N < 2^52, where 1 - u rounds to 1 (Kahan's quotient
  // alone gives 0/0 = NaN there); 2^-54 is the rounding boundary.
  std::vector<double> u{0x1p-39, 0x1p-85, 0x1p-54,     0x1p-53,      1e-12,
                        1e-6,    0.5,     1.0 - 1e-10, 1.0 - 0x1p-53};
  for (int k = 0; k < 997; ++k) u.push_back((k + 0.37) / 997.0);
  const double eps = std::numeric_limits<double>::epsilon();
  for (double spread : {0.7, 1.52, 3.0, 10.0}) {
    const RosinRammler rr{44e-6, spread};
    for (double x : u) {
      INFO("spread " << spread << ", u " << x);
      const double scalar = std::log(mass_quantile(rr, x));
      const double log_d = std::log(44e-6) + reduced_log_quantile(x) / spread;
      const double arg = std::abs(std::log(-std::log1p(-x))) / spread;
      CHECK(std::abs(log_d - scalar) <= 8.0 * 8.0 * (std::abs(std::log(44e-6)) + arg) * eps);
    }
  }
  // In a stratum's upper half r comes from 1 - u = (N - k - xi)/N: the same value as from u
  // to the rounding of u there (2^-53/(1 - u) relative in 1 - u, here at most 2^-53 * 64).
  for (std::uint32_t k : {32u, 40u, 63u}) {
    for (double xi : {1e-9, 0.25, 0.5, 1.0 - 1e-9}) {
      const double v = 1.0 - (k + xi) / 64.0;
      CHECK(stratum_reduced_log_quantile(k, 64, xi) ==
            Approx(reduced_log_quantile((k + xi) / 64.0)).margin(64.0 * eps / (v * -std::log(v))));
    }
  }
}

TEST_CASE("RR tabulated strata agree with the direct reduced log quantile", "[rr]") {
  // StratifiedReducedLogQuantile against stratum_reduced_log_quantile at 200 jitters per
  // stratum (uniform from mt19937, independent of the construction's 33 check points per
  // piece) and at the stratum ends 2^-32/2 and 1 - 2^-32/2 of a 32-bit jitter. Bound: the
  // construction's 1e-13 tolerance; allowed 2e-13 between its check points. N = 1 and 2 have
  // no interior stratum (every stratum direct, so equal); N = 65536 is the config's maximum.
  boost::random::mt19937_64 gen(20261215);
  boost::random::uniform_01<double> unit;
  for (std::uint32_t n : {1u, 2u, 3u, 7u, 64u, 1000u, 65536u}) {
    const StratifiedReducedLogQuantile table(n);
    CHECK(table.max_error() <= StratifiedReducedLogQuantile::kTolerance);
    const std::uint32_t step = n > 1000 ? 97 : 1;
    double worst = 0.0;
    for (std::uint32_t k = 0; k < n; k += step) {
      std::vector<double> xi{0x1p-33, 1.0 - 0x1p-33};
      for (int i = 0; i < 200; ++i) xi.push_back(std::max(unit(gen), 0x1p-33));
      for (double x : xi) {
        const double direct = stratum_reduced_log_quantile(k, n, x);
        if (k == 0 || k + 1 == n) REQUIRE(table(k, x) == direct);
        worst = std::max(worst, std::abs(table(k, x) - direct));
      }
    }
    INFO("N " << n << ", pieces " << table.pieces());
    CHECK(worst <= 2e-13);
  }
  // N = 64 (uq-baseline): 110 pieces when built (measured; most of them in the strata next to
  // the ends, where r is steepest); the header promises a table of a few kB: under 200.
  CHECK(StratifiedReducedLogQuantile(64).pieces() < 200);
}

TEST_CASE("RR stratified ln-quantiles: ln dbar + r/n, in place or not", "[rr]") {
  const StratifiedReducedLogQuantile table(64);
  std::vector<double> jitter(64);
  for (std::size_t k = 0; k < jitter.size(); ++k)
    jitter[k] = std::fmod(0.37 + 0.61 * static_cast<double>(k), 1.0);
  std::vector<double> log_d(jitter.size());
  stratified_mass_log_quantiles(kPaperRR, table, jitter, log_d);
  const double eps = std::numeric_limits<double>::epsilon();
  for (std::uint32_t k = 0; k < 64; ++k) {
    // The quantile of the stratum's fraction: within the table's 2e-13/n, the rounding of u
    // in mass_quantile's ln(1 - u) (as above, /n) and 1e-14 for ln dbar and the exp/log.
    const double u = (k + jitter[k]) / 64.0;
    const double rounding = 64.0 * eps / ((1.0 - u) * -std::log1p(-u));
    CHECK(log_d[k] == Approx(std::log(mass_quantile(kPaperRR, u)))
                          .epsilon(0)
                          .margin((2e-13 + rounding) / kPaperRR.spread + 1e-14));
  }
  std::vector<double> in_place = jitter;
  stratified_mass_log_quantiles(kPaperRR, table, in_place, in_place);
  CHECK(in_place == log_d);
}

TEST_CASE("RR mass density integrates to the mass fractions (quadrature)", "[rr]") {
  // int_{d1}^{d2} f_m = Y(d1) - Y(d2); Gauss-Kronrod to 1e-12 relative.
  for (auto [d1, d2] : {std::pair{1e-6, 5e-6}, {5e-6, 44e-6}, {44e-6, 300e-6}}) {
    const double q = integrate_log([](double d) { return mass_density(kPaperRR, d); }, d1, d2);
    CHECK(q == Approx(mass_fraction_larger(kPaperRR, d1) - mass_fraction_larger(kPaperRR, d2))
                   .epsilon(1e-10));
  }
}

TEST_CASE("upper incomplete gamma for negative a matches quadrature", "[rr]") {
  // Gamma(a, x) = int_0^inf x^a e^{a s} exp(-x e^s) ds (t = x e^s), exp-sinh quadrature.
  boost::math::quadrature::exp_sinh<double> integrator;
  for (double a : {-0.9736842105263157, -1.0, -2.5, 0.0, 0.5, 2.0}) {
    for (double x : {0.003, 0.5, 5.0, 30.0}) {
      auto f = [&](double s) { return std::pow(x, a) * std::exp(a * s - x * std::exp(s)); };
      const double q = integrator.integrate(f, 1e-13);
      INFO("a = " << a << ", x = " << x);
      CHECK(upper_incomplete_gamma(a, x) == Approx(q).epsilon(1e-11));
    }
  }
}

TEST_CASE("RR number weighting: fraction, density and mean volume vs quadrature", "[rr]") {
  const double d_min = 1e-6;
  // Reference: the number density is f_m(d)/d^3 renormalised on [d_min, inf) (header); the
  // upper limit 2 mm makes the neglected tail (d/dbar)^n > 330, i.e. < e^-330.
  auto raw = [](double d) { return mass_density(kPaperRR, d) / (d * d * d); };
  const double total = integrate_log(raw, d_min, 2e-3);
  for (double d : {1.5e-6, 3e-6, 5e-6, 20e-6, 100e-6}) {
    const double above = integrate_log(raw, d, 2e-3) / total;
    INFO("d = " << d);
    CHECK(number_fraction_larger(kPaperRR, d, d_min) == Approx(above).epsilon(1e-9));
    CHECK(number_density(kPaperRR, d, d_min) == Approx(raw(d) / total).epsilon(1e-9));
  }
  // Spec section 5: "RR by mass gives N(>5)/N(>1) ≈ 0.08" (two significant digits).
  CHECK(number_fraction_larger(kPaperRR, 5e-6, d_min) == Approx(0.08).margin(0.005));
  // E[pi d^3/6] by quadrature of d^3 f_N(d).
  const double vol = integrate_log(
      [&](double d) { return std::acos(-1.0) / 6.0 * d * d * d * raw(d) / total; }, d_min, 2e-3);
  CHECK(number_mean_volume(kPaperRR, d_min) == Approx(vol).epsilon(1e-9));
  // n > 3 has a normalisable number density down to d = 0 (a = 1 - 3/n > 0).
  const RosinRammler steep{44e-6, 4.0};
  // Its number density f_m/d^3 is proportional to exp(-(d/dbar)^4) (d^(n-4) = 1), finite at
  // d = 0, so integrate linearly in d from 0.
  auto raw4 = [](double d) { return std::exp(-std::pow(d / 44e-6, 4.0)); };
  using GK = boost::math::quadrature::gauss_kronrod<double, 61>;
  CHECK(number_fraction_larger(steep, 30e-6, 0.0) ==
        Approx(GK::integrate(raw4, 30e-6, 2e-4, 20, 1e-13) /
               GK::integrate(raw4, 0.0, 2e-4, 20, 1e-13))
            .epsilon(1e-10));
}

TEST_CASE("RR number quantile inverts the number fraction", "[rr]") {
  for (double d_min : {1e-6, 0.5e-6}) {
    for (double u : {0.0, 1e-6, 0.2, 0.5, 0.9, 0.99, 1.0 - 1e-10}) {
      const double d = number_quantile(kPaperRR, u, d_min);
      INFO("u = " << u << ", d_min = " << d_min);
      CHECK(d >= d_min);
      CHECK(number_fraction_larger(kPaperRR, d, d_min) == Approx(1.0 - u).epsilon(1e-10));
    }
  }
}

TEST_CASE("RR mass and number sampling pass Kolmogorov-Smirnov at alpha = 0.01", "[rr][ks]") {
  // Critical value: asymptotic 1.628/sqrt(n) (Boost 1.74 has no K-S distribution).
  const double crit = ks_critical_asymptotic(kKsSamples, kAlpha);
  CHECK(crit == Approx(1.628 / 100.0).epsilon(1e-3));
  const auto u = uniforms(kKsSamples, 20210415);
  std::vector<double> mass(u.size()), number(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    mass[i] = mass_quantile(kPaperRR, u[i]);
    number[i] = number_quantile(kPaperRR, u[i], 1e-6);
  }
  CHECK(ks_statistic(mass, [](double d) { return 1.0 - mass_fraction_larger(kPaperRR, d); }) <
        crit);
  CHECK(ks_statistic(number, [](double d) {
          return 1.0 - number_fraction_larger(kPaperRR, d, 1e-6);
        }) < crit);
}

TEST_CASE("modified lognormal: cdf, quantile and pdf are consistent", "[mln]") {
  const ModifiedLognormal m{0.39};
  CHECK(cdf(m, 1e-6) == 0.0);  // Eq. 44: no particles counted below d_ref
  CHECK(cdf(m, 0.5e-6) == 0.0);
  // Eq. 44 at d = e * 1 µm: 1 - exp(-B).
  CHECK(cdf(m, std::exp(1.0) * 1e-6) == Approx(1.0 - std::exp(-0.39)).epsilon(1e-14));
  for (double u : {0.0, 1e-8, 0.1, 0.5, 0.9, 0.9999}) {
    CHECK(cdf(m, quantile(m, u)) == Approx(u).margin(1e-15).epsilon(1e-12));
  }
  // The pdf integrates (Gauss-Kronrod) to the cdf differences.
  for (auto [a, b] : {std::pair{1e-6, 3e-6}, {3e-6, 20e-6}, {20e-6, 1e-3}}) {
    const double q = integrate_log([&](double d) { return pdf(m, d); }, a, b);
    CHECK(q == Approx(cdf(m, b) - cdf(m, a)).epsilon(1e-10));
  }
  const auto u = uniforms(kKsSamples, 44);
  std::vector<double> d(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) d[i] = quantile(m, u[i]);
  CHECK(ks_statistic(d, [&](double x) { return cdf(m, x); }) <
        ks_critical_asymptotic(kKsSamples, kAlpha));
}

TEST_CASE("modified lognormal B fitted to GJB420B class 7 is 0.39", "[mln]") {
  const auto counts = gjb420b_counts_per_100mL(GjbClass{7});
  // Least squares through the origin of ln(N/N0) = -B ln^2(d/d0) over Table 2's class 7
  // (100000 38900 6920 1220 212 32): B = -sum(xy)/sum(x^2) = 332.6/851.8 = 0.3905 by hand;
  // spec section 5: B ≈ 0.39.
  const double B = fit_modified_lognormal_B(kGjbSizes, counts);
  CHECK(B == Approx(0.39).margin(0.01));
  CHECK(B == Approx(0.3905).margin(0.0005));
  // Single-point estimates B_i = -ln(N_i/N_0)/ln^2(d_i/d_0): spec "0.36-0.43".
  for (std::size_t i = 1; i < kGjbSizes.size(); ++i) {
    const std::array<double, 2> s{kGjbSizes[0], kGjbSizes[i]};
    const std::array<double, 2> c{counts[0], counts[i]};
    const double Bi = fit_modified_lognormal_B(s, c);
    CHECK(Bi >= 0.36);
    CHECK(Bi <= 0.43);
  }
  // Classes 2-10 (doubling preserves the ratios up to the table's rounding) fit 0.389-0.391
  // (computed with this fit; 0.3905 ± 0.0015 covers them). Class 1 gives 0.369: its printed
  // counts at 50 and 100 µm (4 and 1) are rounded to integers, which moves the largest-x points.
  for (int k = 2; k <= 10; ++k) {
    CHECK(fit_modified_lognormal_B(kGjbSizes, gjb420b_counts_per_100mL(GjbClass{k})) ==
          Approx(0.3905).margin(0.0015));
  }
  CHECK(fit_modified_lognormal_B(kGjbSizes, gjb420b_counts_per_100mL(GjbClass{1})) ==
        Approx(0.369).margin(0.001));
}

TEST_CASE("modified lognormal fit recovers B from exact data and rejects bad input", "[mln]") {
  const ModifiedLognormal m{0.25};
  std::vector<double> sizes{1e-6, 2e-6, 7e-6, 30e-6};
  std::vector<double> counts;
  for (double s : sizes) counts.push_back(1e5 * (1.0 - cdf(m, s)));
  CHECK(fit_modified_lognormal_B(sizes, counts) == Approx(0.25).epsilon(1e-12));
  CHECK_THROWS_AS(fit_modified_lognormal_B(std::vector<double>{1e-6}, std::vector<double>{1.0}),
                  std::invalid_argument);
  CHECK_THROWS_AS(
      fit_modified_lognormal_B(std::vector<double>{1e-6, 5e-6}, std::vector<double>{10.0, 0.0}),
      std::invalid_argument);
  CHECK_THROWS_AS(
      fit_modified_lognormal_B(std::vector<double>{5e-6, 1e-6}, std::vector<double>{10.0, 1.0}),
      std::invalid_argument);
}
