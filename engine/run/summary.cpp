#include "engine/run/summary.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include <fmt/format.h>

#include "engine/util/json.hpp"

namespace servolife {

namespace {

// A statistic that needs two samples (sd, se, the normal interval of the mean): null below
// that, so that a NaN anywhere else is caught by the output guard (require_finite_json).
nlohmann::json from_two_samples(std::uint64_t samples, double v) {
  return samples >= 2 ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string one_sided_text(const LifeQuantile& q) {
  if (!q.one_sided_level) return {};
  return fmt::format("  one-sided {:g} %: >= {}", 100.0 * *q.one_sided_level,
                     q.one_sided_lower ? fmt::format("{:.0f}", *q.one_sided_lower) : "0");
}

std::string quantile_text(const LifeQuantile& q) {
  if (!q.value) return "beyond the horizon (censored)" + one_sided_text(q);
  return fmt::format("{:.0f}  [{}, {}]", *q.value, q.lower ? fmt::format("{:.0f}", *q.lower) : "0",
                     q.upper ? fmt::format("{:.0f}", *q.upper) : "beyond horizon") +
         one_sided_text(q);
}

// The user's chosen B-lives (those other than B1, B10, B50) and R at the mission times.
std::string questions_text(const LifeStatistics& s) {
  std::string out;
  for (double p : s.b_levels_asked) {
    if (std::abs(p - 0.01) < 1e-12 || std::abs(p - 0.10) < 1e-12 || std::abs(p - 0.50) < 1e-12) {
      continue;
    }
    out += fmt::format("  {:<5} {}\n", fmt::format("B{:g}", 100.0 * p),
                       quantile_text(b_life_at(s, p)));
  }
  if (s.at.empty()) return out;
  out += "reliability at mission times (fraction of samples with life > N, Clopper-Pearson)\n";
  for (const auto& p : s.at) {
    if (!p.reliability) {
      out += fmt::format("  R({:.0f}) not estimable: beyond the horizon {:.0f}\n", p.flights,
                         s.horizon);
      continue;
    }
    out += fmt::format("  R({:.0f}) = {:.4f}  [{:.4f}, {:.4f}]", p.flights, p.reliability->estimate,
                       p.reliability->lower, p.reliability->upper);
    if (s.one_sided && p.one_sided_lower) {
      out += fmt::format("  one-sided {:g} %: >= {:.4f}", 100.0 * *s.one_sided, *p.one_sided_lower);
    }
    out += "\n";
  }
  return out;
}

constexpr std::size_t kKaplanMeierPoints = 500;

// The rules named beside the distribution-free answers to the user's questions.
constexpr const char* kQuantileRule =
    "order statistic X_(k), k = ceil(n p); two-sided bounds X_(l), X_(u) from binomial ranks "
    "(distribution-free)";
constexpr const char* kOneSidedQuantileRule =
    "order statistic X_(l), l the largest rank with P(Bin(n, p) < l) <= 1 - level "
    "(distribution-free one-sided lower bound)";
constexpr const char* kReliabilityRule =
    "fraction of samples with life > N; two-sided Clopper-Pearson bounds";
constexpr const char* kReliabilitySketchRule =
    "fraction of samples with life > N, failure count bracketed by the quantile sketch; "
    "two-sided Clopper-Pearson bounds, outward over the bracket";
constexpr const char* kOneSidedFitRule =
    "the lower end of the two-sided interval at 2 level - 1: Fisher (Wald on ln B_p, the normal "
    "quantile at level) and likelihood ratio (chi-squared(1) quantile at 2 level - 1); p0 by its "
    "Clopper-Pearson limit at 2 level - 1";
constexpr const char* kOneSidedReliabilityRule = "one-sided Clopper-Pearson lower bound";
constexpr const char* kBeyondHorizonRule =
    "not estimable: N beyond the horizon, where the samples are censored";

nlohmann::json b_lives_json(const DistributionFit& f) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& e : f.b_lives) {
    out.push_back({{"p", e.p},
                   {"value", e.value},
                   {"fisher_lower", e.fisher_lower},
                   {"fisher_upper", e.fisher_upper},
                   {"fisher_lower_rule", to_string(e.fisher_lower_rule)},
                   {"fisher_upper_rule", to_string(e.fisher_upper_rule)},
                   {"lr_lower", optional_number(e.lr_lower)},
                   {"lr_upper", optional_number(e.lr_upper)}});
    if (e.one_sided_level) {
      out.back()["one_sided"] = {{"level", *e.one_sided_level},
                                 {"fisher_lower", e.one_sided_fisher_lower},
                                 {"fisher_lower_rule", to_string(e.one_sided_fisher_rule)},
                                 {"lr_lower", optional_number(e.one_sided_lr_lower)},
                                 {"rule", kOneSidedFitRule}};
    }
  }
  return out;
}

void add_parameter(nlohmann::json& j, const std::string& name, const ParameterEstimate& e) {
  j[name] = e.value;
  j[name + "_lower"] = e.fisher_lower;
  j[name + "_upper"] = e.fisher_upper;
  j[name + "_lr_lower"] = optional_number(e.lr_lower);
  j[name + "_lr_upper"] = optional_number(e.lr_upper);
}

nlohmann::json fit_json(const DistributionFit& f) {
  if (!f.fitted) return {{"fitted", false}, {"reason", f.reason}};
  nlohmann::json j = {{"fitted", true}};
  const bool weibull = f.family == LifeFamily::weibull;
  add_parameter(j, weibull ? "shape" : "mu", f.first);
  add_parameter(j, weibull ? "scale" : "sigma", f.second);
  j["log_likelihood"] = f.log_likelihood;
  j["aic"] = f.aic;
  j["b_lives"] = b_lives_json(f);
  j["anderson_darling"] = f.anderson_darling;
  j["ks"] = {{"statistic", f.ks_statistic},
             {"p_value", f.ks_p_value},
             {"p_value_kind", "conservative upper bound (DKW-Massart; parameters estimated)"}};
  return j;
}

nlohmann::json life_fits_json(const LifeAnalysis& a) {
  const LifeFitReport& r = a.fits;
  nlohmann::json j;
  j["fitted_on"] = r.fitted_on;
  j["zero_life"] = {{"count", r.zero_life.count},
                    {"fraction", r.zero_life.samples > 0 ? r.zero_life.interval.estimate : 0.0},
                    {"lower", r.zero_life.interval.lower},
                    {"upper", r.zero_life.interval.upper}};
  j["weibull"] = fit_json(r.weibull);
  j["lognormal"] = fit_json(r.lognormal);
  j["preferred"] = r.preferred ? nlohmann::json(to_string(*r.preferred)) : nlohmann::json(nullptr);
  return j;
}

nlohmann::json kaplan_meier_json(const LifeAnalysis& a) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& st : a.kaplan_meier.steps) {
    out.push_back({{"flights", st.time},
                   {"reliability", st.reliability},
                   {"lower", st.lower},
                   {"upper", st.upper},
                   {"at_risk", st.at_risk}});
  }
  return out;
}

