#include "engine/stats/life_statistics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>

namespace servolife {

namespace {

namespace bm = boost::math;
using RoundDown =
    bm::policies::policy<bm::policies::discrete_quantile<bm::policies::integer_round_down>>;
using Binomial = bm::binomial_distribution<double, RoundDown>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_level(double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("confidence level must be in (0, 1)");
  }
}

// P(B <= j) and P(B > j) for B ~ Bin(n, p), with the trivial ends handled exactly.
struct BinomialTails {
  Binomial dist;
  std::int64_t n;
  double cdf(std::int64_t j) const {
    if (j < 0) return 0.0;
    if (j >= n) return 1.0;
    return bm::cdf(dist, static_cast<double>(j));
  }
  double survival(std::int64_t j) const {
    if (j < 0) return 1.0;
    if (j >= n) return 0.0;
    return bm::cdf(bm::complement(dist, static_cast<double>(j)));
  }
};

std::int64_t as_index(double q) {
  return static_cast<std::int64_t>(std::floor(q));
}

}  // namespace

OrderStatisticRanks quantile_ranks(std::uint64_t n, double p, double confidence) {
  check_level(confidence);
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("quantile level must be in (0, 1)");
  OrderStatisticRanks r;
  if (n == 0) return r;
  const auto N = static_cast<std::int64_t>(n);
  const double a2 = 0.5 * (1.0 - confidence);
  const BinomialTails B{Binomial(static_cast<double>(n), p), N};

  // Point: the inverse of the empirical CDF, k = ceil(n p) (the slack absorbs 0.1 * 100 ~ 10+).
  const double np = static_cast<double>(n) * p;
  r.point = static_cast<std::uint64_t>(
      std::clamp(std::ceil(np * (1.0 - 1e-12)), 1.0, static_cast<double>(n)));

  // Lower rank l = j + 1, j the largest with P(B <= j) <= alpha/2 (j = -1: no lower bound).
  std::int64_t j = -1;
  if (B.cdf(0) <= a2) {
    j = std::clamp<std::int64_t>(as_index(bm::quantile(B.dist, a2)), 0, N);
    while (j + 1 <= N && B.cdf(j + 1) <= a2) ++j;
    while (j >= 0 && B.cdf(j) > a2) --j;
  }
  r.lower = static_cast<std::uint64_t>(j + 1);

  // Upper rank u = j + 1, j the smallest with P(B > j) <= alpha/2 (j = n: no upper bound).
  j = std::clamp<std::int64_t>(as_index(bm::quantile(bm::complement(B.dist, a2))), 0, N);
  while (j > 0 && B.survival(j - 1) <= a2) --j;
  while (j < N && B.survival(j) > a2) ++j;
  r.upper = static_cast<std::uint64_t>(j + 1);

  r.coverage =
      B.cdf(static_cast<std::int64_t>(r.upper) - 1) - B.cdf(static_cast<std::int64_t>(r.lower) - 1);
  return r;
}

ProportionInterval clopper_pearson(std::uint64_t trials, std::uint64_t successes,
                                   double confidence) {
  check_level(confidence);
  if (successes > trials) throw std::invalid_argument("clopper_pearson: successes > trials");
  if (trials == 0) return {kNaN, 0.0, 1.0};
  const double a2 = 0.5 * (1.0 - confidence);
  const auto n = static_cast<double>(trials);
  const auto k = static_cast<double>(successes);
  using B = bm::binomial_distribution<double>;
  return {k / n, B::find_lower_bound_on_p(n, k, a2), B::find_upper_bound_on_p(n, k, a2)};
}

