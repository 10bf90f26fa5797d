// Sobol indices by the Saltelli design (engine/studies/sobol.hpp) on the analytic models with exact
// indices (engine/run/analytic_models.hpp): Ishigami and a linear additive model, with and without
// an intrinsic noise W; bootstrap coverage; the keying of W by row; common random numbers;
// thread-count determinism; output transforms.
#include <cmath>
#include <numbers>
#include <string>

#include <catch2/catch.hpp>

#include "engine/mc/random_streams.hpp"
#include "engine/run/analytic_models.hpp"
#include "engine/studies/sobol.hpp"
#include "engine/util/input_error.hpp"

using namespace servolife;

namespace {

AnalyticConfig config_of(const std::string& text) {
  auto c = read_analytic_config(text, "test.toml");
  REQUIRE(c.has_value());
  return *c;
}

AnalyticConfig ishigami_config() {
  return config_of("[analytic]\nmodel = \"ishigami\"\n");
}

SobolSettings settings(std::uint64_t base, std::uint32_t bootstrap, std::uint64_t seed,
                       double offset) {
  SobolSettings s;
  s.base = base;
  s.bootstrap = bootstrap;
  s.seed = seed;
  s.output_offset = offset;
  s.batch_size = 1000;  // not a divisor of N: batches straddle the A/B/AB_i boundaries
  return s;
}

// y = 10 + u0 + 0.5 w, w uniform from the erosion stream of the sample index the row is
// evaluated as (its history W), and a second input u1 the model ignores. A_j and AB_1,j share
// W, so f(A_j) - f(AB_1,j) is exactly 0 and S_1, ST_1 are exactly 0; independent noise per row
// would give ST_1 = Var(0.5 w) / V = 0.2.
class NoisyEvaluator final : public BatchEvaluator {
 public:
  std::size_t dimensions() const override { return 2; }
  void evaluate(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                std::span<SampleResult> out, BatchScratch&) const override {
    for (std::size_t r = 0; r < out.size(); ++r) {
      SampleRng rng = make_rng(seed, first + r, Stream::erosion_particles);
      const double noise = uniform_open(rng);
      out[r] = {10.0 + u[2 * r] + 0.5 * noise, FailureMode::erosion, false, 0};
    }
  }
};

// life = the sample index a row is evaluated as (exact in a double below 2^53): shows how the
// design keys each row's intrinsic randomness.
class IndexEvaluator final : public BatchEvaluator {
 public:
  std::size_t dimensions() const override { return 2; }
  void evaluate(std::uint64_t, std::uint64_t first, std::span<const double>,
                std::span<SampleResult> out, BatchScratch&) const override {
    for (std::size_t r = 0; r < out.size(); ++r) {
      out[r] = {static_cast<double>(first + r), FailureMode::erosion, false, 0};
    }
  }
};

// Ishigami plus the noise (2 + x1) Z: an interaction of x1 with the intrinsic randomness.
AnalyticConfig noisy_ishigami_config() {
  return config_of(
      "[analytic]\nmodel = \"ishigami\"\nnoise_sd = 2.0\nnoise_input = \"x1\"\n"
      "noise_slope = 1.0\n");
}

}  // namespace

TEST_CASE("Ishigami exact indices (a = 7, b = 0.1)", "[sobol]") {
  // Published values (Saltelli et al. 2008, Sec. 4.9; Sobol' & Levitan 1999).
  const ExactIndices e = exact_indices(ishigami_config());
  CHECK(e.first[0] == Approx(0.3139).margin(5e-5));
  CHECK(e.first[1] == Approx(0.4424).margin(5e-5));
  CHECK(e.first[2] == 0.0);
  CHECK(e.total[0] == Approx(0.5576).margin(5e-5));
  CHECK(e.total[1] == Approx(0.4424).margin(5e-5));
  CHECK(e.total[2] == Approx(0.2437).margin(5e-5));
}

