// Accumulation, the quantile sketch and the run statistics (order-statistic and
// Clopper-Pearson intervals) against analytic and tabulated values.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/exponential.hpp>
#include <boost/math/distributions/lognormal.hpp>
#include <catch2/catch.hpp>

#include "engine/mc/random_streams.hpp"
#include "engine/stats/accumulator.hpp"
#include "engine/stats/life_statistics.hpp"
#include "engine/stats/quantile_sketch.hpp"

using namespace servolife;

namespace {

// Lives by inversion from the parameters stream: a pure function of (seed, i).
template <class Dist>
std::vector<double> draw(const Dist& d, std::uint64_t seed, std::size_t n) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    SampleRng rng = make_rng(seed, i, Stream::erosion_particles);
    x[i] = boost::math::quantile(d, uniform_open(rng));
  }
  return x;
}

SampleResult failure(double life) {
  return {life, FailureMode::erosion, false, 7};
}

}  // namespace

TEST_CASE("Welford/Chan moments match the analytic mean and variance of 1..1000", "[acc]") {
  // Analytic: mean (n+1)/2 = 500.5, sample variance n(n+1)/12 = 83416.67.
  Moments all, a, b;
  for (int k = 1; k <= 1000; ++k) {
    all.add(k);
    (k <= 337 ? a : b).add(k);
  }
  a.merge(b);
  CHECK(all.mean == Approx(500.5).epsilon(1e-14));
  CHECK(all.variance() == Approx(1000.0 * 1001.0 / 12.0).epsilon(1e-13));
  CHECK(a.n == 1000);
  CHECK(a.mean == Approx(500.5).epsilon(1e-14));
  CHECK(a.variance() == Approx(1000.0 * 1001.0 / 12.0).epsilon(1e-13));
}

TEST_CASE("sketch quantiles are within the documented relative bin width", "[acc][sketch]") {
  // 10^6 lognormal lives (median 5000, sigma 1.5) spanning several decades, plus values in
  // the underflow (< 1) and overflow (>= 1e9) bins.
  auto x = draw(boost::math::lognormal_distribution<>(std::log(5000.0), 1.5), 3, 1'000'000);
  x.push_back(0.25);
  x.push_back(0.0);
  x.push_back(3e9);
  QuantileSketch s;
  for (double v : x) s.add(v);
  std::sort(x.begin(), x.end());
  const double width = s.settings().relative_width;
  for (std::size_t k : {2ul, 3ul, 4ul, 10ul, 1000ul, 100000ul, 500000ul, 999000ul, 1000002ul}) {
    const auto r = s.value_at_rank(k);
    const double exact = x[k - 1];
    INFO("rank " << k << " exact " << exact << " sketch " << r.value);
    CHECK(r.lower <= exact);
    CHECK(exact <= r.upper);
    if (exact >= 1.0 && exact < 1e9) CHECK(std::abs(r.value - exact) / exact < width);
  }
  CHECK(s.value_at_rank(1).value == 0.0);         // the minimum is kept exactly
  CHECK(s.value_at_rank(x.size()).value == 3e9);  // and the maximum
  CHECK(s.bins() == 20734);                       // ceil(ln(1e9) / ln(1.001)) = ceil(20733.63)
  // rank_of inverts value_at_rank to within one bin's count, and its bracket holds the count.
  const double v = x[499999];
  const auto rank = s.rank_of(v);
  CHECK(std::abs(rank.estimate - 500000.0) <= static_cast<double>(s.count_in(s.bin_of(v))));
  const auto exact_rank =
      static_cast<std::uint64_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin());
  CHECK(rank.lower <= exact_rank);
  CHECK(exact_rank <= rank.upper);
}

