// configs/example-my-valve.toml, the worked example of docs/user-guide.md ("how do I model my
// valve, my oil, my mission"): it runs end to end with its report, the values it leaves out are
// derived from its own primaries, and its life differs from configs/uq-baseline.toml's in the
// direction the physics says.
#include <filesystem>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using nlohmann::json;
using namespace servolife::test;

namespace {

const std::string kExample = SERVOLIFE_SOURCE_DIR "/configs/example-my-valve.toml";
const std::string kUq = SERVOLIFE_SOURCE_DIR "/configs/uq-baseline.toml";

json run_summary(const std::string& config, const std::string& name, const std::string& extra) {
  const auto dir = temp_path(name);
  std::filesystem::remove_all(dir);
  const Result r = run("run " + config + " --samples 4000 --out " + dir.string() + " " + extra);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(read_file(dir / "summary.json"));
  if (extra.find("--report") != std::string::npos) {
    CHECK(std::filesystem::file_size(dir / "report.html") > 10000);
    CHECK(read_file(dir / "report.md").find("# Reliability report") != std::string::npos);
    CHECK(json::parse(read_file(dir / "manifest.json"))["state"] == "complete");
  }
  std::filesystem::remove_all(dir);
  return j;
}

const json& derived(const json& summary, const std::string& path) {
  for (const json& d : summary["derived_parameters"]) {
    if (d["path"] == path) return d;
  }
  FAIL("summary.json has no derived parameter " << path);
  throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("example-my-valve: derived values follow this valve's primaries", "[cli][example]") {
  const json j = run_summary(kExample, "example_derived", "--samples-csv --report");
  CHECK(j["samples"] == 4000);
  // kc = W·h³/(12·μ·x0) with this valve's h = 2.5 µm (uq-baseline writes 1.1e-13 for 3 µm):
  // 3e-3 · (2.5e-6)³ / (12 · 0.0123 · 5e-6) = 6.35163e-14 m³/(s·Pa), by hand.
  const json& kc = derived(j, "valve.linear.kc");
  CHECK(kc["source"] == "derived");
  CHECK(kc["value"].get<double>() == Approx(6.35163e-14).epsilon(1e-5));
  // Fmax = Av·kp0·xf, xf = r·Kt·ic/(Ka − Km) = 0.012 · 2.122 · 0.060 / 25 m, by hand:
  // 4.5e-5 · 6.0e10 · 6.1114e-5 = 165.007 N (the value uq-baseline writes rounded to 165.0).
  const json& fmax = derived(j, "life.max_friction_N");
  CHECK(fmax["source"] == "derived");
  CHECK(fmax["value"].get<double>() == Approx(165.007).epsilon(1e-5));
  // Dv = √(4·Av/π) = 7.5694 mm; Δp = Ph − Pr = 20.5 MPa.
  CHECK(derived(j, "clamping.geometry.spool_diameter_mm")["value"].get<double>() ==
        Approx(7.5694).epsilon(1e-4));
  CHECK(derived(j, "clamping.flow.pressure_drop_MPa")["value"].get<double>() == Approx(20.5));
}

TEST_CASE("example-my-valve: a tighter, cleaner valve lives longer and fails by erosion",
          "[cli][example]") {
  const json ex = run_summary(kExample, "example_life", "");
  const json uq = run_summary(kUq, "example_uq", "");
  const double p0_ex = ex["life_fits"]["zero_life"]["fraction"].get<double>();
  const double p0_uq = uq["life_fits"]["zero_life"]["fraction"].get<double>();
  // The clamping force grows about as h⁶ with the radial clearance (ε ∝ h³ in Eq. 42 and the
  // leaked volume ∝ h³): uq-baseline's valves near 4 µm fail Eq. 49 when new in their starting
  // class-5-7 oil (p0 ≈ 10 %, docs/user-guide.md); this valve's clearance stops at 3 µm and its
  // oil starts at class 4-5, so almost none does, and B10 is a positive life again.
  CHECK(p0_uq > 0.05);
  CHECK(p0_ex < 0.01);
  CHECK(uq["life"]["b10"]["value"].get<double>() == 0.0);
  CHECK(ex["life"]["b10"]["value"].get<double>() > 1000.0);
  // With clamping tamed, erosion of the pilot stage decides most lives (uq-baseline: 39 %).
  const double erosion_ex = ex["failure_modes"]["erosion"]["share"].get<double>();
  const double erosion_uq = uq["failure_modes"]["erosion"]["share"].get<double>();
  CHECK(erosion_uq < 0.5);
  CHECK(erosion_ex > 0.7);
  // Longer-lived despite more commanded (eroding) minutes per flight (24 against 20) and a
  // faster-moving oil class (every 400-600 flights against 800-1200).
  CHECK(ex["life"]["mean"].get<double>() > 1.5 * uq["life"]["mean"].get<double>());
  CHECK(ex["censored_fraction"].get<double>() < 0.01);  // the mean is not a horizon artefact
}
