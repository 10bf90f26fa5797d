// The Monte-Carlo life engine end to end (engine/run/life_evaluator, engine/run/run_setup): thread
// determinism, agreement with the deterministic life, convergence of the sampled integrals,
// a case with a known life distribution, LHS/Sobol vs plain Monte Carlo, stopping targets.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/random/exponential_distribution.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/poisson_distribution.hpp>

#include "engine/config/config.hpp"
#include "engine/config/model_setup.hpp"
#include "engine/run/run_setup.hpp"
#include "engine/run/summary.hpp"
#include "engine/util/progress.hpp"
#include "models/class_life.hpp"
#include "models/sticking.hpp"

using namespace servolife;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kPaper =
    read_text(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/paper-table3.toml");
const std::string kUq = read_text(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/uq-baseline.toml");

// The paper-reproduction config with a single class for the whole life and extra tables.
std::string single_class_config(const std::string& extra, int particles) {
  std::string text = kPaper;
  const std::string from = "kind = \"progressive\"";
  text.replace(text.find(from), from.size(), "kind = \"list\"\nclasses = [7]");
  for (const char* key : {"start_class = 2", "max_class = 8"}) {
    const auto pos = text.find(key);
    text.erase(pos, std::string(key).size());
  }
  return text + "\n[monte_carlo]\nerosion_particles = " + std::to_string(particles) +
         "\nclamping_particles = " + std::to_string(particles) + "\n" + extra;
}

RunResult run(const Config& c, RunOverrides o, ProgressSink* progress = nullptr) {
  const PreparedRun r = prepare_run(c, o);
  return execute_run(r, progress);
}

// uq-baseline with its text edited (each `from` must occur).
std::string uq_with(std::initializer_list<std::pair<const char*, const char*>> edits) {
  std::string text = kUq;
  for (auto [from, to] : edits) {
    REQUIRE(text.find(from) != std::string::npos);
    text.replace(text.find(from), std::string(from).size(), to);
  }
  return text;
}

// Every progress update of a run (always due).
struct Recorder final : ProgressSink {
  std::vector<ProgressUpdate> updates;
  bool due(double) override { return true; }
  void update(const ProgressUpdate& u) override { updates.push_back(u); }
  void finish(const ProgressUpdate& u) override { updates.push_back(u); }
};

}  // namespace

TEST_CASE("results are bitwise identical for 1, 2 and 4 threads", "[monte_carlo]") {
  const Config c = load_config_string(kUq, "uq-baseline.toml");
  for (const char* plan : {"monte_carlo", "lhs", "sobol"}) {
    INFO("plan " << plan);
    const RunResult r1 = run(c, {4096, 7, 1, plan});
    const RunResult r2 = run(c, {4096, 7, 2, plan});
    const RunResult r4 = run(c, {4096, 7, 4, plan});
    CHECK(r1.accumulator == r2.accumulator);
    CHECK(r1.accumulator == r4.accumulator);
    CHECK(r1.trace == r4.trace);
    CHECK(r1.accumulator.moments().n == 4096);
  }
}

TEST_CASE("fixed inputs with many particles reproduce the deterministic service life",
          "[monte_carlo]") {
  // Every input fixed: the only randomness is the particle estimators (stratified), whose
  // error at 4096 particles is far below 0.2 % of the life (deterministic: test_table3).
  std::string text =
      kPaper + "\n[monte_carlo]\nerosion_particles = 4096\nclamping_particles = 4096\n";
  const Config c = load_config_string(text, "paper-mc.toml");
  const ServiceLife det = deterministic_service_life(degradation_model(c), c.life.trajectory);
  const RunResult r = run(c, {64, 3, 0, "monte_carlo"});
  const auto& m = r.accumulator.moments();
  CHECK(m.mean == Approx(det.flights).epsilon(0.002));
  CHECK(std::sqrt(m.variance()) < 0.002 * det.flights);
  CHECK(r.accumulator.mode_count(FailureMode::erosion) == 64);
}

TEST_CASE("a valve kp0 off the gain curve's kp(0): the run and the deterministic life agree",
          "[monte_carlo]") {
  // kp0 = 6.5e10 on the curve that starts at 6.0e10: `life` and `run` both read the curve as
  // the shape kp(Le)/kp(0) scaled to kp0 (valve_critical_erosion_length). Fixed inputs, so
  // the tolerance is that of the test above (particle estimators at 4096 particles).
  const std::string mc = "\n[monte_carlo]\nerosion_particles = 4096\nclamping_particles = 4096\n";
  std::string text = kPaper;
  const std::string from = "kp = 6.0e10 ";
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), "kp = 6.5e10 ");
  const Config c = load_config_string(text + mc, "paper-kp0.toml");
  const Config c0 = load_config_string(kPaper + mc, "paper-mc.toml");
  REQUIRE(c.valve.kp == 6.5e10);
  const ServiceLife det = deterministic_service_life(degradation_model(c), c.life.trajectory);
  const ServiceLife det0 = deterministic_service_life(degradation_model(c0), c0.life.trajectory);
  // The target kp_crit*6/6.5 lies lower on the curve: a longer life than at kp0 = kp(0)
  // (8,857 -> 9,710 flights); the unscaled `life` of before gave det0 for both.
  CHECK(det.flights > 1.05 * det0.flights);
  const RunResult r = run(c, {64, 3, 0, "monte_carlo"});
  CHECK(r.accumulator.moments().mean == Approx(det.flights).epsilon(0.002));
  CHECK(r.accumulator.mode_count(FailureMode::erosion) == 64);
}

