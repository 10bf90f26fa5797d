// Questions asked in the user's terms (issue 23): R(N) at mission times, B_p at chosen p, and
// one-sided lower bounds, each against an independent computation (Clopper-Pearson through
// boost::math::ibeta_inv, order-statistic ranks through the binomial sum written out here),
// then `servolife run --at --b-lives --one-sided` end to end on configs/uq-baseline.toml.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <boost/math/special_functions/beta.hpp>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "engine/stats/accumulator.hpp"
#include "engine/stats/kaplan_meier.hpp"
#include "engine/stats/life_fit.hpp"
#include "engine/stats/life_statistics.hpp"

using nlohmann::json;
using namespace servolife;
using namespace servolife::test;

namespace {

const std::string kUq = SERVOLIFE_SOURCE_DIR "/configs/uq-baseline.toml";

// Binomial CDF P(Bin(n, p) <= j) by the sum of its terms (lgamma), independent of the engine.
double binomial_cdf(int n, double p, int j) {
  double sum = 0.0;
  for (int i = 0; i <= std::min(j, n); ++i) {
    const double log_c = std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0);
    sum += std::exp(log_c + i * std::log(p) + (n - i) * std::log1p(-p));
  }
  return sum;
}

// The largest rank l with P(Bin(n, p) <= l - 1) <= tail (0: none).
int lower_rank(int n, double p, double tail) {
  int l = 0;
  for (int k = 1; k <= n; ++k) {
    if (binomial_cdf(n, p, k - 1) <= tail) l = k;
  }
  return l;
}

// Clopper-Pearson bounds on a proportion k/n, each at one-sided tail `tail`.
double cp_lower(double n, double k, double tail) {
  return k == 0 ? 0.0 : boost::math::ibeta_inv(k, n - k + 1, tail);
}
double cp_upper(double n, double k, double tail) {
  return k == n ? 1.0 : boost::math::ibeta_inv(k + 1, n - k, 1.0 - tail);
}

SampleResult failure(double life) {
  return {life, FailureMode::erosion, false, 0};
}

// 20 samples: 10 failures at 100, 200, ..., 1000 flights and 10 censored at H = 5000.
constexpr double kH = 5000.0;
Accumulator hand_example() {
  Accumulator acc({kH, 1000, {}});
  for (int i = 1; i <= 10; ++i) acc.add(failure(100.0 * i));
  for (int i = 0; i < 10; ++i) acc.add(SampleResult{kH, FailureMode::none, true, 0});
  return acc;
}

}  // namespace

TEST_CASE("R(N) at mission times: counts and Clopper-Pearson bounds by ibeta_inv", "[mission]") {
  const Accumulator acc = hand_example();
  StatisticsSettings set;
  set.confidence = 0.90;
  set.mission_flights = {550.0, 1000.0, kH, 6000.0};
  set.one_sided = 0.99;
  const LifeStatistics st = compute_statistics(acc, set);
  REQUIRE(st.at.size() == 4);
  // N = 550: 5 failures of 20, R = 0.75; N = 1000: 10 (life <= N), N = H: 10, R = 0.5.
  const double failures[] = {5, 10, 10};
  for (int i = 0; i < 3; ++i) {
    const ReliabilityPoint& p = st.at[i];
    REQUIRE(p.reliability);
    const double k = failures[i];
    CHECK(p.reliability->estimate == Approx(1.0 - k / 20.0).epsilon(1e-15));
    CHECK(p.reliability->lower == Approx(1.0 - cp_upper(20, k, 0.05)).epsilon(1e-10));
    CHECK(p.reliability->upper == Approx(1.0 - cp_lower(20, k, 0.05)).epsilon(1e-10));
    REQUIRE(p.one_sided_lower);
    CHECK(*p.one_sided_lower == Approx(1.0 - cp_upper(20, k, 0.01)).epsilon(1e-10));
    CHECK(*p.one_sided_lower < p.reliability->lower);  // 99 % one-sided is below 95 % one-sided
  }
  // Beyond the horizon the samples are censored: not estimable by counting, no value at all.
  CHECK(!st.at[3].reliability);
  CHECK(!st.at[3].one_sided_lower);
  // Without a one-sided level, no one-sided bound.
  set.one_sided.reset();
  CHECK(!compute_statistics(acc, set).at[0].one_sided_lower);
}

