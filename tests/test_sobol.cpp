// Sobol indices by the Saltelli design (engine/sobol.hpp) on the analytic models with exact
// indices (engine/analytic_models.hpp): Ishigami and a linear additive model; bootstrap
// coverage; common random numbers; thread-count determinism; output transforms.
#include <cmath>
#include <numbers>
#include <string>

#include <catch2/catch.hpp>

#include "engine/analytic_models.hpp"
#include "engine/input_error.hpp"
#include "engine/random_streams.hpp"
#include "engine/sobol.hpp"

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

// y = 10 + u0 + 0.5 w_j, w_j uniform from the erosion stream of sample j, and a second input
// u1 the model ignores. Common random numbers make f(A_j) - f(AB_1,j) exactly 0, so S_1 and
// ST_1 are exactly 0; independent noise per row would give ST_1 = Var(0.5 w) / V = 0.2.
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
  REQUIRE(r.evaluations == (1u << 14) * 5);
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
  // No random streams in the model: their index is 0 (A and B independent), within 0.02.
  CHECK(*r.streams.first == Approx(0.0).margin(0.02));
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

TEST_CASE("Common random numbers: A_j and AB_i,j share the model's streams", "[sobol]") {
  const NoisyEvaluator model;
  const SobolResult r = sobol_analysis(model, settings(2048, 50, 3, 0.0));
  // Exactly 0: f(A_j) = f(AB_1,j) bit for bit (same u0, same noise stream j), so both
  // estimators' sums are sums of exact zeros.
  CHECK(*r.indices[1].total == 0.0);
  CHECK(*r.indices[1].first == 0.0);
  // V = Var(u0) + Var(0.5 noise) = 1/12 + 0.25/12; the AB_0 rows differ from A only in u0
  // (same noise), so S_0 = ST_0 = (1/12) / (1.25/12) = 0.8, the noise share 0.2 belongs to no
  // input. Tolerance 0.03: estimator sd ~ 0.01 at N = 2048.
  CHECK(*r.indices[0].first == Approx(0.8).margin(0.03));
  CHECK(*r.indices[0].total == Approx(0.8).margin(0.03));
  CHECK(r.variance == Approx(1.25 / 12.0).epsilon(0.05));
  // The streams' first-order index: Var(0.5 w) / V = 0.2 (A_j and B_j share only w).
  CHECK(*r.streams.first == Approx(0.2).margin(0.03));
}

TEST_CASE("Sobol results are bit-identical for 1 and 2 threads", "[sobol]") {
  const AnalyticEvaluator model(ishigami_config());
  SobolSettings s = settings(4096, 100, 11, model.offset());
  s.threads = 1;
  const SobolResult a = sobol_analysis(model, s);
  s.threads = 2;
  const SobolResult b = sobol_analysis(model, s);
  REQUIRE(a.indices.size() == b.indices.size());
  CHECK(a.variance == b.variance);
  for (std::size_t i = 0; i < a.indices.size(); ++i) {
    CHECK(*a.indices[i].first == *b.indices[i].first);
    CHECK(*a.indices[i].total == *b.indices[i].total);
    CHECK(a.indices[i].first_ci->lower == b.indices[i].first_ci->lower);
    CHECK(a.indices[i].total_ci->upper == b.indices[i].total_ci->upper);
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
  CHECK_FALSE(read_analytic_config("[valve]\n", "life.toml").has_value());
}
