// Derived parameters (engine/derived_params.hpp): kq, kc and Fmax follow their primary inputs
// unless the config writes them (an override, reported in summary.json), and follow an
// uncertain primary per sample.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "config_support.hpp"
#include "engine/config.hpp"
#include "engine/config_override.hpp"
#include "engine/derived_params.hpp"
#include "engine/uncertain_inputs.hpp"

using namespace servolife;
using test::replace;

namespace {

// The baseline without its written kq, kc and Fmax (lines 43, 46, 108 of configs/baseline.toml).
std::string derived_baseline() {
  std::string t = test::baseline_text();
  t = replace(t, "kq = 0.2606 ", "# kq = 0.2606 ");
  t = replace(t, "kc = 1.1e-13 ", "# kc = 1.1e-13 ");
  t = replace(t, "max_friction_N = 165.0 ", "# max_friction_N = 165.0 ");
  return t;
}

const DerivedValue& derived(const Config& c, std::string_view path) {
  for (const DerivedValue& d : c.derived) {
    if (d.definition->path == path) return d;
  }
  FAIL("no derived value " << path);
  return c.derived.front();
}

}  // namespace

TEST_CASE("Derived kq, kc and Fmax equal their formulas evaluated by hand", "[derived]") {
  const Config c = load_config_string(derived_baseline(), "derived.toml");
  // Expected values evaluated by hand (Python, double precision) from the baseline's primaries:
  // kq = Cv·W·√(Ph/ρ): Eq. 8's ∂QL/∂xv at Ps = Ph/2 (spec section 2, Eqs. 8-9)
  //    = 0.62·3e-3·√(21e6/1070)
  CHECK(c.valve.kq == Approx(0.2605737737931142).epsilon(1e-14));
  // kc = W·h³/(12·μ·x0): laminar slot leakage of the 3 µm clearance over the 5 µm overlap
  //    = 3e-3·(3e-6)³/(12·0.0123·5e-6)
  CHECK(c.valve.kc == Approx(1.097560975609756e-13).epsilon(1e-14));
  // Fmax = Av·kp·r·Kt·ic/(Ka − Km): the full-command drive force (Eqs. 1-4 at rest, Eq. 54)
  //    = 4.5e-5·6e10·0.012·2.122·0.06/(40 − 15)
  CHECK(c.life.max_friction == Approx(165.00671999999997).epsilon(1e-14));
  for (const DerivedValue& d : c.derived) CHECK_FALSE(d.overridden);
}

TEST_CASE("A written derived value is an override, the formula's value kept beside it",
          "[derived]") {
  const Config c = load_config_string(test::baseline_text(), "baseline.toml");
  // The shipped configs write kq, kc and Fmax: overrides, bit for bit the values written.
  CHECK(c.valve.kq == 0.2606);
  CHECK(c.valve.kc == 1.1e-13);
  CHECK(c.life.max_friction == 165.0);
  CHECK(derived(c, "valve.linear.kq").overridden);
  CHECK(derived(c, "valve.linear.kq").formula_value == Approx(0.2605737737931142).epsilon(1e-14));
}