TEST_CASE("the mean compound-Poisson friction equals Eq. 47 and the sampled integrals converge",
          "[monte_carlo]") {
  const Config c = load_config_string(single_class_config("", 64), "single.toml");
  const DegradationModel det = degradation_model(c);
  const ClassLevel level = evaluate_class_level(det, 7);
  const ErosionKernel kernel = make_erosion_kernel(det.erosion, det.erosion.operating_offset);
  const double exact_erosion = erosion_rate_quadrature(kernel, det.erosion.size, 1.0);
  std::vector<double> friction_error, erosion_error;
  for (std::uint32_t n : {16u, 256u, 4096u}) {
    LifeEvaluator ev(SampleModel{det, c.life.trajectory}, {}, {n, n});
    double fe = 0.0, ee = 0.0;
    constexpr int kSamples = 8;
    for (int i = 0; i < kSamples; ++i) {
      const SampleTrace t = ev.trace(11, static_cast<std::uint64_t>(i), {});
      REQUIRE(t.classes.size() == 1);
      fe += std::pow(t.classes[0].second.mean_friction / level.sticking_force - 1.0, 2);
      ee += std::pow(t.erosion_rate_per_mass_flow / exact_erosion - 1.0, 2);
    }
    friction_error.push_back(std::sqrt(fe / kSamples));
    erosion_error.push_back(std::sqrt(ee / kSamples));
  }
  // Stratified estimators converge at least as fast as 1/sqrt(N): x16 particles, error / 4.
  for (std::size_t i = 0; i + 1 < friction_error.size(); ++i) {
    CHECK(friction_error[i + 1] < friction_error[i] / 4.0);
    CHECK(erosion_error[i + 1] < erosion_error[i] / 4.0);
  }
  // At 4096 particles the compound-Poisson mean is Eq. 47-48's k*F of the class (Table 3
  // path) to 0.1 %, and the sampled erosion sum is the Rosin-Rammler quadrature to 0.1 %.
  CHECK(friction_error.back() < 1e-3);
  CHECK(erosion_error.back() < 1e-3);
}

TEST_CASE("translated-gamma tail matches an exact compound Poisson", "[monte_carlo]") {
  // Compound Poisson with exponential jumps (mean theta): P(S > x) = sum_n Pois(n) Q(n, x/theta)
  // exactly (Gamma(n, theta) sums). Cumulants: lambda*n!*theta^n -> mean, var, k3.
  const double lambda = 20.0, theta = 1.5;
  const double mean = lambda * theta, var = 2 * lambda * theta * theta,
               k3 = 6 * lambda * theta * theta * theta;
  for (double x : {35.0, 45.0, 55.0, 65.0}) {
    double exact = 0.0, pn = std::exp(-lambda);
    for (int n = 1; n < 200; ++n) {
      pn *= lambda / n;
      exact += pn * boost::math::gamma_q(static_cast<double>(n), x / theta);
    }
    INFO("x = " << x << " exact " << exact);
    // Tail probabilities 0.28 .. 1.1e-3: the three-cumulant approximation is within 10 %.
    CHECK(compound_poisson_tail(mean, var, k3, x) == Approx(exact).epsilon(0.10));
  }
}

