// `servolife bench`: the JSON schema of docs/performance.md, what its numbers must satisfy by
// construction (shares sum to 1, speed-up 1 at the first thread count, efficiency = speed-up /
// thread ratio, the median among the runs), and bad input (exit 2). Nothing here is timed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace servolife::test;

TEST_CASE("bench --json: schema and internal consistency", "[cli][bench]") {
  const Result r = run("bench " + kBaseline + " --samples 2048 --repeat 3 --threads 1,2 --json");
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["samples"] == 2048);
  CHECK(j["repeat"] == 3);
  REQUIRE(j["configs"].size() == 1);
  const auto& c = j["configs"][0];
  CHECK(c["config"] == kBaseline);
  REQUIRE(c["throughput"].size() == 2);
  for (const auto& p : c["throughput"]) {
    const auto runs = p["runs_samples_per_s"].get<std::vector<double>>();
    REQUIRE(runs.size() == 3);
    std::vector<double> sorted = runs;
    std::sort(sorted.begin(), sorted.end());
    CHECK(p["samples_per_s"].get<double>() == sorted[1]);       // the median of 3, exactly
    CHECK(p["best_samples_per_s"].get<double>() == sorted[2]);  // the fastest run
    CHECK(p["samples_per_s"].get<double>() > 0.0);
  }
  CHECK(c["throughput"][0]["threads"] == 1);
  CHECK(c["throughput"][0]["speedup"].get<double>() == 1.0);
  const auto& two = c["throughput"][1];
  CHECK(two["threads"] == 2);
  CHECK(two["speedup"].get<double>() == Approx(two["samples_per_s"].get<double>() /
                                               c["throughput"][0]["samples_per_s"].get<double>())
                                            .epsilon(1e-12));
  CHECK(two["efficiency"].get<double>() ==
        Approx(two["speedup"].get<double>() / 2.0).epsilon(1e-12));
  CHECK(c["throughput"][0]["best_speedup"].get<double>() == 1.0);
  CHECK(two["best_speedup"].get<double>() ==
        Approx(two["best_samples_per_s"].get<double>() /
               c["throughput"][0]["best_samples_per_s"].get<double>())
            .epsilon(1e-12));
  CHECK(two["best_efficiency"].get<double>() ==
        Approx(two["best_speedup"].get<double>() / 2.0).epsilon(1e-12));
  // The independent-threads ceiling: only above one thread, one run per timed run, its
  // median and the pipeline's fraction of it by definition.
  CHECK_FALSE(c["throughput"][0].contains("independent"));
  REQUIRE(two.contains("independent"));
  const auto& ind = two["independent"];
  auto ind_runs = ind["runs_samples_per_s"].get<std::vector<double>>();
  REQUIRE(ind_runs.size() == 3);
  std::sort(ind_runs.begin(), ind_runs.end());
  CHECK(ind["samples_per_s"].get<double>() == ind_runs[1]);
  CHECK(ind["best_samples_per_s"].get<double>() == ind_runs[2]);
  CHECK(ind["speedup"].get<double>() ==
        Approx(ind_runs[1] / c["throughput"][0]["samples_per_s"].get<double>()).epsilon(1e-12));
  CHECK(ind["pipeline_fraction"].get<double>() ==
        Approx(two["samples_per_s"].get<double>() / ind_runs[1]).epsilon(1e-12));
  const auto& st = c["stages"];
  CHECK(st["samples"] == 2048);
  double share = 0.0, us = 0.0;
  for (const char* name :
       {"parameters", "erosion", "clamping", "critical_values", "walk", "accumulation"}) {
    INFO(name);
    CHECK(st["share"][name].get<double>() >= 0.0);
    share += st["share"][name].get<double>();
    us += st["us_per_sample_by_stage"][name].get<double>();
  }
  CHECK(share == Approx(1.0).epsilon(1e-12));
  CHECK(us == Approx(st["us_per_sample"].get<double>()).epsilon(1e-12));
  // A life sample of the baseline costs microseconds; the erosion and clamping stages are
  // the model's bulk and must be measured as nonzero.
  CHECK(st["share"]["erosion"].get<double>() > 0.0);
  CHECK(st["share"]["clamping"].get<double>() > 0.0);
}

TEST_CASE("bench: bad options exit 2 with a message", "[cli][bench]") {
  for (const std::string& args : {std::string("--threads 0"), std::string("--samples 0"),
                                  std::string("--repeat 0"), std::string("no-such.toml")}) {
    INFO(args);
    const Result r = run("bench " + args);
    CHECK(r.exit_code == 2);
    CHECK(!r.err.empty());
    CHECK(r.out.empty());
  }
}
