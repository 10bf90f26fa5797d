// The dynamics commands of the built binary (step, sensitivity, threshold): one JSON document
// on stdout with --json, exit 2 with a message naming the key on bad input, --help exit 0.
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using nlohmann::json;

namespace {
using servolife::test::bad_config;
using servolife::test::kBaseline;
using servolife::test::Result;
using servolife::test::run;
}  // namespace

TEST_CASE("step --json: one document with metrics and series", "[cli]") {
  const Result r = run("step " + kBaseline + " --json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);  // throws unless stdout is exactly one JSON document
  for (const char* key : {"final_pressure_Pa", "rise_time_s", "settling_time_s", "overshoot",
                          "steady_state_error", "series"}) {
    CHECK(j.contains(key));
  }
  // Fig. 3 through the CLI: 21 MPa within 0.5 %.
  CHECK(j["final_pressure_Pa"].get<double>() == Approx(21e6).epsilon(0.005));
  const auto& t = j["series"]["t_s"];
  const auto& ps = j["series"]["Ps_Pa"];
  CHECK(t.size() == ps.size());
  CHECK(t.size() == 1501);  // 0.15 s every 0.1 ms
  // --model linear: the analytic steady state above the supply (no saturation): 23.93 MPa.
  const json lin = json::parse(run("step " + kBaseline + " --model linear --json").out);
  CHECK(lin["final_pressure_Pa"].get<double>() == Approx(23.93e6).epsilon(1e-3));
}

TEST_CASE("step --csv and the default table", "[cli]") {
  const Result csv = run("step " + kBaseline + " --csv");
  REQUIRE(csv.exit_code == 0);
  CHECK(csv.out.rfind("t_s,Ps_Pa\n0,0\n", 0) == 0);
  const Result table = run("step " + kBaseline);
  REQUIRE(table.exit_code == 0);
  CHECK_THAT(table.out, Catch::Contains("settling time"));
}

TEST_CASE("sensitivity --json: lambda series per parameter", "[cli]") {
  const Result r = run("sensitivity " + kBaseline + " --param kp,Ff,Kh --json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["params"] == json({"kp", "Ff", "Kh"}));
  CHECK(j["series"]["dPs_dparam"]["Ff"].size() == j["series"]["t_s"].size());
  // Steady dPs/dFf ~ -1/Af = -1.43e5 Pa/N (spec section 2; kc shifts it by ~1.2 %).
  CHECK(j["steady_state"]["Ff"].get<double>() == Approx(-1.0 / 6.99e-6).epsilon(0.02));
}

TEST_CASE("threshold --json: Table 3 through the CLI", "[cli]") {
  const Result r = run("threshold " + kBaseline + " --param kp --friction 7.29,14.57,29.17 --json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["results"].size() == 3);
  const double table3[] = {4.45e10, 4.71e10, 5.25e10};  // paper Table 3
  for (std::size_t i = 0; i < 3; ++i) {
    const json& e = j["results"][i];
    CHECK(e.contains("friction_N"));
    // Settling is violated only in a narrow band near 1e9 Pa/m (a long-failed valve filling
    // slowly to Pr), far below the steady-state error's edge; overshoot never.
    CHECK(e["criteria"]["settling"].get<double>() < 0.25 * table3[i]);
    CHECK(e["criteria"]["overshoot"].is_null());
    CHECK(e["critical_value"] == e["criteria"]["steady_state_error"]);
    CHECK(e["criteria"]["steady_state_error"].is_number());
    CHECK(e["critical_value"].get<double>() == Approx(table3[i]).epsilon(0.02));
  }
  const json f = json::parse(run("threshold " + kBaseline + " --param Ff1 --json").out);
  CHECK(f["results"][0]["gain_Pa_per_m"].get<double>() == 6e10);
  CHECK(f["results"][0]["critical_value"].get<double>() == Approx(49.07).epsilon(1e-3));
}

TEST_CASE("bad input exits 2 with a clear message", "[cli]") {
  // A destabilising flow gain: the Routh check of validate() names the key.
  const Result unstable = run("step " + bad_config("kq = 0.2606", "kq = 50.0") + " --json");
  CHECK(unstable.exit_code == 2);
  CHECK(unstable.out.empty());
  CHECK_THAT(unstable.err, Catch::Contains("valve.linear.kq") && Catch::Contains("unstable"));
  const Result mass = run("threshold " + bad_config("mv = 0.012", "mv = -1.0") + " --param kp");
  CHECK(mass.exit_code == 2);
  CHECK_THAT(mass.err, Catch::Contains("valve.spool.mv"));
  const Result negative = run("step " + kBaseline + " --current-mA -10");
  CHECK(negative.exit_code == 2);
  CHECK_THAT(negative.err, Catch::Contains("--current-mA -10 is out of range"));
  const Result param = run("threshold " + kBaseline + " --param kq");
  CHECK(param.exit_code == 2);
  CHECK_THAT(param.err, Catch::Contains("--param"));
  const Result names = run("sensitivity " + kBaseline + " --param kp,Kx");
  CHECK(names.exit_code == 2);
  CHECK_THAT(names.err, Catch::Contains("--param \"Kx\" is not a parameter"));
  const Result mixed = run("threshold " + kBaseline + " --param kp --gain 5e10");
  CHECK(mixed.exit_code == 2);
  CHECK_THAT(mixed.err, Catch::Contains("--gain"));
  CHECK(run("step /nonexistent.toml").exit_code == 2);
}

TEST_CASE("every dynamics command exits 0 for --help", "[cli]") {
  for (const char* cmd : {"step", "sensitivity", "threshold"}) {
    const Result r = run(std::string(cmd) + " --help");
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("--json"));
  }
}
