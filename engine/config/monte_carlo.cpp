#include "engine/config/monte_carlo.hpp"

#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/toml/limits.hpp"
#include "engine/toml/reader.hpp"

namespace servolife {

MonteCarloSettings read_monte_carlo(const TableReader& t) {
  const MonteCarloSettings d{};  // the defaults, also used when [monte_carlo] is absent
  MonteCarloSettings s;
  const auto count = [&t](std::string_view key, std::uint64_t fallback, double max,
                          std::string_view unit) {
    return t.integer_or<std::uint64_t>(key, fallback, Range::closed(1, max), unit);
  };
  s.samples = count("samples", d.samples, 1e12, "samples");
  s.seed = t.integer_or<std::uint64_t>("seed", d.seed, Range::closed(0, 9.2e18), "-");
  s.plan = t.text_or("plan", d.plan, {"monte_carlo", "lhs", "sobol"});
  s.batch_size = count("batch_size", d.batch_size, 1 << 20, "samples");
  s.erosion_particles = static_cast<std::uint32_t>(
      count("erosion_particles", d.erosion_particles, 1 << 16, "particles"));
  s.clamping_particles = static_cast<std::uint32_t>(
      count("clamping_particles", d.clamping_particles, 1 << 16, "particles"));
  s.confidence = t.number_or("confidence", d.confidence, "-", Range::open(0.0, 1.0));
  s.exact_storage_cap = t.integer_or<std::uint64_t>("exact_storage_cap", d.exact_storage_cap,
                                                    Range::closed(0, 1e9), "lives");
  // Statistics only: they change no sample (docs/running.md "summary.json": at, b_lives).
  s.at_flights = t.numbers_or_empty("at_flights", "flights", Range::non_negative());
  s.b_lives_percent = t.numbers_or_empty("b_lives_percent", "%", Range::open(0.0, 100.0));
  s.one_sided_confidence = t.number_or("one_sided_confidence", 0.0, "-", Range::open(0.5, 1.0));
  if (const auto st = t.optional_table("stopping")) {
    s.stopping.target_rel_se_mean =
        st->number_or("target_rel_se_mean", 0.0, "-", Range::closed(0.0, 1.0));
    s.stopping.target_rel_halfwidth_b10 =
        st->number_or("target_rel_halfwidth_b10", 0.0, "-", Range::closed(0.0, 1.0));
    s.stopping.max_samples =
        st->integer_or<std::uint64_t>("max_samples", 0, Range::closed(0, 1e12), "samples");
    s.stopping.wall_time_limit =
        st->number_or("wall_time_limit_s", 0.0, "s", Range::non_negative());
    const bool has_target =
        s.stopping.target_rel_se_mean > 0.0 || s.stopping.target_rel_halfwidth_b10 > 0.0;
    if (has_target && s.stopping.max_samples < s.samples) {
      st->fail("max_samples", fmt::format("with a stopping target, max_samples must be given and "
                                          "at least monte_carlo.samples = {}",
                                          s.samples));
    }
  }
  return s;
}

std::vector<UncertainParameter> read_uncertainty(const TableReader& t) {
  std::vector<UncertainParameter> out;
  if (!t.has("parameter")) return out;
  std::set<std::string> seen;
  for (const TableReader& p : t.array_of_tables("parameter")) {
    const std::string path = p.text("path");
    if (!seen.insert(path).second)
      p.fail("path", fmt::format("'{}' is listed twice", bounded_text(path)));
    const std::string kind = p.text("dist");
    DistributionParams params;
    for (const std::string& key : p.keys()) {
      if (key == "path" || key == "dist") continue;
      params[key] = p.number(key, "the path key's unit (gsd, sigma, shape: -; mu: ln of it)");
    }
    try {
      out.push_back({path, make_distribution(kind, params), p.line_of("path")});
    } catch (const std::invalid_argument& e) {
      p.fail(key_quoted_in(e.what(), p.keys(), "dist"), e.what());
    }
  }
  return out;
}

std::string mission_flights_violation(const std::vector<double>& flights, double horizon) {
  for (double n : flights) {
    if (n > horizon) {
      return fmt::format(
          "{} flights is beyond the horizon life.trajectory.horizon_flights = {}, where the "
          "samples are censored and R(N) is not estimable by counting; allowed: 0 to {}",
          n, horizon, horizon);
    }
  }
  return {};
}

}  // namespace servolife