TEST_CASE("the sketch carries point masses exactly", "[acc][sketch]") {
  // A life sample with atoms: 10.5 % zeros (failures at installation), whole-flight ties (1,
  // 2, 37, 250 and 4000 flights, as sticking failures are) and continuous lognormal lives
  // around them. Every rank and every R(N) is checked against the sorted values (exact): a
  // rank in a bin of equal values, or at a bin's min or max, is exact; every other value lies
  // in its bracket and within the relative width; rank_of's bracket holds the exact count.
  auto x = draw(boost::math::lognormal_distribution<>(std::log(3000.0), 1.2), 12, 40000);
  for (int k = 0; k < 4700; ++k) x.push_back(0.0);
  for (double tie : {1.0, 2.0, 37.0, 250.0, 4000.0}) {
    for (int k = 0; k < 700; ++k) x.push_back(tie);
  }
  QuantileSketch s;
  for (double v : x) s.add(v);
  std::sort(x.begin(), x.end());
  CHECK(s.zeros() == 4700);
  const double width = s.settings().relative_width;
  std::size_t exact_ranks = 0;
  for (std::size_t k = 1; k <= x.size(); k += 7) {
    const auto r = s.value_at_rank(k);
    const double truth = x[k - 1];
    INFO("rank " << k << " exact " << truth << " sketch " << r.value);
    REQUIRE(r.lower <= truth);
    REQUIRE(truth <= r.upper);
    if (r.lower == r.upper) {
      REQUIRE(r.value == truth);
      ++exact_ranks;
    }
    if (truth == 0.0) REQUIRE(r.value == 0.0);  // the zero-life atom
    REQUIRE(std::abs(r.value - truth) <= width * truth);
  }
  // The zeros and the ties below ~1000 flights (bins narrower than a flight) are all exact.
  CHECK(exact_ranks >= (4700 + 4 * 700) / 7);
  for (double N : {0.0, 0.5, 1.0, 1.5, 2.0, 37.0, 249.9, 250.0, 3999.0, 4000.0, 12345.6, 1e6}) {
    const auto b = s.rank_of(N);
    const auto truth =
        static_cast<std::uint64_t>(std::upper_bound(x.begin(), x.end(), N) - x.begin());
    INFO("N " << N << " exact count " << truth << " bracket " << b.lower << "-" << b.upper);
    CHECK(b.lower <= truth);
    CHECK(truth <= b.upper);
    CHECK(static_cast<double>(b.lower) <= b.estimate);
    CHECK(b.estimate <= static_cast<double>(b.upper));
  }
  // At an atom alone in its bin the count is exact (all of the tie is <= N): the zeros and
  // the ties at 1, 2 and 37 flights (~0.02 lognormal lives expected in 37's bin, 37 / 1000
  // flights wide; 250's bin holds some).
  for (double N : {0.0, 1.0, 2.0, 37.0}) {
    const auto b = s.rank_of(N);
    const auto truth =
        static_cast<std::uint64_t>(std::upper_bound(x.begin(), x.end(), N) - x.begin());
    CHECK(b.lower == truth);
    CHECK(b.upper == truth);
  }
}

TEST_CASE("sketches merge exactly", "[acc][sketch]") {
  const auto x = draw(boost::math::exponential_distribution<>(1e-4), 4, 20000);
  QuantileSketch all, a, b;
  for (std::size_t i = 0; i < x.size(); ++i) {
    all.add(x[i]);
    (i % 3 == 0 ? a : b).add(x[i]);
  }
  a.merge(b);
  CHECK(a == all);
  std::uint64_t sum = 0;
  for (const auto& h : all.histogram(10)) sum += h.count;
  CHECK(sum == x.size());
  CHECK_THROWS_AS(a.merge(QuantileSketch({1.0, 1e6, 1e-2})), std::invalid_argument);
}

