#include "engine/report/charts.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <fmt/format.h>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <boost/math/statistics/bivariate_statistics.hpp>

#include "engine/config/model_setup.hpp"
#include "engine/deterministic/figures.hpp"
#include "engine/report/svg_plot.hpp"
#include "engine/util/input_error.hpp"

namespace servolife {

namespace {

const char* const kLife = "life N [flights]";

svg::Style colored(std::size_t i, double width = 1.8, std::string dash = "") {
  svg::Style s;
  s.color = svg::palette(i);
  s.width = width;
  s.dash = std::move(dash);
  return s;
}

svg::Style band_style(std::size_t i, double opacity = 0.22) {
  svg::Style s = colored(i);
  s.opacity = opacity;
  return s;
}

int confidence_percent(const nlohmann::json& s) {
  return static_cast<int>(std::lround(100 * json_number(s, "/confidence").value_or(0.9)));
}

std::vector<double> numbers(const nlohmann::json& array) {
  std::vector<double> v;
  for (const auto& x : array) v.push_back(x.is_number() ? x.get<double>() : std::nan(""));
  return v;
}

// The column `key` of an array of objects (NaN where absent).
std::vector<double> column(const nlohmann::json& rows, const std::string& pointer) {
  std::vector<double> v;
  for (const auto& r : rows) v.push_back(json_number(r, pointer).value_or(std::nan("")));
  return v;
}

// Empirical reliability: the Kaplan-Meier table when recorded, else the Clopper-Pearson grid.
struct Reliability {
  std::vector<double> flights, R, lower, upper;
  bool kaplan_meier = false;
};

// A Kaplan-Meier table has a step per distinct failure life (thousands); for drawing, keep
// the steps where R moved by at least 0.1 % (and the last), which no screen can tell apart.
Reliability thinned(const Reliability& r) {
  Reliability out;
  out.kaplan_meier = r.kaplan_meier;
  for (std::size_t i = 0; i < r.flights.size(); ++i) {
    const bool last = i + 1 == r.flights.size();
    if (!out.R.empty() && !last && std::abs(r.R[i] - out.R.back()) < 1e-3) continue;
    out.flights.push_back(r.flights[i]);
    out.R.push_back(r.R[i]);
    out.lower.push_back(r.lower[i]);
    out.upper.push_back(r.upper[i]);
  }
  return out;
}

Reliability empirical_reliability(const nlohmann::json& s) {
  Reliability r;
  if (const auto* km = json_array(s, "/kaplan_meier"); km && !km->empty()) {
    r.flights = column(*km, "/flights");
    r.R = column(*km, "/reliability");
    r.lower = column(*km, "/lower");
    r.upper = column(*km, "/upper");
    r.kaplan_meier = true;
    return thinned(r);
  }
  const nlohmann::json& g = s.at("reliability");
  r.flights = numbers(g.at("flights"));
  r.R = numbers(g.at("R"));
  r.lower = numbers(g.at("lower"));
  r.upper = numbers(g.at("upper"));
  return r;
}

std::vector<double> geometric_grid(double lo, double hi, int n) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  return x;
}

std::vector<double> linear_grid(double lo, double hi, int n) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(lo + (hi - lo) * i / (n - 1));
  return x;
}

const FittedLife* preferred_fit(const LifeFits& f) {
  for (const auto& fit : f.fits) {
    if ((fit.weibull ? "weibull" : "lognormal") == f.preferred) return &fit;
  }
  return f.fits.empty() ? nullptr : &f.fits.front();
}

