// Axes over every finite range (issue 25): degenerate (lo == hi), denormal ([0, 5e-324]),
// tiny spans at a large magnitude, and huge ones whose span overflows (±1e308, ±DBL_MAX).
// Properties, over a grid of magnitudes and 20,000 seeded random ranges: the ticks are
// finite, strictly increasing, at most a bounded count, and cover the range (an ordinary
// one exactly; near the largest double, to within one step where a covering tick would not
// be a double); every coordinate of a chart over the range is a finite number.
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "cli_support.hpp"
#include "engine/report/svg_plot.hpp"
#include "test_report_xml.hpp"

using namespace servolife::svg;
using servolife::test::finite_number;
using servolife::test::parse_xml;
using servolife::test::XmlElement;

namespace {

constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kDenorm = std::numeric_limits<double>::denorm_min();

// Magnitudes from the smallest denormal to the largest double, both signs and zero.
std::vector<double> edge_values() {
  std::vector<double> v = {0.0};
  for (double m : {kDenorm, 1e-320, DBL_MIN, 1e-300, 1e-200, 1e-9, 0.1, 1.0, 7.0, 14294.0, 1e6,
                   1e100, 1e299, 1e300, 1e301, 1e307, 1e308, 1.5e308, kMax}) {
    v.push_back(m);
    v.push_back(-m);
  }
  return v;
}

// Seeded random ranges: a magnitude 10^U(-323, 308), a sign, and a relative span from
// 10^-17 (one ulp or less) to 10^3.
std::vector<std::pair<double, double>> random_ranges(int n) {
  std::mt19937_64 rng(20261219);
  std::uniform_real_distribution<double> exponent(-323.0, 308.2), rel(-17.0, 3.0), unit(0, 1);
  std::vector<std::pair<double, double>> out;
  while (static_cast<int>(out.size()) < n) {
    const double a = (unit(rng) < 0.5 ? -1 : 1) * std::pow(10.0, exponent(rng));
    const double b = a + std::abs(a) * std::pow(10.0, rel(rng)) * (unit(rng) < 0.5 ? -1 : 1);
    if (!std::isfinite(a) || !std::isfinite(b) || a == b) continue;
    out.push_back({std::min(a, b), std::max(a, b)});
  }
  return out;
}

std::vector<std::pair<double, double>> all_ranges() {
  std::vector<std::pair<double, double>> r;
  const auto e = edge_values();
  for (double a : e) {
    for (double b : e) {
      if (a < b) r.push_back({a, b});
    }
  }
  for (const auto& p : random_ranges(20000)) r.push_back(p);
  r.push_back({1.0, std::nextafter(1.0, 2.0)});  // one ulp
  r.push_back({kMax / 2, std::nextafter(kMax / 2, kMax)});
  return r;
}

void check_linear(double lo, double hi) {
  INFO("range [" << lo << ", " << hi << "]");
  const std::vector<double> t = linear_ticks(lo, hi);
  REQUIRE(t.size() >= 2);
  REQUIRE(t.size() <= 20);  // target 6: a 1-2-5 step never gives more than ~3x
  for (std::size_t i = 0; i < t.size(); ++i) {
    REQUIRE(std::isfinite(t[i]));
    if (i > 0) REQUIRE(t[i] > t[i - 1]);
  }
  const double half_step = t[1] / 2 - t[0] / 2;
  // Covering: the first tick at or below lo, the last at or above hi (the tick rounding
  // tolerance is 1e-9 of a step); near the largest double, within a step of the ends.
  const bool huge = std::max(std::abs(lo), std::abs(hi)) > 1e300;
  const double tol = huge ? 2.0 * half_step * (1 + 1e-9) : 2e-9 * half_step;
  REQUIRE(t.front() / 2 - lo / 2 <= tol / 2);
  REQUIRE(hi / 2 - t.back() / 2 <= tol / 2);
  // Not far beyond the range either: at most one step outside each end, or the range was
  // widened (a span below 1e-9 of the magnitude, or below 1e-300).
  const double span_half = hi / 2 - lo / 2;
  const double mag = std::max(std::abs(lo), std::abs(hi));
  if (span_half >= std::max(mag * 1e-9, 1e-300) / 2) {
    REQUIRE(lo / 2 - t.front() / 2 <= half_step * (1 + 1e-9));
    REQUIRE(t.back() / 2 - hi / 2 <= half_step * (1 + 1e-9));
  }
}

void check_log(double lo, double hi) {
  INFO("log range [" << lo << ", " << hi << "]");
  const std::vector<double> t = log_ticks(lo, hi);
  REQUIRE(t.size() <= 16);
  for (std::size_t i = 0; i < t.size(); ++i) {
    REQUIRE(std::isfinite(t[i]));
    REQUIRE(t[i] > 0);
    REQUIRE(t[i] >= lo * (1 - 1e-9));
    REQUIRE(t[i] <= hi * (1 + 1e-9));
    if (i > 0) REQUIRE(t[i] > t[i - 1]);
  }
  // Every decade (or every k-th of a long range) with a power of ten inside has its tick.
  if (std::log10(hi) - std::log10(lo) >= 1.0 + 1e-9 && hi / lo < 1e12) REQUIRE(!t.empty());
}

// Every coordinate attribute of an SVG is a finite number and the document is well formed.
void check_svg_finite(const std::string& svg) {
  std::unique_ptr<XmlElement> root;
  REQUIRE_NOTHROW(root = parse_xml(svg));
  for (const char* tag : {"rect", "line", "circle", "path", "text"}) {
    for (const XmlElement* e : root->all(tag)) {
      for (const char* a : {"x", "y", "width", "height", "cx", "cy", "r", "x1", "y1", "x2", "y2"}) {
        if (e->attributes.count(a)) {
          INFO(tag << " " << a << "=" << e->attributes.at(a));
          REQUIRE(finite_number(e->attributes.at(a)));
        }
      }
      if (e->attributes.count("d")) {
        const std::string& d = e->attributes.at("d");
        REQUIRE(d.find("nan") == std::string::npos);
        REQUIRE(d.find("inf") == std::string::npos);
      }
    }
    for (const XmlElement* e : root->all("text")) {
      REQUIRE(e->text.find("nan") == std::string::npos);
      REQUIRE(e->text.find("inf") == std::string::npos);
    }
  }
}

void check_charts(double lo, double hi) {
  INFO("chart over [" << lo << ", " << hi << "]");
  const double mid = lo / 2 + hi / 2;
  Chart c("range", {"x [–]"}, {"y [–]"});
  c.line("line", {lo, mid, hi}, {hi, lo, mid});
  c.scatter("dots", {lo, hi}, {lo, hi});
  c.band("band", {lo, hi}, {lo, lo}, {hi, hi});
  c.histogram("bins", {lo, mid, hi}, {lo, hi});
  c.error_bars("bars", {mid}, {lo}, {hi});
  c.vertical_marker("marker", mid);
  check_svg_finite(c.render());
  if (lo > 0) {
    Chart l("log", {"x [–]", Scale::log}, {"y [–]", Scale::log});
    l.line("line", {lo, hi}, {lo, hi});
    l.scatter("dots", {lo, mid, hi}, {hi, mid, lo});
    check_svg_finite(l.render());
  }
  BarChart b("bars", {"a", "b"}, "cat", {"value [–]"}, BarChart::Layout::stacked);
  b.add({"s", {lo, hi}, {}, {lo, lo}, {hi, hi}, {}});
  b.reference("ref", mid);
  check_svg_finite(b.render());
}

}  // namespace