TEST_CASE("Ishigami indices within 0.02 at 2^14 base rows and 99 % intervals cover", "[sobol]") {
  const AnalyticConfig c = ishigami_config();
  const AnalyticEvaluator model(c);
  SobolSettings s = settings(1 << 14, 300, 20261214, model.offset());
  s.confidence = 0.99;
  const SobolResult r = sobol_analysis(model, s);
  const ExactIndices e = exact_indices(c);
  REQUIRE(r.evaluations == (1u << 14) * 6);  // A, B, AB_1..3, BA_W
  // Total variance V = 13.8446 (analytic: V1 + V2 + V13); tolerance 2 %.
  CHECK(r.variance == Approx(13.8446).epsilon(0.02));
  for (std::size_t i = 0; i < 3; ++i) {
    INFO("input " << i);
    CHECK(*r.indices[i].first == Approx(e.first[i]).margin(0.02));  // tolerance of issue 7
    CHECK(*r.indices[i].total == Approx(e.total[i]).margin(0.02));
    // 99 % percentile intervals (300 replicates) contain the exact values.
    CHECK(r.indices[i].first_ci->lower <= e.first[i]);
    CHECK(r.indices[i].first_ci->upper >= e.first[i]);
    CHECK(r.indices[i].total_ci->lower <= e.total[i]);
    CHECK(r.indices[i].total_ci->upper >= e.total[i]);
    CHECK(r.indices[i].first_ci->upper - r.indices[i].first_ci->lower < 0.1);
  }
  // No intrinsic randomness: f(BA_W) = f(B) bit for bit, so S_W = ST_W = 0 and the
  // fixed-history index is the classical one, exactly.
  CHECK(*r.streams.first == 0.0);
  CHECK(*r.streams.total == 0.0);
  for (std::size_t i = 0; i < 3; ++i) CHECK(*r.indices[i].fixed_history == *r.indices[i].first);
}

TEST_CASE("Ishigami with noise (2 + x1) Z: exact classical and fixed-history indices", "[sobol]") {
  const AnalyticConfig c = noisy_ishigami_config();
  const ExactIndices e = exact_indices(c);
  // By hand (engine/run/analytic_models.hpp): h = 2 + x1, m = E h = 2, v = Var h = π²/3;
  // V = 13.8446 + 4 + π²/3 = 21.1345; V1 = 4.3459, VT1 = 7.7196, V2 = 6.125, VT3 = 3.3737.
  const double v = std::numbers::pi * std::numbers::pi / 3.0;
  const double total = 13.844588 + 4.0 + v;
  CHECK(e.first[0] == Approx(4.345888 / total).epsilon(1e-6));
  CHECK(e.first[1] == Approx(6.125 / total).epsilon(1e-6));
  CHECK(e.first[2] == 0.0);
  CHECK(e.total[0] == Approx((7.719588 + v) / total).epsilon(1e-6));
  CHECK(e.total[2] == Approx(3.373700 / total).epsilon(1e-6));
  CHECK(e.fixed_history[0] == Approx((4.345888 + v) / total).epsilon(1e-6));
  CHECK(e.fixed_history[1] == e.first[1]);  // x2 does not interact with the noise
  CHECK(e.streams_first == Approx(4.0 / total).epsilon(1e-6));
  CHECK(e.streams_total == Approx((4.0 + v) / total).epsilon(1e-6));

  const AnalyticEvaluator model(c);
  SobolSettings s = settings(1 << 14, 200, 20261214, model.offset());
  s.confidence = 0.99;
  const SobolResult r = sobol_analysis(model, s);
  CHECK(r.variance == Approx(total).epsilon(0.03));
  // Tolerance 0.025: bootstrap sd of these estimators at N = 2^14 is below 0.008 here.
  for (std::size_t i = 0; i < 3; ++i) {
    INFO("input " << i);
    CHECK(*r.indices[i].first == Approx(e.first[i]).margin(0.025));
    CHECK(*r.indices[i].total == Approx(e.total[i]).margin(0.025));
    CHECK(*r.indices[i].fixed_history == Approx(e.fixed_history[i]).margin(0.025));
    CHECK(r.indices[i].first_ci->lower <= e.first[i]);
    CHECK(r.indices[i].first_ci->upper >= e.first[i]);
    CHECK(r.indices[i].fixed_history_ci->lower <= e.fixed_history[i]);
    CHECK(r.indices[i].fixed_history_ci->upper >= e.fixed_history[i]);
  }
  CHECK(*r.streams.first == Approx(e.streams_first).margin(0.025));
  CHECK(*r.streams.total == Approx(e.streams_total).margin(0.025));
  // The classical and the fixed-history index of x1 differ by v / V = 0.156, far beyond
  // the estimators' noise: the first-order index reported as S1 is the classical one.
  CHECK(*r.indices[0].fixed_history - *r.indices[0].first == Approx(v / total).margin(0.03));
}

