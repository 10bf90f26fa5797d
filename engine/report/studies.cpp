#include "engine/report/studies.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "engine/report/inputs.hpp"
#include "engine/report/svg_plot.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/output.hpp"

namespace servolife {

namespace {

svg::Style fill(std::size_t i, double opacity) {
  svg::Style s;
  s.color = svg::palette(i);
  s.opacity = opacity;
  return s;
}

svg::Style line(std::size_t i, std::string dash = "") {
  svg::Style s;
  s.color = svg::palette(i);
  s.dash = std::move(dash);
  return s;
}

// A number at a pointer, 0 when absent (bars need a value; the tables show "—" instead).
double or_zero(const nlohmann::json& j, const std::string& p) {
  return json_number(j, p).value_or(0.0);
}

std::string with_unit(const std::string& path, const std::string& unit) {
  return unit.empty() ? path : fmt::format("{} [{}]", path, unit);
}

// " unit", or nothing for a dimensionless ("-", "") value.
std::string unit_suffix(const std::string& unit) {
  return unit.empty() || unit == "-" ? "" : " " + unit;
}

std::string share_text(const nlohmann::json& j, const std::string& p) {
  return format_general(json_number(j, p), 3);
}

std::string interval_text(const nlohmann::json& j, const std::string& p) {
  const auto v = json_number(j, p), lo = json_number(j, p + "_lower"),
             hi = json_number(j, p + "_upper");
  if (!v) return "—";
  if (!lo || !hi) return fmt::format("{:.3f}", *v);
  return fmt::format("{:.3f} [{:.3f}, {:.3f}]", *v, *lo, *hi);
}

std::string b_life_text(const nlohmann::json& stats, const char* key) {
  const std::string p = fmt::format("/{}", key);
  if (json_bool(stats, p + "/censored", false)) return "> horizon";
  const auto v = json_number(stats, p + "/value");
  return fmt::format("{} [{}, {}]", format_flights(v),
                     format_flights(json_number(stats, p + "/lower")),
                     format_flights(json_number(stats, p + "/upper")));
}

std::string study_note(const nlohmann::json& j) {
  return fmt::format("{} of {} (seed {}, config SHA-256 {}), servolife {}.",
                     json_text(j, "/command"), json_text(j, "/config"), json_text(j, "/seed"),
                     json_text(j, "/config_sha256").substr(0, 12),
                     json_text(j, "/servolife_version"));
}

// ---- Sobol ----

StudySection sobol_section(const nlohmann::json& j) {
  StudySection sec{"sobol", "Sobol indices", {}, {}};
  std::vector<nlohmann::json> rows;
  if (const auto* a = json_array(j, "/inputs")) rows.assign(a->begin(), a->end());
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return or_zero(a, "/ST") > or_zero(b, "/ST");
  });
  // The model's intrinsic randomness W (one more input group) after the inputs; a sobol.json
  // of servolife before W had its own column has no streams ST: no bar then.
  const bool has_w = json_number(j, "/streams/ST").has_value();
  std::vector<nlohmann::json> bar_rows = rows;
  if (has_w) {
    nlohmann::json w = j.at("streams");
    w["path"] = "random history W (streams)";
    bar_rows.push_back(std::move(w));
  }
  ReportFigure f{"sobol-indices", "Sobol indices S1 and ST per input", "", ""};
  std::vector<std::string> names;
  std::array<svg::BarSeries, 2> bars;
  for (const auto& r : bar_rows) {
    names.push_back(json_text(r, "/path"));
    for (int k = 0; k < 2; ++k) {
      const std::string key = k == 0 ? "/S1" : "/ST";
      const double v = or_zero(r, key);
      bars[k].values.push_back(v);
      bars[k].lower.push_back(json_number(r, key + "_lower").value_or(v));
      bars[k].upper.push_back(json_number(r, key + "_upper").value_or(v));
    }
  }
  const std::string conf = format_percent(json_number(j, "/confidence"), 0);
  if (!rows.empty()) {
    // Horizontal: the input paths are long, so they go down the side.
    svg::BarChart c(f.title, names, "", svg::Axis("Sobol index [–]"),
                    svg::BarChart::Layout::grouped, true);
    bars[0].name = "S1 (first order)";
    bars[0].style = fill(0, 0.85);
    bars[1].name = "ST (total effect)";
    bars[1].style = fill(1, 0.85);
    c.add(bars[0]);
    c.add(bars[1]);
    f.svg = c.render(svg::kReportChartWidth + 160,
                     std::max(svg::kReportChartHeight, 120 + 34 * static_cast<int>(names.size())));
  }
  f.caption = fmt::format(
      "Output {}, base N = {} ({} evaluations, plan {}); whiskers: {} bootstrap intervals "
      "({} replicates); inputs sorted by ST. Classical indices: the random history W "
      "(particles, class trajectory, sticking draws) is an input of its own{}.",
      json_text(j, "/output"), json_text(j, "/base_samples"), json_text(j, "/evaluations"),
      json_text(j, "/plan"), conf, json_text(j, "/bootstrap_used"),
      has_w ? fmt::format(" (last bar: S_W = {}, ST_W = {})", interval_text(j, "/streams/S1"),
                          interval_text(j, "/streams/ST"))
            : "");
  if (rows.empty()) f.caption = "Missing: sobol.json lists no inputs.";
  sec.figures.push_back(f);
  ReportTable t{"sobol-table",
                "Sobol indices",
                {"input", "unit", "S1", "ST", "S1 at a fixed history"},
                {},
                ""};
  for (const auto& r : rows) {
    t.rows.push_back({json_text(r, "/path"), json_text(r, "/unit", ""), interval_text(r, "/S1"),
                      interval_text(r, "/ST"), interval_text(r, "/S1_fixed_history")});
  }
  if (json_number(j, "/streams/S1")) {
    t.rows.push_back({"random history W (streams)", "", interval_text(j, "/streams/S1"),
                      interval_text(j, "/streams/ST"), "—"});
  }
  t.note = fmt::format(
      "Output {}, N = {}, sum S1 = {}; intervals {} bootstrap. S1 at a fixed history = "
      "S1 + S1W, the first-order index of the input with the random history held common "
      "(its main effect plus its interaction with the history). {}",
      json_text(j, "/output"), json_text(j, "/base_samples"), share_text(j, "/sum_S1"), conf,
      study_note(j));
  sec.tables.push_back(t);
  return sec;
}