TEST_CASE("horizon censoring and the evaluator contract", "[acc]") {
  Accumulator acc({1000.0, 10, {}});
  acc.add(failure(10.0));
  acc.add(failure(2000.0));                       // fails after the horizon: censored
  acc.add({1000.0, FailureMode::none, true, 0});  // censored at the horizon
  acc.add({1.0e6, FailureMode::none, true, 0});   // evaluator horizon beyond ours: fine
  CHECK(acc.count() == 4);
  CHECK(acc.failures() == 1);
  CHECK(acc.censored() == 3);
  CHECK(acc.moments().mean == Approx((10.0 + 3 * 1000.0) / 4));  // restricted mean
  CHECK_THROWS_AS(acc.add({500.0, FailureMode::none, true, 0}), std::logic_error);
  CHECK_THROWS_AS(acc.add({500.0, FailureMode::none, false, 0}), std::logic_error);
  CHECK_THROWS_AS(acc.add({std::nan(""), FailureMode::erosion, false, 0}), std::logic_error);
  CHECK(acc.class_counts().at(7)[0] == 1);
}

TEST_CASE("exact storage cap switches to the sketch, merging equals sequential", "[acc]") {
  const auto x = draw(boost::math::exponential_distribution<>(1e-3), 5, 5000);
  Accumulator small({1e9, 1000, {}}), big({1e9, 10'000'000, {}});
  Accumulator first({1e9, 10'000'000, {}}), second({1e9, 10'000'000, {}});
  for (std::size_t i = 0; i < x.size(); ++i) {
    small.add(failure(x[i]));
    big.add(failure(x[i]));
    (i < 2000 ? first : second).add(failure(x[i]));
  }
  CHECK(!small.exact());
  CHECK(small.failure_lives().empty());
  CHECK(big.exact());
  first.merge(second);
  CHECK(first.failure_lives().size() == 5000);
  CHECK(std::equal(first.failure_lives().begin(), first.failure_lives().end(),
                   big.failure_lives().begin()));
  CHECK(first.sketch() == big.sketch());
  CHECK(first.moments().mean == Approx(big.moments().mean).epsilon(1e-13));
  CHECK(first.moments().m2 == Approx(big.moments().m2).epsilon(1e-12));
  // Statistics from the sketch agree with the exact ones to the sketch's bin width.
  const auto exact = compute_statistics(big);
  const auto sketched = compute_statistics(small);
  CHECK(!sketched.exact_quantiles);
  for (std::size_t k = 0; k < 3; ++k) {
    REQUIRE(exact.b_lives[k].value);
    CHECK(*sketched.b_lives[k].value == Approx(*exact.b_lives[k].value).epsilon(1e-3));
    CHECK(*sketched.b_lives[k].lower <= *exact.b_lives[k].lower);
    CHECK(*sketched.b_lives[k].upper >= *exact.b_lives[k].upper);
  }
}

namespace {

// A run-like sample: 10.5 % zero lives, sticking failures in whole flights, fractional erosion
// lives, 8 % censored at the horizon H = 30,000 flights; in index order (seeded).
std::vector<SampleResult> mixed_lives(std::size_t n) {
  const boost::math::lognormal_distribution<> erosion(std::log(9000.0), 0.9);
  const auto u = draw(boost::math::exponential_distribution<>(1.0), 13, n);
  const auto e = draw(erosion, 14, n);
  std::vector<SampleResult> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = u[i];  // Exp(1): P(v < 0.111) = 0.105
    if (v < 0.11093) {
      out.push_back({0.0, FailureMode::clamping, false, 7});
    } else if (v < 0.8) {
      out.push_back({std::floor(50.0 * v * v * v * 300.0), FailureMode::clamping, false, 8});
    } else if (e[i] < 30000.0) {
      out.push_back({e[i], FailureMode::erosion, false, 7});
    } else {
      out.push_back({30000.0, FailureMode::none, true, 7});
    }
  }
  return out;
}

}  // namespace

