#include "models/pilot_gain.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

// Boost 1.74's pchip.hpp calls unqualified isnan without including its declaration.
#include <boost/math/special_functions/fpclassify.hpp>
// clang-format off
namespace boost::math::interpolators { using boost::math::isnan; }
// clang-format on
#include <boost/math/interpolators/pchip.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>

namespace servolife {

struct GainCurveInterpolant {
  boost::math::interpolators::pchip<std::vector<double>> pchip;
};

namespace {

constexpr double kPi = 3.14159265358979323846;

// Root of a decreasing function f on [lo, hi] with f(lo) >= 0 >= f(hi) (TOMS 748).
template <class F>
double decreasing_root(F f, double lo, double hi) {
  const double flo = f(lo);
  const double fhi = f(hi);
  if (flo <= 0.0) return lo;
  if (fhi >= 0.0) return hi;
  std::uintmax_t iters = 200;
  const auto r = boost::math::tools::toms748_solve(
      f, lo, hi, flo, fhi, boost::math::tools::eps_tolerance<double>(48), iters);
  return 0.5 * (r.first + r.second);
}

// The Le in [x_i, x_i+1] where the PCHIP equals kp_crit (kp_i > kp_crit >= kp_i+1): Boost's
// bracketed Newton on the interpolant and its derivative, from the secant point. The PCHIP is
// monotone on the segment, so Newton converges quadratically: 3-5 evaluations against
// TOMS 748's ~12.
double segment_root(const PilotGainModel& m, std::size_t i, double kp_crit) {
  const auto& pchip = m.interpolant->pchip;
  const double x0 = m.erosion_length[i], x1 = m.erosion_length[i + 1];
  const double y0 = m.kp[i], y1 = m.kp[i + 1];
  const double guess = x0 + (x1 - x0) * (y0 - kp_crit) / (y0 - y1);  // the secant's point
  std::uintmax_t iters = 100;
  return boost::math::tools::newton_raphson_iterate(
      [&](double le) {
        return std::pair{pchip(le) - kp_crit, pchip.prime(le)};
      },
      guess, x0, x1, std::numeric_limits<double>::digits - 3, iters);
}

// Slope of the curve beyond its last point: the last secant (PCHIP's right-end derivative).
double end_slope(const PilotGainModel& m) {
  const std::size_t n = m.erosion_length.size();
  return (m.kp[n - 1] - m.kp[n - 2]) / (m.erosion_length[n - 1] - m.erosion_length[n - 2]);
}

double curve_gain(const PilotGainModel& m, double le) {
  const auto& x = m.erosion_length;
  const auto& y = m.kp;
  const std::size_t n = x.size();
  if (le >= x[n - 1]) return std::max(0.0, y[n - 1] + end_slope(m) * (le - x[n - 1]));
  if (m.interpolant) return m.interpolant->pchip(le);
  // Piecewise linear (2-3 points).
  std::size_t i = 1;
  while (x[i] < le) ++i;
  const double t = (le - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + t * (y[i] - y[i - 1]);
}

}  // namespace

double receiver_spacing(const Eq32Params& g, double le) {
  // Eq. 30 (reading): Le = (e - e0) tan(alpha)/2  =>  e = e0 + 2 Le / tan(alpha).
  return g.e0 + 2.0 * le / std::tan(g.flank_angle);
}

double erosion_length_at_spacing(const Eq32Params& g, double e) {
  // Eq. 30 (reading): Le = (e - e0) tan(alpha)/2.
  return 0.5 * (e - g.e0) * std::tan(g.flank_angle);
}

double position_ratio(const Eq32Params& g, double e) {
  // Eq. 31: K = 2c/(B - e).
  return 2.0 * g.c / (g.B - e);
}

double receiver_pressure(const Eq32Params& g, double e) {
  // Eq. 31: p3 = p4 = p1/(1 + (K - 1)^2).
  const double km1 = position_ratio(g, e) - 1.0;
  return g.p1 / (1.0 + km1 * km1);
}

double pressure_gain_eq32(const Eq32Params& g, double e) {
  // Eq. 32 with c = K(B - e)/2 substituted: kp = 8(K-1)(K-2) p1/((B - e)[1 + (K-1)^2]^2).
  const double K = position_ratio(g, e);
  const double s = 1.0 + (K - 1.0) * (K - 1.0);
  return 8.0 * (K - 1.0) * (K - 2.0) * g.p1 / ((g.B - e) * s * s);
}

double pressure_gain_eq32_printed(const Eq32Params& g, double e) {
  // Eq. 32 as printed: kp = 4(K-1)(K-2) p1 / {[(K-1)c + (1 - K/2)(B - e)][1 + (K-1)^2]}.
  const double K = position_ratio(g, e);
  const double bracket = (K - 1.0) * g.c + (1.0 - 0.5 * K) * (g.B - e);
  return 4.0 * (K - 1.0) * (K - 2.0) * g.p1 / (bracket * (1.0 + (K - 1.0) * (K - 1.0)));
}

double gain_peak_spacing(const Eq32Params& g) {
  const double lo = std::max(0.0, g.B - g.c);  // K = 2 there: kp = 0
  const double hi = g.B * (1.0 - 1e-9);        // K -> inf: kp -> 0
  std::uintmax_t iters = 200;
  const auto r = boost::math::tools::brent_find_minima(
      [&](double e) { return -pressure_gain_eq32(g, e); }, lo, hi, 40, iters);
  return r.first;
}

PilotGainModel make_eq32_gain(const Eq32Params& g) {
  if (!(g.p1 > 0.0)) throw std::invalid_argument("Eq. 32 needs p1 > 0");
  if (!(g.B > 0.0 && g.c > 0.0)) throw std::invalid_argument("Eq. 32 needs B > 0 and c > 0");
  if (!(g.flank_angle > 0.0 && g.flank_angle < 0.5 * kPi)) {
    throw std::invalid_argument("Eq. 30 needs a flank angle in (0, 90) deg");
  }
  if (!(g.e0 > std::max(0.0, g.B - g.c) && g.e0 < g.B)) {
    throw std::invalid_argument("Eq. 32 needs max(0, B - c) < e0 < B (K > 2)");
  }
  const double peak = gain_peak_spacing(g);
  if (g.e0 < peak * (1.0 - 1e-6)) {
    throw std::invalid_argument(
        "e0 = " + std::to_string(g.e0 * 1e3) + " mm lies before the maximum of Eq. 32 at e = " +
        std::to_string(peak * 1e3) + " mm, where kp would first rise with erosion (Fig. 10 falls)");
  }
  PilotGainModel m;
  m.kind = PilotGainKind::eq32;
  m.eq32 = g;
  return m;
}

PilotGainModel make_curve_gain(std::vector<double> le, std::vector<double> kp) {
  if (le.size() != kp.size()) {
    throw std::invalid_argument("gain curve: as many erosion lengths as gains are needed");
  }
  if (le.size() < 2) throw std::invalid_argument("gain curve: at least two points are needed");
  if (le[0] != 0.0) throw std::invalid_argument("gain curve: the first point must be Le = 0");
  for (std::size_t i = 0; i < le.size(); ++i) {
    if (!(std::isfinite(kp[i]) && kp[i] > 0.0)) {
      throw std::invalid_argument("gain curve: kp must be finite and > 0");
    }
    if (i > 0 && !(le[i] > le[i - 1])) {
      throw std::invalid_argument("gain curve: erosion lengths must be strictly increasing");
    }
    if (i > 0 && !(kp[i] < kp[i - 1])) {
      throw std::invalid_argument(
          "gain curve: kp must be strictly decreasing in the erosion length (point " +
          std::to_string(i) + ")");
    }
  }
  PilotGainModel m;
  m.kind = PilotGainKind::curve;
  m.erosion_length = le;
  m.kp = kp;
  if (le.size() >= 4) {
    // PCHIP keeps monotone data monotone; end derivatives = the end secants (Boost default).
    m.interpolant = std::make_shared<const GainCurveInterpolant>(GainCurveInterpolant{
        boost::math::interpolators::pchip<std::vector<double>>(std::move(le), std::move(kp))});
  }
  return m;
}

double pilot_gain(const PilotGainModel& m, double le) {
  assert(le >= 0.0);
  if (m.kind == PilotGainKind::eq32) {
    const double e = receiver_spacing(m.eq32, le);
    if (e >= m.eq32.B) return 0.0;
    return pressure_gain_eq32(m.eq32, e);
  }
  return curve_gain(m, le);
}

double max_erosion_length(const PilotGainModel& m) {
  if (m.kind == PilotGainKind::eq32) return erosion_length_at_spacing(m.eq32, m.eq32.B);
  const std::size_t n = m.erosion_length.size();
  return m.erosion_length[n - 1] - m.kp[n - 1] / end_slope(m);
}

double critical_erosion_length(const PilotGainModel& m, double kp_crit) {
  assert(!std::isnan(kp_crit));
  // kp_crit <= 0 (Eq. 49 static balance with the return pressure alone above the pressure the
  // criterion asks for, e.g. a tiny demand): even a valve with no pilot gain left meets the
  // criterion, so erosion can never fail it. Every gain curve stays positive, so no finite
  // length reaches such a gain.
  if (!(kp_crit > 0.0)) return std::numeric_limits<double>::infinity();
  if (kp_crit >= pilot_gain(m, 0.0)) return 0.0;
  auto f = [&](double le) { return pilot_gain(m, le) - kp_crit; };
  if (m.kind == PilotGainKind::eq32) {
    return decreasing_root(f, 0.0, max_erosion_length(m) * (1.0 - 1e-12));
  }
  const auto& x = m.erosion_length;
  const std::size_t n = x.size();
  if (kp_crit <= m.kp[n - 1]) {
    // Beyond the last point: the extended last secant, inverted exactly.
    return x[n - 1] + (kp_crit - m.kp[n - 1]) / end_slope(m);
  }
  std::size_t i = 1;
  while (m.kp[i] > kp_crit) ++i;  // kp[i-1] > kp_crit >= kp[i]
  if (m.interpolant) return segment_root(m, i - 1, kp_crit);
  return decreasing_root(f, x[i - 1], x[i]);
}

double scaled_gain_target(double kp_crit, double gain_at_zero, double kp0) {
  assert(gain_at_zero > 0.0 && kp0 > 0.0);
  // kp0*kp(Le)/kp(0) = kp_crit  <=>  kp(Le) = kp_crit*kp(0)/kp0 (this order of operations is
  // the one the Monte-Carlo samples were produced with).
  return kp_crit * gain_at_zero / kp0;
}

double valve_critical_erosion_length(const PilotGainModel& m, double kp_crit, double kp0) {
  return critical_erosion_length(m, scaled_gain_target(kp_crit, pilot_gain(m, 0.0), kp0));
}

}  // namespace servolife