TEST_CASE("Design keys W by row: A, AB_i, BA_W at index j and B at 2^32 + j", "[sobol]") {
  const IndexEvaluator model;
  const std::uint64_t n = 8;
  const std::vector<double> ab = saltelli_base_points(PlanKind::monte_carlo, 2, n, 3);
  const SaltelliEvaluator design(model, ab, n);
  REQUIRE(design.rows() == n * 5);
  // Batches of 3 rows straddle the variant boundaries (k = 8, 16, ...).
  std::vector<SampleResult> out(design.rows());
  BatchScratch scratch;
  for (std::uint64_t k = 0; k < design.rows(); k += 3) {
    const std::size_t len = std::min<std::uint64_t>(3, design.rows() - k);
    design.evaluate(3, k, {}, std::span(out).subspan(k, len), scratch);
  }
  for (std::uint64_t v = 0; v < 5; ++v) {
    for (std::uint64_t j = 0; j < n; ++j) {
      INFO("variant " << v << " row " << j);
      const double expected = static_cast<double>(v == 1 ? kSobolHistoryOffset + j : j);
      CHECK(out[v * n + j].life == expected);
    }
  }
}

TEST_CASE("Bootstrap 90 % intervals cover the exact Ishigami indices about 90 % of the time",
          "[sobol]") {
  // 24 independent Monte-Carlo designs of 512 base rows, 6 intervals each (144 intervals).
  // Binomial(144, 0.9) has sd 3.6 intervals: >= 0.80 coverage is 4 sd below 0.9. Percentile
  // intervals of these skewed estimators under-cover slightly; a wrong interval (e.g. the
  // bootstrap of one replicate, or sd instead of the percentiles) falls far below.
  const AnalyticConfig c = ishigami_config();
  const AnalyticEvaluator model(c);
  const ExactIndices e = exact_indices(c);
  int covered = 0;
  int total = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    SobolSettings s = settings(512, 200, seed, model.offset());
    s.plan = PlanKind::monte_carlo;
    const SobolResult r = sobol_analysis(model, s);
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& x = r.indices[i];
      covered += (x.first_ci->lower <= e.first[i] && e.first[i] <= x.first_ci->upper) ? 1 : 0;
      covered += (x.total_ci->lower <= e.total[i] && e.total[i] <= x.total_ci->upper) ? 1 : 0;
      total += 2;
    }
  }
  INFO("covered " << covered << " of " << total);
  CHECK(static_cast<double>(covered) / total >= 0.80);
  CHECK(static_cast<double>(covered) / total <= 0.99);  // not trivially wide
}

TEST_CASE("Linear model: exact S_i = ST_i = c_i^2 Var x_i / sum", "[sobol]") {
  const AnalyticConfig c = config_of(R"([analytic]
model = "linear"
[[analytic.input]]
name = "x1"
coefficient = 2.0
dist = "normal"
mean = 1.0
sd = 1.0
[[analytic.input]]
name = "x2"
coefficient = -1.0
dist = "uniform"
lower = 0.0
upper = 6.0
[[analytic.input]]
name = "x3"
coefficient = 3.0
dist = "triangular"
lower = 0.0
mode = 1.0
upper = 2.0
)");
  // By hand: c^2 Var = 4 * 1, 1 * 36/12, 9 * (0 + 1 + 4 - 0 - 0 - 2)/18 = 4, 3, 1.5; sum 8.5.
  const ExactIndices e = exact_indices(c);
  CHECK(e.first[0] == Approx(4.0 / 8.5).epsilon(1e-12));
  CHECK(e.first[1] == Approx(3.0 / 8.5).epsilon(1e-12));
  CHECK(e.first[2] == Approx(1.5 / 8.5).epsilon(1e-12));
  const AnalyticEvaluator model(c);
  const SobolResult r = sobol_analysis(model, settings(1 << 14, 0, 5, model.offset()));
  // Tolerance 0.01 absolute: the Saltelli/Jansen estimators' standard errors at N = 2^14
  // with a Sobol plan are below 0.003 for this model (bootstrap sd in the Ishigami test
  // scale as sqrt(1/N)).
  CHECK(r.mean == Approx(2.0 - 3.0 + 3.0).margin(0.01));  // E y = sum c_i E x_i = 2
  CHECK(r.variance == Approx(8.5).epsilon(0.01));
  for (std::size_t i = 0; i < 3; ++i) {
    INFO("input " << i);
    CHECK(*r.indices[i].first == Approx(e.first[i]).margin(0.01));
    CHECK(*r.indices[i].total == Approx(e.total[i]).margin(0.01));
  }
}