ReportFigure reliability_figure(const ReportInputs& in, const LifeFits& fits) {
  const nlohmann::json& s = in.summary;
  const Reliability r = empirical_reliability(s);
  const int pct = confidence_percent(s);
  ReportFigure f{"reliability", "Reliability R(N)", "", ""};
  if (r.flights.empty()) {
    f.caption = "Not drawn: summary.json's reliability grid and Kaplan–Meier table are empty.";
    return f;
  }
  svg::Chart c(f.title, {kLife}, svg::Axis("reliability R(N) [–]").range(0.0, 1.0));
  if (r.kaplan_meier) {
    c.band(fmt::format("{} % band", pct), r.flights, r.lower, r.upper, band_style(0), true);
    c.step_line("Kaplan–Meier", r.flights, r.R, colored(0));
    f.caption = fmt::format(
        "Kaplan–Meier estimate of R(N) = P(life > N) with its pointwise {} % band.", pct);
  } else {
    c.band(fmt::format("{} % Clopper–Pearson band", pct), r.flights, r.lower, r.upper,
           band_style(0));
    c.line("empirical R(N)", r.flights, r.R, colored(0));
    f.caption = fmt::format(
        "Empirical R(N) = P(life > N) on a {}-point grid with pointwise {} % Clopper–Pearson "
        "bounds (summary.json has no kaplan_meier table).",
        r.flights.size(), pct);
  }
  const double top = r.flights.empty() ? 0.0 : *std::ranges::max_element(r.flights);
  const auto horizon = json_number(s, "/horizon_flights");
  if (horizon && *horizon <= 1.05 * top) {
    c.vertical_marker(fmt::format("horizon {} flights", format_flights(horizon)), *horizon,
                      colored(7, 1.2, "5 4"));
    f.caption += " Dashed vertical: the censoring horizon.";
  }
  if (const FittedLife* fit = preferred_fit(fits); fit && top > 0) {
    std::vector<double> x = linear_grid(top / 400, top, 200), y;
    for (double n : x) y.push_back((1 - fits.zero_fraction) * (1 - fit->cdf(n)));
    c.line(fmt::format("{} fit (mixture)", fit->name), x, y, colored(1, 1.6, "6 4"));
    f.caption +=
        fmt::format(" Dashed: the {} fit of the positive lives, scaled by 1 − p₀.", fit->name);
  }
  f.svg = c.render(svg::kReportChartWidth, svg::kReportChartHeight);
  return f;
}

// A histogram of the failure lives (positive, not censored).
struct ReportHistogram {
  std::vector<double> edges, counts;
  std::optional<double> zero_life, censored;
  std::string source;
};

std::optional<ReportHistogram> report_histogram(const ReportInputs& in) {
  if (const auto* h = summary_histogram(in.summary)) {
    return ReportHistogram{numbers(h->at("edges")), numbers(h->at("counts")),
                           json_number(*h, "/zero_life"), json_number(*h, "/censored"),
                           "summary.json life_histogram"};
  }
  if (!in.samples || !in.samples->histogram) return std::nullopt;
  return ReportHistogram{in.samples->histogram->edges, in.samples->histogram->counts,
                         static_cast<double>(in.samples->zero_life),
                         static_cast<double>(in.samples->censored), "samples.csv"};
}

ReportFigure histogram_figure(const ReportInputs& in, const LifeFits& fits) {
  ReportFigure f{"histogram", "Life histogram and fitted densities", "", ""};
  const std::optional<ReportHistogram> h = report_histogram(in);
  if (!h) {
    f.caption = fmt::format("Missing: summary.json has no life_histogram and {}.",
                            in.samples ? "no sample of samples.csv failed at a positive life"
                            : in.samples_note.empty() ? "samples.csv was not read"
                                                      : in.samples_note);
    return f;
  }
  const double w = (h->edges.back() - h->edges.front()) / static_cast<double>(h->counts.size());
  svg::Chart c(
      f.title, {kLife},
      svg::Axis(fmt::format("samples per bin ({} flights wide)", svg::tick_label(w, w / 10)))
          .from_zero());
  c.histogram("failure lives", h->edges, h->counts, band_style(5, 0.75));
  const double n = json_number(in.summary, "/samples").value_or(0.0);
  const std::vector<double> x = linear_grid(h->edges.front(), h->edges.back(), 240);
  for (std::size_t k = 0; k < fits.fits.size(); ++k) {
    // Expected samples per bin: N (1 - p0) f(x) w (fits are of the positive lives).
    std::vector<double> y;
    for (double t : x) y.push_back(n * (1 - fits.zero_fraction) * fits.fits[k].pdf(t) * w);
    c.line(fmt::format("{} density × N(1 − p₀)·Δ", fits.fits[k].name), x, y,
           colored(k == 0 ? 1 : 2, 2.0, k == 0 ? "" : "6 3"));
  }
  f.svg = c.render(svg::kReportChartWidth, svg::kReportChartHeight);
  f.caption = fmt::format("Failure lives > 0 from {}.", h->source);
  if (h->zero_life) {
    f.caption += fmt::format(" Not shown: {:.0f} lives of 0 (failure at installation, p₀ = {}).",
                             *h->zero_life, format_percent(*h->zero_life / std::max(n, 1.0), 2));
  }
  if (h->censored) f.caption += fmt::format(" {:.0f} lives censored at the horizon.", *h->censored);
  f.caption += fits.fits.empty() ? fmt::format(" {}", fits.note)
                                 : " Curves: fitted densities scaled to counts, the mixture "
                                   "with the zero-life fraction (1 − p₀).";
  return f;
}