TEST_CASE("A derived kq follows rho, the geometry and the pressures", "[derived]") {
  const std::string text = derived_baseline();
  // rho 1070 -> 900 kg/m³: kq = 0.62·3e-3·√(21e6/900) (by hand).
  const Config rho = load_config_string(replace(text, "rho = 1070.0", "rho = 900.0"), "rho.toml");
  CHECK(rho.valve.kq == Approx(0.2841196930872621).epsilon(1e-14));
  // W doubles kq and kc; the clearance cubes into kc; kp scales Fmax.
  const Config base = load_config_string(text, "derived.toml");
  const Config w = load_config_string(replace(text, "W = 3.0e-3", "W = 6.0e-3"), "w.toml");
  CHECK(w.valve.kq == Approx(2.0 * base.valve.kq).epsilon(1e-14));
  CHECK(w.valve.kc == Approx(2.0 * base.valve.kc).epsilon(1e-14));
  const Config h = load_config_string(replace(text, "clearance_um = 3.0", "clearance_um = 6.0"),
                                      "h.toml");
  CHECK(h.valve.kc == Approx(8.0 * base.valve.kc).epsilon(1e-14));
  // A sweep of a primary (an override of the document) re-derives too.
  const ConfigOverride kp{"valve.jet_amplifier.kp", 5.0e10};
  CHECK(apply_overrides(base, {&kp, 1}).life.max_friction == Approx(137.5056).epsilon(1e-14));
  // A derived value that cannot be formed (x0 = 0 divides kc by zero) names the formula.
  const std::string e = test::error_of(replace(text, "x0 = 5.0e-6", "x0 = 0.0"));
  CHECK_THAT(e, Catch::Contains("key 'valve.linear.kc' is derived as W·h³/(12·μ·x0)"));
  CHECK_THAT(e, Catch::Contains("give 'valve.linear.kc' explicitly"));
}

TEST_CASE("An uncertain primary moves its derived value per sample", "[derived]") {
  const std::string text = derived_baseline() +
                           "\n[[uncertainty.parameter]]\npath = \"valve.jet_amplifier.kp\"\n"
                           "dist = \"uniform\"\nlower = 5.0e10\nupper = 6.5e10\n";
  const Config c = load_config_string(text, "kp.toml");
  const auto inputs = resolve_uncertain_inputs(c.uncertainty);
  SampleModel m = nominal_sample_model(c, inputs);
  REQUIRE(m.rederived.size() == 1);  // Fmax: kq and kc do not read kp
  inputs[0].definition->apply(m, 5.0e10);
  finish_inputs(m);
  CHECK(m.degradation.max_friction == Approx(137.5056).epsilon(1e-14));  // by hand, as above
  // With Fmax written (an override) nothing is re-derived.
  const Config written =
      load_config_string(test::baseline_text() +
                             "\n[[uncertainty.parameter]]\npath = \"valve.jet_amplifier.kp\"\n"
                             "dist = \"uniform\"\nlower = 5.0e10\nupper = 6.5e10\n",
                         "kp.toml");
  CHECK(nominal_sample_model(written, resolve_uncertain_inputs(written.uncertainty))
            .rederived.empty());
}

TEST_CASE("summary.json reports every derived parameter and whether it is an override",
          "[derived][cli]") {
  const auto dir = test::temp_path("derived_run");
  std::filesystem::remove_all(dir);
  const auto r =
      test::run("run " + test::kBaseline + " --samples 16 --threads 1 --out " + dir.string());
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("override: valve.linear.kq = 0.2606 m²/s"));
  const auto j = nlohmann::json::parse(test::read_file(dir / "summary.json"));
  const auto& d = j["derived_parameters"];
  REQUIRE(d.size() == 3);
  CHECK(d[0]["path"] == "valve.linear.kq");
  CHECK(d[0]["source"] == "override");
  CHECK(d[0]["value"] == 0.2606);
  CHECK(d[0]["formula_value"].get<double>() == Approx(0.2605737737931142).epsilon(1e-14));
  CHECK(d[2]["path"] == "life.max_friction_N");
  CHECK(d[2]["source"] == "override");
  // Left out, the value is derived and reported so.
  const std::string derived_cfg = test::temp_path("derived.toml").string();
  std::ofstream(derived_cfg) << derived_baseline();
  std::filesystem::remove_all(dir);
  REQUIRE(test::run("run " + derived_cfg + " --samples 16 --threads 1 --out " + dir.string())
              .exit_code == 0);
  const auto k = nlohmann::json::parse(test::read_file(dir / "summary.json"));
  CHECK(k["derived_parameters"][0]["source"] == "derived");
  CHECK(k["derived_parameters"][0]["value"].get<double>() ==
        Approx(0.2605737737931142).epsilon(1e-14));
  std::filesystem::remove_all(dir);
  std::filesystem::remove(derived_cfg);
}
