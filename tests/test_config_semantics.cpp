// Keys the configured life model does not read (engine/toml/reader.hpp: life_model_use): an
// uncertain input or a study path (sweep, elasticity, require) that names one is refused with
// the model choice that makes it inert, instead of giving bit-identical results.
#include <string>

#include <catch2/catch.hpp>

#include "cli_support.hpp"
#include "config_support.hpp"
#include "engine/config/override.hpp"
#include "engine/toml/reader.hpp"
#include "engine/util/input_error.hpp"

using namespace servolife;
using servolife::test::override_error;

namespace {

const std::string kUq = std::string(SERVOLIFE_SOURCE_DIR) + "/configs/uq-baseline.toml";

// The baseline with one uncertain input appended (and `from` replaced by `to` first).
std::string with_uncertain(const std::string& path, const std::string& from = {},
                           const std::string& to = {}) {
  std::string text = test::baseline_text();
  if (!from.empty()) text = test::replace(text, from, to);
  return text + "\n[[uncertainty.parameter]]\npath = \"" + path +
         "\"\ndist = \"uniform\"\nlower = 0.1\nupper = 0.2\n";
}

KeyUse::Kind use_of(const Config& c, const std::string& path) {
  return life_model_use(*c.document, path).kind;
}

}  // namespace

TEST_CASE("contamination.class is not a study path of the life model", "[semantics]") {
  const Config uq = load_config(kUq);
  const std::string e = override_error(uq, "contamination.class", 5);
  CHECK_THAT(e, Catch::StartsWith("contamination.class = 5: key 'contamination.class' is not read "
                                  "by the life model"));
  // The message names the model choice and its line (uq-baseline.toml line 113).
  CHECK_THAT(e, Catch::Contains("life.trajectory.kind = \"markov\" ("));
  CHECK_THAT(e, Catch::Contains("uq-baseline.toml:113)"));
  CHECK_THAT(e, Catch::Contains("start_class"));
  // Every study command refuses it, exit 2, before any run.
  using test::run;
  const std::string out = " --samples 64 --out " + test::temp_path("sem_out").string();
  for (const std::string& cmd :
       {"sweep " + kUq + " --param contamination.class --values 5,7",
        "elasticity " + kUq + " --no-inputs --param contamination.class",
        "require " + kUq + " --b10 100 --param contamination.class --range 4,8"}) {
    const auto r = run(cmd + out);
    INFO(cmd);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("'contamination.class' is not read by the life model"));
    CHECK_FALSE(std::filesystem::exists(test::temp_path("sem_out")));
  }
}

TEST_CASE("A step-response key is not a study path of the life model", "[semantics]") {
  const Config uq = load_config(kUq);
  // The life model's Eq. 49 is the static force balance: rho, the solver, the settling
  // criterion, the linear model and the clean-oil Ff1 do not enter it.
  for (const char* path : {"valve.flow.rho", "valve.torque_motor.Ja", "solver.horizon_s",
                           "criteria.settling_multiple", "valve.linear.kq"}) {
    INFO(path);
    CHECK_THAT(override_error(uq, path, 0.5), Catch::Contains("static force balance of Eq. 49"));
  }
  CHECK_THAT(override_error(uq, "valve.spool.Ff1", 1.0),
             Catch::Contains("the clamping model sets Ff1 of every class"));
  CHECK_THAT(override_error(uq, "life.report_classes", 1.0), Catch::Contains("not read"));
  // The keys the static balance reads are study paths.
  CHECK(override_error(uq, "valve.spool.Kh", 2.1e5).empty());
  CHECK(override_error(uq, "criteria.steady_state_error_max", 0.21).empty());
}

