#pragma once
// The axes of the SVG charts: an axis fixed to a pixel range, with its range and ticks taken
// from the data (or fixed), for svg_plot.cpp. Internal to engine/report/; the tick helpers
// (nice_number, linear_ticks, log_ticks, tick_label) are public in svg_plot.hpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/report/svg_plot.hpp"

namespace servolife::svg::detail {

inline constexpr double kFar = 1e7;  // [px]: farther than any screen, finite after px()
inline constexpr double kHuge = std::numeric_limits<double>::max();

inline bool usable(double v, Scale s) {
  return std::isfinite(v) && (s == Scale::linear || v > 0.0);
}

// An axis fixed to a pixel range: its data range, scale and ticks.
struct ScaledAxis {
  double lo = 0, hi = 1;
  Scale scale = Scale::linear;
  std::vector<Tick> ticks;
  double p0 = 0, p1 = 1;  // pixel positions of lo and hi

  double t(double v) const { return scale == Scale::log ? std::log10(v) : v; }
  // Halves, so that a span beyond the largest double (lo = -1e308, hi = 1e308) stays finite
  // (exact otherwise: halving commutes with rounding); the pixel is kept within +-kFar so that
  // a point far outside a fixed range still has a finite coordinate (the clip path hides it).
  double map(double v) const {
    const double f = (t(v) / 2 - t(lo) / 2) / (t(hi) / 2 - t(lo) / 2);
    return std::clamp(p0 + f * (p1 - p0), -kFar, kFar);
  }
  double clamp_map(double v) const {
    const double p = map(std::clamp(v, lo, hi));
    return p;
  }
  bool contains(double v) const { return usable(v, scale) && v >= lo && v <= hi; }
};

// The axis of `a` over the usable values of `data` (or a's fixed range), with nice ticks (or
// a's explicit ones); its pixel range p0, p1 is the caller's to set.
ScaledAxis scale_axis(const Axis& a, std::vector<double> data);

}  // namespace servolife::svg::detail
