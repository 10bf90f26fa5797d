#include "engine/report/svg_plot.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "engine/report/svg_axis.hpp"

namespace servolife::svg {

namespace {

using detail::scale_axis;
using detail::ScaledAxis;
using detail::usable;

constexpr const char* kFont =
    "system-ui, -apple-system, 'Segoe UI', Roboto, 'Helvetica Neue', 'DejaVu Sans', Arial, "
    "sans-serif";
constexpr double kCharWidth = 6.6;  // average glyph width at 12 px [px], for layout estimates
constexpr const char* kAxisColor = "#444";
constexpr const char* kGridColor = "#e3e3e3";

// Coordinates with two decimals: enough at screen resolution, and finite by construction.
std::string px(double v) {
  assert(std::isfinite(v));
  return fmt::format("{:.2f}", v);
}

double text_width(std::string_view s, double font_px = 12.0) {
  std::size_t glyphs = 0;
  for (unsigned char c : s) glyphs += (c & 0xC0) != 0x80;  // count UTF-8 code points
  return static_cast<double>(glyphs) * kCharWidth * font_px / 12.0;
}

std::string text(double x, double y, std::string_view s, std::string_view attrs = "") {
  return fmt::format("<text x=\"{}\" y=\"{}\"{}{}>{}</text>\n", px(x), px(y),
                     attrs.empty() ? "" : " ", attrs, escape_xml(s));
}

std::string line_segment(double x0, double y0, double x1, double y1, std::string_view stroke,
                         double width, std::string_view dash = "") {
  return fmt::format(
      "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"{}/>\n",
      px(x0), px(y0), px(x1), px(y1), stroke, width,
      dash.empty() ? "" : fmt::format(" stroke-dasharray=\"{}\"", dash));
}

std::string rect(double x, double y, double w, double h, std::string_view fill, double opacity,
                 std::string_view extra = "") {
  return fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" fill-opacity=\"{}\"{}/>\n",
      px(x), px(y), px(std::max(w, 0.0)), px(std::max(h, 0.0)), fill, opacity, extra);
}

// A stable id for a chart's clip path (several charts share one HTML document).
std::string clip_id(std::string_view title, int width, int height) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : title) h = (h ^ c) * 1099511628211ull;
  h = (h ^ static_cast<std::uint64_t>(width * 7919 + height)) * 1099511628211ull;
  return fmt::format("clip{:016x}", h);
}

struct LegendEntry {
  std::string name;
  std::string swatch;  // "line", "band", "dot"
  Style style;
};

// Legend laid out in rows under the title; returns the markup and the height it takes.
std::pair<std::string, double> legend(const std::vector<LegendEntry>& entries, double x0, double y0,
                                      double width) {
  std::string out;
  double x = x0, y = y0;
  bool any = false;
  for (const auto& e : entries) {
    const double w = 28 + text_width(e.name) + 18;
    if (x + w > x0 + width && x > x0) {
      x = x0;
      y += 18;
    }
    any = true;
    const Style& s = e.style;
    if (e.swatch == "line") {
      out += line_segment(x, y, x + 22, y, s.color, s.width, s.dash);
    } else if (e.swatch == "dot") {
      out += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\"/>\n", px(x + 11), px(y),
                         s.marker, s.color);
    } else {
      out += rect(x, y - 6, 22, 12, s.color, std::max(s.opacity, 0.35));
    }
    out += text(x + 28, y + 4, e.name, "font-size=\"12\" fill=\"#222\"");
    x += w;
  }
  if (!any) return {"", 0.0};
  return {"<g class=\"legend\">\n" + out + "</g>\n", y - y0 + 22};
}

std::string svg_open(int width, int height, std::string_view title) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\" font-family=\"{2}\" role=\"img\" aria-label=\"{3}\">\n<title>{3}</title>\n"
      "<rect x=\"0\" y=\"0\" width=\"{0}\" height=\"{1}\" fill=\"#ffffff\"/>\n",
      width, height, kFont, escape_xml(title));
}