TEST_CASE("a lognormal erosion coefficient gives a lognormal life, recovered", "[monte_carlo]") {
  // Only C is uncertain, one class for the whole life: life = L0 * C0 / C, so with
  // ln C ~ N(mu, sigma), ln life ~ N(ln(L0 C0) - mu, sigma) and B_p = L0*C0*exp(-mu + sigma z_p).
  const double C0 = 6.2468e-14, sigma = 0.3;
  const std::string extra =
      "samples = 4000\nconfidence = 0.99\n[[uncertainty.parameter]]\npath = \"erosion.C\"\n"
      "dist = \"lognormal\"\nmedian = 6.2468e-14\ngsd = " +
      std::to_string(std::exp(sigma)) + "\n";
  const Config c = load_config_string(single_class_config(extra, 512), "lognormal.toml");
  const double L0 = evaluate_class_level(degradation_model(c), 7).erosion_life;
  const PreparedRun pr = prepare_run(c, {});
  const RunResult r = execute_run(pr, nullptr);
  const LifeStatistics s = run_statistics(r, 0.99);
  const boost::math::normal z;
  for (const auto& q : s.b_lives) {
    const double expected =
        L0 * C0 / std::exp(std::log(C0) - sigma * boost::math::quantile(z, q.p));
    INFO("B" << q.p * 100 << " expected " << expected);
    REQUIRE(q.value);
    CHECK(*q.lower <= expected);
    CHECK(expected <= *q.upper);
    CHECK(*q.value == Approx(expected).epsilon(0.05));
  }
}

TEST_CASE("LHS and Sobol estimate a smooth mean better than plain Monte Carlo", "[monte_carlo]") {
  // C ~ uniform(a, b), one class: mean life = L0*C0*ln(b/a)/(b - a) exactly.
  const double a = 4e-14, b = 9e-14;
  const std::string extra =
      "[[uncertainty.parameter]]\npath = \"erosion.C\"\ndist = \"uniform\"\n"
      "lower = 4e-14\nupper = 9e-14\n";
  const Config c = load_config_string(single_class_config(extra, 512), "uniform.toml");
  const double L0 = evaluate_class_level(degradation_model(c), 7).erosion_life;
  const double exact = L0 * 6.2468e-14 * std::log(b / a) / (b - a);
  auto rmse = [&](const char* plan) {
    double sum = 0.0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const RunResult r = run(c, {256, seed, 0, plan});
      sum += std::pow(r.accumulator.moments().mean / exact - 1.0, 2);
    }
    return std::sqrt(sum / 8);
  };
  const double mc = rmse("monte_carlo"), lhs = rmse("lhs"), sobol = rmse("sobol");
  INFO("rmse mc " << mc << " lhs " << lhs << " sobol " << sobol);
  CHECK(lhs < mc / 3);
  CHECK(sobol < mc / 3);
}

TEST_CASE("a stopping target is met when reported as met", "[monte_carlo]") {
  std::string text = kUq;
  for (auto [from, to] : {std::pair{"samples = 20000", "samples = 1024"},
                          {"target_rel_se_mean = 0.0", "target_rel_se_mean = 0.01"},
                          {"max_samples = 0", "max_samples = 200000"}}) {
    REQUIRE(text.find(from) != std::string::npos);
    text.replace(text.find(from), std::string(from).size(), to);
  }
  const Config c = load_config_string(text, "stop.toml");
  const RunResult r = run(c, {});
  REQUIRE(r.stop_reason == StopReason::target_met);
  const auto& m = r.accumulator.moments();
  CHECK(m.standard_error() / m.mean <= 0.01);
  CHECK(m.n < 200000);
}

