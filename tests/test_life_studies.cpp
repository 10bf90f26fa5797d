// One-at-a-time studies of the life model (engine/studies/sweep.hpp, elasticity.hpp,
// requirement.hpp) with common random numbers: monotone sweeps in the oil class, analytic
// elasticities, requirement inversion checked against an independent scan.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <catch2/catch.hpp>

#include "config_support.hpp"
#include "engine/studies/elasticity.hpp"
#include "engine/studies/requirement.hpp"
#include "engine/studies/sweep.hpp"
#include "engine/util/input_error.hpp"
#include "regex_support.hpp"

using namespace servolife;
using servolife::test::baseline_text;

namespace {

const std::string kUq = std::string(SERVOLIFE_SOURCE_DIR) + "/configs/uq-baseline.toml";

RunOverrides samples(std::uint64_t n) {
  RunOverrides o;
  o.samples = n;
  return o;
}

// The baseline with the oil held at one class (a one-class list trajectory).
Config one_class_config(int code) {
  std::string text = baseline_text();
  text = test::replace(text, "kind = \"progressive\"",
                       "kind = \"list\"\nclasses = [" + std::to_string(code) + "]");
  text = test::regex_replace_all(text, "\nstart_class = 2[^\n]*", "");
  text = test::regex_replace_all(text, "\nmax_class = 8[^\n]*", "");
  return load_config_string(text, "one-class.toml");
}

double b10_lower_bound(const Config& c, const std::string& path, double x, double confidence,
                       const RunOverrides& o) {
  const ConfigOverride ov{path, x};
  const LifeRun r = run_life(apply_overrides(c, {&ov, 1}), o);
  StatisticsSettings s;
  s.confidence = 2.0 * confidence - 1.0;
  s.b_levels = {0.10};
  return compute_statistics(r.result.accumulator, s).b_lives[0].lower.value_or(0.0);
}

// B10 >= target flights at 90 % confidence, searched for over `path` in [lo, hi].
RequirementSettings b10_requirement(std::string path, double target, double lo, double hi) {
  RequirementSettings s;
  s.path = std::move(path);
  s.target = target;
  s.lo = lo;
  s.hi = hi;
  return s;
}

// The boundary of `r` checked by independent runs: the lower bound of B10 meets the target at
// the value found and fails it at the neighbour (or bracket end) found failing.
void check_boundary(const Config& c, const RequirementSettings& s, const RequirementResult& r,
                    const RunOverrides& o) {
  REQUIRE((r.meets_at.has_value() && r.fails_at.has_value()));
  CHECK(b10_lower_bound(c, s.path, r.meets_at->value, s.confidence, o) >= s.target);
  CHECK(b10_lower_bound(c, s.path, r.fails_at->value, s.confidence, o) < s.target);
}

}  // namespace

TEST_CASE("Dirtier oil never gives a longer life in a sweep (common random numbers)", "[studies]") {
  // Physics: a dirtier starting class raises every class of the trajectory, so each sample's
  // wear rate and clamping force can only grow; with the same streams per sample the order
  // statistics cannot rise. Checked on the uncertain config (Markov history).
  const Config c = load_config(kUq);
  const std::vector<double> classes{4, 5, 6, 7, 8, 9, 10};
  const auto points = run_sweep(c, "life.trajectory.start_class", classes, samples(4000));
  REQUIRE(points.size() == classes.size());
  for (std::size_t k = 1; k < points.size(); ++k) {
    INFO("class " << classes[k]);
    const auto& prev = points[k - 1].stats;
    const auto& cur = points[k].stats;
    CHECK(cur.mean <= prev.mean);
    CHECK(b_life_at(cur, 0.10).value.value_or(0) <= b_life_at(prev, 0.10).value.value_or(0));
    CHECK(b_life_at(cur, 0.50).value.value_or(0) <= b_life_at(prev, 0.50).value.value_or(0));
  }
  CHECK(*b_life_at(points[0].stats, 0.10).value > 0.0);  // not trivially 0 everywhere
  // The same value twice: bit-identical statistics (the runs share seed, plan and streams).
  const auto again = run_sweep(c, "life.trajectory.start_class", {6, 6}, samples(4000));
  CHECK(again[0].stats.mean == again[1].stats.mean);
  CHECK(again[0].stats.mean == points[2].stats.mean);
}