TEST_CASE("Intrinsic randomness: A_j and AB_i,j share W, B_j has its own", "[sobol]") {
  const NoisyEvaluator model;
  const SobolResult r = sobol_analysis(model, settings(2048, 50, 3, 0.0));
  // Exactly 0: f(A_j) = f(AB_1,j) bit for bit (same u0, same noise stream j), so both
  // estimators' sums are sums of exact zeros.
  CHECK(*r.indices[1].total == 0.0);
  CHECK(*r.indices[1].first == 0.0);
  CHECK(*r.indices[1].fixed_history == 0.0);
  // V = Var(u0) + Var(0.5 w) = 1/12 + 0.25/12; additive, so S_0 = ST_0 = (1/12) / (1.25/12)
  // = 0.8 (also at a fixed history) and S_W = ST_W = 0.2. Tolerance 0.03: estimator sd ~ 0.01
  // at N = 2048.
  CHECK(*r.indices[0].first == Approx(0.8).margin(0.03));
  CHECK(*r.indices[0].total == Approx(0.8).margin(0.03));
  CHECK(*r.indices[0].fixed_history == Approx(0.8).margin(0.03));
  CHECK(r.variance == Approx(1.25 / 12.0).epsilon(0.05));
  CHECK(*r.streams.first == Approx(0.2).margin(0.03));
  CHECK(*r.streams.total == Approx(0.2).margin(0.03));
}

TEST_CASE("Sobol results are bit-identical for 1 and 2 threads", "[sobol]") {
  // With the noise, so that the keying of W is exercised in parallel batches too.
  const AnalyticEvaluator model(noisy_ishigami_config());
  SobolSettings s = settings(4096, 100, 11, model.offset());
  s.threads = 1;
  const SobolResult a = sobol_analysis(model, s);
  s.threads = 2;
  const SobolResult b = sobol_analysis(model, s);
  REQUIRE(a.indices.size() == b.indices.size());
  CHECK(a.variance == b.variance);
  CHECK(*a.streams.first == *b.streams.first);
  CHECK(*a.streams.total == *b.streams.total);
  CHECK(a.streams.total_ci->lower == b.streams.total_ci->lower);
  for (std::size_t i = 0; i < a.indices.size(); ++i) {
    CHECK(*a.indices[i].first == *b.indices[i].first);
    CHECK(*a.indices[i].total == *b.indices[i].total);
    CHECK(*a.indices[i].fixed_history == *b.indices[i].fixed_history);
    CHECK(a.indices[i].first_ci->lower == b.indices[i].first_ci->lower);
    CHECK(a.indices[i].total_ci->upper == b.indices[i].total_ci->upper);
    CHECK(a.indices[i].fixed_history_ci->upper == b.indices[i].fixed_history_ci->upper);
  }
}

TEST_CASE("Output transforms: log(life + 1), B10 indicator of the A sample", "[sobol]") {
  // base 10: A = 0..9 (shuffled), B = 10..19; the B10 of A is X_(1) = 0.
  std::vector<double> f = {3, 1, 0, 2, 9, 8, 7, 6, 5, 4, 10, 11, 12, 13, 14, 15, 16, 17, 18, 0.5};
  std::vector<double> g = f;
  const auto t = transform_outputs(g, 10, SobolOutput::b10_indicator);
  REQUIRE(t.has_value());
  CHECK(*t == 0.0);
  CHECK(g[2] == 1.0);   // the A minimum itself
  CHECK(g[19] == 0.0);  // 0.5 > 0
  CHECK(std::count(g.begin(), g.end(), 1.0) == 1);
  std::vector<double> h = {0.0, std::expm1(2.0)};
  transform_outputs(h, 1, SobolOutput::log_life);
  CHECK(h[0] == 0.0);  // a life of 0 flights stays finite
  CHECK(h[1] == Approx(2.0).epsilon(1e-15));
}

