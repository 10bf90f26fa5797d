#include "engine/analytic_models.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/input_error.hpp"
#include "engine/sha256.hpp"
#include "engine/toml_reader.hpp"

namespace servolife {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kUMin = 0x1p-53;        // the plan's smallest coordinate
constexpr double kUMax = 1.0 - 0x1p-53;  // and largest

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
    out.push_back(std::move(in));
  }
  if (out.empty()) t.fail("input", "the linear model needs at least one [[analytic.input]]");
  return out;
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
    c.a = t->number_or("a", 7.0, "-", Range::any());
    c.b = t->number_or("b", 0.1, "-", Range::any());
    c.inputs = ishigami_inputs();
  } else {
    c.kind = AnalyticKind::linear;
    c.inputs = read_linear_inputs(*t);
  }
  if (const auto mc = root.optional_table("monte_carlo")) c.monte_carlo = read_monte_carlo(*mc);
  root.reject_unused();
  return c;
}

ExactIndices exact_indices(const AnalyticConfig& c) {
  ExactIndices e;
  if (c.kind == AnalyticKind::ishigami) {
    const double pi4 = std::pow(kPi, 4);
    const double v1 = 0.5 * std::pow(1.0 + c.b * pi4 / 5.0, 2);  // V1 = (1 + bπ⁴/5)²/2
    const double v2 = c.a * c.a / 8.0;                           // V2 = a²/8
    const double v13 = 8.0 * c.b * c.b * pi4 * pi4 / 225.0;      // V13 = 8b²π⁸/225
    const double v = v1 + v2 + v13;
    e.first = {v1 / v, v2 / v, 0.0};
    e.total = {(v1 + v13) / v, v2 / v, v13 / v};
    return e;
  }
  double sum = 0.0;
  for (const auto& in : c.inputs)
    sum += in.coefficient * in.coefficient * variance(in.distribution);
  for (const auto& in : c.inputs) {
    const double s =
        sum > 0.0 ? in.coefficient * in.coefficient * variance(in.distribution) / sum : 0.0;
    e.first.push_back(s);
    e.total.push_back(s);
  }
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
}

double AnalyticEvaluator::value(std::span<const double> x) const {
  if (config_.kind == AnalyticKind::ishigami) return ishigami(config_.a, config_.b, x);
  double y = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) y += config_.inputs[i].coefficient * x[i];
  return y;
}

void AnalyticEvaluator::evaluate(std::uint64_t /*seed*/, std::uint64_t /*first*/,
                                 std::span<const double> u, std::span<SampleResult> out,
                                 BatchScratch& /*scratch*/) const {
  const std::size_t d = config_.inputs.size();
  std::vector<double> x(d);
  for (std::size_t r = 0; r < out.size(); ++r) {
    for (std::size_t i = 0; i < d; ++i)
      x[i] = quantile(config_.inputs[i].distribution, u[r * d + i]);
    // y - y_min >= 0 up to rounding of the Ishigami terms; clamp that rounding.
    out[r] = {std::max(0.0, value(x) - offset_), FailureMode::erosion, false, 0};
  }
}

}  // namespace servolife