TEST_CASE("Elasticities of life to wear density and erosion coefficient are +1 and -1",
          "[studies]") {
  // At one class the erosion life is Le,crit / (wear per flight), with wear per flight
  // = rate * T0 / rho_wear and rate proportional to C (Eqs. 29, 50): life ∝ rho_wear / C, so
  // the elasticities are exactly +1 and -1 up to the rounding of lives to whole flights
  // (1 flight in 7e4: tolerance 1e-3). The interval length M does not matter at one class.
  const Config c = one_class_config(7);
  ElasticitySettings s;
  s.uncertain_inputs = false;
  s.params = {"life.wear_density", "erosion.C", "life.trajectory.flights_per_interval"};
  const ElasticityStudy e = run_elasticity(c, s, samples(500));
  REQUIRE(e.rows.size() == 3);
  CHECK(*e.rows[0].mean_elasticity == Approx(1.0).margin(1e-3));
  CHECK(*e.rows[0].b10_elasticity == Approx(1.0).margin(1e-3));
  CHECK(*e.rows[1].mean_elasticity == Approx(-1.0).margin(1e-3));
  CHECK(*e.rows[1].b10_elasticity == Approx(-1.0).margin(1e-3));
  CHECK(*e.rows[2].mean_elasticity == Approx(0.0).margin(1e-3));
  CHECK(e.rows[0].nominal == 7800.0);
  CHECK(e.rows[0].minus.x == Approx(7800.0 * 0.95).epsilon(1e-15));
  CHECK_FALSE(e.rows[0].tornado_low.has_value());  // a config value, not an uncertain input
}

TEST_CASE("log_slope: the elasticity of a power law, undefined at zero", "[studies]") {
  // S = 3 x^2.5: ln S(1.1) - ln S(0.9) over ln 1.1 - ln 0.9 is exactly 2.5.
  CHECK(*log_slope(0.9, 1.1, 3 * std::pow(0.9, 2.5), 3 * std::pow(1.1, 2.5)) ==
        Approx(2.5).epsilon(1e-12));
  CHECK_FALSE(log_slope(0.9, 1.1, 0.0, 5.0).has_value());
  CHECK_FALSE(log_slope(0.9, 1.1, std::nullopt, 5.0).has_value());
  CHECK_FALSE(log_slope(0.0, 0.0, 1.0, 2.0).has_value());
}

TEST_CASE("Tornado rows for uncertain inputs at their 10 % / 90 % quantiles", "[studies]") {
  const Config c = load_config(kUq);
  ElasticitySettings s;
  s.uncertain_inputs = false;
  s.params = {"clamping.geometry.clearance_um"};  // uniform(2, 4) in the config
  const ElasticityStudy e = run_elasticity(c, s, samples(1000));
  REQUIRE(e.rows.size() == 1);
  const ElasticityRow& r = e.rows[0];
  CHECK(r.uncertain);
  CHECK(r.nominal == Approx(3.0).epsilon(1e-12));  // the median of uniform(2, 4)
  CHECK(r.tornado_low->x == Approx(2.2).epsilon(1e-12));
  CHECK(r.tornado_high->x == Approx(3.8).epsilon(1e-12));
  // The clamping force grows about as h^6 (docs/methods.md, clamping): a tight valve lives longer.
  CHECK(r.tornado_low->stats.mean > e.base.mean);
  CHECK(r.tornado_high->stats.mean < e.base.mean);
  CHECK(*r.mean_elasticity < -1.0);
}

