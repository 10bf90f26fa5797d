#include "distributions/rosin_rammler.hpp"

#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include <boost/math/distributions/weibull.hpp>
#include <boost/math/special_functions/expint.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/tools/roots.hpp>

namespace servolife {

namespace {

// Boost's incomplete gamma and E1 evaluated in double (its default promotes to long double,
// whose x87 arithmetic is far slower in this per-sample call): relative accuracy a few ulp
// (tests/test_particle_distributions.cpp checks 1e-11 against quadrature).
using DoublePolicy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;

// The mass-weighted RR distribution is a Weibull with shape n and scale dbar (Eq. 27:
// 1 - F(d) = exp(-(d/dbar)^n)).
boost::math::weibull_distribution<double> mass_weibull(const RosinRammler& rr) {
  assert(rr.characteristic_diameter > 0.0 && rr.spread > 0.0);
  return boost::math::weibull_distribution<double>(rr.spread, rr.characteristic_diameter);
}

// Reduced size x = (d/dbar)^n.
double reduced(const RosinRammler& rr, double d) {
  return std::pow(d / rr.characteristic_diameter, rr.spread);
}

// Exponent of the number-weighted upper incomplete gamma: a = 1 - 3/n.
double number_exponent(const RosinRammler& rr) {
  return 1.0 - 3.0 / rr.spread;
}

}  // namespace

double upper_incomplete_gamma(double a, double x) {
  assert(x > 0.0 || (a > 0.0 && x >= 0.0));
  if (a > 0.0) return boost::math::tgamma(a, x, DoublePolicy());
  // Step up to a + k >= 0, then recur down with Gamma(b, x) = (Gamma(b+1, x) - x^b e^-x) / b.
  const int k = static_cast<int>(std::ceil(-a));
  const double top = a + k;  // in [0, 1)
  double g = top > 0.0 ? boost::math::tgamma(top, x, DoublePolicy())
                       : boost::math::expint(1, x, DoublePolicy());  // E1 = Γ(0,x)
  const double ex = std::exp(-x);
  for (int j = k - 1; j >= 0; --j) {
    const double b = a + j;
    g = (g - std::pow(x, b) * ex) / b;
  }
  return g;
}

double mass_fraction_larger(const RosinRammler& rr, double d) {
  if (d <= 0.0) return 1.0;
  // Eq. 27: Y(d) = exp(-(d/dbar)^n).
  return std::exp(-reduced(rr, d));
}

double mass_quantile(const RosinRammler& rr, double u) {
  assert(u >= 0.0 && u < 1.0);
  // Inverse of 1 - Y(d) = u (Eq. 27): d = dbar (-ln(1-u))^(1/n), the power as
  // exp(ln(-ln(1-u))/n), cheaper than pow in this inner loop of the erosion particle sampling
  // (bench/bench_transcendentals.cpp). Relative error about
  // (2 + |ln(-ln(1-u))|/n) ulp, below 30 ulp for every u in [2^-53, 1 - 2^-53].
  return rr.characteristic_diameter * std::exp(std::log(-std::log1p(-u)) / rr.spread);
}

double mass_density(const RosinRammler& rr, double d) {
  if (d < 0.0) return 0.0;
  return boost::math::pdf(mass_weibull(rr), d);
}

// With x = (d/dbar)^n the number density f_m(d)/d^3 integrates to
//   int_d^inf f_m(s) s^-3 ds = dbar^-3 Gamma(1 - 3/n, x(d)),
// so the number fraction larger than d is Gamma(a, x(d)) / Gamma(a, x(d_min)).
double number_fraction_larger(const RosinRammler& rr, double d, double d_min) {
  assert(d_min > 0.0 || rr.spread > 3.0);
  if (d <= d_min) return 1.0;
  const double a = number_exponent(rr);
  const double x = reduced(rr, d);
  if (x > 700.0) return 0.0;  // Gamma(a, x) ~ x^(a-1) e^-x underflows
  return upper_incomplete_gamma(a, x) / upper_incomplete_gamma(a, reduced(rr, d_min));
}

double number_density(const RosinRammler& rr, double d, double d_min) {
  assert(d_min > 0.0 || rr.spread > 3.0);
  if (d < d_min) return 0.0;
  const double a = number_exponent(rr);
  const double norm =
      upper_incomplete_gamma(a, reduced(rr, d_min)) / std::pow(rr.characteristic_diameter, 3.0);
  return mass_density(rr, d) / (d * d * d) / norm;
}

double number_quantile(const RosinRammler& rr, double u, double d_min) {
  assert(u >= 0.0 && u < 1.0);
  assert(d_min > 0.0 || rr.spread > 3.0);
  if (u == 0.0) return d_min;
  const double a = number_exponent(rr);
  const double x_min = reduced(rr, d_min);
  const double log_target = std::log(upper_incomplete_gamma(a, x_min)) + std::log1p(-u);
  // Decreasing in x: root of ln Gamma(a, x) - ln target on [x_min, x_hi].
  auto f = [&](double x) { return std::log(upper_incomplete_gamma(a, x)) - log_target; };
  double lo = x_min;
  double hi = std::max(2.0 * x_min, x_min + 1.0);
  while (f(hi) > 0.0) {
    lo = hi;
    hi *= 2.0;
    assert(hi < 1e4);
  }
  std::uintmax_t iters = 200;
  const auto r = boost::math::tools::toms748_solve(
      f, lo, hi, boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits - 3),
      iters);
  const double x = 0.5 * (r.first + r.second);
  return rr.characteristic_diameter * std::pow(x, 1.0 / rr.spread);
}

// E_number[d^3] = int f_m ds / int f_m s^-3 ds over [d_min, inf) = Y(d_min) dbar^3 / Gamma(a,
// x_min).
double number_mean_volume(const RosinRammler& rr, double d_min) {
  assert(d_min > 0.0 || rr.spread > 3.0);
  const double x_min = reduced(rr, d_min);
  const double mean_d3 = std::exp(-x_min) * std::pow(rr.characteristic_diameter, 3.0) /
                         upper_incomplete_gamma(number_exponent(rr), x_min);
  return std::numbers::pi / 6.0 * mean_d3;
}

}  // namespace servolife