TEST_CASE("past the storage cap every statistic matches the exact run to the sketch accuracy",
          "[acc][stats]") {
  // The same 20,000 samples into an exact accumulator and one capped at 1000 failures: the
  // zero lives, R(0) and every B-life that is 0 agree exactly, every other B-life to the
  // relative width with bounds outward, every R(N) interval contains the exact one.
  const auto samples = mixed_lives(20000);
  Accumulator exact({30000.0, 10'000'000, {}}), capped({30000.0, 1000, {}});
  for (const SampleResult& r : samples) {
    exact.add(r);
    capped.add(r);
  }
  REQUIRE(exact.exact());
  REQUIRE(!capped.exact());
  CHECK(capped.sketch().zeros() == exact.sketch().zeros());
  const auto zeros = static_cast<std::uint64_t>(
      std::count(exact.failure_lives().begin(), exact.failure_lives().end(), 0.0));
  CHECK(capped.sketch().zeros() == zeros);
  CHECK(static_cast<double>(zeros) / 20000.0 == Approx(0.105).margin(0.01));
  StatisticsSettings set;
  set.b_levels = {0.01, 0.05, 0.10, 0.11, 0.2, 0.3, 0.5, 0.7, 0.9, 0.95};
  set.reliability_grid = {0.0, 1.0, 10.0, 99.0, 100.0, 1234.5, 5000.0, 9000.0, 29999.0, 30000.0};
  const LifeStatistics a = compute_statistics(exact, set);
  const LifeStatistics b = compute_statistics(capped, set);
  CHECK(a.exact_quantiles);
  CHECK(!b.exact_quantiles);
  const double width = b.sketch_relative_width;
  CHECK(width == 1e-3);
  for (std::size_t k = 0; k < a.b_lives.size(); ++k) {
    const LifeQuantile& qa = a.b_lives[k];
    const LifeQuantile& qb = b.b_lives[k];
    INFO("B" << 100 * qa.p << " exact " << qa.value.value_or(-1) << " sketch "
             << qb.value.value_or(-1));
    CHECK(qb.from_sketch);
    CHECK(qa.ranks == qb.ranks);
    CHECK(qa.censored == qb.censored);
    CHECK(qa.upper_censored == qb.upper_censored);
    if (!qa.value) continue;
    REQUIRE(qb.value);
    if (*qa.value == 0.0) CHECK(*qb.value == 0.0);
    CHECK(std::abs(*qb.value - *qa.value) <= width * *qa.value);
    CHECK(qb.lower.value_or(0.0) <= qa.lower.value_or(0.0));
    if (qa.lower) CHECK(*qb.lower >= *qa.lower / (1.0 + width));
    if (qa.upper) {
      REQUIRE(qb.upper);
      CHECK(*qb.upper >= *qa.upper);
      CHECK(*qb.upper <= *qa.upper * (1.0 + width));
    }
  }
  CHECK(*b_life_at(b, 0.10).value == 0.0);  // p0 = 10.5 % > 10 %: B10 = 0, not a short life
  for (std::size_t k = 0; k < a.reliability.size(); ++k) {
    const auto& ra = a.reliability[k];
    const auto& rb = b.reliability[k];
    INFO("R(" << ra.flights << ")");
    REQUIRE(ra.reliability);
    REQUIRE(rb.reliability);
    CHECK(rb.failures_lower <= ra.failures_lower);
    CHECK(ra.failures_lower <= rb.failures_upper);
    CHECK(rb.reliability->lower <= ra.reliability->lower + 1e-15);
    CHECK(rb.reliability->upper >= ra.reliability->upper - 1e-15);
    CHECK(rb.reliability->lower <= rb.reliability->estimate);
    CHECK(rb.reliability->estimate <= rb.reliability->upper);
  }
  // R(0) = 1 - p0 exactly.
  CHECK(b.reliability[0].reliability->estimate == a.reliability[0].reliability->estimate);
  CHECK(b.reliability[0].reliability->lower == a.reliability[0].reliability->lower);
  CHECK(b.reliability[0].reliability->upper == a.reliability[0].reliability->upper);
  // life_quantile is the same estimator: exact (order statistics) and sketch paths.
  for (double p : set.b_levels) {
    CHECK(life_quantile(exact, p, 0.90) == b_life_at(a, p));
    CHECK(life_quantile(capped, p, 0.90) == b_life_at(b, p));
  }
}

