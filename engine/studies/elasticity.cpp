#include "engine/studies/elasticity.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "engine/util/input_error.hpp"

namespace servolife {

namespace {

StatAt run_fixed(const Config& c, const std::string& path, double x, const RunOverrides& o) {
  const ConfigOverride ov{path, x};
  return {x, run_life(apply_overrides(c, {&ov, 1}), o).stats};
}

std::optional<double> b10_of(const LifeStatistics& s) {
  return b_life_at(s, 0.10).value;
}

void check(const ElasticitySettings& s) {
  if (!(s.step > 0.0 && s.step < 1.0)) {
    throw InputError(fmt::format("--step {} is out of range; allowed: 0 < h < 1", s.step));
  }
  if (!(s.q_low > 0.0 && s.q_low < s.q_high && s.q_high < 1.0)) {
    throw InputError(fmt::format("--quantiles {},{}: need 0 < low < high < 1", s.q_low, s.q_high));
  }
}

// The values one row runs at, chosen and validated before any run.
struct RowPlan {
  std::string path;
  bool uncertain = false;
  double nominal = 0.0;
  double x_minus = 0.0, x_plus = 0.0;
  std::optional<double> tornado_low, tornado_high;  // uncertain inputs only
};

RowPlan plan_row(const Config& c, const std::string& path, const ElasticitySettings& s) {
  RowPlan r;
  r.path = path;
  const UncertainParameter* u = find_uncertain(c, path);
  r.uncertain = u != nullptr;
  if (u != nullptr) {
    r.nominal = quantile(u->distribution, 0.5);
  } else {
    const auto v = config_number(c, path);
    if (!v) {
      throw InputError(
          fmt::format("--param: \"{}\" is not given in {} (elasticity needs its "
                      "nominal value: write it in the config)",
                      path, c.source));
    }
    r.nominal = *v;
  }
  r.x_minus = r.nominal * (1.0 - s.step);
  r.x_plus = r.nominal * (1.0 + s.step);
  if (u != nullptr) {
    r.tornado_low = quantile(u->distribution, s.q_low);
    r.tornado_high = quantile(u->distribution, s.q_high);
  }
  if (config_value_is_integer(c, path)) {
    // A whole-number key (a class, M): the nearest distinct whole values, at least one step
    // from the nominal, so the difference is never taken inside one rounding cell.
    r.nominal = std::round(r.nominal);
    r.x_minus = std::min(std::round(r.x_minus), r.nominal - 1.0);
    r.x_plus = std::max(std::round(r.x_plus), r.nominal + 1.0);
    if (r.tornado_low) r.tornado_low = std::round(*r.tornado_low);
    if (r.tornado_high) r.tornado_high = std::round(*r.tornado_high);
  }
  // Every point through the override's validation now: fails before the long runs.
  for (const std::optional<double> x :
       {std::optional<double>(r.x_minus), std::optional<double>(r.x_plus), r.tornado_low,
        r.tornado_high}) {
    if (!x) continue;
    const ConfigOverride ov{path, *x};
    apply_overrides(c, {&ov, 1});
  }
  return r;
}

ElasticityRow run_row(const Config& c, const RowPlan& p, const RunOverrides& o) {
  ElasticityRow row;
  row.path = p.path;
  row.unit = unit_of(p.path);
  row.uncertain = p.uncertain;
  row.nominal = p.nominal;
  row.minus = run_fixed(c, p.path, p.x_minus, o);
  row.plus = run_fixed(c, p.path, p.x_plus, o);
  row.mean_elasticity =
      log_slope(row.minus.x, row.plus.x, row.minus.stats.mean, row.plus.stats.mean);
  row.b10_elasticity =
      log_slope(row.minus.x, row.plus.x, b10_of(row.minus.stats), b10_of(row.plus.stats));
  if (p.tornado_low && p.tornado_high) {
    row.tornado_low = run_fixed(c, p.path, *p.tornado_low, o);
    row.tornado_high = run_fixed(c, p.path, *p.tornado_high, o);
  }
  return row;
}

nlohmann::json stat_json(const StatAt& a) {
  return {{"x", a.x},
          {"mean", a.stats.mean},
          {"b10", b10_of(a.stats) ? nlohmann::json(*b10_of(a.stats)) : nlohmann::json(nullptr)},
          {"stats", life_stats_json(a.stats)}};
}

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

std::optional<double> log_slope(double x_minus, double x_plus, std::optional<double> s_minus,
                                std::optional<double> s_plus) {
  if (!s_minus || !s_plus || !(*s_minus > 0.0) || !(*s_plus > 0.0)) return std::nullopt;
  if (x_minus == 0.0 || x_plus == 0.0 || (x_minus < 0.0) != (x_plus < 0.0)) return std::nullopt;
  const double dx = std::log(std::abs(x_plus)) - std::log(std::abs(x_minus));
  if (dx == 0.0) return std::nullopt;
  const double e = (std::log(*s_plus) - std::log(*s_minus)) / dx;
  return std::isfinite(e) ? std::optional<double>(e) : std::nullopt;
}

ElasticityStudy run_elasticity(const Config& c, const ElasticitySettings& s,
                               const RunOverrides& o) {
  check(s);
  std::vector<std::string> paths;
  if (s.uncertain_inputs) {
    for (const auto& u : c.uncertainty) paths.push_back(u.path);
  }
  for (const auto& p : s.params) {
    if (std::find(paths.begin(), paths.end(), p) == paths.end()) paths.push_back(p);
  }
  if (paths.empty()) {
    throw InputError(
        fmt::format("{} has no uncertain inputs: name config values with --param", c.source));
  }
  ElasticityStudy e;
  e.settings = s;
  std::vector<RowPlan> plans;
  for (const auto& p : paths) plans.push_back(plan_row(c, p, s));
  if (o.progress) {
    std::uint64_t runs = 1;  // the base run, then two per row and two per tornado
    for (const auto& p : plans) runs += p.tornado_low && p.tornado_high ? 4 : 2;
    o.progress->set_runs(runs, true);
  }
  e.base = run_life(c, o).stats;
  for (const auto& p : plans) e.rows.push_back(run_row(c, p, o));
  return e;
}

nlohmann::json elasticity_json(const ElasticityStudy& e) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : e.rows) {
    nlohmann::json j = {{"path", r.path},
                        {"unit", r.unit},
                        {"nominal_kind", r.uncertain ? "median" : "config"},
                        {"nominal", r.nominal},
                        {"minus", stat_json(r.minus)},
                        {"plus", stat_json(r.plus)},
                        {"elasticity_mean", optional_json(r.mean_elasticity)},
                        {"elasticity_b10", optional_json(r.b10_elasticity)}};
    if (r.tornado_low && r.tornado_high) {
      j["tornado"] = {{"low", stat_json(*r.tornado_low)}, {"high", stat_json(*r.tornado_high)}};
    } else {
      j["tornado"] = nullptr;
    }
    rows.push_back(std::move(j));
  }
  return {{"step", e.settings.step},
          {"quantiles", {e.settings.q_low, e.settings.q_high}},
          {"base",
           {{"mean", e.base.mean},
            {"b10", optional_json(b10_of(e.base))},
            {"stats", life_stats_json(e.base)}}},
          {"rows", rows}};
}

}  // namespace servolife