nlohmann::json histogram_json(const LifeAnalysis& a) {
  return {{"unit", "flights"},
          {"edges", a.histogram.edges},
          {"counts", a.histogram.counts},
          {"zero_life", a.zero_lives},
          {"censored", a.censored}};
}

std::string bound_text(const std::optional<double>& v) {
  return v ? fmt::format("{:.4g}", *v) : "-";
}

std::string fit_text(const DistributionFit& f) {
  const bool weibull = f.family == LifeFamily::weibull;
  std::string out = fmt::format("  {:<10}", weibull ? "Weibull" : "lognormal");
  if (!f.fitted) return out + "not fitted: " + f.reason + "\n";
  const char* n1 = weibull ? "shape" : "mu";
  const char* n2 = weibull ? "scale" : "sigma";
  out += fmt::format(
      "{} {:.5g} [{:.5g}, {:.5g}]  {} {:.5g} [{:.5g}, {:.5g}]  AIC {:.1f}  AD {:.3g}  "
      "KS {:.3g}\n",
      n1, f.first.value, f.first.fisher_lower, f.first.fisher_upper, n2, f.second.value,
      f.second.fisher_lower, f.second.fisher_upper, f.aic, f.anderson_darling, f.ks_statistic);
  for (const auto& e : f.b_lives) {
    out += fmt::format("    B{:<4g} {:.4g}  Fisher [{:.4g}, {:.4g}]  LR [{}, {}]", 100.0 * e.p,
                       e.value, e.fisher_lower, e.fisher_upper, bound_text(e.lr_lower),
                       bound_text(e.lr_upper));
    if (e.one_sided_level) {
      out +=
          fmt::format("  one-sided {:g} %: Fisher >= {:.4g}, LR >= {}", 100.0 * *e.one_sided_level,
                      e.one_sided_fisher_lower, bound_text(e.one_sided_lr_lower));
    }
    out += "\n";
  }
  return out;
}

