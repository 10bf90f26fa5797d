// `report` streams samples.csv (issue 25: it read a 10^6-row file whole, 564 MiB): its peak
// resident memory must not grow with the row count. Two generated samples.csv files of 2e5
// and 1e6 rows (3 inputs, lives, censoring; ~60 bytes a row) beside a real run's summary
// (its life_histogram removed, so the histogram pass over the file runs too); the child's
// peak RSS is wait4's ru_maxrss (tests/process_support.hpp). Reading the file
// whole took at least its size twice (text and stream copy) plus 40 bytes a row of vectors:
// > 150 MiB at 1e6 rows. Labelled "long" (tests/CMakeLists.txt).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "process_support.hpp"

namespace fs = std::filesystem;
using namespace servolife::test;

namespace {

// A run directory with `rows` generated samples.csv rows (deterministic values).
fs::path generated_dir(const nlohmann::json& summary, std::uint64_t rows) {
  const fs::path d = temp_path(fmt::format("report_memory_{}", rows));
  fs::remove_all(d);
  fs::create_directories(d);
  nlohmann::json s = summary;
  s["samples"] = rows;
  s.erase("life_histogram");
  std::ofstream(d / "summary.json") << s.dump();
  std::FILE* f = std::fopen((d / "samples.csv").c_str(), "w");
  REQUIRE(f != nullptr);
  std::fputs("index,valve.a,valve.b,oil.c,life_flights,mode,censored,failure_class\n", f);
  std::uint64_t x = 88172645463325252ull;  // xorshift64: any values will do
  std::string line;
  for (std::uint64_t i = 0; i < rows; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    const double u = static_cast<double>(x >> 11) * 0x1p-53;
    const bool censored = u > 0.9;
    line = fmt::format("{},{},{},{},{},{},{},{}\n", i, u, 1e-5 * (1 - u), 4 + (x & 7),
                       censored ? 2e5 : std::floor(2e5 * u * u), censored ? "none" : "erosion",
                       censored ? 1 : 0, censored ? "" : "8");
    std::fputs(line.c_str(), f);
  }
  std::fclose(f);
  return d;
}

}  // namespace

TEST_CASE("report's peak memory does not grow with the rows of samples.csv", "[report]") {
  const fs::path base = temp_path("report_memory_base");
  fs::remove_all(base);
  const Result r = run("run " SERVOLIFE_SOURCE_DIR
                       "/configs/uq-baseline.toml --samples 200 "
                       "--threads 2 --out " +
                       base.string());
  REQUIRE(r.exit_code == 0);
  const auto summary = nlohmann::json::parse(read_file(base / "summary.json"));
  long rss[2] = {0, 0};
  const std::uint64_t sizes[2] = {200'000, 1'000'000};
  for (int k = 0; k < 2; ++k) {
    const fs::path d = generated_dir(summary, sizes[k]);
    const ChildUsage u = run_measured(kBinary, {"report", d.string(), "--quiet"});
    REQUIRE(u.exit_code == 0);
    const long kib = u.max_rss_kib;
    const std::string md = read_file(d / "report.md");
    // The rank correlation over a bounded subsample, the histogram over every row.
    CHECK(md.find(fmt::format("over 20000 of the {} samples", sizes[k])) != std::string::npos);
    CHECK(md.find("Failure lives > 0 from samples.csv.") != std::string::npos);
    rss[k] = kib;
    WARN(sizes[k] << " rows (" << fs::file_size(d / "samples.csv") / (1 << 20) << " MiB): peak RSS "
                  << kib / 1024 << " MiB");
    fs::remove_all(d);
  }
  fs::remove_all(base);
  CHECK(rss[1] < 64 * 1024);
  CHECK(rss[1] - rss[0] < 8 * 1024);  // 800,000 more rows (48 MB more file): no more memory
}