TEST_CASE("life_quantile equals the sorted order statistics", "[stats]") {
  // The selection through the sketch's bins against a full sort, at every 1 % level.
  const auto samples = mixed_lives(7000);
  Accumulator acc({30000.0, 10'000'000, {}});
  for (const SampleResult& r : samples) acc.add(r);
  std::vector<double> sorted(acc.failure_lives().begin(), acc.failure_lives().end());
  std::sort(sorted.begin(), sorted.end());
  for (int k = 1; k < 100; ++k) {
    const double p = k / 100.0;
    const LifeQuantile q = life_quantile(acc, p, 0.90);
    CHECK(q == sorted_quantile(sorted, acc.count(), acc.horizon(), p, 0.90));
  }
}

TEST_CASE("order-statistic ranks match the tabulated median interval", "[stats]") {
  // n = 100, 95 %: the classic distribution-free median interval (X_(40), X_(61)) with
  // coverage P(40 <= Bin(100, 1/2) <= 60) = 0.9648 (exact binomial sum, computed in Python).
  const auto r = quantile_ranks(100, 0.5, 0.95);
  CHECK(r.point == 50);
  CHECK(r.lower == 40);
  CHECK(r.upper == 61);
  CHECK(r.coverage == Approx(0.9647998).epsilon(1e-6));
  // Too few samples: B10 from n = 10 at 90 % has no lower bound (P(B = 0) = 0.349 > 0.05).
  const auto small = quantile_ranks(10, 0.1, 0.90);
  CHECK(small.lower == 0);
  CHECK(small.point == 1);
  // k = ceil(n p) must not be pushed up by rounding: 100 * 0.1 = 10.000000000000002.
  CHECK(quantile_ranks(100, 0.1, 0.9).point == 10);
}

TEST_CASE("Clopper-Pearson matches closed forms and tables", "[stats]") {
  // 0 failures in n: upper = 1 - (alpha/2)^(1/n) (closed form); n = 10, 95 %: 0.308497.
  const auto zero = clopper_pearson(10, 0, 0.95);
  CHECK(zero.lower == 0.0);
  CHECK(zero.upper == Approx(1.0 - std::pow(0.025, 0.1)).epsilon(1e-9));
  CHECK(zero.upper == Approx(0.308497).epsilon(1e-5));
  // 5 of 20 at 95 %: [0.0866, 0.4910] (tables; 0.0865715 / 0.4910459 by bisection on exact
  // binomial sums in Python).
  const auto five = clopper_pearson(20, 5, 0.95);
  CHECK(five.lower == Approx(0.0865715).epsilon(1e-6));
  CHECK(five.upper == Approx(0.4910459).epsilon(1e-6));
}

TEST_CASE("B10 interval coverage matches its exact binomial coverage", "[stats]") {
  // 400 replications of n = 200 exponential lives (mean 1000 flights). True B10 =
  // -1000 ln 0.9 = 105.36. The distribution-free interval covers with probability
  // r.coverage (>= 0.90); the empirical rate must be within 4 binomial sd of it.
  const boost::math::exponential_distribution<> d(1e-3);
  const double truth = boost::math::quantile(d, 0.10);
  constexpr int reps = 400;
  constexpr std::size_t n = 200;
  int covered = 0;
  OrderStatisticRanks ranks;
  for (int rep = 0; rep < reps; ++rep) {
    auto x = draw(d, 1000 + static_cast<std::uint64_t>(rep), n);
    std::sort(x.begin(), x.end());
    const LifeQuantile q = sorted_quantile(x, n, 1e12, 0.10, 0.90);
    ranks = q.ranks;
    covered += (*q.lower <= truth && truth <= *q.upper);
  }
  CHECK(ranks.coverage >= 0.90);
  const double sd = std::sqrt(ranks.coverage * (1 - ranks.coverage) / reps);
  CHECK(static_cast<double>(covered) / reps == Approx(ranks.coverage).margin(4 * sd));
}