// Weibull probability paper: y = ln(-ln R) with unreliability ticks, x = N on a log axis.
double weibull_y(double unreliability) {
  return std::log(-std::log(1 - unreliability));
}

ReportFigure weibull_figure(const ReportInputs& in, const LifeFits& fits) {
  ReportFigure f{"weibull-plot", "Weibull probability plot", "", ""};
  const Reliability r = empirical_reliability(in.summary);
  const double p0 = zero_life(in.summary).value_or(ZeroLife{}).fraction;
  std::vector<double> x, y;
  for (std::size_t i = 0; i < r.flights.size(); ++i) {
    const double fc = 1 - r.R[i] / (1 - p0);  // unreliability of the positive lives
    if (r.flights[i] > 0 && fc > 0 && fc < 1 && std::isfinite(fc)) {
      x.push_back(r.flights[i]);
      y.push_back(weibull_y(fc));
    }
  }
  if (x.size() < 2) {
    f.caption =
        "Not drawn: fewer than two points of R(N) strictly between 0 and 1 at N > 0 (the "
        "lives are (nearly) all equal).";
    return f;
  }
  std::vector<svg::Tick> ticks;
  for (double u : {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.632, 0.8, 0.9, 0.95,
                   0.99, 0.999}) {
    ticks.push_back({weibull_y(u), fmt::format("{:g}", 100 * u)});
  }
  const auto [ymin, ymax] = std::ranges::minmax(y);
  const double lo = std::min(ymin, weibull_y(0.01)) - 0.2,
               hi = std::max(ymax, weibull_y(0.9)) + 0.2;
  svg::Chart c(f.title, {kLife, svg::Scale::log},
               svg::Axis("F of the lives > 0 [%]").range(lo, hi).with_ticks(ticks));
  const auto [xmin, xmax] = std::ranges::minmax(x);
  const std::vector<double> grid = geometric_grid(xmin / 2, xmax * 1.5, 160);
  for (std::size_t k = 0; k < fits.fits.size(); ++k) {
    std::vector<double> fy;
    for (double n : grid) {
      const double u = fits.fits[k].cdf(n);
      fy.push_back(u > 0 && u < 1 ? weibull_y(u) : std::nan(""));
    }
    c.line(fmt::format("{} fit", fits.fits[k].name), grid, fy,
           colored(k == 0 ? 1 : 2, 2.0, k == 0 ? "" : "6 3"));
  }
  svg::Style dots = colored(0);
  dots.marker = 3.2;
  c.scatter(r.kaplan_meier ? "Kaplan–Meier" : "empirical (grid)", x, y, dots);
  f.svg = c.render(svg::kReportChartWidth, svg::kReportChartHeight);
  f.caption = fmt::format(
      "ln(−ln R) against ln N for the lives > 0: R conditional on surviving installation, R/(1 − "
      "p₀) with p₀ = {}. A Weibull distribution is a straight line of slope β.",
      format_percent(p0, 2));
  if (fits.fits.empty()) f.caption += fmt::format(" {}", fits.note);
  return f;
}

