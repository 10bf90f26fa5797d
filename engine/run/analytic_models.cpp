#include "engine/run/analytic_models.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/mc/random_streams.hpp"
#include "engine/toml/reader.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/sha256.hpp"

namespace servolife {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kUMin = 0x1p-53;        // the plan's smallest coordinate
constexpr double kUMax = 1.0 - 0x1p-53;  // and largest
// The largest |f| term and standard deviation allowed: the estimators square and sum f over
// up to 1e12 rows, which must stay finite.
constexpr double kMaxMagnitude = 1e100;

// The parameter of largest magnitude among `keys` (the one to name when a range overflows).
std::string largest_parameter(const DistributionParams& params, std::string_view fallback) {
  std::string worst(fallback);
  double largest = -1.0;
  for (const auto& [key, value] : params) {
    if (!(std::abs(value) <= largest)) {
      largest = std::abs(value);
      worst = key;
    }
  }
  return worst;
}

// An input's sampled range and sd, and the coefficient times them, within kMaxMagnitude.
void check_input_magnitude(const TableReader& p, const AnalyticInput& in,
                           const DistributionParams& params) {
  const double lo = quantile(in.distribution, kUMin);
  const double hi = quantile(in.distribution, kUMax);
  const double sd = std::sqrt(variance(in.distribution));
  const double reach = std::max({std::abs(lo), std::abs(hi), sd});
  if (!(reach <= kMaxMagnitude)) {
    p.fail(largest_parameter(params, "dist"),
           fmt::format("the input's sampled range [{:.4g}, {:.4g}] (sd {:.4g}) reaches beyond "
                       "±1e100, where the estimators' sums of squares overflow; allowed: a "
                       "distribution within ±1e100",
                       lo, hi, sd));
  }
  if (!(std::abs(in.coefficient) * reach <= kMaxMagnitude)) {
    p.fail("coefficient",
           fmt::format("coefficient × input reaches {:.4g}, beyond ±1e100, where the "
                       "estimators' sums of squares overflow; allowed: |coefficient| ≤ {:.4g}",
                       std::abs(in.coefficient) * reach, kMaxMagnitude / reach));
  }
}

std::vector<AnalyticInput> ishigami_inputs() {
  std::vector<AnalyticInput> in;
  for (const char* name : {"x1", "x2", "x3"}) {
    in.push_back({name, ParameterDistribution::uniform(-kPi, kPi), 1.0});
  }
  return in;
}

std::vector<AnalyticInput> read_linear_inputs(const TableReader& t) {
  std::vector<AnalyticInput> out;
  std::set<std::string> seen;
  for (const TableReader& p : t.array_of_tables("input")) {
    AnalyticInput in;
    in.name = p.text("name");
    if (!seen.insert(in.name).second) p.fail("name", fmt::format("'{}' is listed twice", in.name));
    in.coefficient = p.number("coefficient", "1/(unit of x)", Range::any());
    const std::string kind = p.text("dist");
    DistributionParams params;
    for (const std::string& key : p.keys()) {
      if (key == "name" || key == "dist" || key == "coefficient") continue;
      params[key] = p.number(key, "the unit of x (gsd, sigma, shape: -; mu: ln of it)");
    }
    try {
      in.distribution = make_distribution(kind, params);
    } catch (const std::invalid_argument& e) {
      p.fail(key_quoted_in(e.what(), p.keys(), "dist"), e.what());
    }
    check_input_magnitude(p, in, params);
    out.push_back(std::move(in));
  }
  if (out.empty()) t.fail("input", "the linear model needs at least one [[analytic.input]]");
  return out;
}

AnalyticNoise read_noise(const TableReader& t, const std::vector<AnalyticInput>& inputs) {
  AnalyticNoise n;
  n.sd = t.number_or("noise_sd", 0.0, "unit of y", Range::closed(0.0, kMaxMagnitude));
  if (t.has("noise_input") != t.has("noise_slope")) {
    t.fail(t.has("noise_input") ? "noise_input" : "noise_slope",
           "noise_input and noise_slope go together (the noise is (noise_sd + noise_slope x) Z)");
  }
  if (t.has("noise_input")) {
    const std::string name = t.text("noise_input");
    const auto it = std::find_if(inputs.begin(), inputs.end(),
                                 [&](const AnalyticInput& in) { return in.name == name; });
    if (it == inputs.end()) {
      std::string names;
      for (const auto& in : inputs) names += (names.empty() ? "" : ", ") + in.name;
      t.fail("noise_input", fmt::format("'{}' is not an input; allowed: {}", name, names));
    }
    n.input = static_cast<std::size_t>(it - inputs.begin());
    n.slope = t.number("noise_slope", "unit of y / unit of x", Range::any());
    const auto& dist = inputs[n.input.value()].distribution;
    const double reach = std::max(std::abs(quantile(dist, kUMin)), std::abs(quantile(dist, kUMax)));
    if (!(std::abs(n.slope) * reach <= kMaxMagnitude)) {
      t.fail("noise_slope", fmt::format("noise_slope × {} reaches {:.4g}, beyond ±1e100; allowed: "
                                        "|noise_slope| ≤ {:.4g}",
                                        name, std::abs(n.slope) * reach, kMaxMagnitude / reach));
    }
  }
  return n;
}

double ishigami(double a, double b, std::span<const double> x) {
  const double s1 = std::sin(x[0]);
  const double s2 = std::sin(x[1]);
  const double x3sq = x[2] * x[2];
  return s1 + a * s2 * s2 + b * x3sq * x3sq * s1;
}

}  // namespace

