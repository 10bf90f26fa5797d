// Kaplan-Meier with Greenwood variance and the log-log band (engine/stats/kaplan_meier), and the
// life statistics of a real run in summary.json (fields, finiteness, thread independence).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "engine/run/summary.hpp"
#include "engine/stats/kaplan_meier.hpp"

using namespace servolife;

namespace {

// Freireich et al. (1963), 6-MP group: remission weeks of 21 leukaemia patients, "+" censored:
// 6 6 6 6+ 7 9+ 10 10+ 11+ 13 16 17+ 19+ 20+ 22 23 25+ 32+ 32+ 34+ 35+.
RightCensoredLives six_mp() {
  return make_lives({6, 6, 6, 7, 10, 13, 16, 22, 23}, {{6, 1},
                                                       {9, 1},
                                                       {10, 1},
                                                       {11, 1},
                                                       {17, 1},
                                                       {19, 1},
                                                       {20, 1},
                                                       {25, 1},
                                                       {32, 2},
                                                       {34, 1},
                                                       {35, 1}});
}

}  // namespace

TEST_CASE("Kaplan-Meier of the 6-MP data: the published table", "[kaplan_meier]") {
  const KaplanMeier km = kaplan_meier(six_mp(), 0.95);
  // Klein & Moeschberger (2003), Survival Analysis, Table 4.1A (product-limit estimate and
  // Greenwood standard error of the 6-MP group), to the table's 4 digits.
  const std::vector<double> t{6, 7, 10, 13, 16, 22, 23};
  const std::vector<double> at_risk{21, 17, 15, 12, 11, 7, 6};
  const std::vector<double> S{0.8571, 0.8067, 0.7529, 0.6902, 0.6275, 0.5378, 0.4482};
  const std::vector<double> se{0.0764, 0.0869, 0.0963, 0.1068, 0.1141, 0.1282, 0.1346};
  REQUIRE(km.steps.size() == t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    CHECK(km.steps[i].time == t[i]);
    CHECK(km.steps[i].at_risk == at_risk[i]);
    CHECK(km.steps[i].reliability == Approx(S[i]).margin(5e-5));
    CHECK(km.steps[i].greenwood_se == Approx(se[i]).margin(5e-5));
  }
  // 95 % log-log band at t = 6 and t = 23, from the formula of Kalbfleisch & Prentice (2002,
  // eq. 1.11) evaluated independently (Python, z = 1.959964): [0.6197, 0.9516], [0.1881,
  // 0.6801].
  CHECK(km.steps.front().lower == Approx(0.6197).margin(1e-4));
  CHECK(km.steps.front().upper == Approx(0.9516).margin(1e-4));
  CHECK(km.steps.back().lower == Approx(0.1881).margin(1e-4));
  CHECK(km.steps.back().upper == Approx(0.6801).margin(1e-4));
  CHECK(km.last_time == 35.0);
  CHECK(km.reliability(5.9) == 1.0);
  CHECK(km.reliability(12.0) == Approx(0.7529).margin(5e-5));
  CHECK(km.reliability(100.0) == Approx(0.4482).margin(5e-5));
}

TEST_CASE("without censoring Kaplan-Meier is the empirical survival function", "[kaplan_meier]") {
  const std::vector<double> lives{3, 1, 4, 1, 5, 9, 2, 6, 5, 3, 5};
  const KaplanMeier km = kaplan_meier(make_lives(lives), 0.90);
  const double n = static_cast<double>(lives.size());
  for (const auto& s : km.steps) {
    double surviving = 0.0;
    for (double x : lives) surviving += x > s.time;
    const double R = surviving / n;
    CHECK(s.reliability == Approx(R).margin(1e-15));
    // Greenwood reduces to the binomial variance R (1 - R) / n without censoring.
    CHECK(s.greenwood_se == Approx(std::sqrt(R * (1.0 - R) / n)).margin(1e-15));
    CHECK(0.0 <= s.lower);
    CHECK(s.lower <= s.reliability);
    CHECK(s.reliability <= s.upper);
    CHECK(s.upper <= 1.0);
  }
  CHECK(km.steps.back().reliability == 0.0);  // everyone failed: the band is the point
  CHECK(km.steps.back().upper == 0.0);
}