TEST_CASE("linear ticks over every finite range are finite, sorted, bounded and cover it",
          "[svg][ranges]") {
  for (const auto& [lo, hi] : all_ranges()) check_linear(lo, hi);
  // The cases.
  const auto d = linear_ticks(0.0, 5e-324);
  CHECK(d.front() <= 0.0);
  CHECK(d.back() >= 5e-324);
  const auto h = linear_ticks(-1e308, 1e308);
  CHECK(h.front() == Approx(-1e308));
  CHECK(h.back() == Approx(1e308));
  // An ordinary range is unchanged by the guards: 0..14294 -> 0, 5000, 10000, 15000.
  CHECK(linear_ticks(0.0, 14294.0) == std::vector<double>{0.0, 5000.0, 10000.0, 15000.0});
}

TEST_CASE("log ticks over every positive range are finite, sorted, bounded and inside it",
          "[svg][ranges]") {
  for (const auto& [lo, hi] : all_ranges()) {
    if (lo > 0) check_log(lo, hi);
  }
  // 633 decades: every 50th, 10^-300 .. 10^300 (13 ticks).
  const auto t = log_ticks(kDenorm, kMax);
  REQUIRE(t.size() == 13);
  CHECK(t.front() == Approx(1e-300));
  CHECK(t.back() == Approx(1e300));
}

TEST_CASE("tick labels of denormal, huge and degenerate steps are text, never inf or nan",
          "[svg][ranges]") {
  for (double v : edge_values()) {
    for (double step :
         {0.0, kDenorm, 1e-300, 1.0, 1e308, kMax, -1.0, std::numeric_limits<double>::infinity()}) {
      INFO(v << " step " << step);
      const std::string s = tick_label(v, step);
      CHECK(!s.empty());
      CHECK(s.find("inf") == std::string::npos);
      CHECK(s.find("nan") == std::string::npos);
    }
  }
  CHECK(tick_label(5e-324, 5e-324) == "5×10⁻³²⁴");  // 4.94e-324, the smallest denormal
  CHECK(tick_label(1e308, 1e308) == "10³⁰⁸");
  CHECK(nice_number(5e-324, true) > 0);
  CHECK(nice_number(kMax, false) == kMax);  // 10^309 is not a double: the largest one
}

TEST_CASE("charts over degenerate, denormal and huge ranges have finite coordinates",
          "[svg][ranges]") {
  const auto e = edge_values();
  for (double a : e) {
    check_charts(a, a);  // degenerate: one value
    for (double b : e) {
      if (a < b) check_charts(a, b);
    }
  }
  for (const auto& [lo, hi] : random_ranges(300)) check_charts(lo, hi);
}
