// The sensitivity-study commands through the binary: sobol (determinism across thread
// counts, exact Ishigami values, sobol.json), sweep / elasticity / require (JSON schema,
// atomically written files) and their input errors (exit 2, nothing written).
#include <cmath>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace servolife::test;

namespace {

const std::string kIshigami = SERVOLIFE_SOURCE_DIR "/configs/ishigami.toml";
const std::string kLinear = SERVOLIFE_SOURCE_DIR "/configs/linear.toml";

nlohmann::json without_timing(nlohmann::json j) {
  j.erase("timing");
  return j;
}

}  // namespace

TEST_CASE("sobol: bit-identical JSON for 1 and 2 threads and Ishigami within 0.02", "[cli]") {
  const Result one =
      run("sobol " + kIshigami + " --samples 8192 --bootstrap 100 --threads 1 --json");
  const Result two =
      run("sobol " + kIshigami + " --samples 8192 --bootstrap 100 --threads 2 --json");
  REQUIRE(one.exit_code == 0);
  REQUIRE(two.exit_code == 0);
  const auto a = nlohmann::json::parse(one.out);
  const auto b = nlohmann::json::parse(two.out);
  CHECK(without_timing(a).dump() == without_timing(b).dump());
  CHECK(a["model"] == "ishigami");
  CHECK(a["evaluations"] == 8192 * 6);  // A, B, AB_1..3, BA_W
  REQUIRE(a["inputs"].size() == 3);
  for (const auto& in : a["inputs"]) {
    // Exact values in the document (analytic), estimates within issue 7's 0.02.
    CHECK(in["S1"].get<double>() == Approx(in["exact_S1"].get<double>()).margin(0.02));
    CHECK(in["ST"].get<double>() == Approx(in["exact_ST"].get<double>()).margin(0.02));
    // No intrinsic randomness: the fixed-history index is the classical one, bit for bit.
    CHECK(in["S1_fixed_history"] == in["S1"]);
    CHECK(in["exact_S1_fixed_history"] == in["exact_S1"]);
  }
  CHECK(a["streams"]["S1"] == 0.0);
  CHECK(a["streams"]["ST"] == 0.0);
  CHECK(a["streams"]["exact_ST"] == 0.0);
  CHECK(a["inputs"][0]["exact_S1"].get<double>() == Approx(0.3139).margin(5e-5));
}

TEST_CASE("sobol of the life model: identical JSON for 1 and 2 threads", "[cli]") {
  const std::string base =
      "sobol " + kSource + "/configs/uq-baseline.toml --samples 256 --bootstrap 50";
  const Result one = run(base + " --threads 1 --json --output log_life");
  const Result two = run(base + " --threads 2 --json --output log_life");
  REQUIRE(one.exit_code == 0);
  REQUIRE(two.exit_code == 0);
  const auto a = nlohmann::json::parse(one.out);
  CHECK(without_timing(a).dump() == without_timing(nlohmann::json::parse(two.out)).dump());
  CHECK(a["model"] == "life");
  CHECK(a["evaluations"] == 256 * 17);  // 14 uncertain inputs: N (d + 3)
  CHECK(a["inputs"].size() == 14);
  // The random history W has its own first-order and total index, with intervals.
  CHECK(a["streams"]["ST"].get<double>() > 0.0);
  CHECK(a["streams"]["ST_upper"].get<double>() >= a["streams"]["ST_lower"].get<double>());
  CHECK(a["inputs"][0].contains("S1_fixed_history_lower"));
}

TEST_CASE("sobol: linear config and out DIR", "[cli]") {
  const auto dir = temp_path("sobol_out");
  std::filesystem::remove_all(dir);
  const Result r = run("sobol " + kLinear + " --samples 4096 --bootstrap 50 --out " + dir.string());
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("Sobol indices"));
  const auto j = nlohmann::json::parse(read_file(dir / "sobol.json"));
  // configs/linear.toml: exact S = 4/8.5, 3/8.5, 1.5/8.5 (its header comment); 0.02 at N = 4096.
  CHECK(j["inputs"][0]["S1"].get<double>() == Approx(4.0 / 8.5).margin(0.02));
  CHECK(j["inputs"][1]["ST"].get<double>() == Approx(3.0 / 8.5).margin(0.02));
  CHECK(j["inputs"][2]["S1"].get<double>() == Approx(1.5 / 8.5).margin(0.02));
  std::filesystem::remove_all(dir);
}