TEST_CASE("past the exact-storage cap uq-baseline keeps its zero lives and its statistics",
          "[monte_carlo][sketch]") {
  // 5,000 samples with exact_storage_cap = 1000 against the exact run of the same samples
  // (same seed, default cap): p0 ~ 0.105 so B10 = 0 and R(0) = 1 - p0 exactly; every other
  // B-life within the sketch's relative width with its bounds outward; the summary names
  // the statistics that come from the sketch.
  const Config capped_config = load_config_string(
      uq_with({{"samples = 20000", "samples = 5000\nexact_storage_cap = 1000"}}), "capped.toml");
  const Config exact_config =
      load_config_string(uq_with({{"samples = 20000", "samples = 5000"}}), "exact.toml");
  const RunResult capped = run(capped_config, {});
  const RunResult exact = run(exact_config, {});
  REQUIRE(!capped.accumulator.exact());
  REQUIRE(exact.accumulator.exact());
  const LifeStatistics a = run_statistics(exact, 0.90);
  const LifeStatistics b = run_statistics(capped, 0.90);
  const LifeAnalysis la = analyze_lives(exact, a);
  const LifeAnalysis lb = analyze_lives(capped, b);
  CHECK(lb.fits.zero_life.count == la.fits.zero_life.count);
  CHECK(lb.fits.zero_life.interval.estimate == la.fits.zero_life.interval.estimate);
  CHECK(lb.fits.zero_life.interval.lower == la.fits.zero_life.interval.lower);
  CHECK(la.fits.zero_life.interval.estimate == Approx(0.105).margin(0.015));
  REQUIRE(a.reliability.front().flights == 0.0);
  REQUIRE(b.reliability.front().flights == 0.0);
  CHECK(b.reliability.front().reliability->estimate == a.reliability.front().reliability->estimate);
  CHECK(b.reliability.front().reliability->estimate == Approx(0.895).margin(0.015));
  const double width = b.sketch_relative_width;
  for (std::size_t k = 0; k < a.b_lives.size(); ++k) {
    const LifeQuantile& qa = a.b_lives[k];
    const LifeQuantile& qb = b.b_lives[k];
    INFO("B" << 100 * qa.p);
    REQUIRE(qa.value);
    REQUIRE(qb.value);
    CHECK(qb.from_sketch);
    if (*qa.value == 0.0) CHECK(*qb.value == 0.0);
    CHECK(std::abs(*qb.value - *qa.value) <= width * *qa.value);
    CHECK(qb.lower.value_or(0.0) <= qa.lower.value_or(0.0));
    CHECK(qb.lower.value_or(0.0) >= qa.lower.value_or(0.0) / (1.0 + width));
    REQUIRE(qa.upper);
    REQUIRE(qb.upper);
    CHECK(*qb.upper >= *qa.upper);
    CHECK(*qb.upper <= *qa.upper * (1.0 + width));
  }
  CHECK(*b_life_at(b, 0.10).value == 0.0);  // main reported 0.94 [0, 1]
  // Every R(N) of the capped run's grid: its interval holds the exact run's at that N.
  StatisticsSettings grid;
  for (const auto& rp : b.reliability) grid.reliability_grid.push_back(rp.flights);
  const LifeStatistics a_on_b = compute_statistics(exact.accumulator, grid);
  for (std::size_t k = 0; k < b.reliability.size(); ++k) {
    INFO("R(" << b.reliability[k].flights << ")");
    REQUIRE(a_on_b.reliability[k].reliability);
    REQUIRE(b.reliability[k].reliability);
    CHECK(b.reliability[k].reliability->lower <= a_on_b.reliability[k].reliability->lower);
    CHECK(b.reliability[k].reliability->upper >= a_on_b.reliability[k].reliability->upper);
  }
  const nlohmann::json source = statistics_source_json(b);
  CHECK(source["exact_lives_stored"] == false);
  CHECK(source["from_sketch"].size() == 5);
  CHECK(source["sketch_relative_width"] == 1e-3);
  CHECK(statistics_source_json(a)["from_sketch"].empty());
  CHECK(quantile_json(b_life_at(b, 0.5))["from_sketch"] == true);
  const std::string text = summary_text({}, {}, capped, b, lb);
  CHECK(text.find("from the quantile sketch (more than 1000 failures") != std::string::npos);
  CHECK(text.find("p0 = 0.00 %") == std::string::npos);
}

