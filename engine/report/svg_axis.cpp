#include "engine/report/svg_axis.hpp"

#include <cassert>
#include <string>

#include <fmt/format.h>

namespace servolife::svg {

using detail::kHuge;

namespace {

std::string superscript(int k) {
  static const char* kDigits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string digits = std::to_string(std::abs(k));
  std::string out = k < 0 ? "⁻" : "";
  for (char c : digits) out += kDigits[c - '0'];
  return out;
}

// Thousands grouped with a narrow no-break space (SI style) for plain numbers >= 10 000.
std::string group_thousands(std::string s) {
  const auto dot = s.find('.');
  const std::size_t int_end = dot == std::string::npos ? s.size() : dot;
  const std::size_t int_begin = (!s.empty() && s[0] == '-') ? 1 : 0;
  if (int_end - int_begin < 5) return s;
  for (std::size_t pos = int_end; pos > int_begin + 3; pos -= 3) s.insert(pos - 3, "\u202f");
  return s;
}

// The nearest 1-2-5 value (fine) or power of ten at or below (up: at or above) v > 0; v
// itself where that value is not a positive finite double (denormal or near the largest).
double log_round_unchecked(double v, bool up, bool fine);
double log_round(double v, bool up, bool fine) {
  const double rounded = log_round_unchecked(v, up, fine);
  return rounded > 0 && rounded <= kHuge ? rounded : v;
}

double log_round_unchecked(double v, bool up, bool fine) {
  const double decade = std::pow(10.0, std::floor(std::log10(v) + 1e-9));
  const std::vector<double> steps =
      fine ? std::vector<double>{1, 2, 5, 10} : std::vector<double>{1, 10};
  if (up) {
    for (double m : steps) {
      if (m * decade >= v * (1 - 1e-9)) return m * decade;
    }
    return 10 * decade;
  }
  double best = decade;
  for (double m : steps) {
    if (m * decade <= v * (1 + 1e-9)) best = m * decade;
  }
  return best;
}

// A range of one value (or an empty one) made drawable: +-10 % around it (+-1 around 0) on a
// linear axis, a decade either side on a log axis; both ends finite (and positive on a log
// axis) whatever the value, the largest double and denormals included.
void widen_degenerate(double& lo, double& hi, Scale scale) {
  if (scale == Scale::log) {
    const double v = std::max(lo, hi);
    lo = std::max(v / 10.0, std::numeric_limits<double>::denorm_min());
    hi = std::min(v * 10.0, kHuge);
    if (!(hi > lo)) hi = std::nextafter(lo, kHuge);
    return;
  }
  const double c = std::max(lo, hi);
  const double pad = std::max(std::abs(c) * 0.1, 1.0);
  lo = std::max(c - pad, -kHuge);
  hi = std::min(c + pad, kHuge);
}

}  // namespace

double nice_number(double x, bool round) {
  assert(x > 0 && std::isfinite(x));
  const double exponent = std::floor(std::log10(x));
  // Below 1e-290 the power of ten is denormal or 0: take the fraction from x scaled by 1e300.
  const double fraction =
      exponent < -290 ? x * 1e300 / std::pow(10.0, exponent + 300) : x / std::pow(10.0, exponent);
  double nice;
  if (round) {
    nice = fraction < 1.5 ? 1 : fraction < 3 ? 2 : fraction < 7 ? 5 : 10;
  } else {
    nice = fraction <= 1 ? 1 : fraction <= 2 ? 2 : fraction <= 5 ? 5 : 10;
  }
  if (exponent < -290) return nice * std::pow(10.0, exponent + 300) / 1e300;
  return std::min(nice * std::pow(10.0, exponent), kHuge);
}

namespace {

// Ticks at a nice step over [lo, hi], for ranges whose span and steps are ordinary doubles
// (|lo|, |hi| <= 1e300, hi - lo >= 1e-300 and >= 1e-9 of the larger magnitude).
std::vector<double> ordinary_linear_ticks(double lo, double hi, int target) {
  // Among 1-2-5 steps near (hi - lo)/(target - 1), the one whose ticks best balance a count
  // near `target` against the axis length wasted beyond the data (coverage).
  const double raw = (hi - lo) / (target - 1);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 0, best = std::numeric_limits<double>::infinity();
  for (double scale : {0.1, 1.0, 10.0}) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double candidate = m * scale * decade;
      const double n = std::ceil(hi / candidate - 1e-9) - std::floor(lo / candidate + 1e-9);
      if (!(n >= 1)) continue;  // a step wider than the range at a tolerance edge
      const double coverage = (hi - lo) / (n * candidate);
      const double score = 0.5 * std::abs(n + 1 - target) + 4.0 * (1 - coverage);
      if (score < best - 1e-12) {
        best = score;
        step = candidate;
      }
    }
  }
  const double first = std::floor(lo / step + 1e-9);
  const double last = std::ceil(hi / step - 1e-9);
  std::vector<double> ticks;
  // An integer count: k * step never stalls (k stays far below 2^53: step >= span / 50).
  const auto count = static_cast<long>(last - first);
  for (long i = 0; i <= count; ++i) {
    const double v = (first + static_cast<double>(i)) * step;
    ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  }
  return ticks;
}

}  // namespace