ReportFigure modes_by_class_figure(const ReportInputs& in) {
  ReportFigure f{"modes-by-class", "Failures by class and mode", "", ""};
  const auto* by_class = json_object(in.summary, "/failures_by_class");
  if (!by_class || by_class->empty()) {
    f.caption = "Missing: summary.json has no failures_by_class (or no sample failed).";
    return f;
  }
  std::vector<std::pair<std::string, std::pair<double, double>>> rows;
  for (const auto& [name, counts] : by_class->items()) {
    rows.push_back({name,
                    {json_number(counts, "/erosion").value_or(0),
                     json_number(counts, "/clamping").value_or(0)}});
  }
  const auto order = [](const std::string& a) {
    char* end = nullptr;
    const double v = std::strtod(a.c_str(), &end);
    return end != a.c_str() ? v : 1e9;
  };
  std::ranges::stable_sort(
      rows, [&](const auto& a, const auto& b) { return order(a.first) < order(b.first); });
  std::vector<std::string> names;
  std::vector<double> erosion, clamping;
  for (const auto& [name, c] : rows) {
    names.push_back(name);
    erosion.push_back(c.first);
    clamping.push_back(c.second);
  }
  svg::BarChart c(f.title, names, "contamination class at failure (GJB420B)",
                  {"failures [samples]"}, svg::BarChart::Layout::stacked);
  c.add({"erosion (pilot-stage wear)", erosion, {}, {}, {}, band_style(0, 0.9)});
  c.add({"clamping (spool friction)", clamping, {}, {}, {}, band_style(1, 0.9)});
  f.svg = c.render(svg::kReportChartWidth, svg::kReportChartHeight);
  f.caption = "Number of failed samples by the oil class they failed in, stacked by mode.";
  return f;
}

ReportFigure mode_share_figure(const ReportInputs& in) {
  ReportFigure f{"mode-shares", "Failure-mode shares", "", ""};
  const nlohmann::json& m = in.summary.at("failure_modes");
  std::vector<std::string> names;
  std::vector<double> share, lower, upper;
  for (const char* mode : {"erosion", "clamping", "censored"}) {
    const std::string p = std::string("/") + mode;
    const auto v = json_number(m, p + "/share");
    if (!v) continue;
    names.push_back(mode);
    share.push_back(100 * *v);
    lower.push_back(100 * json_number(m, p + "/lower").value_or(*v));
    upper.push_back(100 * json_number(m, p + "/upper").value_or(*v));
  }
  if (names.empty()) {
    f.caption = "Missing: summary.json failure_modes has no shares.";
    return f;
  }
  svg::BarChart c(f.title, names, "outcome", {"share of samples [%]"});
  c.add({"share", share, {}, lower, upper, band_style(2, 0.85)});
  f.svg = c.render(svg::kReportChartWidth, svg::kReportChartHeight);
  f.caption = fmt::format("Share of samples by outcome; whiskers: {} % Clopper–Pearson intervals.",
                          confidence_percent(in.summary));
  return f;
}

ReportFigure convergence_figure(const ReportInputs& in) {
  ReportFigure f{"convergence", "Convergence of the estimates", "", ""};
  const auto* conv = json_array(in.summary, "/convergence");
  if (!conv || conv->size() < 2) {
    f.caption = "Missing: summary.json has fewer than two convergence points.";
    return f;
  }
  const std::vector<double> n = column(*conv, "/samples");
  svg::Chart c(f.title, {"samples accumulated [–]", svg::Scale::log},
               svg::Axis("estimate [flights]").from_zero());
  const int pct = confidence_percent(in.summary);
  c.band(fmt::format("mean, {} % interval", pct), n, column(*conv, "/mean_lower"),
         column(*conv, "/mean_upper"), band_style(0));
  c.line("mean", n, column(*conv, "/mean"), colored(0));
  c.error_bars(fmt::format("B10, {} % bounds", pct), n, column(*conv, "/b10/lower"),
               column(*conv, "/b10/upper"), colored(1, 1.2));
  svg::Style b10 = colored(1);
  c.line("B10", n, column(*conv, "/b10/value"), b10);
  f.svg = c.render(svg::kReportChartWidth, svg::kReportChartHeight);
  f.caption =
      "Running mean (band: normal interval) and B10 (whiskers: order-statistic bounds) "
      "at the batch boundaries; a B10 beyond the horizon is not drawn.";
  return f;
}