TEST_CASE("statistics of lognormal lives cover the analytic values", "[stats]") {
  // Lognormal(mu = ln 8000, sigma = 0.6): mean 8000 e^0.18 = 9577.8; B_p = 8000 e^(0.6 z_p);
  // R(N) = 1 - Phi(ln(N / 8000) / 0.6). 99.9 % intervals: a miss is a 0.1 % event per
  // quantity (this seed's sample mean is 2.5 sd low; over 1000 seeds the z-scores of these
  // streams have variance 0.97, checked separately).
  const boost::math::lognormal_distribution<> d(std::log(8000.0), 0.6);
  const auto x = draw(d, 8, 20000);
  Accumulator acc;
  for (double v : x) acc.add(failure(v));
  StatisticsSettings set;
  set.confidence = 0.999;
  set.reliability_grid = {2000.0, 5000.0, 8000.0};
  const LifeStatistics st = compute_statistics(acc, set);
  CHECK(st.mean_lower <= boost::math::mean(d));
  CHECK(boost::math::mean(d) <= st.mean_upper);
  CHECK(!st.mean_restricted);
  for (const LifeQuantile& q : st.b_lives) {
    const double truth = boost::math::quantile(d, q.p);
    INFO("B" << q.p * 100 << " " << *q.lower << " <= " << truth << " <= " << *q.upper);
    CHECK(*q.lower <= truth);
    CHECK(truth <= *q.upper);
  }
  for (const ReliabilityPoint& rp : st.reliability) {
    const double truth = boost::math::cdf(boost::math::complement(d, rp.flights));
    CHECK(rp.reliability->lower <= truth);
    CHECK(truth <= rp.reliability->upper);
  }
  CHECK(st.modes[0].count == 20000);
  CHECK(st.modes[1].share.upper == Approx(1.0 - std::pow(0.0005, 1.0 / 20000)).epsilon(1e-9));
}

TEST_CASE("B-lives beyond the horizon are reported as censored", "[stats]") {
  // Exponential lives (mean 1000) censored at the true 5 % quantile H = 51.29 flights: B1 is
  // an observed order statistic, B10 and B50 lie beyond H (null, "censored"); R(N) is null
  // for N > H.
  const boost::math::exponential_distribution<> d(1e-3);
  const double H = boost::math::quantile(d, 0.05);
  Accumulator acc({H, 10'000'000, {}});
  for (double v : draw(d, 9, 10000)) {
    acc.add(v < H ? failure(v) : SampleResult{H, FailureMode::none, true, 0});
  }
  StatisticsSettings set;
  set.reliability_grid = {10.0, 2 * H};
  const LifeStatistics st = compute_statistics(acc, set);
  CHECK(st.mean_restricted);
  REQUIRE(st.b_lives[0].value);
  CHECK(!st.b_lives[0].censored);
  // X_(100) of 10^4: relative sd sqrt(p(1-p)/n) / (f(x_p) x_p) = 0.10; 4 sd.
  CHECK(*st.b_lives[0].value == Approx(boost::math::quantile(d, 0.01)).epsilon(0.4));
  CHECK(st.b_lives[1].censored);
  CHECK(!st.b_lives[1].value);
  CHECK(*st.b_lives[1].lower == H);  // only "beyond the horizon" is known
  CHECK(st.b_lives[1].upper_censored);
  CHECK(st.reliability[0].reliability);
  CHECK(!st.reliability[1].reliability);
  // The censored fraction is exactly the survivors: R(H) estimate ~ 0.95 within 4 sd.
  CHECK(static_cast<double>(st.censored) / 10000 == Approx(0.95).margin(4 * 0.0022));
}