std::vector<double> linear_ticks(double lo, double hi, int target) {
  assert(std::isfinite(lo) && std::isfinite(hi) && hi > lo && target >= 2);
  // A span below 1e-9 of the magnitude (or below 1e-300) is widened around its centre: its
  // ticks would need more digits than a double has (k * step would stall), and no plot can
  // tell its ends apart.
  const double mag = std::max(std::abs(lo), std::abs(hi));
  const double min_span = std::max(mag * 1e-9, 1e-300);
  if (hi / 2 - lo / 2 < min_span / 2) {
    const double c = lo / 2 + hi / 2;
    lo = std::max(c - min_span / 2, -kHuge);
    hi = std::min(c + min_span / 2, kHuge);
  }
  if (mag <= 1e300) {
    std::vector<double> ticks = ordinary_linear_ticks(lo, hi, target);
    if (ticks.size() < 2) ticks = {lo, hi};  // never seen; the axis needs two ends
    return ticks;
  }
  // Near the largest double, ticks in units of 1e300 (exact powers of ten are not needed:
  // the labels round), leaving out a tick that would lie beyond the largest double.
  const double unit = 1e300;
  std::vector<double> ticks;
  for (double v : ordinary_linear_ticks(lo / unit, hi / unit, target)) {
    const double t = v * unit;
    if (std::isfinite(t)) ticks.push_back(t);
  }
  if (ticks.size() < 2) ticks = {lo, hi};
  return ticks;
}

std::vector<double> log_ticks(double lo, double hi) {
  assert(lo > 0 && hi > lo && std::isfinite(hi));
  const int k0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  const int k1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  const bool fine = k1 - k0 < 3;
  // Over more than 12 decades, every 2nd, 5th, 10th, ... decade (at most 13 ticks).
  int every = 1;
  for (int m : {2, 5, 10, 20, 50, 100}) {
    if ((k1 - k0) / every <= 12) break;
    every = m;
  }
  std::vector<double> ticks;
  for (int k = k0; k <= k1; ++k) {
    if (k % every != 0) continue;
    for (double m : fine ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
      // 10^k below 1e-290 via 1e300 (std::pow(10, -320) alone is denormal and inexact).
      const double v = k < -290 ? m * std::pow(10.0, k + 300) / 1e300 : m * std::pow(10.0, k);
      if (v > 0 && std::isfinite(v) && v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) {
        ticks.push_back(v);
      }
    }
  }
  return ticks;
}

namespace {

// ceil(-log10(x) - 1e-9) clamped to [0, most]; 0 for an x that is not positive and finite.
int decimals_for(double x, int most) {
  if (!(x > 0) || !std::isfinite(x)) return 0;
  return static_cast<int>(
      std::clamp(std::ceil(-std::log10(x) - 1e-9), 0.0, static_cast<double>(most)));
}

}  // namespace

std::string tick_label(double value, double step) {
  if (value == 0.0 || !std::isfinite(value)) return value == 0.0 ? "0" : "—";
  const double mag = std::abs(value);
  if (mag >= 1e6 || mag < 1e-3) {
    const int e = static_cast<int>(std::floor(std::log10(mag) + 1e-9));
    // Below 1e-290 the power of ten is denormal or 0: divide by it in two steps.
    const auto in_units = [e](double v) {
      return e < -290 ? v * 1e300 / std::pow(10.0, e + 300) : v / std::pow(10.0, e);
    };
    const double mantissa = in_units(value);
    const double rel_step = in_units(std::abs(step));
    const int decimals = decimals_for(rel_step, 4);
    std::string m = fmt::format("{:.{}f}", mantissa, decimals);
    if (m == "1") return "10" + superscript(e);
    return m + "×10" + superscript(e);
  }
  const int decimals = decimals_for(std::abs(step), 6);
  return group_thousands(fmt::format("{:.{}f}", value, decimals));
}

namespace detail {

ScaledAxis scale_axis(const Axis& a, std::vector<double> data) {
  ScaledAxis s;
  s.scale = a.scale;
  std::erase_if(data, [&](double v) { return !usable(v, a.scale); });
  double lo = data.empty() ? (a.scale == Scale::log ? 1.0 : 0.0) : *std::ranges::min_element(data);
  double hi = data.empty() ? (a.scale == Scale::log ? 10.0 : 1.0) : *std::ranges::max_element(data);
  if (a.include_zero && a.scale == Scale::linear) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  if (a.min) lo = *a.min;
  if (a.max) hi = *a.max;
  if (!(hi > lo)) widen_degenerate(lo, hi, a.scale);
  if (!a.ticks.empty()) {
    s.lo = lo;
    s.hi = hi;
    for (const Tick& t : a.ticks) {
      if (usable(t.value, a.scale) && t.value >= lo && t.value <= hi) s.ticks.push_back(t);
    }
    return s;
  }
  if (a.scale == Scale::log) {
    // Short ranges end on a 1-2-5 value, longer ones on whole decades.
    const bool fine = std::log10(hi / lo) < 2.5;
    if (!a.min) lo = log_round(lo, false, fine);
    if (!a.max) hi = log_round(hi, true, fine);
    if (!(hi > lo)) hi = std::min(lo * 10.0, kHuge);
    if (!(hi > lo)) widen_degenerate(lo, hi, a.scale);
    for (double v : log_ticks(lo, hi)) s.ticks.push_back({v, tick_label(v, v)});
  } else {
    const std::vector<double> ticks = linear_ticks(lo, hi);
    const double step = ticks[1] / 2 - ticks[0] / 2;  // half the step (finite at any range)
    // The axis ends on the outer ticks, which cover the data unless a tick beyond the
    // largest double was left out (then the axis ends at the data).
    if (!a.min && ticks.front() <= lo + step) lo = ticks.front();
    if (!a.max && ticks.back() >= hi - step) hi = ticks.back();
    for (double v : ticks) {
      if (v >= lo - 2e-9 * step && v <= hi + 2e-9 * step)
        s.ticks.push_back({v, tick_label(v, 2 * step)});
    }
  }
  s.lo = lo;
  s.hi = hi;
  return s;
}
}  // namespace detail

}  // namespace servolife::svg
