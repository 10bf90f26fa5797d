#pragma once
// A small SVG chart builder for self-contained reports: linear and log axes with nice ticks,
// axis labels with units, lines, bands, step lines, scatter, histograms, and category charts
// (grouped/stacked bars, bars with whisker intervals, horizontal bars for tornado charts),
// with legends. Output is plain SVG 1.1 markup (no scripts, no external resources), every
// text escaped; coordinates are finite numbers (non-finite data points are dropped).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace servolife::svg {

// Size of the report's charts (report_charts.cpp, report_studies.cpp), in px.
inline constexpr int kReportChartWidth = 600;
inline constexpr int kReportChartHeight = 340;

// Text escaped for XML character data and attribute values (& < > " ').
std::string escape_xml(std::string_view text);

// The "nice" number (1, 2, 5 × 10^k) nearest to x (round) or not below x (ceil), x > 0.
double nice_number(double x, bool round);

// Tick positions at a nice (1, 2, 5 × 10^k) step covering [lo, hi] (lo < hi), about `target`
// of them with little axis beyond the data; the first and last tick lie on or outside the
// range (so the axis ends on a tick).
std::vector<double> linear_ticks(double lo, double hi, int target = 6);
// Ticks of a log axis over [lo, hi] (0 < lo < hi): the decades inside; 1-2-5 per decade
// when the range spans fewer than three decades.
std::vector<double> log_ticks(double lo, double hi);
// A tick label: `step` sets the decimals (0.25 -> "0.25"); large/small magnitudes use
// powers of ten ("1e+05" style is avoided: "100 000" and "1×10⁻⁶").
std::string tick_label(double value, double step);

enum class Scale { linear, log };

struct Tick {
  double value;
  std::string label;
};

struct Axis {
  std::string label;  // with its unit, e.g. "life N [flights]"
  Scale scale = Scale::linear;
  std::optional<double> min, max;  // fixed range; otherwise from the data (+ nice ticks)
  bool include_zero = false;       // linear autoscale: extend the range to 0
  std::vector<Tick> ticks;         // explicit ticks (value in data units) instead of nice ones

  Axis() = default;
  Axis(std::string axis_label, Scale axis_scale = Scale::linear)
      : label(std::move(axis_label)), scale(axis_scale) {}
  Axis& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  Axis& from_zero() {
    include_zero = true;
    return *this;
  }
  Axis& with_ticks(std::vector<Tick> t) {
    ticks = std::move(t);
    return *this;
  }
};

struct Style {
  std::string color = "#1f77b4";
  double width = 1.8;    // stroke width [px]
  std::string dash;      // SVG dash array, e.g. "6 3"; empty = solid
  double opacity = 1.0;  // fill opacity for bands and bars
  double marker = 3.0;   // scatter marker radius [px]
  bool in_legend = true;
};

// The default colour cycle (colour-blind-safe Okabe-Ito order).
const std::string& palette(std::size_t i);

// An x-y chart with continuous axes.
class Chart {
 public:
  Chart(std::string title, Axis x, Axis y);

  void line(std::string name, std::vector<double> x, std::vector<double> y, Style s = {});
  // A right-continuous step function: y[i] holds on [x[i], x[i+1]).
  void step_line(std::string name, std::vector<double> x, std::vector<double> y, Style s = {});
  // A filled band between lower and upper; `step` draws it as a step band.
  void band(std::string name, std::vector<double> x, std::vector<double> lower,
            std::vector<double> upper, Style s = {}, bool step = false);
  void scatter(std::string name, std::vector<double> x, std::vector<double> y, Style s = {});
  // Vertical error bars at x from lower to upper (with caps), e.g. intervals at sample sizes.
  void error_bars(std::string name, std::vector<double> x, std::vector<double> lower,
                  std::vector<double> upper, Style s = {});
  // Bars between consecutive edges (counts.size() == edges.size() - 1).
  void histogram(std::string name, std::vector<double> edges, std::vector<double> counts,
                 Style s = {});
  // A labelled vertical reference line (e.g. the horizon).
  void vertical_marker(std::string name, double x, Style s = {});

  std::string render(int width = 760, int height = 380) const;

 private:
  enum class Kind { line, step, band, scatter, error_bars, bars, vmarker };
  struct Series {
    Kind kind;
    std::string name;
    std::vector<double> x, y, y2;  // y2: upper (band, error bars)
    Style style;
    bool step = false;
  };
  std::string title_;
  Axis x_, y_;
  std::vector<Series> series_;
};

// A chart over named categories: bars per series, grouped side by side or stacked, optional
// whiskers (interval per bar), vertical or horizontal (categories down the side, as in a
// tornado chart: a series' bar spans from `from[i]` to `values[i]`).
struct BarSeries {
  std::string name;
  std::vector<double> values;
  std::vector<double> from;          // bar start per category (empty: 0, or the stack top)
  std::vector<double> lower, upper;  // whisker interval per category (empty: none)
  Style style;
};

class BarChart {
 public:
  enum class Layout { grouped, stacked, overlaid };
  BarChart(std::string title, std::vector<std::string> categories, std::string category_label,
           Axis value_axis, Layout layout = Layout::grouped, bool horizontal = false);
  void add(BarSeries s);
  // A reference value drawn across the bars (e.g. the nominal output of a tornado chart).
  void reference(std::string name, double value);
  std::string render(int width = 760, int height = 380) const;

 private:
  // Each bar's [start, end] in value units per series and category (stacked where asked).
  std::vector<std::vector<std::pair<double, double>>> bar_spans() const;

  std::string title_;
  std::vector<std::string> categories_;
  std::string category_label_;
  Axis value_;
  Layout layout_;
  bool horizontal_;
  std::vector<BarSeries> series_;
  std::optional<std::pair<std::string, double>> reference_;
};

}  // namespace servolife::svg