std::string chart_title(std::string_view title) {
  return text(12, 20, title, "font-size=\"14\" font-weight=\"600\" fill=\"#111\"");
}

// Grid lines, tick labels and the axis label of a horizontal (x) or vertical (y) axis.
std::string draw_axis(const ScaledAxis& a, bool is_x, std::string_view label, double other0,
                      double other1) {
  std::string out;
  double last = -1e300, last_half_width = 0;
  for (const Tick& t : a.ticks) {
    const double p = a.map(t.value);
    // Labels that would touch the previous one are left out (dense explicit ticks).
    const double half_width = is_x ? text_width(t.label, 11) / 2 : 7;
    if (std::abs(p - last) < last_half_width + half_width + 6) continue;
    last = p;
    last_half_width = half_width;
    if (is_x) {
      out += line_segment(p, other0, p, other1, kGridColor, 1);
      out += line_segment(p, other0, p, other0 + 4, kAxisColor, 1);
      out += text(p, other0 + 17, t.label, "font-size=\"11\" fill=\"#333\" text-anchor=\"middle\"");
    } else {
      out += line_segment(other0, p, other1, p, kGridColor, 1);
      out += line_segment(other0 - 4, p, other0, p, kAxisColor, 1);
      out += text(other0 - 7, p + 4, t.label, "font-size=\"11\" fill=\"#333\" text-anchor=\"end\"");
    }
  }
  if (is_x) {
    out += line_segment(a.p0, other0, a.p1, other0, kAxisColor, 1);
    out += text((a.p0 + a.p1) / 2, other0 + 36, label,
                "font-size=\"12\" fill=\"#222\" text-anchor=\"middle\"");
  } else {
    out += line_segment(other0, a.p0, other0, a.p1, kAxisColor, 1);
  }
  return out;
}

std::string y_label(double x, double yc, std::string_view label) {
  return fmt::format(
      "<text x=\"{0}\" y=\"{1}\" transform=\"rotate(-90 {0} {1})\" font-size=\"12\" "
      "fill=\"#222\" text-anchor=\"middle\">{2}</text>\n",
      px(x), px(yc), escape_xml(label));
}

double widest_label(const std::vector<Tick>& ticks) {
  double w = 0;
  for (const Tick& t : ticks) w = std::max(w, text_width(t.label, 11));
  return w;
}

// Polyline path through the usable points, broken where a point is unusable.
std::string path_data(const std::vector<double>& x, const std::vector<double>& y,
                      const ScaledAxis& ax, const ScaledAxis& ay) {
  std::string d;
  bool pen_down = false;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!usable(x[i], ax.scale) || !usable(y[i], ay.scale)) {
      pen_down = false;
      continue;
    }
    d += fmt::format("{}{} {} ", pen_down ? "L" : "M", px(ax.map(x[i])), px(ay.map(y[i])));
    pen_down = true;
  }
  if (!d.empty()) d.pop_back();
  return d;
}

// Step-expanded copy: (x0,y0) (x1,y0) (x1,y1) (x2,y1) ...
void expand_steps(std::vector<double>& x, std::vector<double>& y) {
  std::vector<double> sx, sy;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (i > 0) {
      sx.push_back(x[i]);
      sy.push_back(y[i - 1]);
    }
    sx.push_back(x[i]);
    sy.push_back(y[i]);
  }
  x = std::move(sx);
  y = std::move(sy);
}

}  // namespace

std::string escape_xml(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        // XML 1.0 forbids most control characters; drop them.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\n' || c == '\t') out += c;
    }
  }
  return out;
}

const std::string& palette(std::size_t i) {
  static const std::vector<std::string> kColors = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                   "#E69F00", "#56B4E9", "#F0E442", "#000000"};
  return kColors[i % kColors.size()];
}