TEST_CASE("B_p at chosen p and its one-sided bound: order statistics at binomial-sum ranks",
          "[mission]") {
  const Accumulator acc = hand_example();
  for (const double level : {0.8, 0.9, 0.95}) {
    StatisticsSettings set;
    set.confidence = 0.90;
    set.b_levels = {0.05, 0.2, 0.35, 0.45, 0.6};
    set.one_sided = level;
    const LifeStatistics st = compute_statistics(acc, set);
    for (const LifeQuantile& q : st.b_lives) {
      CAPTURE(level, q.p);
      const int k = static_cast<int>(std::ceil(20 * q.p - 1e-9));
      if (k <= 10) {
        REQUIRE(q.value);
        CHECK(*q.value == 100.0 * k);
      } else {
        CHECK(q.censored);  // B60 lies beyond the 10 observed failures
      }
      // Two-sided 90 %: l the largest with P(Bin <= l - 1) <= 0.05.
      const int l2 = lower_rank(20, q.p, 0.05);
      const int l1 = lower_rank(20, q.p, 1.0 - level);
      REQUIRE(q.one_sided_level);
      CHECK(*q.one_sided_level == level);
      if (l1 == 0) {
        CHECK(!q.one_sided_lower);
      } else {
        REQUIRE(q.one_sided_lower);
        CHECK(*q.one_sided_lower == (l1 <= 10 ? 100.0 * l1 : kH));
      }
      if (l2 == 0) {
        CHECK(!q.lower);
      } else {
        REQUIRE(q.lower);
        CHECK(*q.lower == (l2 <= 10 ? 100.0 * l2 : kH));
      }
      // Coverage of the one-sided bound: P(X_(l) > B_p) = P(Bin <= l - 1) <= 1 - level.
      if (l1 > 0) CHECK(binomial_cdf(20, q.p, l1 - 1) <= 1.0 - level + 1e-12);
      if (l1 < 20) CHECK(binomial_cdf(20, q.p, l1) > 1.0 - level);
    }
  }
  // A hand value: B20 (k = 4, 400 flights), one-sided 90 %: P(Bin(20, 0.2) <= 1) = 0.0692 <=
  // 0.1 < P(<= 2) = 0.2061, so l = 2: X_(2) = 200 flights.
  StatisticsSettings set;
  set.b_levels = {0.2};
  set.one_sided = 0.9;
  const LifeQuantile q = compute_statistics(acc, set).b_lives[0];
  CHECK(*q.value == 400.0);
  CHECK(*q.one_sided_lower == 200.0);
  CHECK(two_sided_equivalent(0.95) == Approx(0.90).epsilon(1e-15));
  CHECK_THROWS_AS(two_sided_equivalent(0.5), std::invalid_argument);
  CHECK_THROWS_AS(two_sided_equivalent(1.0), std::invalid_argument);
}

namespace {

// The life_flights column of a run's samples.csv.
std::vector<double> csv_lives(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  const auto col = static_cast<std::size_t>(std::find(names.begin(), names.end(), "life_flights") -
                                            names.begin());
  REQUIRE(col < names.size());
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i <= col; ++i) std::getline(row, cell, ',');
    out.push_back(std::stod(cell));
  }
  return out;
}

}  // namespace