// ---- Elasticity and tornado ----

StudySection elasticity_section(const nlohmann::json& j) {
  StudySection sec{"tornado", "Tornado chart and elasticities", {}, {}};
  std::vector<nlohmann::json> rows;
  if (const auto* a = json_array(j, "/rows")) rows.assign(a->begin(), a->end());
  const double base = or_zero(j, "/base/mean");
  const auto swing = [](const nlohmann::json& r) {
    return std::abs(or_zero(r, "/tornado/high/mean") - or_zero(r, "/tornado/low/mean"));
  };
  std::vector<nlohmann::json> tor;
  std::copy_if(rows.begin(), rows.end(), std::back_inserter(tor),
               [](const auto& r) { return json_object(r, "/tornado") != nullptr; });
  std::stable_sort(tor.begin(), tor.end(),
                   [&](const auto& a, const auto& b) { return swing(a) > swing(b); });
  const auto* q = json_array(j, "/quantiles");
  const std::string ql = q && q->size() == 2 ? format_percent(json_number(*q, "/0"), 0) : "low";
  const std::string qh = q && q->size() == 2 ? format_percent(json_number(*q, "/1"), 0) : "high";
  ReportFigure f{"tornado-chart", "Tornado chart: mean life at the input quantiles", "", ""};
  if (!tor.empty()) {
    std::vector<std::string> names;
    svg::BarSeries lo{fmt::format("input at its {} quantile", ql), {}, {}, {}, {}, fill(0, 0.85)};
    svg::BarSeries hi{fmt::format("input at its {} quantile", qh), {}, {}, {}, {}, fill(1, 0.85)};
    for (const auto& r : tor) {
      names.push_back(json_text(r, "/path"));
      lo.values.push_back(or_zero(r, "/tornado/low/mean"));
      lo.from.push_back(base);
      hi.values.push_back(or_zero(r, "/tornado/high/mean"));
      hi.from.push_back(base);
    }
    svg::BarChart c(f.title, names, "", svg::Axis("mean life [flights]"),
                    svg::BarChart::Layout::overlaid, true);
    c.add(lo);
    c.add(hi);
    c.reference(fmt::format("all inputs random: {}", format_flights(base)), base);
    f.svg = c.render(svg::kReportChartWidth + 160,
                     std::max(svg::kReportChartHeight, 110 + 24 * static_cast<int>(names.size())));
    f.caption = fmt::format(
        "Mean life with one input fixed at its {} / {} quantile, the others random, against the "
        "unconditional mean {} flights; sorted by swing.",
        ql, qh, format_flights(base));
  } else {
    f.caption = "Missing: elasticity.json has no tornado rows (uncertain inputs).";
  }
  sec.figures.push_back(f);
  ReportTable t{"elasticity-table",
                "Elasticities",
                {"input", "nominal", "E(mean)", "E(B10)", fmt::format("mean at {} / {}", ql, qh)},
                {},
                ""};
  for (const auto& r : rows) {
    const std::string nominal =
        fmt::format("{}{} ({})", format_general(json_number(r, "/nominal")),
                    unit_suffix(json_text(r, "/unit", "")), json_text(r, "/nominal_kind"));
    const std::string tr =
        json_object(r, "/tornado")
            ? fmt::format("{} / {}", format_flights(json_number(r, "/tornado/low/mean")),
                          format_flights(json_number(r, "/tornado/high/mean")))
            : "—";
    t.rows.push_back({json_text(r, "/path"), nominal,
                      format_general(json_number(r, "/elasticity_mean"), 3),
                      format_general(json_number(r, "/elasticity_b10"), 3), tr});
  }
  t.note = fmt::format(
      "E = d ln S / d ln x by central differences at x0(1 ± {}); base mean {} flights, B10 {} "
      "flights. {}",
      json_text(j, "/step"), format_flights(json_number(j, "/base/mean")),
      format_flights(json_number(j, "/base/b10")), study_note(j));
  sec.tables.push_back(t);
  return sec;
}

