#include "engine/report/tables.hpp"

#include <cmath>

#include <fmt/format.h>

namespace servolife {

namespace {

std::string interval(const std::optional<double>& lo, const std::optional<double>& hi,
                     const std::string& open_upper = "beyond horizon") {
  if (!lo && !hi) return "—";
  return fmt::format("[{}, {}]", lo ? format_flights(lo) : "0",
                     hi ? format_flights(hi) : open_upper);
}

std::string interval_general(const std::optional<double>& lo, const std::optional<double>& hi) {
  if (!lo && !hi) return "—";
  return fmt::format("[{}, {}]", format_general(lo), format_general(hi));
}

std::string percent_interval(const std::optional<double>& lo, const std::optional<double>& hi) {
  if (!lo || !hi) return "—";
  return fmt::format("[{}, {}]", format_percent(lo), format_percent(hi));
}

std::vector<std::string> b_life_row(const nlohmann::json& s, const std::string& key,
                                    const std::string& label) {
  const std::string p = fmt::format("/life/{}", key);
  const auto value = json_number(s, p + "/value");
  const bool censored = json_bool(s, p + "/censored", false);
  if (!value) {
    return {label, censored ? "beyond horizon" : "—", interval(json_number(s, p + "/lower"), {}),
            censored ? "censored: fewer failures than p·N within the horizon" : ""};
  }
  const bool sketch = json_bool(s, p + "/from_sketch", false);
  const auto width = json_number(s, "/statistics_source/sketch_relative_width");
  return {label, format_flights(value),
          interval(json_number(s, p + "/lower"), json_number(s, p + "/upper")),
          sketch ? fmt::format("from the quantile sketch (exact lives not stored): within {} of "
                               "the order statistic, bounds widened to its bins",
                               format_percent(width.value_or(1e-3), 2))
                 : "order statistic, distribution-free (binomial) bounds"};
}

std::string fit_name(const std::string& key) {
  return key == "weibull" ? "Weibull" : "lognormal";
}

}  // namespace

ReportTable metadata_table(const ReportInputs& in) {
  const nlohmann::json& s = in.summary;
  ReportTable t{"run", "Run", {}, {}, ""};
  const auto row = [&t](std::string k, std::string v) {
    t.rows.push_back({std::move(k), std::move(v)});
  };
  row("config", json_text(s, "/config"));
  row("config SHA-256", json_text(s, "/config_sha256"));
  row("servolife version", json_text(s, "/servolife_version"));
  row("seed", json_text(s, "/seed"));
  row("sampling plan", json_text(s, "/plan"));
  row("samples N (requested)",
      fmt::format("{} ({})", json_text(s, "/samples"), json_text(s, "/requested_samples")));
  row("particles per sample",
      fmt::format("erosion {}, clamping {}", json_text(s, "/particles/erosion"),
                  json_text(s, "/particles/clamping")));
  row("contamination trajectory", json_text(s, "/trajectory"));
  row("horizon", json_number(s, "/horizon_flights")
                     ? format_flights(json_number(s, "/horizon_flights")) + " flights"
                     : "none");
  row("confidence of intervals", format_percent(json_number(s, "/confidence"), 0) + " two-sided");
  row("stop reason", fmt::format("{}{}", json_text(s, "/stop_reason"),
                                 json_bool(s, "/reproducible", true) ? "" : " (NOT reproducible)"));
  row("run date", in.run_date.empty() ? "not recorded" : in.run_date);
  row("report generated", in.generated);
  if (json_number(s, "/timing/seconds")) {
    row("run time", fmt::format("{:.2f} s on {} threads", *json_number(s, "/timing/seconds"),
                                json_text(s, "/timing/threads")));
  }
  return t;
}

ReportTable summary_table(const nlohmann::json& s) {
  const int pct = static_cast<int>(std::lround(100 * json_number(s, "/confidence").value_or(0.9)));
  ReportTable t{"summary",
                "Summary",
                {"quantity", "estimate", fmt::format("{} % interval", pct), "note"},
                {},
                ""};
  t.rows.push_back({"samples N", json_text(s, "/samples"), "", ""});
  t.rows.push_back(
      {"mean life [flights]", format_flights(json_number(s, "/life/mean")),
       interval(json_number(s, "/life/mean_lower"), json_number(s, "/life/mean_upper")),
       json_bool(s, "/life/mean_restricted_to_horizon", false)
           ? "mean of min(life, horizon): lives were censored"
           : "normal interval"});
  t.rows.push_back({"sd of life [flights]", format_flights(json_number(s, "/life/sd")), "", ""});
  t.rows.push_back(b_life_row(s, "b1", "B1 life [flights]"));
  t.rows.push_back(b_life_row(s, "b10", "B10 life [flights]"));
  t.rows.push_back(b_life_row(s, "b50", "B50 life [flights]"));
  if (const auto z = zero_life(s)) {
    t.rows.push_back(
        {"zero-life fraction p₀", format_percent(z->fraction, 2),
         percent_interval(z->lower, z->upper),
         fmt::format("{} samples fail at installation (life 0)", format_flights(z->count))});
  }
  for (const char* mode : {"erosion", "clamping"}) {
    const std::string p = std::string("/failure_modes/") + mode;
    t.rows.push_back({fmt::format("{} failures", mode),
                      format_percent(json_number(s, p + "/share")),
                      percent_interval(json_number(s, p + "/lower"), json_number(s, p + "/upper")),
                      json_text(s, p + "/count", "—") + " samples, Clopper–Pearson interval"});
  }
  t.rows.push_back(
      {"censored fraction", format_percent(json_number(s, "/censored_fraction")), "",
       json_text(s, "/failure_modes/censored/count", "—") + " samples beyond the horizon"});
  return t;
}

ReportTable questions_table(const nlohmann::json& s) {
  const int pct = static_cast<int>(std::lround(100 * json_number(s, "/confidence").value_or(0.9)));
  const auto one_sided = json_number(s, "/one_sided_confidence");
  ReportTable t{"questions", "At mission times and chosen B-lives", {}, {}, ""};
  t.header = {"quantity", "estimate", fmt::format("{} % interval", pct)};
  if (one_sided) t.header.push_back(fmt::format("one-sided {:g} % lower", 100.0 * *one_sided));
  t.header.push_back("rule");
  const auto one_sided_cell = [&](const nlohmann::json& e, bool flights) {
    const auto lo = json_number(e, "/one_sided/lower");
    if (!json_object(e, "/one_sided")) return std::string("—");
    if (!lo) return std::string(flights ? "0" : "—");
    return flights ? format_flights(lo) : format_general(lo, 4);
  };
  if (const auto* at = json_array(s, "/at")) {
    for (const auto& e : *at) {
      if (!e.is_object()) continue;
      std::vector<std::string> row{
          fmt::format("R({} flights)", format_flights(json_number(e, "/flights")))};
      const auto r = json_number(e, "/reliability");
      row.push_back(r ? format_general(r, 4) : "not estimable");
      row.push_back(interval_general(json_number(e, "/lower"), json_number(e, "/upper")));
      if (one_sided) row.push_back(one_sided_cell(e, false));
      row.push_back(json_text(e, "/rule", ""));
      t.rows.push_back(std::move(row));
    }
  }
  if (const auto* b = json_array(s, "/b_lives")) {
    for (const auto& e : *b) {
      if (!e.is_object()) continue;
      std::vector<std::string> row{
          fmt::format("B{} life [flights]", format_general(json_number(e, "/percent"), 4))};
      const auto v = json_number(e, "/value");
      const bool censored = json_bool(e, "/censored", false);
      row.push_back(v ? format_flights(v) : censored ? "beyond horizon" : "—");
      row.push_back(v ? interval(json_number(e, "/lower"), json_number(e, "/upper"))
                      : interval(json_number(e, "/lower"), {}));
      if (one_sided) row.push_back(one_sided_cell(e, true));
      row.push_back(json_text(e, "/rule", ""));
      t.rows.push_back(std::move(row));
    }
  }
  if (!t.rows.empty()) {
    t.note =
        "R(N): the fraction of samples with life > N; B_p: an order statistic. Both "
        "distribution-free; a one-sided lower bound at level c is the lower end of the "
        "two-sided 2c − 1 interval.";
  }
  return t;
}

std::vector<ReportTable> fit_tables(const nlohmann::json& s) {
  const auto* lf = json_object(s, "/life_fits");
  if (!lf) {
    return {{"fits",
             "Fitted life distributions",
             {},
             {},
             "Missing: summary.json has no life_fits (Weibull and lognormal fits of the lives). "
             "The distribution-free statistics above do not depend on them."}};
  }
  const std::string preferred = json_text(*lf, "/preferred", "");
  ReportTable params{"fits",
                     "Fitted life distributions",
                     {"distribution", "parameter", "estimate", "interval"},
                     {},
                     ""};
  ReportTable quality{
      "fit-quality",
      "Goodness of fit",
      {"distribution", "log-likelihood", "AIC", "Anderson–Darling", "KS statistic", "KS p-value"},
      {},
      ""};
  ReportTable blives{"fit-blives",
                     "B-lives of the fits [flights]",
                     {"distribution", "p", "B_p", "Fisher interval", "likelihood-ratio interval"},
                     {},
                     ""};
  const auto one_sided = json_number(s, "/one_sided_confidence");
  if (one_sided) {
    blives.header.push_back(fmt::format("one-sided {:g} % lower", 100.0 * *one_sided));
  }
  params.note = fmt::format("Fitted on {}. ", json_text(*lf, "/fitted_on"));
  if (const auto p0 = json_number(*lf, "/zero_life/fraction")) {
    params.note += fmt::format(
        "Mixture with the zero-life fraction p₀ = {}: B_p = 0 for p ≤ p₀, else the fitted "
        "quantile at (p − p₀)/(1 − p₀). ",
        format_percent(p0, 2));
  }
  for (const std::string key : {"weibull", "lognormal"}) {
    const auto* fit = json_object(*lf, "/" + key);
    std::string name = fit_name(key) + (preferred == key ? " (preferred)" : "");
    if (!fit || !json_bool(*fit, "/fitted", false)) {
      params.rows.push_back(
          {name, "not fitted", fit ? json_text(*fit, "/reason", "—") : "absent", ""});
      continue;
    }
    const auto param = [&](const std::string& label, const std::string& k) {
      params.rows.push_back({name, label, format_general(json_number(*fit, "/" + k)),
                             interval_general(json_number(*fit, "/" + k + "_lower"),
                                              json_number(*fit, "/" + k + "_upper"))});
    };
    if (key == "weibull") {
      param("shape β [–]", "shape");
      param("scale η [flights]", "scale");
    } else {
      param("μ [ln flights]", "mu");
      param("σ [ln flights]", "sigma");
    }
    quality.rows.push_back({name, format_general(json_number(*fit, "/log_likelihood"), 6),
                            format_general(json_number(*fit, "/aic"), 6),
                            format_general(json_number(*fit, "/anderson_darling")),
                            format_general(json_number(*fit, "/ks/statistic")),
                            format_general(json_number(*fit, "/ks/p_value"))});
    if (const auto* bl = json_array(*fit, "/b_lives")) {
      for (const auto& b : *bl) {
        blives.rows.push_back(
            {name, format_percent(json_number(b, "/p"), 1),
             format_flights(json_number(b, "/value")),
             interval(json_number(b, "/fisher_lower"), json_number(b, "/fisher_upper"), "—"),
             interval(json_number(b, "/lr_lower"), json_number(b, "/lr_upper"), "—")});
        if (one_sided) {
          const auto lr = json_number(b, "/one_sided/lr_lower");
          blives.rows.back().push_back(
              json_object(b, "/one_sided")
                  ? fmt::format("Fisher ≥ {}, LR ≥ {}",
                                format_flights(json_number(b, "/one_sided/fisher_lower")),
                                lr ? format_flights(lr) : "—")
                  : "—");
        }
      }
    }
  }
  params.note += "Intervals at the run's confidence level.";
  if (one_sided) {
    blives.note =
        "One-sided lower bounds: the lower ends of the Fisher and likelihood-ratio intervals at "
        "the two-sided level 2c − 1.";
  }
  return {params, quality, blives};
}

ReportTable inputs_table(const nlohmann::json& s) {
  ReportTable t{"inputs", "Uncertain inputs", {"config key", "unit", "distribution"}, {}, ""};
  if (const auto* in = json_array(s, "/inputs")) {
    for (const auto& i : *in) {
      t.rows.push_back(
          {json_text(i, "/path"), json_text(i, "/unit"), json_text(i, "/distribution")});
    }
  }
  if (t.rows.empty()) t.note = "No uncertain inputs: every valve, material and oil value is fixed.";
  return t;
}

}  // namespace servolife