Chart::Chart(std::string title, Axis x, Axis y)
    : title_(std::move(title)), x_(std::move(x)), y_(std::move(y)) {}

void Chart::line(std::string name, std::vector<double> x, std::vector<double> y, Style s) {
  series_.push_back({Kind::line, std::move(name), std::move(x), std::move(y), {}, s});
}

void Chart::step_line(std::string name, std::vector<double> x, std::vector<double> y, Style s) {
  series_.push_back({Kind::step, std::move(name), std::move(x), std::move(y), {}, s});
}

void Chart::band(std::string name, std::vector<double> x, std::vector<double> lower,
                 std::vector<double> upper, Style s, bool step) {
  series_.push_back(
      {Kind::band, std::move(name), std::move(x), std::move(lower), std::move(upper), s, step});
}

void Chart::scatter(std::string name, std::vector<double> x, std::vector<double> y, Style s) {
  series_.push_back({Kind::scatter, std::move(name), std::move(x), std::move(y), {}, s});
}

void Chart::error_bars(std::string name, std::vector<double> x, std::vector<double> lower,
                       std::vector<double> upper, Style s) {
  series_.push_back(
      {Kind::error_bars, std::move(name), std::move(x), std::move(lower), std::move(upper), s});
}

void Chart::histogram(std::string name, std::vector<double> edges, std::vector<double> counts,
                      Style s) {
  assert(edges.size() == counts.size() + 1 || counts.empty());
  series_.push_back({Kind::bars, std::move(name), std::move(edges), std::move(counts), {}, s});
}

void Chart::vertical_marker(std::string name, double x, Style s) {
  series_.push_back({Kind::vmarker, std::move(name), {x}, {}, {}, s});
}

namespace {

// The mapped axes and the vertical extent of a chart's plot area.
struct Plot {
  const ScaledAxis& ax;
  const ScaledAxis& ay;
  double top, bottom;
};

using Values = std::vector<double>;

std::string draw_line(Values x, Values y, const Style& st, bool step, const Plot& p) {
  if (step) expand_steps(x, y);
  const std::string d = path_data(x, y, p.ax, p.ay);
  if (d.empty()) return "";
  return fmt::format(
      "<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" "
      "stroke-linejoin=\"round\"{}/>\n",
      d, st.color, st.width,
      st.dash.empty() ? "" : fmt::format(" stroke-dasharray=\"{}\"", st.dash));
}

// The area between lo and hi: along hi forwards, back along lo, closed.
std::string draw_band(Values x, Values lo, Values hi, const Style& st, bool step, const Plot& p) {
  if (step) {
    Values x2 = x;
    expand_steps(x, lo);
    expand_steps(x2, hi);
  }
  std::string d;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!usable(x[i], p.ax.scale) || !usable(hi[i], p.ay.scale)) continue;
    d += fmt::format("{}{} {} ", d.empty() ? "M" : "L", px(p.ax.map(x[i])),
                     px(p.ay.clamp_map(hi[i])));
  }
  for (std::size_t i = x.size(); i-- > 0;) {
    if (!usable(x[i], p.ax.scale) || !usable(lo[i], p.ay.scale) || d.empty()) continue;
    d += fmt::format("L{} {} ", px(p.ax.map(x[i])), px(p.ay.clamp_map(lo[i])));
  }
  if (d.empty()) return "";
  return fmt::format("<path d=\"{}Z\" fill=\"{}\" fill-opacity=\"{}\" stroke=\"none\"/>\n", d,
                     st.color, st.opacity);
}

std::string draw_scatter(const Values& x, const Values& y, const Style& st, const Plot& p) {
  std::string out;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!p.ax.contains(x[i]) || !p.ay.contains(y[i])) continue;
    out += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\" fill-opacity=\"{}\"/>\n",
                       px(p.ax.map(x[i])), px(p.ay.map(y[i])), st.marker, st.color, st.opacity);
  }
  return out;
}

