#include "models/sticking.hpp"

#include <numbers>

#include <boost/math/special_functions/erf.hpp>
#include <boost/math/special_functions/gamma.hpp>

namespace servolife {

namespace {

// The translated gamma of a skewed sum: shape 4/γ², scale √κ2·γ/2, shift κ1 - 2√κ2/γ.
struct TranslatedGamma {
  double shape, scale, shift;
};

TranslatedGamma translated_gamma(double mean, double sd, double skew) {
  return {4.0 / (skew * skew), 0.5 * sd * skew, mean - 2.0 * sd / skew};
}

constexpr double kMinSkew = 1e-8;  // below: the normal tail

}  // namespace

double compound_poisson_tail(double mean, double variance, double third_cumulant, double x) {
  if (!(variance > 0.0)) return mean > x ? 1.0 : 0.0;
  const double sd = std::sqrt(variance);
  const double skew = third_cumulant / (variance * sd);
  if (!(skew > kMinSkew)) {
    return 0.5 * boost::math::erfc((x - mean) / (sd * std::numbers::sqrt2));
  }
  const TranslatedGamma g = translated_gamma(mean, sd, skew);
  const double z = (x - g.shift) / g.scale;
  if (z <= 0.0) return 1.0;
  return boost::math::gamma_q(g.shape, z);
}

// Chernoff's Q(a, z) <= exp(-a (r - 1 - ln r)) for r = z/a > 1, and erfc(w) <= exp(-w²) for
// w >= 0 on the normal branch; 1 where r is too close to 1 for the difference to be accurate.
double compound_poisson_tail_bound(double mean, double variance, double third_cumulant, double x) {
  if (!(variance > 0.0)) return 1.0;
  const double sd = std::sqrt(variance);
  const double skew = third_cumulant / (variance * sd);
  if (!(skew > kMinSkew)) {
    const double w = (x - mean) / (sd * std::numbers::sqrt2);
    return w > 0.0 ? 0.5 * std::exp(-w * w) : 1.0;
  }
  const TranslatedGamma g = translated_gamma(mean, sd, skew);
  const double excess = ((x - g.shift) / g.scale - g.shape) / g.shape;  // r - 1
  if (!(excess > 1e-3)) return 1.0;
  return std::exp(-g.shape * (excess - std::log1p(excess)));
}

}  // namespace servolife