// Ranks 1..n with ties given their average rank (for Spearman's rank correlation).
std::vector<double> average_ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::ranges::stable_sort(order, [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double r = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = r;
    i = j + 1;
  }
  return rank;
}

struct InputInfluence {
  std::string path;
  double rho;          // Spearman rank correlation with the life
  std::size_t column;  // index into SampleLives::input_names
};

// Inputs by |Spearman rho| with the life (over the rank subsample), largest first; constant
// columns are left out.
std::vector<InputInfluence> input_influence(const SampleLives& s) {
  const std::vector<double> life_rank = average_ranks(s.rank.life);
  std::vector<InputInfluence> out;
  for (std::size_t j = 0; j < s.input_names.size(); ++j) {
    const std::vector<double>& values = s.rank.inputs[j];
    if (values.size() < 2) continue;
    const auto [lo, hi] = std::ranges::minmax(values);
    if (!(hi > lo)) continue;
    const double rho =
        boost::math::statistics::correlation_coefficient(average_ranks(values), life_rank);
    if (std::isfinite(rho)) out.push_back({s.input_names[j], rho, j});
  }
  std::ranges::stable_sort(
      out, [](const auto& a, const auto& b) { return std::abs(a.rho) > std::abs(b.rho); });
  return out;
}

// "every 50th" (or "every 1" for all rows, as before).
std::string every(std::uint64_t stride) {
  return fmt::format("every {}{}", stride, stride == 1 ? "" : "th");
}

std::string input_unit(const nlohmann::json& summary, const std::string& path) {
  if (const auto* inputs = json_array(summary, "/inputs")) {
    for (const auto& i : *inputs) {
      if (json_text(i, "/path", "") == path) return json_text(i, "/unit", "–");
    }
  }
  return "–";
}

std::vector<ReportFigure> input_figures(const ReportInputs& in) {
  ReportFigure bars{"input-influence", "Rank correlation of life with each input", "", ""};
  ReportFigure scatter{"life-vs-input", "Life against the most influential input", "", ""};
  const std::vector<InputInfluence> inf =
      in.samples ? input_influence(*in.samples) : std::vector<InputInfluence>{};
  if (inf.empty()) {
    bars.caption = scatter.caption =
        in.samples
            ? "Missing: no input of samples.csv varies (no input was uncertain)."
            : fmt::format("Missing: {}.",
                          in.samples_note.empty() ? "samples.csv was not read" : in.samples_note);
    return {bars, scatter};
  }
  std::vector<std::string> names;
  std::vector<double> rho;
  for (const auto& i : inf) {
    names.push_back(i.path);
    rho.push_back(i.rho);
  }
  svg::BarChart c(bars.title, names, "", svg::Axis("Spearman rank correlation ρ [–]").range(-1, 1),
                  svg::BarChart::Layout::overlaid, true);
  c.add({"ρ(input, life)", rho, {}, {}, {}, band_style(0, 0.85)});
  bars.svg = c.render(svg::kReportChartWidth,
                      std::max(svg::kReportChartHeight, 110 + 22 * static_cast<int>(names.size())));
  const SampleLives& sl = *in.samples;
  const std::string over = sl.rank.stride == 1
                               ? fmt::format("{} samples", sl.rows)
                               : fmt::format("{} of the {} samples ({})", sl.rank.life.size(),
                                             sl.rows, every(sl.rank.stride));
  bars.caption = fmt::format(
      "Spearman's ρ between each sampled input and the life over {} (samples.csv), by "
      "|ρ|: negative means a larger input value shortens the life.",
      over);
  const InputInfluence& top = inf.front();
  const std::vector<double>& x = sl.scatter.inputs[top.column];
  const std::vector<double>& y = sl.scatter.life;
  svg::Chart sc(scatter.title,
                svg::Axis(fmt::format("{} [{}]", top.path, input_unit(in.summary, top.path))),
                svg::Axis(kLife).from_zero());
  svg::Style dots = colored(0);
  dots.marker = 1.8;
  dots.opacity = 0.45;
  dots.in_legend = false;
  sc.scatter("", x, y, dots);
  scatter.svg = sc.render(svg::kReportChartWidth, svg::kReportChartHeight);
  scatter.caption = fmt::format("{} of the {} samples ({}), ρ = {:.2f}.", x.size(), sl.rows,
                                every(sl.scatter.stride), top.rho);
  return {bars, scatter};
}