TEST_CASE("thinning keeps the first and last steps, deterministically", "[kaplan_meier]") {
  std::vector<double> lives;
  for (int i = 1; i <= 2000; ++i) lives.push_back(i);
  const KaplanMeier km = kaplan_meier(make_lives(lives), 0.90);
  const auto thin = thin_steps(km.steps, 500);
  REQUIRE(thin.size() == 500);
  CHECK(thin.front().time == 1.0);
  CHECK(thin.back().time == 2000.0);
  for (std::size_t i = 1; i < thin.size(); ++i) CHECK(thin[i - 1].time < thin[i].time);
  CHECK(thin_steps(km.steps, 5000).size() == 2000);
}

TEST_CASE("kaplan_meier with max_points keeps exactly the steps thin_steps picks",
          "[kaplan_meier]") {
  // The streaming selection (what a run's summary uses) against thinning the full curve: the
  // same steps with the same band, bit for bit, with ties and censoring inside the range.
  std::vector<double> failures;
  for (int i = 1; i <= 3000; ++i) failures.push_back(std::floor(i / 2.0));  // ties, one zero
  const RightCensoredLives lives = make_lives(failures, {{700.5, 40.0}, {1600.0, 300.0}});
  const KaplanMeier full = kaplan_meier(lives, 0.90);
  const KaplanMeier streamed = kaplan_meier(lives, 0.90, 500);
  const auto thin = thin_steps(full.steps, 500);
  REQUIRE(streamed.steps.size() == thin.size());
  for (std::size_t i = 0; i < thin.size(); ++i) {
    CHECK(streamed.steps[i].time == thin[i].time);
    CHECK(streamed.steps[i].at_risk == thin[i].at_risk);
    CHECK(streamed.steps[i].reliability == thin[i].reliability);
    CHECK(streamed.steps[i].lower == thin[i].lower);
    CHECK(streamed.steps[i].upper == thin[i].upper);
  }
  CHECK(streamed.last_time == full.last_time);
  CHECK(kaplan_meier(lives, 0.90, 5000).steps.size() == full.steps.size());
}

namespace {

// Every number in the document is finite (nlohmann writes NaN/Inf as null: none may be).
void check_finite(const nlohmann::json& j) {
  if (j.is_number_float()) CHECK(std::isfinite(j.get<double>()));
  if (j.is_structured()) {
    for (const auto& v : j) check_finite(v);
  }
}

}  // namespace