std::string life_fits_text(const LifeAnalysis& a) {
  const LifeFitReport& r = a.fits;
  std::string out = fmt::format(
      "life fits: at-installation fraction p0 = {:.2f} % [{:.2f}, {:.2f}] ({} zero lives); {}\n",
      100.0 * (r.zero_life.samples > 0 ? r.zero_life.interval.estimate : 0.0),
      100.0 * r.zero_life.interval.lower, 100.0 * r.zero_life.interval.upper, r.zero_life.count,
      r.weibull.fitted || r.lognormal.fitted ? "G fitted to the positive lives"
                                             : "no G fitted (below)");
  out += fit_text(r.weibull);
  out += fit_text(r.lognormal);
  out += fmt::format("  preferred by AIC: {}\n", r.preferred ? to_string(*r.preferred) : "none");
  return out;
}

}  // namespace

std::string utc_timestamp(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

nlohmann::json life_json(const LifeStatistics& s) {
  return {{"mean", s.mean},
          {"mean_lower", from_two_samples(s.samples, s.mean_lower)},
          {"mean_upper", from_two_samples(s.samples, s.mean_upper)},
          {"mean_restricted_to_horizon", s.mean_restricted},
          {"sd", from_two_samples(s.samples, s.sd)},
          {"se", from_two_samples(s.samples, s.se)},
          {"b1", quantile_json(b_life_at(s, 0.01))},
          {"b10", quantile_json(b_life_at(s, 0.10))},
          {"b50", quantile_json(b_life_at(s, 0.50))},
          {"exact_quantiles", s.exact_quantiles}};
}

nlohmann::json statistics_source_json(const LifeStatistics& s) {
  nlohmann::json sketch = nlohmann::json::array();
  if (!s.exact_quantiles) {
    sketch = {"life.b1", "life.b10", "life.b50", "reliability", "convergence[].b10 (from_sketch)"};
  }
  return {{"exact_lives_stored", s.exact_quantiles},
          {"from_sketch", sketch},
          {"sketch_relative_width", s.sketch_relative_width},
          {"exact_always",
           {"life.mean", "life.sd", "life.se", "failure_modes", "censored_fraction",
            "failures_by_class", "life_fits.zero_life"}}};
}

static std::string statistics_source_text(const LifeStatistics& s, std::uint64_t cap) {
  if (s.exact_quantiles) return {};
  return fmt::format(
      "  B-lives and R(N) from the quantile sketch (more than {} failures: exact lives not "
      "stored): each value within {:.2g} % of the exact order statistic, bounds widened to the "
      "bins' extents; zero lives, counts and the mean exact; no fits\n",
      cap, 100.0 * s.sketch_relative_width);
}

nlohmann::json failure_modes_json(const LifeStatistics& s) {
  const double n = static_cast<double>(std::max<std::uint64_t>(s.samples, 1));
  nlohmann::json modes;
  for (const auto& m : s.modes) {
    modes[m.mode == FailureMode::erosion ? "erosion" : "clamping"] = {{"count", m.count},
                                                                      {"share", m.share.estimate},
                                                                      {"lower", m.share.lower},
                                                                      {"upper", m.share.upper}};
  }
  modes["censored"] = {{"count", s.censored}, {"share", static_cast<double>(s.censored) / n}};
  return modes;
}

nlohmann::json quantile_json(const LifeQuantile& q) {
  nlohmann::json j = {{"value", optional_number(q.value)},
                      {"lower", optional_number(q.lower)},
                      {"upper", optional_number(q.upper)},
                      {"censored", q.censored},
                      {"from_sketch", q.from_sketch}};
  if (q.one_sided_level) {
    j["one_sided"] = {{"level", *q.one_sided_level},
                      {"lower", optional_number(q.one_sided_lower)},
                      {"rule", kOneSidedQuantileRule}};
  }
  return j;
}

static nlohmann::json chosen_b_lives_json(const LifeStatistics& s) {
  nlohmann::json out = nlohmann::json::array();
  for (double p : s.b_levels_asked) {
    nlohmann::json j = quantile_json(b_life_at(s, p));
    j["p"] = p;
    j["percent"] = 100.0 * p;
    j["rule"] = kQuantileRule;
    out.push_back(std::move(j));
  }
  return out;
}

static nlohmann::json mission_json(const LifeStatistics& s) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : s.at) {
    nlohmann::json j = {{"flights", p.flights}};
    if (p.reliability) {
      j["reliability"] = p.reliability->estimate;
      j["lower"] = p.reliability->lower;
      j["upper"] = p.reliability->upper;
      j["rule"] = s.exact_quantiles ? kReliabilityRule : kReliabilitySketchRule;
    } else {
      j["reliability"] = j["lower"] = j["upper"] = nullptr;
      j["rule"] = kBeyondHorizonRule;
    }
    if (s.one_sided) {
      j["one_sided"] = {{"level", *s.one_sided},
                        {"lower", optional_number(p.one_sided_lower)},
                        {"rule", p.reliability ? kOneSidedReliabilityRule : kBeyondHorizonRule}};
    }
    out.push_back(std::move(j));
  }
  return out;
}