ReportFigure step_figure(const Config& cfg) {
  ReportFigure f{"step", "Nominal step response", "", ""};
  const NominalStep st = nominal_step(cfg, std::nullopt);
  const auto& r = st.response;
  const PressureSeries shown = decimate(r.series, 2001).series;
  std::vector<double> t, p;
  for (std::size_t i = 0; i < shown.t.size(); ++i) {
    t.push_back(shown.t[i] * 1e3);
    p.push_back(shown.Ps[i] * 1e-6);
  }
  svg::Chart c(f.title, {"time t [ms]"}, svg::Axis("output pressure Ps [MPa]").from_zero());
  const double band = cfg.criteria.settling_band * r.metrics.final_pressure * 1e-6;
  const double fin = r.metrics.final_pressure * 1e-6;
  const std::vector<double> ends = {t.front(), t.back()};
  c.band(fmt::format("settling band ±{:g} %", 100 * cfg.criteria.settling_band), ends,
         {fin - band, fin - band}, {fin + band, fin + band}, band_style(2, 0.18));
  c.line(fmt::format("demand {:.2f} MPa", st.demand.pressure * 1e-6), ends,
         {st.demand.pressure * 1e-6, st.demand.pressure * 1e-6}, colored(7, 1.1, "5 4"));
  c.line("Ps(t), nonlinear model", t, p, colored(0, 2.0));
  f.svg = c.render(svg::kReportChartWidth, svg::kReportChartHeight);
  const auto ms = [](double s) {
    return std::isfinite(s) ? fmt::format("{:.1f} ms", s * 1e3) : std::string("not reached");
  };
  f.caption = fmt::format(
      "Unworn valve, step to {:.1f} mA (paper Fig. 3). Final {:.3f} MPa, rise time {}, settling "
      "time {}, overshoot {:.2f} %, steady-state error {:.2f} %.",
      st.demand.current * 1e3, fin, ms(r.metrics.rise_time), ms(r.metrics.settling_time),
      100 * r.metrics.overshoot, 100 * r.metrics.steady_state_error);
  return f;
}

ReportFigure curve_figure(const DegradationModel& m, int cls, const std::string& model,
                          const std::string& vs, const std::string& title, bool log_y) {
  ReportFigure f{fmt::format("curve-{}-{}", model, vs), title, "", ""};
  try {
    const Curve cv = degradation_curve(m, cls, model, vs);
    svg::Chart c(
        f.title, {cv.x_label},
        log_y ? svg::Axis(cv.y_label, svg::Scale::log) : svg::Axis(cv.y_label).from_zero());
    c.line("", cv.x, cv.y, colored(0));
    svg::Style dots = colored(0);
    dots.in_legend = false;
    c.scatter("", cv.x, cv.y, dots);
    f.svg = c.render(svg::kReportChartWidth, svg::kReportChartHeight);
    f.caption = fmt::format("{} (servolife's model at the config's parameters).", cv.figure);
  } catch (const InputError& e) {
    f.caption = fmt::format("Not available for this config: {}", e.what());
  }
  return f;
}

}  // namespace