std::string draw_error_bars(const Values& x, const Values& lo, const Values& hi, const Style& st,
                            const Plot& p) {
  std::string out;
  for (std::size_t i = 0; i < x.size() && i < lo.size(); ++i) {
    if (!p.ax.contains(x[i]) || !usable(lo[i], p.ay.scale) || !usable(hi[i], p.ay.scale)) {
      continue;
    }
    const double xp = p.ax.map(x[i]), y0 = p.ay.clamp_map(lo[i]), y1 = p.ay.clamp_map(hi[i]);
    out += line_segment(xp, y0, xp, y1, st.color, st.width);
    out += line_segment(xp - 4, y0, xp + 4, y0, st.color, st.width);
    out += line_segment(xp - 4, y1, xp + 4, y1, st.color, st.width);
  }
  return out;
}

// Histogram bars from the axis base (0, or the bottom of a log axis) to each count.
std::string draw_bins(const Values& edges, const Values& counts, const Style& st, const Plot& p) {
  std::string out;
  const double base = p.ay.clamp_map(p.ay.scale == Scale::log ? p.ay.lo : std::max(p.ay.lo, 0.0));
  for (std::size_t i = 0; i + 1 < edges.size() && i < counts.size(); ++i) {
    if (!usable(edges[i], p.ax.scale) || !usable(edges[i + 1], p.ax.scale) ||
        !usable(counts[i], p.ay.scale)) {
      continue;
    }
    const double x0 = p.ax.clamp_map(edges[i]), x1 = p.ax.clamp_map(edges[i + 1]);
    const double yv = p.ay.clamp_map(counts[i]);
    out += rect(x0, std::min(yv, base), x1 - x0, std::abs(base - yv), st.color, st.opacity,
                " stroke=\"#ffffff\" stroke-width=\"0.6\"");
  }
  return out;
}

std::string draw_vmarker(double x, const Style& st, const Plot& p) {
  if (!p.ax.contains(x)) return "";
  const double xp = p.ax.map(x);
  return line_segment(xp, p.top, xp, p.bottom, st.color, st.width,
                      st.dash.empty() ? "5 4" : st.dash);
}

// An interval from w0 to w1 (pixels along the value axis) with caps, across a bar's centre.
std::string whisker(double centre, double w0, double w1, double cap, bool horizontal) {
  if (horizontal) {
    return line_segment(w0, centre, w1, centre, "#222", 1.3) +
           line_segment(w0, centre - cap, w0, centre + cap, "#222", 1.3) +
           line_segment(w1, centre - cap, w1, centre + cap, "#222", 1.3);
  }
  return line_segment(centre, w0, centre, w1, "#222", 1.3) +
         line_segment(centre - cap, w0, centre + cap, w0, "#222", 1.3) +
         line_segment(centre - cap, w1, centre + cap, w1, "#222", 1.3);
}

}  // namespace