TEST_CASE("run: life_fits, kaplan_meier and life_histogram in summary.json", "[cli]") {
  using namespace servolife::test;
  const std::string uq = kSource + "/configs/uq-baseline.toml";
  std::string first;
  for (int threads : {1, 2}) {
    const auto dir = temp_path("life_stats_t" + std::to_string(threads));
    std::filesystem::remove_all(dir);
    const Result r = run("run " + uq + " --samples 2000 --threads " + std::to_string(threads) +
                         " --out " + dir.string());
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("life fits"));
    nlohmann::json j = nlohmann::json::parse(read_file(dir / "summary.json"));
    std::filesystem::remove_all(dir);
    const auto& fits = j["life_fits"];
    CHECK(fits["fitted_on"].is_string());
    // uq-baseline: > 10 % of the valves fail at installation (docs/user-guide.md, uq-baseline
    // results).
    CHECK(fits["zero_life"]["count"].get<int>() > 100);
    CHECK(fits["zero_life"]["lower"].get<double>() < fits["zero_life"]["fraction"].get<double>());
    for (const char* family : {"weibull", "lognormal"}) {
      const auto& f = fits[family];
      REQUIRE(f["fitted"] == true);
      for (const char* k : {"log_likelihood", "aic", "anderson_darling"}) CHECK(f[k].is_number());
      CHECK(f["ks"]["p_value"].is_number());
      REQUIRE(f["b_lives"].size() == 3);
      for (const auto& b : f["b_lives"]) {
        for (const char* k :
             {"p", "value", "fisher_lower", "fisher_upper", "lr_lower", "lr_upper"}) {
          CHECK(b.contains(k));
        }
      }
    }
    for (const char* k :
         {"shape", "scale", "shape_lower", "shape_upper", "scale_lower", "scale_upper"}) {
      CHECK(fits["weibull"][k].is_number());
    }
    for (const char* k : {"mu", "sigma", "mu_lower", "mu_upper", "sigma_lower", "sigma_upper"}) {
      CHECK(fits["lognormal"][k].is_number());
    }
    CHECK(fits["preferred"].is_string());
    const auto& km = j["kaplan_meier"];
    REQUIRE(km.size() >= 2);
    CHECK(km.size() <= 500);
    CHECK(km[0]["flights"] == 0.0);  // the zero lives are the first step
    CHECK(km[0]["at_risk"] == 2000.0);
    const auto& h = j["life_histogram"];
    CHECK(h["unit"] == "flights");
    CHECK(h["edges"].size() == h["counts"].size() + 1);
    CHECK(h["counts"].size() <= 60);
    check_finite(j);
    j.erase("timing");
    if (first.empty()) first = j.dump();
    CHECK(j.dump() == first);
  }
}

TEST_CASE("analyze_lives: exact lives, and the sketch-only case", "[kaplan_meier]") {
  // 30 samples: 3 zero lives, 24 failures at 10, 20, ..., 240 flights, 3 censored at H = 250.
  const auto fill = [](Accumulator& acc) {
    for (int i = 0; i < 3; ++i) acc.add({0.0, FailureMode::clamping, false, 7});
    for (int i = 1; i <= 24; ++i) acc.add({10.0 * i, FailureMode::erosion, false, 7});
    for (int i = 0; i < 3; ++i) acc.add({300.0, FailureMode::none, true, 7});
  };
  RunResult exact;
  exact.accumulator = Accumulator({250.0});
  fill(exact.accumulator);
  const LifeAnalysis a = analyze_lives(exact, compute_statistics(exact.accumulator));
  CHECK(a.exact);
  CHECK(a.zero_lives == 3);
  CHECK(a.censored == 3);
  CHECK(a.fits.zero_life.interval.estimate == Approx(0.1).epsilon(1e-12));  // 3 / 30
  CHECK(a.fits.weibull.fitted);
  // Kaplan-Meier: the zero lives are the first step, R(0) = 27/30; 24 more steps.
  REQUIRE(a.kaplan_meier.steps.size() == 25);
  CHECK(a.kaplan_meier.steps.front().reliability == Approx(0.9).epsilon(1e-12));
  CHECK(a.kaplan_meier.steps.back().reliability == Approx(0.1).epsilon(1e-12));  // 3 / 30 left
  std::uint64_t total = 0;
  for (auto c : a.histogram.counts) total += c;
  CHECK(total == 24);
  // Past the exact-storage cap only the sketch remains: no fit, a reason, empty curves.
  AccumulatorSettings capped;
  capped.horizon = 250.0;
  capped.exact_storage_cap = 5;
  RunResult sketch;
  sketch.accumulator = Accumulator(capped);
  fill(sketch.accumulator);
  const LifeAnalysis b = analyze_lives(sketch, compute_statistics(sketch.accumulator));
  CHECK_FALSE(b.exact);
  CHECK_FALSE(b.fits.weibull.fitted);
  CHECK_THAT(b.fits.lognormal.reason, Catch::Contains("exact lives not stored"));
  CHECK(b.kaplan_meier.steps.empty());
  CHECK(b.histogram.counts.empty());
}