std::optional<AnalyticConfig> read_analytic_config(std::string_view text, const std::string& name) {
  const auto doc = parse_toml_string(text, name);
  const TableReader root(doc);
  const auto t = root.optional_table("analytic");
  if (!t) return std::nullopt;
  AnalyticConfig c;
  c.source = name;
  c.sha256 = sha256_hex(text);
  const std::string model = t->text("model", {"ishigami", "linear"});
  if (model == "ishigami") {
    c.kind = AnalyticKind::ishigami;
    c.a = t->number_or("a", 7.0, "-", Range::closed(-kMaxMagnitude, kMaxMagnitude));
    c.b = t->number_or("b", 0.1, "-", Range::closed(-kMaxMagnitude / 100, kMaxMagnitude / 100));
    c.inputs = ishigami_inputs();
  } else {
    c.kind = AnalyticKind::linear;
    c.inputs = read_linear_inputs(*t);
  }
  c.noise = read_noise(*t, c.inputs);
  if (const auto mc = root.optional_table("monte_carlo")) c.monte_carlo = read_monte_carlo(*mc);
  root.reject_unused();
  return c;
}

ExactIndices exact_indices(const AnalyticConfig& c) {
  // Partial variances of f: first order V_i and total VT_i.
  std::vector<double> vi, vt;
  double vf = 0.0;
  if (c.kind == AnalyticKind::ishigami) {
    const double pi4 = std::pow(kPi, 4);
    const double v1 = 0.5 * std::pow(1.0 + c.b * pi4 / 5.0, 2);  // V1 = (1 + bπ⁴/5)²/2
    const double v2 = c.a * c.a / 8.0;                           // V2 = a²/8
    const double v13 = 8.0 * c.b * c.b * pi4 * pi4 / 225.0;      // V13 = 8b²π⁸/225
    vi = {v1, v2, 0.0};
    vt = {v1 + v13, v2, v13};
    vf = v1 + v2 + v13;
  } else {
    for (const auto& in : c.inputs) {
      vi.push_back(in.coefficient * in.coefficient * variance(in.distribution));
      vf += vi.back();
    }
    vt = vi;
  }
  // The noise (σ + τ x_k) Z: m = E h, v = Var h.
  const AnalyticNoise& n = c.noise;
  const double m = n.sd + (n.input ? n.slope * mean(c.inputs[*n.input].distribution) : 0.0);
  const double v = n.input ? n.slope * n.slope * variance(c.inputs[*n.input].distribution) : 0.0;
  const double total = vf + m * m + v;
  const auto share = [total](double x) { return total > 0.0 ? x / total : 0.0; };
  ExactIndices e;
  for (std::size_t i = 0; i < vi.size(); ++i) {
    const double own = n.input == i ? v : 0.0;
    e.first.push_back(share(vi[i]));
    e.total.push_back(share(vt[i] + own));
    e.fixed_history.push_back(share(vi[i] + own));
  }
  e.streams_first = share(m * m);
  e.streams_total = share(m * m + v);
  return e;
}

AnalyticEvaluator::AnalyticEvaluator(AnalyticConfig config) : config_(std::move(config)) {
  if (config_.kind == AnalyticKind::ishigami) {
    // |sin x1 (1 + b x3⁴)| <= 1 + |b| π⁴ and a sin² x2 >= min(0, a).
    offset_ = -(1.0 + std::abs(config_.b) * std::pow(kPi, 4)) + std::min(0.0, config_.a);
  } else {
    for (const auto& in : config_.inputs) {
      const double lo = in.coefficient * quantile(in.distribution, kUMin);
      const double hi = in.coefficient * quantile(in.distribution, kUMax);
      offset_ += std::min(lo, hi);
    }
  }
  // |(σ + τ x_k) Z| <= max |σ + τ x_k| over the box times max |Z| over u in [2^-53, 1 - 2^-53].
  const AnalyticNoise& n = config_.noise;
  if (n.active()) {
    double h = std::abs(n.sd);
    if (n.input) {
      const auto& dist = config_.inputs[*n.input].distribution;
      h = std::max(std::abs(n.sd + n.slope * quantile(dist, kUMin)),
                   std::abs(n.sd + n.slope * quantile(dist, kUMax)));
    }
    const double z =
        std::max(-quantile(standard_normal_, kUMin), quantile(standard_normal_, kUMax));
    offset_ -= h * z;
  }
}

double AnalyticEvaluator::value(std::span<const double> x) const {
  if (config_.kind == AnalyticKind::ishigami) return ishigami(config_.a, config_.b, x);
  double y = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) y += config_.inputs[i].coefficient * x[i];
  return y;
}

void AnalyticEvaluator::evaluate(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                                 std::span<SampleResult> out, BatchScratch& /*scratch*/) const {
  const std::size_t d = config_.inputs.size();
  const AnalyticNoise& n = config_.noise;
  std::vector<double> x(d);
  for (std::size_t r = 0; r < out.size(); ++r) {
    for (std::size_t i = 0; i < d; ++i)
      x[i] = quantile(config_.inputs[i].distribution, u[r * d + i]);
    double y = value(x);
    if (n.active()) {
      SampleRng rng = make_rng(seed, first + r, Stream::analytic_noise);
      const double z = quantile(standard_normal_, uniform_open(rng));
      y += (n.sd + (n.input ? n.slope * x[*n.input] : 0.0)) * z;
    }
    // y - y_min >= 0 up to rounding of the Ishigami terms; clamp that rounding.
    out[r] = {std::max(0.0, y - offset_), FailureMode::erosion, false, 0};
  }
}

}  // namespace servolife
