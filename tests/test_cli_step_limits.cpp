// The deterministic dynamics commands through the built binary, each run under `timeout`:
// threshold finds every violation band of Eq. 49 (issue 19.1), the step response runs until
// steady (19.2), solver settings the solver cannot take and values that overflow are input
// errors naming the key (exit 2), never a hang, a 1-point series, a huge output or inf/nan.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using nlohmann::json;
using servolife::test::kBaseline;
using servolife::test::read_file;
using servolife::test::Result;
using servolife::test::run_limited;
using servolife::test::temp_path;

namespace {

// The baseline with each `key = ` line (the first one, at the start of a line) given a value.
std::string config_with(const std::vector<std::pair<std::string, std::string>>& edits,
                        const std::string& name) {
  std::string text = read_file(kBaseline);
  for (const auto& [key, value] : edits) {
    const std::string head = "\n" + key + " = ";
    const auto pos = text.find(head);
    REQUIRE(pos != std::string::npos);
    const auto end = text.find_first_of("#\n", pos + head.size());
    text.replace(pos + head.size(), end - pos - head.size(), value + " ");
  }
  const auto path = temp_path(name + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

std::string fmt_double(double x) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.17g", x);
  return buf.data();
}

json step_json(const std::string& config) {
  const Result r = run_limited("step " + config + " --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return json::parse(r.out);
}

// ts/ts0 of `step` at (kp, Ff1) against the healthy baseline valve (ts0), alpha_s = 1.8.
double settling_ratio(double kp, double ff1, double ts0) {
  const std::string c = config_with(
      {{"kp", fmt_double(kp)}, {"Ff1", fmt_double(ff1)}, {"settling_multiple", "1.8"}}, "ratio");
  return step_json(c)["settling_time_s"].get<double>() / ts0;
}

}  // namespace

TEST_CASE("threshold finds the settling band inside the kp range (alpha_s = 1.8)", "[cli]") {
  // Issue 19.1: ts/ts0 peaks near the onset of saturation (kp ~ 5.5e10 Pa/m at 7.29 N); with
  // alpha_s = 1.8 a band violates the settling criterion there, between healthy values on both
  // sides, so the first-bracket search missed it (settling null, combined 4.48e10).
  const std::string config = config_with({{"settling_multiple", "1.8"}}, "alpha18");
  const Result r = run_limited("threshold " + config + " --param kp --friction 7.29,14.57 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  const json& row = j["results"][0];
  REQUIRE(row["friction_N"].get<double>() == 7.29);
  // Two settling bands: the one near the onset of saturation, last (ascending kp), and one
  // at ~1e9 Pa/m, where a valve that has long failed the steady-state error fills slowly
  // from the return line to Pr.
  const json& bands = row["violation_intervals"]["settling"];
  REQUIRE(bands.size() == 2);
  CHECK(bands[0]["to"].get<double>() < 2e9);
  const json& band = bands[1];
  const double from = band["from"].get<double>(), to = band["to"].get<double>();
  CHECK(from < 5.55e10);
  CHECK(to > 5.55e10);
  CHECK_FALSE(band["from_is_range_end"].get<bool>());
  CHECK_FALSE(band["to_is_range_end"].get<bool>());
  // Eq. 49: the largest kp at which any criterion is violated is the band's upper edge.
  CHECK(row["criteria"]["settling"].get<double>() == to);
  CHECK(row["critical_value"].get<double>() == to);
  CHECK(row["scan"]["points"].get<int>() == 401);
  // The steady-state-error interval runs from the range's bottom up to Table 3's 4.48e10.
  const json& sse = row["violation_intervals"]["steady_state_error"];
  REQUIRE(sse.size() == 1);
  CHECK(sse[0]["from_is_range_end"].get<bool>());
  CHECK(sse[0]["to"].get<double>() == Approx(4.4808e10).epsilon(1e-3));
  // The band's edges against `step` (an independent evaluation: another command, its own
  // ts0 from the healthy baseline) 0.2 % inside and outside each edge.
  const double ts0 = step_json(config_with({}, "healthy"))["settling_time_s"].get<double>();
  CHECK(settling_ratio(from * 1.002, 7.29, ts0) > 1.8);
  CHECK(settling_ratio(to * 0.998, 7.29, ts0) > 1.8);
  CHECK(settling_ratio(from * 0.998, 7.29, ts0) < 1.8);
  CHECK(settling_ratio(to * 1.002, 7.29, ts0) < 1.8);
  // The text output lists the band too.
  const Result text = run_limited("threshold " + config + " --param kp --friction 7.29");
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(text.out, Catch::Contains("violation intervals") && Catch::Contains("settling: [") &&
                           Catch::Contains("401 points"));
}

TEST_CASE("the step response runs until steady near the onset of saturation", "[cli]") {
  // Issue 19.2: at kp = 5.55e10 Pa/m, Ff1 = 7.29 N the response creeps to Ph = 21 MPa; over
  // the configured 0.15 s its tail mean was 20.947 MPa and ts/ts0 = 1.83. Expected: the same
  // valve over a fixed 6 s horizon (40 x, steady from the start: final 21.0000 MPa), whose
  // settling time is 0.05323 s against ts0 = 0.02746 s, ts/ts0 = 1.938.
  const json healthy = step_json(config_with({}, "healthy"));
  const double ts0 = healthy["settling_time_s"].get<double>();
  CHECK(healthy["horizon_s"].get<double>() == 0.15);  // steady at the configured horizon
  const json r = step_json(config_with({{"kp", "5.55e10"}, {"Ff1", "7.29"}}, "onset"));
  const json fixed =
      step_json(config_with({{"kp", "5.55e10"}, {"Ff1", "7.29"}, {"horizon_s", "6.0"}}, "long"));
  CHECK(fixed["horizon_s"].get<double>() == 6.0);
  CHECK(r["horizon_s"].get<double>() > 0.15);
  CHECK(r["horizon_s"].get<double>() <= 0.15 * 64);
  CHECK(r["final_pressure_Pa"].get<double>() == Approx(21e6).margin(2e3));
  // Steady to 2 % of the band (8.4 kPa): the settling time within 0.2 % of the long run's.
  const double ts = r["settling_time_s"].get<double>();
  CHECK(ts == Approx(fixed["settling_time_s"].get<double>()).epsilon(2e-3));
  CHECK(ts / ts0 == Approx(1.938).epsilon(5e-3));
  // The text output says that the horizon was extended.
  const Result text = run_limited("step " + config_with({{"kp", "5.55e10"}, {"Ff1", "7.29"}}, "t"));
  CHECK_THAT(text.out, Catch::Contains("extended from horizon_s = 0.15 s"));
}

TEST_CASE("a response that does not settle within 64 x horizon_s is an input error", "[cli]") {
  // 0.1 ms (x 64 = 6.4 ms) is far shorter than the 27 ms the valve needs to settle.
  const Result r = run_limited(
      "step " + config_with({{"horizon_s", "1e-4"}, {"output_step_s", "1e-6"}}, "short") +
      " --json");
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains("solver.horizon_s") && Catch::Contains("not steady") &&
                        Catch::Contains("64 x"));
}

TEST_CASE("solver keys the solver cannot take are refused, exit 2 naming the key", "[cli]") {
  // Issue 25: each of these hung `step` (> 30 s), gave a 1-point series ("0 Pa, 100 % error")
  // with exit 0, wrote 370 MB of JSON or ended in bad_alloc.
  const std::vector<std::pair<std::vector<std::pair<std::string, std::string>>, std::string>>
      cases = {
          {{{"abs_tol", "1e-300"}}, "solver.abs_tol"},
          {{{"Ph", "1e308"}}, "valve.flow.Ph"},
          {{{"horizon_s", "1e308"}}, "solver.horizon_s"},
          {{{"output_step_s", "1e-300"}}, "solver.output_step_s"},
          {{{"horizon_s", "1e3"}}, "solver.horizon_s"},
          {{{"horizon_s", "1e5"}}, "solver.horizon_s"},
          {{{"horizon_s", "100.0"}, {"output_step_s", "1e-5"}}, "solver.output_step_s"},
      };
  for (const auto& [edits, key] : cases) {
    const std::string config = config_with(edits, "solver");
    for (const char* cmd : {"step ", "threshold "}) {
      const std::string extra = cmd[0] == 't' ? " --param kp" : " --json";
      const Result r = run_limited(cmd + config + extra, 30);
      INFO(cmd << edits.front().first << " = " << edits.front().second << "\n" << r.err);
      CHECK(r.exit_code == 2);
      CHECK(r.out.empty());
      CHECK_THAT(r.err, Catch::Contains(key) && Catch::Contains("allowed"));
    }
  }
}

TEST_CASE("sensitivity thins its printed series like step", "[cli]") {
  // 100 s every 0.1 ms once printed 104 MB of JSON (1,000,001 samples of 17 sensitivities).
  const Result r = run_limited(
      "sensitivity " + config_with({{"horizon_s", "100.0"}}, "sens100") + " --param kp,Ff --json",
      60);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["series_stride"].get<int>() == 50);
  REQUIRE(j["series"]["t_s"].size() == 20001);
  CHECK(j["series"]["dPs_dparam"]["kp"].size() == 20001);
  CHECK(j["series"]["t_s"].back().get<double>() == Approx(100.0));
  // The steady sensitivities do not depend on the horizon (Eq. 17 at rest).
  const json base = json::parse(
      run_limited("sensitivity " + config_with({}, "sens015") + " --param kp,Ff --json", 60).out);
  CHECK(base["series_stride"].get<int>() == 1);
  CHECK(j["steady_state"]["kp"].get<double>() == base["steady_state"]["kp"].get<double>());
  // The CSV has the same rows.
  const Result csv = run_limited(
      "sensitivity " + config_with({{"horizon_s", "100.0"}}, "sens100c") + " --param kp --csv", 60);
  REQUIRE(csv.exit_code == 0);
  CHECK(std::count(csv.out.begin(), csv.out.end(), '\n') == 20002);  // header + 20,001
}

TEST_CASE("a response the solver cannot integrate in its step limit is an input error", "[cli]") {
  // Ja = 1e-12 kg·m² (inside its range) makes the armature mode sqrt((Ka - Km)/Ja) = 5e6 rad/s:
  // the explicit Dormand-Prince solver reaches ~1.3 ms of 0.15 s in its 10^6 steps. Exit 2
  // naming the tolerances and the stiff parameters, in bounded time (not a hang).
  const Result r = run_limited("step " + config_with({{"Ja", "1e-12"}}, "stiff") + " --json", 60);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains("solver.abs_tol") && Catch::Contains("solver.rel_tol") &&
                        Catch::Contains("valve.torque_motor.Ja") &&
                        Catch::Contains("1000000 steps"));
}