// ---- Sweep ----

std::vector<double> column(const std::vector<nlohmann::json>& pts, const std::string& p) {
  std::vector<double> out;
  for (const auto& pt : pts) out.push_back(json_number(pt, p).value_or(std::nan("")));
  return out;
}

StudySection sweep_section(const nlohmann::json& j) {
  StudySection sec{"sweep", "Sweep curves", {}, {}};
  std::vector<nlohmann::json> pts;
  if (const auto* a = json_array(j, "/points")) pts.assign(a->begin(), a->end());
  std::stable_sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return or_zero(a, "/value") < or_zero(b, "/value");
  });
  const std::string param = json_text(j, "/param");
  const std::string axis = with_unit(param, json_text(j, "/unit", ""));
  const std::string conf = format_percent(json_number(j, "/confidence"), 0);
  ReportFigure f{"sweep-curves", fmt::format("Life statistics against {}", param), "", ""};
  ReportFigure m{"sweep-modes", fmt::format("Failure modes against {}", param), "", ""};
  if (!pts.empty()) {
    const std::vector<double> x = column(pts, "/value");
    svg::Chart c(f.title, svg::Axis(axis), svg::Axis("life N [flights]").from_zero());
    const char* keys[] = {"mean", "b10", "b50"};
    const char* labels[] = {"mean", "B10", "B50"};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string p = k == 0 ? "/mean" : fmt::format("/{}/value", keys[k]);
      const std::string lo = k == 0 ? "/mean_lower" : fmt::format("/{}/lower", keys[k]);
      const std::string hi = k == 0 ? "/mean_upper" : fmt::format("/{}/upper", keys[k]);
      svg::Style b = fill(k, 0.2);
      b.in_legend = false;
      c.band("", x, column(pts, lo), column(pts, hi), b);
      c.line(fmt::format("{} ({} interval shaded)", labels[k], conf), x, column(pts, p), line(k));
      c.scatter("", x, column(pts, p), [&] {
        svg::Style s = line(k);
        s.in_legend = false;
        return s;
      }());
    }
    f.svg = c.render(svg::kReportChartWidth, svg::kReportChartHeight);
    svg::Chart mc(m.title, svg::Axis(axis), svg::Axis("share of samples [%]").range(0, 100));
    const char* modes[] = {"erosion", "clamping", "censored"};
    for (std::size_t k = 0; k < 3; ++k) {
      std::vector<double> y = column(pts, fmt::format("/failure_modes/{}/share", modes[k]));
      for (auto& v : y) v *= 100;
      mc.line(modes[k], x, y, line(k + 3));
    }
    m.svg = mc.render(svg::kReportChartWidth, svg::kReportChartHeight);
  }
  f.caption = fmt::format(
      "{} points, {} samples each, same seed and streams at every point{}; bands: {} intervals.",
      pts.size(), json_text(j, "/samples"),
      json_bool(j, "/uncertain", false) ? " (the uncertain input fixed at each value)" : "", conf);
  m.caption = "Share of the samples failing by erosion, by clamping, or censored at the horizon.";
  if (pts.empty()) f.caption = m.caption = "Missing: sweep.json has no points.";
  sec.figures = {f, m};
  ReportTable t{"sweep-table",
                "Sweep",
                {axis, "mean", "B10 [interval]", "B50 [interval]", "erosion / clamping / censored"},
                {},
                ""};
  for (const auto& pt : pts) {
    t.rows.push_back(
        {format_general(json_number(pt, "/value")), format_flights(json_number(pt, "/mean")),
         b_life_text(pt, "b10"), b_life_text(pt, "b50"),
         fmt::format("{} / {} / {}",
                     format_percent(json_number(pt, "/failure_modes/erosion/share")),
                     format_percent(json_number(pt, "/failure_modes/clamping/share")),
                     format_percent(json_number(pt, "/failure_modes/censored/share")))});
  }
  t.note = fmt::format("Lives in flights, intervals {}. {}", conf, study_note(j));
  sec.tables.push_back(t);
  return sec;
}

