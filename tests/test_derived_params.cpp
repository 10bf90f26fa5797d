// Derived parameters (engine/config/derived_params.hpp): kq, kc, Fmax, Dv, the land's Δp, the jet's
// pressures and oil, and Eq. 32's p1 follow their primary inputs unless the config writes them
// (an override, reported in summary.json), and follow an uncertain primary per sample.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "config_support.hpp"
#include "engine/config/config.hpp"
#include "engine/config/derived_params.hpp"
#include "engine/config/override.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "engine/run/life_evaluator.hpp"
#include "engine/toml/reader.hpp"

using namespace servolife;
using test::replace;

namespace {

// The baseline without the restatements of [valve] and [clamping] values in [clamping],
// [erosion.jet] and [pilot_gain.eq32] (lines 137, 148, 179-182, 211 of configs/baseline.toml).
std::string restated_baseline(std::string t = test::baseline_text()) {
  for (const char* key : {"spool_diameter_mm = 7.57 ", "pressure_drop_MPa = 20.5 ",
                          "inlet_pressure_MPa = 21.0 ", "outlet_pressure_MPa = 0.5 ",
                          "oil_density = 1070.0 ", "oil_viscosity = 0.0123 ", "p1_MPa = 21.0 "}) {
    t = replace(t, key, std::string("# ") + key);
  }
  return t;
}

// The baseline without any written derived value: also kq, kc and Fmax (lines 43, 46, 108).
std::string derived_baseline() {
  std::string t = restated_baseline();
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

// `text` with one more uncertain input: `path` uniform over [lower, upper].
std::string with_uniform_input(const std::string& text, const std::string& path,
                               const std::string& lower, const std::string& upper) {
  return text + "\n[[uncertainty.parameter]]\npath = \"" + path +
         "\"\ndist = \"uniform\"\nlower = " + lower + "\nupper = " + upper + "\n";
}

// How many derived values the uncertain inputs of `text` re-derive per sample.
std::size_t rederived_count(const std::string& text) {
  const Config c = load_config_string(text, "uncertain.toml");
  return nominal_sample_model(c, resolve_uncertain_inputs(c.uncertainty)).rederived.size();
}

// The sample model of `text` (one uncertain input) with that input at `value`, its derived
// values re-derived; `rederived` of them must read the input.
SampleModel sample_at(const std::string& text, double value, std::size_t rederived) {
  const Config c = load_config_string(text, "uncertain.toml");
  const auto inputs = resolve_uncertain_inputs(c.uncertainty);
  REQUIRE(inputs.size() == 1);
  SampleModel m = nominal_sample_model(c, inputs);
  REQUIRE(m.rederived.size() == rederived);
  inputs[0].definition->apply(m, value);
  finish_inputs(m);
  return m;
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
  const Config h =
      load_config_string(replace(text, "clearance_um = 3.0", "clearance_um = 6.0"), "h.toml");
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
  // Fmax is re-derived (kq and kc do not read kp).
  const std::string text =
      with_uniform_input(derived_baseline(), "valve.jet_amplifier.kp", "5.0e10", "6.5e10");
  const SampleModel m = sample_at(text, 5.0e10, 1);
  CHECK(m.degradation.max_friction == Approx(137.5056).epsilon(1e-14));  // by hand, as above
  // With Fmax written (an override) nothing is re-derived.
  CHECK(rederived_count(with_uniform_input(test::baseline_text(), "valve.jet_amplifier.kp",
                                           "5.0e10", "6.5e10")) == 0);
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
  REQUIRE(d.size() == derived_definitions().size());  // the baseline has [pilot_gain.eq32]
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

TEST_CASE(
    "Derived Dv, the land's pressure drop, the jet's pressures and oil, and p1 equal "
    "their formulas evaluated by hand",
    "[derived]") {
  const Config c = load_config_string(restated_baseline(), "restated.toml");
  // Dv = √(4·Av/π) = √(4·4.5e-5/π) m (Eq. 42; by hand, Python double precision).
  CHECK(c.clamping.params.spool_diameter == Approx(0.00756939756606048).epsilon(1e-14));
  // Δp = Ph − Pr = 21e6 − 0.5e6 Pa; the jet's pi = Ph, pout = Pr; p1 = Ph (Eq. 32).
  CHECK(c.clamping.params.pressure_drop == 20.5e6);
  CHECK(c.erosion.inlet_pressure == 21.0e6);
  CHECK(c.erosion.outlet_pressure == 0.5e6);
  CHECK(c.gain.eq32.p1 == 21.0e6);
  // One oil: valve.flow.rho and clamping.flow.viscosity.
  CHECK(c.erosion.oil_density == 1070.0);
  CHECK(c.erosion.oil_viscosity == 0.0123);
  for (const char* path :
       {"clamping.geometry.spool_diameter_mm", "clamping.flow.pressure_drop_MPa",
        "erosion.jet.inlet_pressure_MPa", "erosion.jet.outlet_pressure_MPa",
        "erosion.jet.oil_density", "erosion.jet.oil_viscosity", "pilot_gain.eq32.p1_MPa"}) {
    CHECK_FALSE(derived(c, path).overridden);
  }
  // Derived, the supply pressure feeds the life model (Δp, pi): it is no longer inert.
  CHECK(life_model_use(*c.document, "valve.flow.Ph").kind == KeyUse::Kind::read);
  const Config written = load_config_string(test::baseline_text(), "baseline.toml");
  CHECK(life_model_use(*written.document, "valve.flow.Ph").kind == KeyUse::Kind::inert);
}

TEST_CASE("A written Dv is an override, bit for bit, the formula's value beside it", "[derived]") {
  const Config c = load_config_string(test::baseline_text(), "baseline.toml");
  CHECK(c.clamping.params.spool_diameter == 7.57 * 1e-3);
  const DerivedValue& dv = derived(c, "clamping.geometry.spool_diameter_mm");
  CHECK(dv.overridden);
  CHECK(dv.formula_value == Approx(0.00756939756606048).epsilon(1e-14));
  CHECK(derived(c, "clamping.flow.pressure_drop_MPa").overridden);
  CHECK(c.clamping.params.pressure_drop == 20.5 * 1e6);
  // Without a [pilot_gain.eq32] table there is no p1 to derive.
  std::string t = test::baseline_text();
  const auto from = t.find("[pilot_gain.eq32]");
  const auto to = t.find("[pilot_gain.curve]");
  REQUIRE((from != std::string::npos && to != std::string::npos));
  t.erase(from, to - from);
  const Config no_eq32 = load_config_string(t, "no_eq32.toml");
  for (const DerivedValue& d : no_eq32.derived) {
    CHECK(d.definition->path != "pilot_gain.eq32.p1_MPa");
  }
}

TEST_CASE("Derived pressures, oil and Dv follow Ph, Pr, rho, the viscosity and Av", "[derived]") {
  const std::string text = restated_baseline();
  const Config ph = load_config_string(replace(text, "Ph = 21.0e6", "Ph = 25.0e6"), "ph.toml");
  CHECK(ph.clamping.params.pressure_drop == 24.5e6);  // 25 − 0.5 MPa
  CHECK(ph.erosion.inlet_pressure == 25.0e6);
  CHECK(ph.gain.eq32.p1 == 25.0e6);
  const Config pr = load_config_string(replace(text, "Pr = 0.5e6", "Pr = 1.0e6"), "pr.toml");
  CHECK(pr.clamping.params.pressure_drop == 20.0e6);  // 21 − 1 MPa
  CHECK(pr.erosion.outlet_pressure == 1.0e6);
  const Config rho = load_config_string(replace(text, "rho = 1070.0", "rho = 900.0"), "rho.toml");
  CHECK(rho.erosion.oil_density == 900.0);
  const Config mu =
      load_config_string(replace(text, "viscosity = 0.0123", "viscosity = 0.02"), "mu.toml");
  CHECK(mu.erosion.oil_viscosity == 0.02);
  // √(4·4e-5/π) m (by hand).
  const Config av = load_config_string(replace(text, "Av = 4.5e-5", "Av = 4.0e-5"), "av.toml");
  CHECK(av.clamping.params.spool_diameter == Approx(0.007136496464611085).epsilon(1e-14));
  // A sweep of Ph (an override of the document) re-derives too.
  const ConfigOverride sweep{"valve.flow.Ph", 25.0e6};
  CHECK(apply_overrides(load_config_string(text, "restated.toml"), {&sweep, 1})
            .clamping.params.pressure_drop == 24.5e6);
  // Δp = Ph − Pr must be positive: Pr = Ph cannot derive it.
  const std::string e = test::error_of(replace(text, "Pr = 0.5e6", "Pr = 21.0e6"));
  CHECK_THAT(e, Catch::Contains("key 'clamping.flow.pressure_drop_MPa' is derived as Ph − Pr"));
  CHECK_THAT(e, Catch::Contains("= 0 MPa"));
}

TEST_CASE("An uncertain Pr or Av moves the derived Δp, pout and Dv per sample", "[derived]") {
  // Δp and pout read Pr.
  const SampleModel m = sample_at(
      with_uniform_input(restated_baseline(), "valve.flow.Pr", "0.2e6", "0.8e6"), 0.8e6, 2);
  CHECK(m.degradation.clamping.pressure_drop == 20.2e6);  // 21 − 0.8 MPa
  CHECK(m.degradation.erosion.outlet_pressure == 0.8e6);
  // Dv is re-derived (Fmax is written).
  const SampleModel a = sample_at(
      with_uniform_input(restated_baseline(), "valve.spool.Av", "4.0e-5", "5.0e-5"), 4.0e-5, 1);
  CHECK(a.degradation.clamping.spool_diameter == Approx(0.007136496464611085).epsilon(1e-14));
  // Written (the shipped configs), nothing is re-derived.
  CHECK(rederived_count(
            with_uniform_input(test::baseline_text(), "valve.flow.Pr", "0.2e6", "0.8e6")) == 0);
}

TEST_CASE("A sample's Δp and pout re-derived from its Pr reach the clamping and erosion models",
          "[derived]") {
  // The evaluator shares the nominal erosion kernel and filter cake unless what feeds them
  // varies: a re-derived Δp, pout must make it evaluate them per sample.
  const Config c = load_config_string(
      with_uniform_input(restated_baseline(), "valve.flow.Pr", "0.2e6", "0.8e6"), "pr.toml");
  auto inputs = resolve_uncertain_inputs(c.uncertainty);
  const LifeEvaluator ev(nominal_sample_model(c, inputs), inputs, {64, 64});
  const double u = 0.75;  // Pr = 0.2e6 + 0.75·0.6e6 = 0.65e6 Pa
  const SampleTrace sampled = ev.trace(11, 3, {&u, 1});
  // The same valve with Pr = 0.65e6 written: the same draws (seed, index), the same model.
  const Config fixed =
      load_config_string(replace(restated_baseline(), "Pr = 0.5e6", "Pr = 0.65e6"), "fixed.toml");
  const LifeEvaluator fixed_ev(nominal_sample_model(fixed, {}), {}, {64, 64});
  const SampleTrace expected = fixed_ev.trace(11, 3, {});
  CHECK(sampled.erosion_rate_per_mass_flow ==
        Approx(expected.erosion_rate_per_mass_flow).epsilon(1e-12));
  REQUIRE(sampled.classes.size() == expected.classes.size());
  REQUIRE_FALSE(sampled.classes.empty());
  CHECK(sampled.classes[0].second.mean_friction ==
        Approx(expected.classes[0].second.mean_friction).epsilon(1e-12));
  CHECK(sampled.classes[0].second.erosion_rate ==
        Approx(expected.classes[0].second.erosion_rate).epsilon(1e-12));
}