namespace {

// A B-life from any rank -> value lookup over the failures (ranks 1..failures, ascending).
using RankLookup = std::function<QuantileSketch::RankValue(std::uint64_t)>;

LifeQuantile quantile_from(const RankLookup& at, std::uint64_t failures, std::uint64_t n,
                           double horizon, double p, double confidence, bool from_sketch) {
  LifeQuantile q;
  q.p = p;
  q.from_sketch = from_sketch;
  q.ranks = quantile_ranks(n, p, confidence);
  if (n == 0) return q;
  const auto& r = q.ranks;
  if (r.point <= failures) {
    q.value = at(r.point).value;
  } else {
    q.censored = true;
  }
  if (r.lower >= 1) {
    // X_(l) > H when l > failures, so H itself is a (conservative) lower bound.
    q.lower = r.lower <= failures ? at(r.lower).lower : horizon;
  }
  if (r.upper <= n) {
    if (r.upper <= failures) {
      q.upper = at(r.upper).upper;
    } else {
      q.upper_censored = true;
    }
  }
  return q;
}

}  // namespace

LifeQuantile sorted_quantile(std::span<const double> sorted_failures, std::uint64_t n,
                             double horizon, double p, double confidence) {
  const auto at = [&](std::uint64_t k) {
    const double v = sorted_failures[k - 1];
    return QuantileSketch::RankValue{v, v, v};
  };
  return quantile_from(at, sorted_failures.size(), n, horizon, p, confidence, false);
}

LifeQuantile sketch_quantile(const Accumulator& acc, double p, double confidence) {
  const QuantileSketch& s = acc.sketch();
  const auto at = [&](std::uint64_t k) { return s.value_at_rank(k); };
  return quantile_from(at, s.count(), acc.count(), acc.horizon(), p, confidence, true);
}

namespace {

// The exact k-th smallest failure life: the sketch's value where it is exact (a bin's min or
// max, or a bin of equal values), else a selection among the stored lives of rank k's bin.
double exact_at_rank(const Accumulator& acc, std::uint64_t k, std::vector<double>& scratch) {
  const QuantileSketch& s = acc.sketch();
  const QuantileSketch::RankValue v = s.value_at_rank(k);
  if (v.lower == v.upper) return v.value;
  const QuantileSketch::RankPlace at = s.place_of_rank(k);
  scratch.clear();
  for (double x : acc.failure_lives()) {
    if (s.in_bin(x, at.bin)) scratch.push_back(x);
  }
  assert(scratch.size() == s.count_in(at.bin) && at.j >= 1 && at.j <= scratch.size());
  const auto nth = scratch.begin() + static_cast<std::ptrdiff_t>(at.j - 1);
  std::nth_element(scratch.begin(), nth, scratch.end());
  return *nth;
}

}  // namespace

LifeQuantile life_quantile(const Accumulator& acc, double p, double confidence) {
  if (!acc.exact()) return sketch_quantile(acc, p, confidence);
  std::vector<double> scratch;
  const auto at = [&](std::uint64_t k) {
    const double v = exact_at_rank(acc, k, scratch);
    return QuantileSketch::RankValue{v, v, v};
  };
  return quantile_from(at, acc.failures(), acc.count(), acc.horizon(), p, confidence, false);
}

double normal_critical_value(double confidence) {
  check_level(confidence);
  return bm::quantile(bm::normal_distribution<double>(), 0.5 * (1.0 + confidence));
}