// ---- Requirement ----

// "lo to hi" of require.json's search range.
std::string range_text(const nlohmann::json& j) {
  return fmt::format("{} to {}", format_general(json_number(j, "/range/0"), 6),
                     format_general(json_number(j, "/range/1"), 6));
}

StudySection require_section(const nlohmann::json& j) {
  StudySection sec{"requirement", "Requirement", {}, {}};
  // The searched path; documents of servolife before the option was --param named it "vary".
  const std::string param = json_text(j, "/param", json_text(j, "/vary")),
                    unit = json_text(j, "/unit", "");
  const std::string b = fmt::format("B{}", format_general(100 * or_zero(j, "/b_level"), 3));
  const std::string req = fmt::format("{} ≥ {} flights at {} confidence", b,
                                      format_flights(json_number(j, "/target_flights")),
                                      format_percent(json_number(j, "/requirement_confidence"), 0));
  const std::string status = json_text(j, "/status");
  const std::string b_key = fmt::format("b{}", format_general(100 * or_zero(j, "/b_level"), 3));
  ReportTable t{
      "require-table",
      "Requirement",
      {"point", param + (unit.empty() ? "" : " [" + unit + "]"), fmt::format("{} lower bound", b),
       fmt::format("{} [interval]", b), "mean", "meets"},
      {},
      ""};
  const auto row = [&](const char* label, const char* p) {
    const auto* o = json_object(j, p);
    if (!o) return;
    const nlohmann::json* s = json_object(*o, "/stats");  // never operator[] on a const json
    t.rows.push_back({label, format_general(json_number(*o, "/value")),
                      format_flights(json_number(*o, "/bound")),
                      s ? b_life_text(*s, b_key.c_str()) : "—",
                      s ? format_flights(json_number(*s, "/mean")) : "—",
                      json_bool(*o, "/meets", false) ? "yes" : "no"});
  };
  row("boundary value", "/at_value");
  row("failing neighbour", "/failing_neighbour");
  if (status == "found") {
    t.note = fmt::format(
        "{} is met at {} = {} {} (search {}, range {}); {} evaluations{}. {}", req, param,
        format_general(json_number(j, "/value"), 6), unit, json_text(j, "/search"), range_text(j),
        json_array(j, "/evaluations") ? json_array(j, "/evaluations")->size() : 0,
        json_bool(j, "/monotone", true) ? "" : "; NOT monotone, see violations", study_note(j));
  } else {
    t.note = fmt::format("{}: {} over {} = {}. {}", req,
                         status == "met_everywhere" ? "met everywhere" : "never met", param,
                         range_text(j), study_note(j));
  }
  sec.tables.push_back(t);
  return sec;
}

}  // namespace

nlohmann::json parse_study(const std::string& text, const std::filesystem::path& file) {
  nlohmann::json j = parse_report_json(text, file);
  if (!j.is_object()) throw InputError(fmt::format("{}: not a JSON object", file.string()));
  return j;
}

namespace {

std::optional<nlohmann::json> read_study(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  return parse_study(read_text_file(file, file.filename().string()), file);
}

}  // namespace

StudyInputs load_study_inputs(const std::filesystem::path& dir) {
  // Aggregate order: sobol, elasticity, sweep, require.
  return {read_study(dir / "sobol.json"), read_study(dir / "elasticity.json"),
          read_study(dir / "sweep.json"), read_study(dir / "require.json")};
}

std::vector<StudySection> study_sections(const StudyInputs& s) {
  std::vector<StudySection> out;
  if (s.sobol) out.push_back(sobol_section(*s.sobol));
  if (s.elasticity) out.push_back(elasticity_section(*s.elasticity));
  if (s.sweep) out.push_back(sweep_section(*s.sweep));
  if (s.require) out.push_back(require_section(*s.require));
  return out;
}

}  // namespace servolife