TEST_CASE("Zero output variance gives no indices, not NaN", "[sobol]") {
  // b10_indicator of the linear model with a fixed input: f = 1 everywhere.
  const AnalyticConfig c = config_of(
      "[analytic]\nmodel = \"linear\"\n[[analytic.input]]\nname = \"x\"\ncoefficient = 1.0\n"
      "dist = \"fixed\"\nvalue = 2.0\n");
  const AnalyticEvaluator model(c);
  SobolSettings s = settings(64, 20, 1, model.offset());
  s.output = SobolOutput::b10_indicator;
  const SobolResult r = sobol_analysis(model, s);
  CHECK(r.variance == 0.0);
  CHECK_FALSE(r.indices[0].first.has_value());
  CHECK_FALSE(r.indices[0].total_ci.has_value());
  CHECK(r.bootstrap_used == 0);
}

TEST_CASE("Analytic config errors", "[sobol]") {
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      read_analytic_config(text, "bad.toml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  CHECK_THAT(error_of("[analytic]\nmodel = \"sphere\"\n"), Catch::Contains("model"));
  CHECK_THAT(error_of("[analytic]\nmodel = \"ishigami\"\nc = 1.0\n"),
             Catch::Contains("unknown key 'analytic.c'"));
  CHECK_THAT(error_of("[analytic]\nmodel = \"linear\"\n"), Catch::Contains("input"));
  CHECK_THAT(error_of("[analytic]\nmodel = \"linear\"\n[[analytic.input]]\nname = \"x\"\n"
                      "coefficient = 1.0\ndist = \"uniform\"\nlower = 2.0\nupper = 1.0\n"),
             Catch::Contains("dist"));
  CHECK_THAT(error_of("[analytic]\nmodel = \"ishigami\"\nnoise_input = \"x4\"\n"
                      "noise_slope = 1.0\n"),
             Catch::Contains("'x4' is not an input; allowed: x1, x2, x3"));
  CHECK_THAT(error_of("[analytic]\nmodel = \"ishigami\"\nnoise_slope = 1.0\n"),
             Catch::Contains("noise_input and noise_slope go together"));
  CHECK_THAT(error_of("[analytic]\nmodel = \"ishigami\"\nnoise_sd = -1.0\n"),
             Catch::Contains("noise_sd"));
  CHECK_FALSE(read_analytic_config("[valve]\n", "life.toml").has_value());
}

// Issue 25: 1e308 coefficients or bounds gave a non-finite sobol.json (an internal error). The
// estimators square and sum f, so every term must stay within ±1e100; the message names the
// key that overflows, at its line.
TEST_CASE("Analytic models whose terms overflow a double are refused at the key", "[sobol]") {
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      read_analytic_config(text, "big.toml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const auto linear = [](const std::string& coefficient, const std::string& upper) {
    return "[analytic]\nmodel = \"linear\"\n[[analytic.input]]\nname = \"x\"\ncoefficient = " +
           coefficient + "\ndist = \"uniform\"\nlower = 0.0\nupper = " + upper + "\n";
  };
  CHECK(error_of(linear("2.0", "6.0")).empty());
  CHECK(error_of(linear("1e50", "1e49")).empty());  // 1e99: inside the bound
  CHECK_THAT(error_of(linear("1.0", "1e308")), Catch::Contains("big.toml:8") &&
                                                   Catch::Contains("'analytic.input[0].upper'") &&
                                                   Catch::Contains("beyond ±1e100"));
  CHECK_THAT(error_of(linear("1e308", "6.0")),
             Catch::Contains("big.toml:5") && Catch::Contains("'analytic.input[0].coefficient'") &&
                 Catch::Contains("|coefficient| ≤"));
  CHECK_THAT(error_of("[analytic]\nmodel = \"ishigami\"\na = 1e308\n"),
             Catch::Contains("'analytic.a'") && Catch::Contains("[-1e+100, 1e+100]"));
  CHECK_THAT(error_of("[analytic]\nmodel = \"ishigami\"\nnoise_input = \"x1\"\n"
                      "noise_slope = 1e308\n"),
             Catch::Contains("'analytic.noise_slope'") && Catch::Contains("|noise_slope| ≤"));
}