TEST_CASE("run --at --b-lives --one-sided on uq-baseline: summary.json and text",
          "[mission][cli]") {
  const auto dir = temp_path("mission");
  std::filesystem::remove_all(dir);
  const Result r =
      run("run " + kUq + " --samples 600 --threads 2 --out " + dir.string() +
          " --samples-csv --report --at 0,3000,5000 --b-lives 0.1,1,5,10,50 --one-sided 0.95");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(read_file(dir / "summary.json"));
  const std::vector<double> lives = csv_lives(dir / "samples.csv");
  const double n = static_cast<double>(lives.size());
  REQUIRE(n == 600);
  CHECK(j["one_sided_confidence"] == 0.95);
  REQUIRE(j["at"].size() == 3);
  const double at[] = {0, 3000, 5000};
  double previous = 1.0;
  for (int i = 0; i < 3; ++i) {
    const json& a = j["at"][i];
    CHECK(a["flights"] == at[i]);
    const double k = static_cast<double>(
        std::count_if(lives.begin(), lives.end(), [&](double v) { return v <= at[i]; }));
    CHECK(a["reliability"].get<double>() == Approx(1.0 - k / n).epsilon(1e-14));
    CHECK(a["lower"].get<double>() == Approx(1.0 - cp_upper(n, k, 0.05)).epsilon(1e-10));
    CHECK(a["upper"].get<double>() == Approx(1.0 - cp_lower(n, k, 0.05)).epsilon(1e-10));
    // One-sided 95 % is the two-sided 90 % interval's lower end (the run's confidence 0.9).
    CHECK(a["one_sided"]["lower"].get<double>() == Approx(a["lower"].get<double>()).epsilon(1e-12));
    CHECK(a["one_sided"]["level"] == 0.95);
    CHECK(a["rule"].get<std::string>().find("Clopper-Pearson") != std::string::npos);
    // Physics: about 10.4 % of uq-baseline's valves fail at installation, so R(N) <= 0.9.
    CHECK(a["reliability"].get<double>() <= 0.9);
    CHECK(a["reliability"].get<double>() <= previous);
    previous = a["reliability"].get<double>();
  }
  // B_p at the chosen p: the order statistic X_(ceil(n p)) of the csv's lives.
  std::vector<double> sorted = lives;
  std::sort(sorted.begin(), sorted.end());
  REQUIRE(j["b_lives"].size() == 5);
  for (const json& b : j["b_lives"]) {
    const double p = b["p"];
    CHECK(b["percent"].get<double>() == Approx(100.0 * p).epsilon(1e-14));
    const auto k = static_cast<std::size_t>(std::ceil(n * p - 1e-9));
    CHECK(b["value"].get<double>() == sorted[k - 1]);
    const int l1 = lower_rank(600, p, 0.05);
    if (l1 == 0) {
      CHECK(b["one_sided"]["lower"].is_null());
    } else {
      CHECK(b["one_sided"]["lower"].get<double>() == sorted[static_cast<std::size_t>(l1) - 1]);
    }
  }
  // Today's keys are unchanged; B10 of the list is life.b10.
  CHECK(j["b_lives"][3]["value"] == j["life"]["b10"]["value"]);
  CHECK(j["b_lives"][3]["upper"] == j["life"]["b10"]["upper"]);
  CHECK(j["life"]["b50"]["one_sided"]["level"] == 0.95);
  // The fits' B-lives carry their one-sided bounds (Fisher and LR) at the same level.
  for (const char* family : {"weibull", "lognormal"}) {
    const json& fit = j["life_fits"][family];
    REQUIRE(fit["fitted"] == true);
    REQUIRE(fit["b_lives"].size() == 5);  // B1, B10, B50 and the chosen 0.1 % and 5 %
    for (const json& e : fit["b_lives"]) {
      CHECK(e["one_sided"]["level"] == 0.95);
      // One-sided 95 % is the two-sided 90 % interval's lower end.
      CHECK(e["one_sided"]["fisher_lower"].get<double>() ==
            Approx(e["fisher_lower"].get<double>()).epsilon(1e-12));
    }
  }
  CHECK(r.out.find("R(5000) = ") != std::string::npos);
  CHECK(r.out.find("B0.1 ") != std::string::npos);
  CHECK(r.out.find("one-sided 95 %: >= ") != std::string::npos);
  // The report's table, in both writers.
  for (const char* file : {"report.md", "report.html"}) {
    const std::string report = read_file(dir / file);
    CAPTURE(file);
    CHECK(report.find("At mission times and chosen B-lives") != std::string::npos);
    CHECK(report.find("R(5000 flights)") != std::string::npos);
    CHECK(report.find("B0.1 life [flights]") != std::string::npos);
    CHECK(report.find("one-sided 95 % lower") != std::string::npos);
    CHECK(report.find("Fisher ≥ ") != std::string::npos);  // the fits' B-lives table
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("without the questions summary.json has no at, b_lives or one_sided keys",
          "[mission][cli]") {
  const Result r = run("run " + kUq + " --samples 64 --threads 1 --json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(!j.contains("at"));
  CHECK(!j.contains("b_lives"));
  CHECK(!j.contains("one_sided_confidence"));
  CHECK(!j["life"]["b10"].contains("one_sided"));
  // `report DIR` renders a summary.json without them, without the table.
  const auto dir = temp_path("mission-old");
  std::filesystem::remove_all(dir);
  REQUIRE(run("run " + kUq + " --samples 64 --threads 1 --out " + dir.string()).exit_code == 0);
  REQUIRE(run("report " + dir.string()).exit_code == 0);
  const std::string md = read_file(dir / "report.md");
  CHECK(md.find("## Summary") != std::string::npos);
  CHECK(md.find("At mission times") == std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the questions from [monte_carlo] keys, and their bad values", "[mission][cli]") {
  const std::string good =
      bad_config("[monte_carlo]",
                 "[monte_carlo]\nat_flights = [2000.0]\nb_lives_percent = [2.5]\n"
                 "one_sided_confidence = 0.9",
                 kUq);
  const Result r = run("run " + good + " --samples 64 --threads 1 --json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["at"][0]["flights"] == 2000.0);
  CHECK(j["b_lives"][0]["percent"] == 2.5);
  CHECK(j["one_sided_confidence"] == 0.9);
  // The options replace the keys.
  const json k = json::parse(run("run " + good + " --samples 64 --threads 1 --json --at 10").out);
  CHECK(k["at"].size() == 1);
  CHECK(k["at"][0]["flights"] == 10.0);

  const struct {
    std::string text, key;
  } bad[] = {{"at_flights = [300000.0]", "at_flights"},
             {"at_flights = [-1.0]", "at_flights"},
             {"b_lives_percent = [0.0]", "b_lives_percent"},
             {"b_lives_percent = [100.0]", "b_lives_percent"},
             {"one_sided_confidence = 0.5", "one_sided_confidence"},
             {"one_sided_confidence = 1.0", "one_sided_confidence"}};
  for (const auto& b : bad) {
    CAPTURE(b.text);
    const Result e = run("run " + bad_config("[monte_carlo]", "[monte_carlo]\n" + b.text, kUq) +
                         " --samples 8 --threads 1");
    CHECK(e.exit_code == 2);
    CHECK(e.err.find(b.key) != std::string::npos);
    CHECK(e.err.find("bad.toml:") != std::string::npos);
    CHECK(e.err.find("allowed") != std::string::npos);
  }
}

TEST_CASE("run: bad --at, --b-lives, --one-sided values are errors naming option and value",
          "[mission][cli]") {
  const struct {
    std::string args, option, value, allowed;
  } bad[] = {{"--at -5", "--at", "-5", "allowed: 0 to the horizon"},
             {"--at 3000,300000", "--at", "300000", "allowed: 0 to 200000"},
             {"--at 1,x", "--at", "x", "comma-separated list of numbers"},
             {"--b-lives 0", "--b-lives", "0", "allowed: 0 < p < 100"},
             {"--b-lives 100", "--b-lives", "100", "allowed: 0 < p < 100"},
             {"--b-lives 10,-1", "--b-lives", "-1", "allowed: 0 < p < 100"},
             {"--one-sided 1.5", "--one-sided", "1.5", "allowed: 0.5 < level < 1"},
             {"--one-sided 0.3", "--one-sided", "0.3", "allowed: 0.5 < level < 1"}};
  const auto dir = temp_path("mission-bad");
  std::filesystem::remove_all(dir);
  for (const auto& b : bad) {
    CAPTURE(b.args);
    const Result e =
        run("run " + kUq + " --samples 8 --threads 1 --out " + dir.string() + " " + b.args);
    CHECK(e.exit_code == 2);
    CHECK(e.err.find(b.option) != std::string::npos);
    CHECK(e.err.find(b.value) != std::string::npos);
    CHECK(e.err.find(b.allowed) != std::string::npos);
    CHECK(!std::filesystem::exists(dir / "summary.json"));  // nothing written
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("the fits' one-sided B-life bounds are the lower ends of the 2c - 1 intervals",
          "[mission][fit]") {
  // 400 Weibull(beta 1.5, eta 10000) lives by inverse CDF at (i - 0.5) / 400, 40 of them
  // zero (an at-installation fraction of 10 %), 30 censored at 20000.
  std::vector<double> failures(40, 0.0);
  for (int i = 0; i < 330; ++i) {
    failures.push_back(10000.0 * std::pow(-std::log1p(-(i + 0.5) / 400.0), 1.0 / 1.5));
  }
  const RightCensoredLives lives = make_lives(failures, {{20000.0, 30.0}});
  FitSettings one;
  one.confidence = 0.90;
  one.b_levels = {0.05, 0.2, 0.5};
  one.one_sided = 0.99;
  FitSettings two = one;
  two.confidence = 0.98;  // 2 * 0.99 - 1
  two.one_sided.reset();
  const LifeFitReport a = fit_lives(lives, one);
  const LifeFitReport b = fit_lives(lives, two);
  for (const auto* pair : {&a.weibull, &a.lognormal}) {
    const DistributionFit& fa = *pair;
    const DistributionFit& fb = pair == &a.weibull ? b.weibull : b.lognormal;
    REQUIRE(fa.fitted);
    for (std::size_t i = 0; i < fa.b_lives.size(); ++i) {
      const BLifeEstimate& e = fa.b_lives[i];
      CAPTURE(to_string(fa.family), e.p);
      REQUIRE(e.one_sided_level);
      CHECK(*e.one_sided_level == 0.99);
      CHECK(e.one_sided_fisher_lower == Approx(fb.b_lives[i].fisher_lower).epsilon(1e-12));
      CHECK(e.one_sided_fisher_rule == fb.b_lives[i].fisher_lower_rule);
      REQUIRE(e.one_sided_lr_lower);
      REQUIRE(fb.b_lives[i].lr_lower);
      CHECK(*e.one_sided_lr_lower == Approx(*fb.b_lives[i].lr_lower).epsilon(1e-9));
      // The two-sided values at 0.90 are unchanged by the one-sided request, and the 99 %
      // one-sided bound lies below the 95 % one (the 90 % two-sided lower end).
      CHECK(e.value == Approx(fb.b_lives[i].value).epsilon(1e-12));
      CHECK(e.one_sided_fisher_lower <= e.fisher_lower);
    }
  }
  // B5 lies below p0 = 10 %: every lower bound is 0 by the rule "zero".
  CHECK(a.weibull.b_lives[0].one_sided_fisher_rule == FisherRule::zero);
  CHECK(a.weibull.b_lives[0].one_sided_fisher_lower == 0.0);
}
