// Memory bound of a long run: 2e7 samples of a cheap config (the baseline's fixed inputs at
// class 8, one erosion and one clamping particle per sample; ~94 % of the samples fail, so
// the accumulator keeps failure lives exactly up to its cap of 2·10^6 and then switches to the
// sketch) must peak below 100 MB resident (the issue asks 300 MB). The child's peak RSS is read
// with wait4's rusage (ru_maxrss, in KiB; tests/process_support.hpp). Labelled "long"
// (tests/CMakeLists.txt): the sanitizer variants skip it.
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "process_support.hpp"

namespace fs = std::filesystem;
using namespace servolife::test;

namespace {

// The cheap config: the oil at class 8 from the start (one class state per sample instead of
// seven) in a single 1e5-flight interval, one particle per mechanism (~0.6 µs a sample).
fs::path cheap_config() {
  std::string text = read_file(kBaseline);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"start_class = 2 ", "start_class = 8 "},
        {"flights_per_interval = 1000 ", "flights_per_interval = 1e5 "}}) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  }
  const fs::path config = temp_path("cheap.toml");
  std::ofstream(config) << text
                        << "\n[monte_carlo]\nerosion_particles = 1\nclamping_particles = 1\n"
                           "batch_size = 4096\n";
  return config;
}

// Runs `samples` samples of the cheap config on 2 threads; returns summary.json and the peak.
std::pair<nlohmann::json, long> measured_run(std::uint64_t samples) {
  const fs::path config = cheap_config();
  const fs::path out = temp_path("cheap_summary.json");
  const ChildUsage u = run_measured(
      kBinary,
      {"run", config.string(), "--samples", std::to_string(samples), "--threads", "2", "--json"},
      out);
  REQUIRE(u.exit_code == 0);
  auto summary = nlohmann::json::parse(read_file(out));
  fs::remove(config);
  fs::remove(out);
  WARN("peak RSS " << u.max_rss_kib / 1024 << " MiB, " << summary["timing"]["seconds"] << " s for "
                   << samples << " samples");
  CHECK(summary["samples"].get<std::uint64_t>() == samples);
  return {summary, u.max_rss_kib};
}

}  // namespace

TEST_CASE("2e7 samples of a cheap config stay below 100 MB peak RSS") {
  // More than 2·10^6 of the 2e7 lives are failures (baseline life at class 8 against a 1e6-flight
  // horizon; one clamping particle makes ~6 % long enough to be censored), so the exact store
  // filled to its cap and was dropped for the sketch.
  const auto [summary, rss_kib] = measured_run(20'000'000);
  CHECK(summary["censored_fraction"].get<double>() < 0.5);
  CHECK(summary["life"]["exact_quantiles"].get<bool>() == false);
  // Measured 40 MiB (docs/performance.md "Memory bound"); the bound is 300 MB.
  CHECK(rss_kib < 100 * 1024);
}

TEST_CASE("just under 2e6 failures, kept exactly, sorted and fitted, stay below 150 MB peak RSS") {
  // The worst case of the exact store: ~1.97e6 failures (94 % of 2.1e6) are kept, sorted for
  // the exact quantiles (a second copy) and fitted (grouped lives, Kaplan-Meier steps).
  const auto [summary, rss_kib] = measured_run(2'100'000);
  CHECK(summary["censored_fraction"].get<double>() > 1.0 - 2e6 / 2.1e6);  // <= 2e6 failures
  CHECK(summary["life"]["exact_quantiles"].get<bool>() == true);
  // Measured 74 MiB with the streamed Kaplan-Meier (180 MiB before it).
  CHECK(rss_kib < 150 * 1024);
}