LifeStatistics run_statistics(const RunResult& r, double confidence, const LifeQuestions& q) {
  StatisticsSettings settings;
  settings.confidence = confidence;
  for (double p : q.b_levels) {
    const bool known = std::any_of(settings.b_levels.begin(), settings.b_levels.end(),
                                   [p](double b) { return std::abs(b - p) < 1e-12; });
    if (!known) settings.b_levels.push_back(p);
  }
  settings.mission_flights = q.at_flights;
  settings.one_sided = q.one_sided;
  const Accumulator& acc = r.accumulator;
  double top = 0.0;
  if (acc.exact()) {
    for (double v : acc.failure_lives()) top = std::max(top, v);
  } else {
    top = acc.horizon();
  }
  if (!(top > 0.0)) top = std::isfinite(acc.horizon()) ? acc.horizon() : 1.0;
  top = std::min(top, acc.horizon());
  constexpr int kPoints = 41;
  for (int i = 0; i < kPoints; ++i) settings.reliability_grid.push_back(top * i / (kPoints - 1));
  LifeStatistics s = compute_statistics(acc, settings);
  s.b_levels_asked = q.b_levels;
  return s;
}

LifeAnalysis analyze_lives(const RunResult& r, const LifeStatistics& s) {
  const Accumulator& acc = r.accumulator;
  LifeAnalysis a;
  a.exact = acc.exact();
  a.censored = acc.censored();
  FitSettings settings;
  settings.confidence = s.confidence;
  settings.b_levels.clear();
  for (const auto& q : s.b_lives) settings.b_levels.push_back(q.p);
  settings.one_sided = s.one_sided;
  if (!acc.exact()) {
    const std::string why = fmt::format(
        "exact lives not stored (more than {} failures: the accumulator keeps only its sketch)",
        acc.settings().exact_storage_cap);
    a.fits.fitted_on = "nothing: " + why;
    a.fits.weibull.family = LifeFamily::weibull;
    a.fits.lognormal.family = LifeFamily::lognormal;
    a.fits.weibull.reason = a.fits.lognormal.reason = why;
    // The sketch counts the zero lives exactly (its own bin): p0 stays exact.
    a.fits.zero_life.samples = acc.count();
    a.fits.zero_life.count = acc.sketch().zeros();
    if (acc.count() > 0) {
      a.fits.zero_life.interval =
          clopper_pearson(acc.count(), a.fits.zero_life.count, s.confidence);
    }
    a.zero_lives = a.fits.zero_life.count;
    a.kaplan_meier.confidence = s.confidence;
    return a;
  }
  std::vector<TimeCount> censored;
  if (acc.censored() > 0) censored.push_back({acc.horizon(), static_cast<double>(acc.censored())});
  RightCensoredLives lives = make_lives(
      std::vector<double>(acc.failure_lives().begin(), acc.failure_lives().end()), censored);
  // Memory: the grouped lives are the only per-life copy; the Kaplan-Meier keeps just the
  // reported steps and the fits take the lives over (docs/performance.md "Memory bound").
  a.kaplan_meier = kaplan_meier(lives, s.confidence, kKaplanMeierPoints);
  const bool zero_first = !lives.failures.empty() && lives.failures.front().time == 0.0;
  a.histogram = life_histogram(std::span(lives.failures).subspan(zero_first ? 1 : 0));
  a.fits = fit_lives(std::move(lives), settings);
  a.zero_lives = a.fits.zero_life.count;
  return a;
}