TEST_CASE("eccentricity_um beside an uncertain eccentricity_fraction is inert", "[semantics]") {
  const Config uq = load_config(kUq);
  CHECK(use_of(uq, "clamping.geometry.eccentricity_um") == KeyUse::Kind::inert);
  const std::string e = override_error(uq, "clamping.geometry.eccentricity_um", 0.5);
  CHECK_THAT(e, Catch::Contains("is not read by the life model: the uncertain input "
                                "\"clamping.geometry.eccentricity_fraction\" ("));
  CHECK_THAT(e, Catch::Contains("uq-baseline.toml:252) sets it"));
  // Both uncertain: the second one is refused at load, naming both lines.
  std::string text =
      test::replace(test::read_file(kUq), "path = \"clamping.geometry.aspect_ratio\"",
                    "path = \"clamping.geometry.eccentricity_um\"");
  text = test::replace(text, "lower = 1.2\nmode = 1.5\nupper = 2.0",
                       "lower = 0.3\nmode = 0.5\nupper = 0.6");
  const std::string load = test::error_of(text);
  CHECK_THAT(load, Catch::Contains("key 'uncertainty.parameter.path': "
                                   "\"clamping.geometry.eccentricity_um\" is not read by the "
                                   "life model: the uncertain input "
                                   "\"clamping.geometry.eccentricity_fraction\""));
  // Without the fraction, eccentricity_um is read (the baseline).
  const Config base = load_config_string(test::baseline_text(), "baseline.toml");
  CHECK(use_of(base, "clamping.geometry.eccentricity_um") == KeyUse::Kind::read);
}

TEST_CASE("An uncertain input the trajectory kind does not read is refused", "[semantics]") {
  // p_up on a progressive trajectory (the baseline's kind, line 115).
  const std::string p_up = test::error_of(with_uncertain("life.trajectory.p_up"));
  CHECK_THAT(p_up, Catch::Contains("key 'uncertainty.parameter.path': \"life.trajectory.p_up\" "
                                   "is not read by the life model: life.trajectory.kind = "
                                   "\"progressive\" (bad.toml:115) reads no 'p_up'"));
  // start_class on a list trajectory.
  std::string list_text = test::replace(with_uncertain("life.trajectory.start_class"),
                                        "kind = \"progressive\"", "kind = \"list\"");
  list_text = test::replace(list_text, "start_class = 2 ", "classes = [6, 7, 8] #");
  list_text = test::replace(list_text, "max_class = 8 ", "# max_class = 8 ");
  const std::string list = test::error_of(list_text);
  CHECK_THAT(list, Catch::Contains("life.trajectory.kind = \"list\" (bad.toml:115) reads no "
                                   "'start_class'"));
}

TEST_CASE("An uncertain eq32 input is refused with the curve gain model", "[semantics]") {
  // The baseline's gain model is the curve; [pilot_gain.eq32] only feeds Fig. 10.
  const std::string e = test::error_of(with_uncertain("pilot_gain.eq32.e0_mm"));
  CHECK_THAT(e, Catch::Contains("\"pilot_gain.eq32.e0_mm\" is not read by the life model: "
                                "pilot_gain.model = \"curve\" (bad.toml:"));
  // With model = "eq32" it is read, and the curve's keys are inert.
  const std::string eq32 =
      with_uncertain("pilot_gain.eq32.e0_mm", "model = \"curve\"", "model = \"eq32\"");
  const std::string text =
      test::replace(eq32, "lower = 0.1\nupper = 0.2", "lower = 0.13\nupper = 0.15");
  const Config c = load_config_string(text, "eq32.toml");
  CHECK(use_of(c, "pilot_gain.eq32.e0_mm") == KeyUse::Kind::read);
  CHECK(use_of(c, "pilot_gain.curve.kp_Pa_per_m") == KeyUse::Kind::inert);
}

TEST_CASE("sobol and run refuse a config whose uncertain input is inert", "[semantics][cli]") {
  const std::string cfg = test::temp_path("inert_input.toml").string();
  std::ofstream(cfg) << with_uncertain("life.trajectory.p_up");
  for (const std::string& cmd :
       {"sobol " + cfg + " --samples 8 --bootstrap 0", "run " + cfg + " --samples 8"}) {
    INFO(cmd);
    const auto r = test::run(cmd);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("\"life.trajectory.p_up\" is not read by the life model"));
  }
  std::filesystem::remove(cfg);
}