TEST_CASE("A whole-number input is differenced at whole values, one class either side",
          "[studies]") {
  // uq-baseline samples the start class from uniform(4.5, 7.5), rounded: median 6, and
  // 6 (1 ± 0.05) would round back to 6 (an elasticity of exactly 0 before this rule).
  const Config c = load_config(kUq);
  ElasticitySettings s;
  s.uncertain_inputs = false;
  s.params = {"life.trajectory.start_class"};
  const ElasticityStudy e = run_elasticity(c, s, samples(1000));
  REQUIRE(e.rows.size() == 1);
  const ElasticityRow& r = e.rows[0];
  CHECK(r.nominal == 6.0);
  CHECK(r.minus.x == 5.0);
  CHECK(r.plus.x == 7.0);
  CHECK(r.tornado_low->x == 5.0);   // 10 % quantile 4.8, rounded
  CHECK(r.tornado_high->x == 7.0);  // 90 % quantile 7.2, rounded
  // The same points as a sweep over the class (common random numbers: bit-identical).
  const auto sweep = run_sweep(c, "life.trajectory.start_class", {5, 7}, samples(1000));
  CHECK(r.minus.stats.mean == sweep[0].stats.mean);
  CHECK(r.plus.stats.mean == sweep[1].stats.mean);
  // Dirtier oil, shorter life; E uses ln 7 - ln 5.
  REQUIRE(r.mean_elasticity.has_value());
  CHECK(*r.mean_elasticity ==
        Approx(std::log(sweep[1].stats.mean / sweep[0].stats.mean) / std::log(7.0 / 5.0))
            .epsilon(1e-12));
  CHECK(*r.mean_elasticity < 0.0);
}

TEST_CASE("Requirement inversion over the class returns the boundary of an independent scan",
          "[studies]") {
  const Config c = load_config(kUq);
  const RunOverrides o = samples(4000);
  const RequirementSettings s = b10_requirement("life.trajectory.start_class", 3000.0, 4, 10);
  const RequirementResult r = invert_requirement(c, s, o);
  REQUIRE(r.status == RequirementStatus::found);
  REQUIRE(r.integer);
  REQUIRE(r.meets_at.has_value());
  CHECK(r.monotone);
  const double v = r.meets_at->value;
  CHECK(r.fails_at->value == v + 1.0);
  // Independently: the lower 90 % bound of B10 at every class, the dirtiest that meets.
  double dirtiest = -1.0;
  for (double k = 4; k <= 10; ++k) {
    if (b10_lower_bound(c, s.path, k, s.confidence, o) >= s.target) dirtiest = k;
  }
  CHECK(v == dirtiest);
  check_boundary(c, s, r, o);
  CHECK(r.evaluations.size() < 7);  // bisection, not a scan
}

TEST_CASE("Continuous requirement inversion brackets the boundary within the tolerance",
          "[studies]") {
  const Config c = load_config(kUq);
  const RunOverrides o = samples(3000);
  RequirementSettings s = b10_requirement("clamping.geometry.clearance_um", 8000.0, 2.0, 3.0);
  s.tolerance = 0.01;
  const RequirementResult r = invert_requirement(c, s, o);
  REQUIRE(r.status == RequirementStatus::found);
  CHECK_FALSE(r.integer);
  CHECK(r.meets_at->meets);
  CHECK_FALSE(r.fails_at->meets);
  CHECK(r.fails_at->value > r.meets_at->value);  // a larger clearance is worse
  CHECK(r.fails_at->value - r.meets_at->value <= 0.01);
  check_boundary(c, s, r, o);
}

TEST_CASE("Requirement met everywhere / never, and bad settings", "[studies]") {
  const Config c = load_config_string(baseline_text(), "baseline.toml");
  // The baseline lives ~28,000-33,000 flights at every start class.
  RequirementSettings s = b10_requirement("life.trajectory.start_class", 1000.0, 2, 8);
  CHECK(invert_requirement(c, s, samples(200)).status == RequirementStatus::met_everywhere);
  s.target = 1e6;
  CHECK(invert_requirement(c, s, samples(200)).status == RequirementStatus::never_met);
  s.confidence = 1.0;
  CHECK_THROWS_AS(invert_requirement(c, s, samples(200)), InputError);
  s.confidence = 0.9;
  s.lo = 8;
  s.hi = 2;
  CHECK_THROWS_AS(invert_requirement(c, s, samples(200)), InputError);
}