nlohmann::json summary_json(const RunMetadata& meta, const std::vector<UncertainInput>& inputs,
                            const RunResult& r, const LifeStatistics& s, const LifeAnalysis& a) {
  nlohmann::json j;
  j["servolife_version"] = meta.version;
  j["sample_revision"] = meta.sample_revision;
  j["config"] = meta.config;
  j["config_sha256"] = meta.config_sha256;
  j["seed"] = meta.seed;
  j["plan"] = meta.plan;
  j["samples"] = s.samples;
  j["requested_samples"] = meta.requested_samples;
  j["particles"] = {{"erosion", meta.erosion_particles}, {"clamping", meta.clamping_particles}};
  j["trajectory"] = meta.trajectory;
  j["horizon_flights"] = s.horizon;
  j["confidence"] = s.confidence;
  j["stop_reason"] = std::string(to_string(r.stop_reason));
  j["reproducible"] = r.reproducible;
  j["inputs"] = nlohmann::json::array();
  for (const auto& in : inputs) {
    j["inputs"].push_back({{"path", std::string(in.definition->path)},
                           {"unit", std::string(in.definition->unit)},
                           {"distribution", describe(in.distribution)}});
  }
  j["derived_parameters"] = nlohmann::json::array();
  for (const auto& d : meta.derived) {
    j["derived_parameters"].push_back({{"path", d.path},
                                       {"unit", d.unit},
                                       {"value", d.value},
                                       {"source", d.source},
                                       {"formula", d.formula},
                                       {"formula_value", d.formula_value}});
  }
  j["life"] = life_json(s);
  j["statistics_source"] = statistics_source_json(s);
  nlohmann::json rel = {{"flights", nlohmann::json::array()},
                        {"R", nlohmann::json::array()},
                        {"lower", nlohmann::json::array()},
                        {"upper", nlohmann::json::array()}};
  for (const auto& p : s.reliability) {
    if (!p.reliability) continue;
    rel["flights"].push_back(p.flights);
    rel["R"].push_back(p.reliability->estimate);
    rel["lower"].push_back(p.reliability->lower);
    rel["upper"].push_back(p.reliability->upper);
  }
  j["reliability"] = rel;
  if (!s.at.empty()) j["at"] = mission_json(s);
  if (!s.b_levels_asked.empty()) j["b_lives"] = chosen_b_lives_json(s);
  if (s.one_sided) j["one_sided_confidence"] = *s.one_sided;
  j["failure_modes"] = failure_modes_json(s);
  const double n = static_cast<double>(std::max<std::uint64_t>(s.samples, 1));
  j["censored_fraction"] = static_cast<double>(s.censored) / n;
  nlohmann::json by_class = nlohmann::json::object();
  for (const auto& [code, counts] : r.accumulator.class_counts()) {
    by_class[class_name(code)] = {{"erosion", counts[0]}, {"clamping", counts[1]}};
  }
  j["failures_by_class"] = by_class;
  nlohmann::json conv = nlohmann::json::array();
  for (const auto& t : r.trace) {
    conv.push_back({{"samples", t.samples},
                    {"mean", t.mean},
                    {"se", from_two_samples(t.samples, t.se)},
                    {"mean_lower", from_two_samples(t.samples, t.mean_lower)},
                    {"mean_upper", from_two_samples(t.samples, t.mean_upper)},
                    {"b10", quantile_json(t.b10)}});
  }
  j["convergence"] = conv;
  j["life_fits"] = life_fits_json(a);
  j["kaplan_meier"] = kaplan_meier_json(a);
  j["life_histogram"] = histogram_json(a);
  j["timing"] = {
      {"seconds", r.elapsed_s},
      {"samples_per_s", r.elapsed_s > 0 ? static_cast<double>(s.samples) / r.elapsed_s : 0.0},
      {"threads", r.threads},
      {"finished_utc", utc_timestamp(std::chrono::system_clock::now())}};
  require_finite_json(j, "summary.json");  // never a silent NaN/Inf in the output
  return j;
}