namespace {

// R = 1 - F with Clopper-Pearson bounds, outward from the failure count's bracket.
ProportionInterval reliability_interval(std::uint64_t n, const ReliabilityPoint& rp,
                                        double confidence) {
  const ProportionInterval hi = clopper_pearson(n, rp.failures_upper, confidence);
  const ProportionInterval lo = clopper_pearson(n, rp.failures_lower, confidence);
  return {1.0 - rp.failures / static_cast<double>(n), 1.0 - hi.upper, 1.0 - lo.lower};
}

ReliabilityPoint reliability_point(const Accumulator& acc, const std::vector<double>& sorted,
                                   double N, const LifeStatistics& st) {
  ReliabilityPoint rp;
  rp.flights = N;
  if (acc.exact()) {
    rp.failures_lower = rp.failures_upper = static_cast<std::uint64_t>(
        std::upper_bound(sorted.begin(), sorted.end(), N) - sorted.begin());
    rp.failures = static_cast<double>(rp.failures_lower);
  } else {
    const QuantileSketch::RankBracket b = acc.sketch().rank_of(N);
    rp.failures = b.estimate;
    rp.failures_lower = b.lower;
    rp.failures_upper = b.upper;
  }
  // Censoring is only at H: below it every sample's state at N is known.
  if (N <= st.horizon && st.samples > 0) {
    rp.reliability = reliability_interval(st.samples, rp, st.confidence);
    if (st.one_sided) {
      rp.one_sided_lower =
          reliability_interval(st.samples, rp, two_sided_equivalent(*st.one_sided)).lower;
    }
  }
  return rp;
}

}  // namespace

double two_sided_equivalent(double one_sided) {
  if (!(one_sided > 0.5 && one_sided < 1.0)) {
    throw std::invalid_argument("one-sided level must be in (0.5, 1)");
  }
  return 2.0 * one_sided - 1.0;
}

LifeStatistics compute_statistics(const Accumulator& acc, const StatisticsSettings& settings) {
  check_level(settings.confidence);
  LifeStatistics st;
  st.samples = acc.count();
  st.failures = acc.failures();
  st.censored = acc.censored();
  st.horizon = acc.horizon();
  st.confidence = settings.confidence;
  st.exact_quantiles = acc.exact();
  st.sketch_relative_width = acc.sketch().settings().relative_width;
  st.mean_restricted = st.censored > 0;
  const Moments& m = acc.moments();
  st.mean = st.samples > 0 ? m.mean : kNaN;
  st.sd = std::sqrt(m.variance());
  st.se = m.standard_error();
  const double z = normal_critical_value(settings.confidence);
  st.mean_lower = st.mean - z * st.se;
  st.mean_upper = st.mean + z * st.se;

  std::vector<double> sorted;
  if (acc.exact()) {
    sorted.assign(acc.failure_lives().begin(), acc.failure_lives().end());
    std::sort(sorted.begin(), sorted.end());
  }
  st.one_sided = settings.one_sided;
  if (st.one_sided) two_sided_equivalent(*st.one_sided);  // checks the level
  for (double p : settings.b_levels) {
    LifeQuantile q = life_quantile(acc, p, st.confidence);
    if (st.one_sided) {
      q.one_sided_level = st.one_sided;
      q.one_sided_lower = life_quantile(acc, p, two_sided_equivalent(*st.one_sided)).lower;
    }
    st.b_lives.push_back(q);
  }
  for (double N : settings.reliability_grid) {
    st.reliability.push_back(reliability_point(acc, sorted, N, st));
  }
  for (double N : settings.mission_flights) st.at.push_back(reliability_point(acc, sorted, N, st));
  for (std::size_t i = 0; i < 2; ++i) {
    const auto mode = static_cast<FailureMode>(i);
    st.modes[i].mode = mode;
    st.modes[i].count = acc.mode_count(mode);
    st.modes[i].share = clopper_pearson(st.samples, st.modes[i].count, st.confidence);
  }
  return st;
}

TracePoint trace_point(const Accumulator& acc, double confidence) {
  TracePoint t;
  t.samples = acc.count();
  t.mean = acc.moments().mean;
  t.se = acc.moments().standard_error();
  const double z = normal_critical_value(confidence);
  t.mean_lower = t.mean - z * t.se;
  t.mean_upper = t.mean + z * t.se;
  t.b10 = life_quantile(acc, 0.10, confidence);
  return t;
}

const LifeQuantile& b_life_at(const LifeStatistics& s, double p) {
  for (const auto& q : s.b_lives) {
    if (std::abs(q.p - p) < 1e-12) return q;
  }
  throw std::logic_error("b_life_at: level not computed");
}

}  // namespace servolife