namespace {
// summary.json's parameters may be anything finite (1e300, 1e-300): Boost's overflow and
// domain errors become inf/NaN, which the charts leave out, instead of exceptions.
using Quiet = boost::math::policies::policy<
    boost::math::policies::domain_error<boost::math::policies::ignore_error>,
    boost::math::policies::overflow_error<boost::math::policies::ignore_error>,
    boost::math::policies::underflow_error<boost::math::policies::ignore_error>,
    boost::math::policies::evaluation_error<boost::math::policies::ignore_error>>;
}  // namespace

double FittedLife::cdf(double x) const {
  if (!(x > 0)) return 0.0;
  if (!std::isfinite(x)) return 1.0;
  return weibull ? boost::math::cdf(boost::math::weibull_distribution<double, Quiet>(p1, p2), x)
                 : boost::math::cdf(boost::math::lognormal_distribution<double, Quiet>(p1, p2), x);
}

double FittedLife::pdf(double x) const {
  if (!(x > 0) || !std::isfinite(x)) return 0.0;
  return weibull ? boost::math::pdf(boost::math::weibull_distribution<double, Quiet>(p1, p2), x)
                 : boost::math::pdf(boost::math::lognormal_distribution<double, Quiet>(p1, p2), x);
}

LifeFits parse_life_fits(const nlohmann::json& s) {
  LifeFits f;
  const auto* lf = json_object(s, "/life_fits");
  if (!lf) {
    f.note = "No fitted distributions: summary.json has no life_fits.";
    return f;
  }
  f.zero_fraction = std::clamp(json_number(*lf, "/zero_life/fraction").value_or(0.0), 0.0, 1.0);
  f.preferred = json_text(*lf, "/preferred", "");
  std::vector<std::string> notes;
  for (const auto& [key, name, a, b] : {std::tuple{"weibull", "Weibull", "/shape", "/scale"},
                                        std::tuple{"lognormal", "lognormal", "/mu", "/sigma"}}) {
    const auto* fit = json_object(*lf, std::string("/") + key);
    if (!fit) {
      notes.push_back(fmt::format("no {} fit in summary.json", name));
      continue;
    }
    const auto p1 = json_number(*fit, a), p2 = json_number(*fit, b);
    const bool weibull = std::string(key) == "weibull";
    const bool valid = p1 && p2 && *p2 > 0 && (!weibull || *p1 > 0);
    if (json_bool(*fit, "/fitted", false) && valid) {
      f.fits.push_back({name, weibull, *p1, *p2});
    } else {
      notes.push_back(
          fmt::format("{} not fitted: {}", name, json_text(*fit, "/reason", "parameters missing")));
    }
  }
  for (const auto& n : notes) f.note += (f.note.empty() ? "" : "; ") + n;
  if (!f.note.empty()) f.note += ".";
  return f;
}

std::vector<ReportFigure> report_figures(const ReportInputs& in) {
  const LifeFits fits = parse_life_fits(in.summary);
  std::vector<ReportFigure> figs = {reliability_figure(in, fits), histogram_figure(in, fits),
                                    weibull_figure(in, fits),     mode_share_figure(in),
                                    modes_by_class_figure(in),    convergence_figure(in)};
  for (ReportFigure& f : input_figures(in)) figs.push_back(std::move(f));
  if (!in.config) {
    figs.push_back({"model", "Step response and degradation curves", "",
                    fmt::format("Missing: {}", in.config_note)});
    return figs;
  }
  figs.push_back(step_figure(*in.config));
  const DegradationModel m = degradation_model(*in.config);
  const int cls = in.config->contamination.class_code;
  figs.push_back(
      curve_figure(m, cls, "gain", "erosion-length", "Pilot gain vs erosion length", false));
  figs.push_back(curve_figure(m, cls, "clamping", "class", "Clamping friction vs class", true));
  figs.push_back(curve_figure(m, cls, "erosion", "class", "Erosion rate vs class", true));
  return figs;
}

}  // namespace servolife