TEST_CASE("sobol / sweep / require: bad options exit 2 with a clear message", "[cli]") {
  const auto dir = temp_path("bad_out");
  std::filesystem::remove_all(dir);
  const std::string out = " --out " + dir.string();
  Result r = run("sobol " + kIshigami + " --output log_life" + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("log_life"));
  r = run("sobol " + kIshigami + " --output nonsense" + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("b10_indicator"));
  r = run("sobol " + kBaseline + out);  // no uncertain inputs
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("uncertain"));
  r = run("sweep " + kBaseline + " --param life.trajectory.start_clas --values 3,4" + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("start_clas"));
  CHECK_THAT(r.err, Catch::Contains("did you mean"));
  r = run("sweep " + kBaseline + " --param life.trajectory.start_class --values 3,x" + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("--values"));
  r = run("sweep " + kBaseline + " --param life.trajectory.start_class --values 3,20" + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("life.trajectory.start_class = 20"));
  r = run("require " + kBaseline +
          " --b10 1000 --param life.trajectory.start_class --range 2,8 --confidence 0.3" + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("--confidence"));
  CHECK_FALSE(std::filesystem::exists(dir));  // nothing written
}

TEST_CASE("sweep, elasticity and require write their JSON documents", "[cli]") {
  const auto dir = temp_path("studies_out");
  std::filesystem::remove_all(dir);
  const std::string common = " --samples 300 --threads 2 --out " + dir.string();
  REQUIRE(run("sweep " + kBaseline + " --param life.trajectory.start_class --values 2,5,8" + common)
              .exit_code == 0);
  const auto s = nlohmann::json::parse(read_file(dir / "sweep.json"));
  CHECK(s["command"] == "sweep");
  REQUIRE(s["points"].size() == 3);
  CHECK(s["points"][1]["value"] == 5.0);
  CHECK(s["points"][0]["b10"].contains("lower"));
  CHECK(s["points"][0]["failure_modes"].contains("erosion"));
  // The stats block is summary.json's: sd and its standard error se = sd / sqrt(n), mode
  // counts that add up to the samples.
  const auto& p1 = s["points"][1];
  CHECK(p1["samples"] == 300);
  CHECK(p1["exact_quantiles"] == true);
  CHECK(p1["sd"].get<double>() > 0.0);
  CHECK(p1["se"].get<double>() == Approx(p1["sd"].get<double>() / std::sqrt(300.0)));
  const auto& fm = p1["failure_modes"];
  CHECK(fm["erosion"]["count"].get<int>() + fm["clamping"]["count"].get<int>() +
            fm["censored"]["count"].get<int>() ==
        300);
  REQUIRE(run("elasticity " + kBaseline + " --param life.wear_density" + common).exit_code == 0);
  const auto e = nlohmann::json::parse(read_file(dir / "elasticity.json"));
  REQUIRE(e["rows"].size() == 1);
  CHECK(e["rows"][0]["nominal"] == 7800.0);
  CHECK(e["rows"][0]["tornado"].is_null());
  REQUIRE(run("require " + kBaseline +
              " --b10 30000 --param life.trajectory.start_class --range 2,8" + common)
              .exit_code == 0);
  const auto q = nlohmann::json::parse(read_file(dir / "require.json"));
  // The searched path under the option's name, as sweep.json has it (it was "vary").
  CHECK(q["param"] == "life.trajectory.start_class");
  CHECK_FALSE(q.contains("vary"));
  CHECK(q["search"] == "integer");
  CHECK(q["status"] == "found");
  CHECK(q["at_value"]["meets"] == true);
  CHECK(q["failing_neighbour"]["meets"] == false);
  std::filesystem::remove_all(dir);
}