std::string Chart::render(int width, int height) const {
  std::vector<double> xs, ys;
  for (const Series& s : series_) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
    ys.insert(ys.end(), s.y2.begin(), s.y2.end());
  }
  ScaledAxis ax = scale_axis(x_, xs);
  ScaledAxis ay = scale_axis(y_, ys);

  std::vector<LegendEntry> entries;
  for (const Series& s : series_) {
    if (s.name.empty() || !s.style.in_legend) continue;
    const bool area = s.kind == Kind::band || s.kind == Kind::bars;
    entries.push_back({s.name, area ? "band" : s.kind == Kind::scatter ? "dot" : "line", s.style});
  }
  const double left = 30 + widest_label(ay.ticks) + 10;
  const double right = width - 28.0;
  auto [legend_svg, legend_h] = legend(entries, left, 40, right - left);
  const double top = 34 + legend_h + 6;
  const double bottom = height - 48.0;
  ax.p0 = left;
  ax.p1 = right;
  ay.p0 = bottom;
  ay.p1 = top;

  std::string out = svg_open(width, height, title_) + chart_title(title_) + legend_svg;
  out += draw_axis(ay, false, y_.label, left, right);
  out += draw_axis(ax, true, x_.label, bottom, top);
  out += y_label(14, (top + bottom) / 2, y_.label);
  const std::string id = clip_id(title_, width, height);
  out += fmt::format(
      "<clipPath id=\"{}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>\n<g "
      "class=\"data\" clip-path=\"url(#{})\">\n",
      id, px(left), px(top - 2), px(right - left), px(bottom - top + 4), id);
  const Plot plot{ax, ay, top, bottom};
  for (const Series& s : series_) {
    switch (s.kind) {
      case Kind::line:
        out += draw_line(s.x, s.y, s.style, false, plot);
        break;
      case Kind::step:
        out += draw_line(s.x, s.y, s.style, true, plot);
        break;
      case Kind::band:
        out += draw_band(s.x, s.y, s.y2, s.style, s.step, plot);
        break;
      case Kind::scatter:
        out += draw_scatter(s.x, s.y, s.style, plot);
        break;
      case Kind::error_bars:
        out += draw_error_bars(s.x, s.y, s.y2, s.style, plot);
        break;
      case Kind::bars:
        out += draw_bins(s.x, s.y, s.style, plot);
        break;
      case Kind::vmarker:
        out += draw_vmarker(s.x[0], s.style, plot);
        break;
    }
  }
  out += "</g>\n</svg>\n";
  return out;
}

BarChart::BarChart(std::string title, std::vector<std::string> categories,
                   std::string category_label, Axis value_axis, Layout layout, bool horizontal)
    : title_(std::move(title)),
      categories_(std::move(categories)),
      category_label_(std::move(category_label)),
      value_(std::move(value_axis)),
      layout_(layout),
      horizontal_(horizontal) {}

void BarChart::add(BarSeries s) {
  assert(s.values.size() == categories_.size());
  if (s.style.color == Style{}.color) s.style.color = palette(series_.size());
  series_.push_back(std::move(s));
}

void BarChart::reference(std::string name, double value) {
  reference_ = std::make_pair(std::move(name), value);
}

std::vector<std::vector<std::pair<double, double>>> BarChart::bar_spans() const {
  const std::size_t n = categories_.size();
  std::vector<std::vector<std::pair<double, double>>> spans(series_.size());
  std::vector<double> stack_top(n, 0.0);
  for (std::size_t k = 0; k < series_.size(); ++k) {
    const BarSeries& s = series_[k];
    for (std::size_t i = 0; i < n; ++i) {
      double start = !s.from.empty() ? s.from[i] : layout_ == Layout::stacked ? stack_top[i] : 0.0;
      double end = layout_ == Layout::stacked && s.from.empty() ? start + s.values[i] : s.values[i];
      if (!std::isfinite(start) || !std::isfinite(end)) start = end = 0.0;
      stack_top[i] = end;
      spans[k].push_back({start, end});
    }
  }
  return spans;
}