TEST_CASE("trace, progress line and B10 stopping rule use life.b10's estimator",
          "[monte_carlo][stopping]") {
  // uq-baseline, 20,000 samples: B10 = 0 [0, 0] (p0 ~ 10.4 % and its lower bound > 10 %).
  // The last convergence point and the last progress update equal life.b10, bounds included;
  // every trace point is life_quantile's (order statistics: a life of 0 or a sampled life,
  // never an interpolated value in (0, 1) flight).
  const Config c = load_config_string(kUq, "uq-baseline.toml");
  Recorder progress;
  const RunResult r = run(c, {}, &progress);
  const LifeStatistics st = run_statistics(r, 0.90);
  const LifeQuantile& b10 = b_life_at(st, 0.10);
  REQUIRE(b10.value);
  CHECK(*b10.value == 0.0);
  CHECK(b10.upper.value_or(-1.0) == 0.0);
  REQUIRE(!r.trace.empty());
  CHECK(r.trace.back().samples == 20000);
  CHECK(r.trace.back().b10 == b10);
  for (const TracePoint& t : r.trace) {
    INFO("trace at " << t.samples);
    CHECK(!t.b10.from_sketch);
    if (t.b10.value) CHECK((*t.b10.value == 0.0 || *t.b10.value >= 1.0));
  }
  REQUIRE(!progress.updates.empty());
  const ProgressUpdate& last = progress.updates.back();
  CHECK(last.b10 == b10.value);
  CHECK(last.b10_lower == b10.lower);
  CHECK(last.b10_upper == b10.upper);
  CHECK(format_progress(last).find("B10 0 [0, 0]") != std::string::npos);

  // The B10 rule (target 0.6) on the same config: B10 = 0 has no relative half-width, so the
  // target is never met on it: the run goes to its maximum and says so.
  const Config stop = load_config_string(
      uq_with({{"target_rel_halfwidth_b10 = 0.0", "target_rel_halfwidth_b10 = 0.6"},
               {"max_samples = 0", "max_samples = 20000"},
               {"samples = 20000", "samples = 4096"}}),
      "stop-b10.toml");
  const RunResult rs = run(stop, {});
  CHECK(rs.stop_reason == StopReason::max_samples);
  CHECK(rs.accumulator.count() == 20000);
}

TEST_CASE("uq-baseline seed 21: the mixture B10's Fisher bounds are finite and near LR",
          "[monte_carlo][life_fit]") {
  // run configs/uq-baseline.toml --samples 2000 --seed 21: p = 0.10 lies just above p0, inside
  // p0's Clopper-Pearson interval, where the delta method's Fisher upper bound was 2.39e9
  // flights against the likelihood-ratio bound's 486. The bounds, their rules, and B50 (far
  // from p0: Fisher and LR both valid) against LR.
  const Config c = load_config_string(kUq, "uq-baseline.toml");
  const RunResult r = run(c, {2000, 21, {}, {}});
  const LifeStatistics st = run_statistics(r, 0.90);
  const LifeAnalysis a = analyze_lives(r, st);
  const auto& z = a.fits.zero_life.interval;
  REQUIRE(a.fits.weibull.fitted);
  const BLifeEstimate& b10 = a.fits.weibull.b_lives[1];
  INFO("p0 " << z.estimate << " [" << z.lower << ", " << z.upper << "]; B10 " << b10.value
             << " Fisher [" << b10.fisher_lower << ", " << b10.fisher_upper << "] LR ["
             << b10.lr_lower.value_or(-1) << ", " << b10.lr_upper.value_or(-1) << "]");
  REQUIRE(z.estimate < 0.10);
  REQUIRE(0.10 <= z.upper);
  CHECK(b10.fisher_lower == 0.0);
  CHECK(b10.fisher_lower_rule == FisherRule::zero);
  CHECK(b10.fisher_upper_rule == FisherRule::combined);
  REQUIRE(b10.lr_upper);
  CHECK(b10.fisher_upper == Approx(*b10.lr_upper).epsilon(0.05));  // 489.1 vs 486.4
  CHECK(b10.fisher_upper < *b_life_at(st, 0.10).upper);            // the order statistic's 894
  for (const DistributionFit* f : {&a.fits.weibull, &a.fits.lognormal}) {
    const BLifeEstimate& b50 = f->b_lives[2];
    INFO(to_string(f->family) << " B50 Fisher [" << b50.fisher_lower << ", " << b50.fisher_upper
                              << "]");
    REQUIRE(b50.lr_lower);
    REQUIRE(b50.lr_upper);
    CHECK(b50.fisher_lower == Approx(*b50.lr_lower).epsilon(0.02));
    CHECK(b50.fisher_upper == Approx(*b50.lr_upper).epsilon(0.02));
  }
}
