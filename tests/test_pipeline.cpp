// The oneTBB pipeline: bitwise-identical results for 1, 2 and 4 threads (fixed N and with a
// stopping target), deterministic first-passage stopping, callbacks in index order,
// interruption, steady-state scratch reuse, analytic statistics of a lognormal evaluator.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <catch2/catch.hpp>

#include "engine/mc/pipeline.hpp"
#include "engine/mc/random_streams.hpp"
#include "engine/util/progress.hpp"
#include "lognormal_evaluator.hpp"

using namespace servolife;
using servolife::test::LognormalEvaluator;

namespace {

RunSettings settings(StoppingRule rule, int threads, double horizon = 30000.0) {
  RunSettings s;
  s.seed = 20240607;
  s.batch_size = 512;
  s.threads = threads;
  s.stopping = rule;
  s.horizon = horizon;
  return s;
}

RunResult run(const RunSettings& s, PlanKind kind = PlanKind::latin_hypercube) {
  const LognormalEvaluator eval(s.horizon);
  const SamplingPlan plan(kind, 2, 1024);
  return run_samples(s, eval, plan);
}

void check_identical(const RunResult& a, const RunResult& b) {
  CHECK(a.accumulator.count() == b.accumulator.count());
  CHECK(a.accumulator.moments().mean == b.accumulator.moments().mean);  // bitwise
  CHECK(a.accumulator.moments().m2 == b.accumulator.moments().m2);
  CHECK(a.accumulator == b.accumulator);  // every field, doubles compared with ==
  CHECK(a.trace == b.trace);
  CHECK(a.stop_reason == b.stop_reason);
  CHECK(a.batches == b.batches);
}

}  // namespace

TEST_CASE("1, 2 and 4 threads give bitwise identical results at fixed N", "[pipeline]") {
  // 20,003 samples: 39 full batches of 512 and a partial one of 35.
  const auto r1 = run(settings(StoppingRule::fixed(20003), 1));
  const auto r2 = run(settings(StoppingRule::fixed(20003), 2));
  const auto r4 = run(settings(StoppingRule::fixed(20003), 4));
  CHECK(r1.accumulator.count() == 20003);
  CHECK(r1.batches == 40);
  CHECK(r1.stop_reason == StopReason::samples_reached);
  CHECK(r1.reproducible);
  CHECK(r1.accumulator.censored() > 0);  // the horizon is exercised (P = 1.4 %)
  check_identical(r1, r2);
  check_identical(r1, r4);
  for (PlanKind kind : {PlanKind::monte_carlo, PlanKind::sobol}) {
    check_identical(run(settings(StoppingRule::fixed(5000), 1), kind),
                    run(settings(StoppingRule::fixed(5000), 2), kind));
  }
}

TEST_CASE(
    "a stopping target stops at the first batch boundary that meets it, for any thread "
    "count",
    "[pipeline][stopping]") {
  // sd/mean of min(lognormal(0.5), H) ~ 0.53, so se/mean <= 0.005 needs n ~ 11,000 samples.
  const StoppingRule rule = StoppingRule::mean_se(0.005, 200000);
  const auto r1 = run(settings(rule, 1));
  const auto r2 = run(settings(rule, 2));
  const auto r4 = run(settings(rule, 4));
  CHECK(r1.stop_reason == StopReason::target_met);
  check_identical(r1, r2);
  check_identical(r1, r4);
  const std::uint64_t n = r1.accumulator.count();
  CHECK(n > 5000);
  CHECK(n < 20000);
  CHECK(n % 512 == 0);
  CHECK(achieved_precision(rule, r1.accumulator) <= 0.005);
  // One batch fewer does not meet the target (first passage, not a later boundary).
  const auto before = run(settings(StoppingRule::fixed(n - 512), 2));
  CHECK(achieved_precision(rule, before.accumulator) > 0.005);

  const StoppingRule b10 = StoppingRule::b10_half_width(0.02, 200000);
  const auto q1 = run(settings(b10, 1));
  const auto q2 = run(settings(b10, 2));
  CHECK(q1.stop_reason == StopReason::target_met);
  CHECK(achieved_precision(b10, q1.accumulator) <= 0.02);
  // ~1.645 sqrt(0.09 / n) / (phi(z_0.1) / 0.5) = 0.02 at n ~ 4,900 (normal approximation)
  CHECK(q1.accumulator.count() > 3000);
  CHECK(q1.accumulator.count() < 8000);
  check_identical(q1, q2);

  // An unreachable target runs to the maximum.
  const auto capped = run(settings(StoppingRule::mean_se(1e-6, 6000), 2));
  CHECK(capped.stop_reason == StopReason::max_samples);
  CHECK(capped.accumulator.count() == 6000);
}

