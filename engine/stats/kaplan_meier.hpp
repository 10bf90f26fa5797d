#pragma once
// Right-censored life data and the Kaplan-Meier (product-limit) estimate of R(t).
//
// Data: distinct failure times with their counts and right-censoring times with theirs (a
// censored unit is known to survive at least its time; a run's Type-I censoring at the
// horizon H is one group {H, c}). Ties: at a time with d failures and some censorings, the
// failures come first (the usual convention: a unit censored at t was at risk at t).
//
// Kaplan & Meier (1958): R(t) = prod_{t_i <= t} (1 - d_i / n_i), n_i the number at risk just
// before t_i. Greenwood's variance: Var R(t) = R(t)^2 sum_{t_i <= t} d_i / (n_i (n_i - d_i)).
// The band is pointwise at the given confidence, on the log-log scale (Kalbfleisch & Prentice
// 2002, eq. 1.11; Klein & Moeschberger 2003, eq. 4.3.2): with sigma^2 = sum d/(n(n-d)) and
// theta = exp(z sigma / ln R), the limits are R^(1/theta) and R^theta; they stay in [0, 1].
// Where R = 1 (before the first failure) the band is [1, 1]; where R = 0 (everyone failed)
// it is [0, 0]; where the last at-risk unit fails (n = d) Greenwood is undefined and the band
// is the point itself. Without censoring R(t) is the empirical survival function.
// The order-statistic B-lives and Clopper-Pearson R(N) of engine/stats/life_statistics are the
// distribution-free companions (Type I censoring only); this module adds general censoring.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace servolife {

struct TimeCount {
  double time = 0.0;   // flights (any positive unit)
  double count = 0.0;  // units (integral in a run; real weights allowed)
  bool operator==(const TimeCount&) const = default;
};

struct RightCensoredLives {
  std::vector<TimeCount> failures;  // ascending, distinct times
  std::vector<TimeCount> censored;  // ascending, distinct times
  double failure_count() const;
  double censored_count() const;
  double total() const { return failure_count() + censored_count(); }
};

// Sorts and merges ties. Throws std::invalid_argument on a negative or non-finite time or a
// non-positive count.
std::vector<TimeCount> group_times(std::vector<double> times);
RightCensoredLives make_lives(std::vector<double> failure_times,
                              std::vector<TimeCount> censored = {});

struct KaplanMeierStep {
  double time = 0.0;           // a distinct failure time
  double at_risk = 0.0;        // n_i, just before time
  double failures = 0.0;       // d_i
  double reliability = 1;      // R(time), after the failures at time
  double greenwood_sum = 0.0;  // sum_{t_i <= time} d_i / (n_i (n_i - d_i))
  double greenwood_se = 0.0;   // R sqrt(greenwood_sum)
  double lower = 0.0;          // log-log band (set_band)
  double upper = 1.0;
};

// The log-log band of a step at the two-sided level whose normal critical value is z.
void set_band(KaplanMeierStep& step, double z);

struct KaplanMeier {
  double confidence = 0.0;
  double last_time = 0.0;  // the largest observed time (failure or censoring)
  std::vector<KaplanMeierStep> steps;
  // R(t) (right-continuous step function; 1 before the first failure).
  double reliability(double t) const;
};

// Calls visit(step) for every product-limit step in time order, without storing them (the
// band is left at lower = upper = R); returns the largest observed time. `lives` as
// make_lives gives them (ascending, distinct, checked).
template <class Visit>
double for_each_kaplan_meier_step(const RightCensoredLives& lives, Visit&& visit);

// The steps, with their band. max_points > 0 keeps at most that many, the ones thin_steps
// picks, and computes the band only for those (a run has up to millions of steps and reports
// 500): the same steps as thin_steps(kaplan_meier(lives, confidence).steps, max_points).
KaplanMeier kaplan_meier(const RightCensoredLives& lives, double confidence,
                         std::size_t max_points = 0);

// At most max_points steps, chosen deterministically: evenly spaced ranks, always the first
// and the last step (all of them when there are fewer).
std::vector<KaplanMeierStep> thin_steps(const std::vector<KaplanMeierStep>& steps,
                                        std::size_t max_points);

template <class Visit>
double for_each_kaplan_meier_step(const RightCensoredLives& lives, Visit&& visit) {
  double at_risk = lives.total();
  double R = 1.0;
  double greenwood_sum = 0.0;
  std::size_t c = 0;
  for (const auto& f : lives.failures) {
    // Censored strictly before this failure time leave the risk set first.
    while (c < lives.censored.size() && lives.censored[c].time < f.time) {
      at_risk -= lives.censored[c++].count;
    }
    KaplanMeierStep s;
    s.time = f.time;
    s.at_risk = at_risk;
    s.failures = f.count;
    const bool all_failed = f.count >= at_risk;
    R = all_failed ? 0.0 : R * (1.0 - f.count / at_risk);
    if (!all_failed) greenwood_sum += f.count / (at_risk * (at_risk - f.count));
    s.reliability = R;
    s.greenwood_sum = greenwood_sum;
    s.greenwood_se = all_failed ? 0.0 : R * std::sqrt(greenwood_sum);
    s.lower = s.upper = R;
    visit(static_cast<const KaplanMeierStep&>(s));
    at_risk -= f.count;
  }
  const double last_failure = lives.failures.empty() ? 0.0 : lives.failures.back().time;
  const double last_censored = lives.censored.empty() ? 0.0 : lives.censored.back().time;
  return std::max(last_failure, last_censored);
}

}  // namespace servolife