TEST_CASE("a long horizon is bounded work: the printed series is decimated", "[cli]") {
  // 100 s (the longest allowed) every 0.1 ms: 1,000,001 samples for the metrics, at most
  // 20,001 printed (every 50th, the last kept).
  const json j = step_json(config_with({{"horizon_s", "100.0"}}, "long100"));
  CHECK(j["horizon_s"].get<double>() == 100.0);
  CHECK(j["series_stride"].get<int>() == 50);
  REQUIRE(j["series"]["t_s"].size() == 20001);
  CHECK(j["series"]["t_s"].back().get<double>() == Approx(100.0));
  CHECK(j["final_pressure_Pa"].get<double>() == Approx(21e6).epsilon(1e-6));
  // The settling time is that of the 0.15 s run (both steady): the metrics use every sample.
  const json base = step_json(config_with({}, "base150"));
  CHECK(j["settling_time_s"].get<double>() ==
        Approx(base["settling_time_s"].get<double>()).epsilon(1e-6));
}

TEST_CASE("values that overflowed a model are refused naming the key", "[cli]") {
  // Issue 25: life printed inf (exit 0) or --json exited 1; step --json exited 1; "-nan"
  // blamed crushing_stress_GPa.
  struct Case {
    std::string key, value, path, command;
  };
  const std::vector<Case> cases = {
      {"C", "1e302", "erosion.C", "life"},
      {"wear_density", "1e-320", "life.wear_density", "life"},
      {"Kt", "1e308", "valve.torque_motor.Kt", "step"},
      {"hardness_sleeve_GPa", "1e300", "clamping.materials.hardness_sleeve_GPa", "life"},
  };
  for (const Case& c : cases) {
    const std::string config = config_with({{c.key, c.value}}, "overflow");
    for (const char* flag : {"", " --json"}) {
      const Result r = run_limited(c.command + " " + config + flag, 30);
      INFO(c.command << " " << c.key << " = " << c.value << flag << "\n" << r.err);
      CHECK(r.exit_code == 2);
      CHECK(r.out.empty());
      CHECK_THAT(r.err, Catch::Contains(c.path));
      CHECK_THAT(r.err, !Catch::Contains("crushing_stress_GPa") || Catch::Contains("hardness"));
    }
  }
}

TEST_CASE("a non-finite model result is an input error naming its inputs", "[cli]") {
  // No range bounds the jet's inlet pressure from above: 1e300 MPa gives a jet velocity whose
  // power b = 2.6 overflows, so the erosion rate is inf. The one finiteness check of the life
  // and curves outputs names the quantity and the [erosion] inputs with their line.
  const std::string config = config_with({{"inlet_pressure_MPa", "1e300"}}, "jet");
  for (const std::string& args : {"life " + config, "life " + config + " --json",
                                  "curves " + config + " erosion --vs class"}) {
    const Result r = run_limited(args, 30);
    INFO(args << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::Contains("erosion rate") && Catch::Contains("is inf") &&
                          Catch::Contains("'erosion' ("));
  }
}