std::string summary_text(const RunMetadata& meta, const std::vector<UncertainInput>& inputs,
                         const RunResult& r, const LifeStatistics& s, const LifeAnalysis& a) {
  std::string out;
  out += fmt::format("servolife {}: {} ({} samples, plan {}, seed {})\n", meta.version, meta.config,
                     s.samples, meta.plan, meta.seed);
  out += fmt::format("trajectory: {}; horizon {:.0f} flights\n", meta.trajectory, s.horizon);
  out += fmt::format("uncertain inputs: {}\n", inputs.size());
  for (const auto& in : inputs) {
    out += fmt::format("  {:<42} {} [{}]\n", in.definition->path, describe(in.distribution),
                       in.definition->unit);
  }
  for (const auto& d : meta.derived) {
    if (d.source != "override") continue;
    out += fmt::format("override: {} = {:.6g} {} (derived would be {:.6g})\n", d.path, d.value,
                       d.unit, d.formula_value);
  }
  const int pct = static_cast<int>(std::lround(s.confidence * 100));
  out += fmt::format("\nlife in flights ({} % intervals)\n", pct);
  out += fmt::format("  mean  {:.0f}  [{:.0f}, {:.0f}]{}  sd {:.0f}\n", s.mean, s.mean_lower,
                     s.mean_upper, s.mean_restricted ? " (restricted to the horizon)" : "", s.sd);
  out += fmt::format("  B1    {}\n", quantile_text(b_life_at(s, 0.01)));
  out += fmt::format("  B10   {}\n", quantile_text(b_life_at(s, 0.10)));
  out += fmt::format("  B50   {}\n", quantile_text(b_life_at(s, 0.50)));
  out += questions_text(s);
  out += statistics_source_text(s, r.accumulator.settings().exact_storage_cap);
  const double n = static_cast<double>(std::max<std::uint64_t>(s.samples, 1));
  out += fmt::format("failure modes: erosion {:.1f} %, clamping {:.1f} %, censored {:.1f} %\n",
                     100.0 * s.modes[0].share.estimate, 100.0 * s.modes[1].share.estimate,
                     100.0 * static_cast<double>(s.censored) / n);
  out += life_fits_text(a);
  out += fmt::format("time {:.2f} s on {} threads ({:.0f} samples/s){}\n", r.elapsed_s, r.threads,
                     r.elapsed_s > 0 ? static_cast<double>(s.samples) / r.elapsed_s : 0.0,
                     r.reproducible ? "" : "; NOT reproducible (stopped by time or signal)");
  return out;
}

}  // namespace servolife
