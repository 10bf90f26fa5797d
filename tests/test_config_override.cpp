// Config overrides for sensitivity studies (engine/config/override.hpp): a value written into
// the parsed document and validated like input, uncertain inputs fixed, clear errors.
#include <string>

#include <catch2/catch.hpp>

#include "config_support.hpp"
#include "engine/config/override.hpp"
#include "engine/util/input_error.hpp"

using namespace servolife;
using servolife::test::baseline_text;
using servolife::test::override_error;

namespace {

const std::string kUq = std::string(SERVOLIFE_SOURCE_DIR) + "/configs/uq-baseline.toml";

}  // namespace

TEST_CASE("An override changes the value and keeps everything else", "[override]") {
  const Config base = load_config_string(baseline_text(), "baseline.toml");
  const ConfigOverride o[] = {{"life.trajectory.start_class", 5}, {"life.wear_density", 1070.0}};
  const Config c = apply_overrides(base, o);
  CHECK(base.life.trajectory.start_class == 2);  // the baseline's value
  CHECK(c.life.trajectory.start_class == 5);
  CHECK(c.life.wear_density == 1070.0);
  CHECK(c.valve.Ka == base.valve.Ka);
  CHECK(c.source == base.source);
  CHECK(c.sha256 == base.sha256);
  // A key with a default, absent from the file, is created; an array-of-tables element works.
  const ConfigOverride conf{"monte_carlo.confidence", 0.8};
  CHECK(apply_overrides(base, {&conf, 1}).monte_carlo.confidence == 0.8);
  const ConfigOverride phase{"mission.phase[4].duration_min", 50.0};
  CHECK(apply_overrides(base, {&phase, 1}).mission.phases[4].duration == 3000.0);  // 50 min in s
}

TEST_CASE("An override is validated like input", "[override]") {
  const Config base = load_config_string(baseline_text(), "baseline.toml");
  // Out of the reader's range: the message names the path and the value.
  const std::string range = override_error(base, "life.trajectory.start_class", 20);
  CHECK_THAT(range, Catch::StartsWith("life.trajectory.start_class = 20: "));
  CHECK_THAT(range, Catch::Contains("key 'life.trajectory.start_class'"));
  CHECK_THAT(range, Catch::Contains("value 20 is out of range; allowed: [0, 12]"));
  // Cross-field condition (engine/config/model_conditions.cpp): Ka must exceed Km = 15.
  CHECK_THAT(override_error(base, "valve.torque_motor.Ka", 10.0),
             Catch::Contains("Ka = 10 N·m/rad must exceed Km = 15 N·m/rad"));
  // An integer key given a fraction.
  CHECK_THAT(override_error(base, "life.trajectory.start_class", 4.5),
             Catch::Contains("start_class = 4.5"));
  // Unknown path: the usual unknown-key error with a suggestion.
  const std::string unknown = override_error(base, "life.trajectory.start_clas", 4);
  CHECK_THAT(unknown, Catch::Contains("start_clas"));
  CHECK_THAT(unknown, Catch::Contains("did you mean"));
  // Not a number at that path.
  CHECK_THAT(override_error(base, "life.trajectory.kind", 1), Catch::Contains("not a number"));
  CHECK_THAT(override_error(base, "life.trajectory", 1), Catch::Contains("table"));
  CHECK_THAT(override_error(base, "mission.phase[99].duration_min", 1),
             Catch::Contains("index 99"));
}

TEST_CASE("An uncertain input is fixed at the value, checked against its range", "[override]") {
  const Config base = load_config(kUq);
  const ConfigOverride o{"clamping.geometry.clearance_um", 2.5};
  const Config c = apply_overrides(base, {&o, 1});
  const UncertainParameter* p = find_uncertain(c, "clamping.geometry.clearance_um");
  REQUIRE(p != nullptr);
  CHECK(p->distribution.kind() == DistributionKind::fixed);
  CHECK(quantile(p->distribution, 0.3) == 2.5);
  CHECK(c.uncertainty.size() == base.uncertainty.size());  // the plan keeps its dimensions
  CHECK(find_uncertain(c, "erosion.C")->distribution.kind() == DistributionKind::lognormal);
  const std::string negative = override_error(base, "clamping.geometry.clearance_um", -1.0);
  CHECK_THAT(negative, Catch::Contains("clearance_um = -1"));
  CHECK_THAT(negative, Catch::Contains("outside what the key allows (> 0 µm)"));
  // The fixed value meets the cross-field rules too: uq-baseline's Markov chain never goes
  // below min_class = 4 (configs/uq-baseline.toml), so a start class of 3 is refused.
  const std::string below = override_error(base, "life.trajectory.start_class", 3);
  CHECK_THAT(below, Catch::StartsWith("life.trajectory.start_class = 3: "));
  CHECK_THAT(below, Catch::Contains("start class 3 is below min_class 4"));
  CHECK(override_error(base, "life.trajectory.start_class", 4).empty());
  // A sampled class is rounded, but a fixed one must be whole.
  CHECK_THAT(override_error(base, "life.trajectory.start_class", 4.5),
             Catch::Contains("expected an integer, got 4.5"));
}

TEST_CASE("Config values and number lists", "[override]") {
  const Config base = load_config_string(baseline_text(), "baseline.toml");
  CHECK(config_number(base, "life.wear_density") == 7800.0);
  CHECK_FALSE(config_number(base, "monte_carlo.confidence").has_value());
  CHECK(config_value_is_integer(base, "life.trajectory.start_class"));
  CHECK_FALSE(config_value_is_integer(base, "life.wear_density"));
  CHECK_THROWS_AS(config_number(base, "life.trajectory.kind"), InputError);
  CHECK(parse_number_list("4, 5,6.5", "--values") == std::vector<double>{4, 5, 6.5});
  CHECK_THROWS_WITH(parse_number_list("4,x", "--values"), Catch::Contains("\"x\""));
  CHECK_THROWS_AS(parse_number_list("", "--values"), InputError);
  CHECK_THROWS_AS(parse_number_list("1,,2", "--values"), InputError);
}

TEST_CASE("An override path is bounded like a config's nesting", "[override]") {
  const Config base = load_config_string(baseline_text(), "baseline.toml");
  // 40 keys: an override would build tables deeper than a file may (32 levels).
  std::string deep = "valve";
  for (int i = 0; i < 39; ++i) deep += ".a";
  CHECK_THAT(override_error(base, deep, 1.0),
             Catch::Contains("has 40 keys and 83 characters; at most 32 keys and 256 characters"));
  const std::string long_path = "valve." + std::string(300, 'k');
  const std::string msg = override_error(base, long_path, 1.0);
  CHECK_THAT(msg, Catch::Contains("at most 32 keys and 256 characters allowed"));
  CHECK(msg.size() < 400);  // the path is quoted cut to a bounded prefix
  // A key made by an override that no reader asks for is an unknown key, as in a file.
  CHECK_THAT(override_error(base, "valve.torque_motor.Kx", 1.0),
             Catch::Contains("unknown key 'valve.torque_motor.Kx'"));
}