TEST_CASE("statistics of the pipeline match the analytic lognormal", "[pipeline][stats]") {
  // life ~ lognormal(ln 10^4, 0.5): mean 10^4 e^0.125 = 11331.5, B10 = 10^4 e^(0.5 z_0.1) =
  // 5268.8. 99 % intervals: each check misses with probability 1 %.
  auto s = settings(StoppingRule::fixed(40000), 2, std::numeric_limits<double>::infinity());
  const auto r = run(s, PlanKind::monte_carlo);
  StatisticsSettings set;
  set.confidence = 0.99;
  const LifeStatistics st = compute_statistics(r.accumulator, set);
  const boost::math::lognormal_distribution<> d(LognormalEvaluator::kMu, 0.5);
  CHECK(st.mean_lower <= boost::math::mean(d));
  CHECK(boost::math::mean(d) <= st.mean_upper);
  for (const auto& q : st.b_lives) {
    CHECK(*q.lower <= boost::math::quantile(d, q.p));
    CHECK(boost::math::quantile(d, q.p) <= *q.upper);
  }
  // Clamping share: P(u1 < 0.3) = 0.3 exactly (u1 uniform); Clopper-Pearson 99 % covers it.
  CHECK(st.modes[1].share.lower <= 0.3);
  CHECK(0.3 <= st.modes[1].share.upper);
  CHECK(r.accumulator.class_counts().size() == 3);  // classes 6, 7, 8
  // The last trace point agrees with the final statistics (sketch vs exact: < 1e-3).
  REQUIRE(!r.trace.empty());
  CHECK(r.trace.back().samples == 40000);
  CHECK(*r.trace.back().b10.value == Approx(*st.b_lives[1].value).epsilon(1e-3));
  // Geometric schedule: counts grow by >= 1.25 between trace points.
  for (std::size_t k = 1; k + 1 < r.trace.size(); ++k) {
    CHECK(static_cast<double>(r.trace[k].samples) >=
          1.25 * static_cast<double>(r.trace[k - 1].samples));
  }
}

TEST_CASE("per-sample callback sees every accumulated sample in index order", "[pipeline]") {
  auto s = settings(StoppingRule::mean_se(0.01, 100000), 2);
  std::vector<std::uint64_t> order;
  double sum = 0;
  s.on_sample = [&](std::uint64_t i, const SampleResult& r) {
    order.push_back(i);
    sum += r.life;
  };
  const auto r = run(s);
  REQUIRE(order.size() == r.accumulator.count());
  for (std::size_t k = 0; k < order.size(); ++k) REQUIRE(order[k] == k);
  CHECK(sum / static_cast<double>(order.size()) ==
        Approx(r.accumulator.moments().mean).epsilon(1e-12));
}

TEST_CASE("batch size changes only floating-point merge order", "[pipeline]") {
  auto a = settings(StoppingRule::fixed(10000), 2);
  auto b = a;
  b.batch_size = 100;
  const auto ra = run(a), rb = run(b);
  const auto la = ra.accumulator.failure_lives(), lb = rb.accumulator.failure_lives();
  REQUIRE(la.size() == lb.size());
  CHECK(std::equal(la.begin(), la.end(), lb.begin()));  // same samples, same order
  CHECK(ra.accumulator.sketch() == rb.accumulator.sketch());
  CHECK(ra.accumulator.moments().mean == Approx(rb.accumulator.moments().mean).epsilon(1e-13));
}

TEST_CASE("stop flag and wall-time limit cut the run and flag it", "[pipeline]") {
  std::atomic<bool> flag{true};
  auto s = settings(StoppingRule::fixed(100000), 2);
  s.stop_flag = &flag;
  const auto r = run(s);
  CHECK(r.accumulator.count() == 0);
  CHECK(r.stop_reason == StopReason::interrupted);
  CHECK(!r.reproducible);

  auto w = settings(StoppingRule::fixed(10'000'000), 2);
  w.wall_time_limit_s = 0.0;  // stops at the first accumulated batch
  const auto rw = run(w);
  CHECK(rw.stop_reason == StopReason::wall_time);
  CHECK(!rw.reproducible);
  CHECK(rw.accumulator.count() == 512);
}

TEST_CASE("scratch buffers stop growing after each token's first batch", "[pipeline]") {
  const auto r = run(settings(StoppingRule::fixed(200000), 2));
  // The evaluator uses one scratch buffer: at most one growth per token (slot), however many
  // of the 391 batches each slot carried.
  CHECK(r.batches == 391);
  CHECK(r.scratch_growths <= r.tokens);
  CHECK(r.tokens == 4 * static_cast<std::size_t>(r.threads));
}

TEST_CASE("bad settings and evaluator contract violations are reported", "[pipeline]") {
  const LognormalEvaluator eval(30000.0);
  const SamplingPlan wrong(PlanKind::monte_carlo, 3);
  CHECK_THROWS_AS(run_samples(settings(StoppingRule::fixed(10), 1), eval, wrong),
                  std::invalid_argument);
  auto s = settings(StoppingRule::fixed(10000), 2, 1.0e9);  // evaluator censors at 30000 < H
  s.horizon = 1.0e9;
  const LognormalEvaluator early(30000.0);
  const SamplingPlan plan(PlanKind::monte_carlo, 2);
  CHECK_THROWS_AS(run_samples(s, early, plan), std::logic_error);
}

TEST_CASE("terminal progress writes a throttled line and clears it", "[progress]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  TerminalProgress p(f, /*force=*/true, /*max_hz=*/4.0);
  CHECK(p.active());
  const LognormalEvaluator eval(30000.0);
  const SamplingPlan plan(PlanKind::monte_carlo, 2);
  auto s = settings(StoppingRule::fixed(20000), 2);
  run_samples(s, eval, plan, &p);
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text.push_back(static_cast<char>(c));
  std::fclose(f);
  CHECK(text.find(" / 20000 samples") != std::string::npos);  // at least the first update
  CHECK(text.find("B10 ") != std::string::npos);
  CHECK(text.size() >= 4);
  CHECK(text.substr(text.size() - 4) == "\r\x1b[K");  // finish() clears the line
  ProgressUpdate u;
  u.samples = 500;
  u.max_samples = 1000;
  u.elapsed_s = 2.0;
  u.b10 = 5268.8;
  u.b10_lower = 5100.0;
  u.b10_upper = 5400.0;
  CHECK(format_progress(u) == "500 / 1000 samples  250/s  ETA 2s  mean 0  B10 5269 [5100, 5400]");
  TerminalProgress quiet(nullptr);
  CHECK(!quiet.active());  // no stream: never active
}