std::string BarChart::render(int width, int height) const {
  const std::size_t n = categories_.size();
  const auto spans = bar_spans();
  std::vector<double> values;
  for (std::size_t k = 0; k < series_.size(); ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      values.insert(values.end(), {spans[k][i].first, spans[k][i].second});
      if (!series_[k].lower.empty()) {
        values.insert(values.end(), {series_[k].lower[i], series_[k].upper[i]});
      }
    }
  }
  if (reference_) values.push_back(reference_->second);
  Axis value_axis = value_;
  if (value_axis.scale == Scale::linear && !value_axis.min) value_axis.include_zero = true;
  ScaledAxis av = scale_axis(value_axis, values);

  std::vector<LegendEntry> entries;
  for (const BarSeries& s : series_) {
    if (!s.name.empty() && s.style.in_legend) entries.push_back({s.name, "band", s.style});
  }
  if (reference_) entries.push_back({reference_->first, "line", Style{"#333", 1.2, "5 4"}});
  double cat_label_w = 0;
  for (const auto& c : categories_) cat_label_w = std::max(cat_label_w, text_width(c, 11));
  const double left = horizontal_ ? 30 + cat_label_w + 10 : 30 + widest_label(av.ticks) + 10;
  const double right = width - 28.0;
  auto [legend_svg, legend_h] = legend(entries, left, 40, right - left);
  const double top = 34 + legend_h + 6;
  const double bottom = height - 48.0;
  std::string out = svg_open(width, height, title_) + chart_title(title_) + legend_svg;

  // Category slots along the other axis.
  const double c0 = horizontal_ ? top : left, c1 = horizontal_ ? bottom : right;
  const double slot = (c1 - c0) / static_cast<double>(std::max<std::size_t>(n, 1));
  const bool grouped = layout_ == Layout::grouped && series_.size() > 1;
  const double group_w = slot * 0.72;
  const double bar_w = grouped ? group_w / static_cast<double>(series_.size()) : group_w;
  if (horizontal_) {
    av.p0 = left;
    av.p1 = right;
    out += draw_axis(av, true, value_.label, bottom, top);
    out += line_segment(left, top, left, bottom, kAxisColor, 1);
    out += y_label(14, (top + bottom) / 2, category_label_);
  } else {
    av.p0 = bottom;
    av.p1 = top;
    out += draw_axis(av, false, value_.label, left, right);
    out += line_segment(left, bottom, right, bottom, kAxisColor, 1);
    out += y_label(14, (top + bottom) / 2, value_.label);
    out += text((left + right) / 2, bottom + 36, category_label_,
                "font-size=\"12\" fill=\"#222\" text-anchor=\"middle\"");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double centre = c0 + slot * (static_cast<double>(i) + 0.5);
    if (horizontal_) {
      out += text(left - 7, centre + 4, categories_[i],
                  "font-size=\"11\" fill=\"#333\" text-anchor=\"end\"");
    } else {
      out += text(centre, bottom + 17, categories_[i],
                  "font-size=\"11\" fill=\"#333\" text-anchor=\"middle\"");
    }
  }
  out += "<g class=\"data\">\n";
  for (std::size_t k = 0; k < series_.size(); ++k) {
    const BarSeries& s = series_[k];
    for (std::size_t i = 0; i < n; ++i) {
      const double offset =
          grouped ? (static_cast<double>(k) - static_cast<double>(series_.size() - 1) / 2.0) * bar_w
                  : 0.0;
      const double centre = c0 + slot * (static_cast<double>(i) + 0.5) + offset;
      double a = av.clamp_map(std::max(spans[k][i].first, av.scale == Scale::log ? av.lo : -1e300));
      double b = av.clamp_map(spans[k][i].second);
      if (a > b) std::swap(a, b);
      const double half = bar_w / 2;
      out += horizontal_ ? rect(a, centre - half, b - a, bar_w, s.style.color, s.style.opacity)
                         : rect(centre - half, a, bar_w, b - a, s.style.color, s.style.opacity);
      if (s.lower.empty() || !std::isfinite(s.lower[i]) || !std::isfinite(s.upper[i])) continue;
      out += whisker(centre, av.clamp_map(s.lower[i]), av.clamp_map(s.upper[i]),
                     std::min(5.0, half * 0.6), horizontal_);
    }
  }
  if (reference_ && av.contains(reference_->second)) {
    const double p = av.map(reference_->second);
    out += horizontal_ ? line_segment(p, top, p, bottom, "#333", 1.2, "5 4")
                       : line_segment(left, p, right, p, "#333", 1.2, "5 4");
  }
  out += "</g>\n</svg>\n";
  return out;
}

}  // namespace servolife::svg
