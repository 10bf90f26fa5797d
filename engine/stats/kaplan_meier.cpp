#include "engine/stats/kaplan_meier.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/stats/life_statistics.hpp"

namespace servolife {

namespace {

double sum_counts(const std::vector<TimeCount>& v) {
  double s = 0.0;
  for (const auto& g : v) s += g.count;
  return s;
}

void check_groups(const std::vector<TimeCount>& v, const char* what) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(std::isfinite(v[i].time) && v[i].time >= 0.0 && v[i].count > 0.0)) {
      throw std::invalid_argument(std::string(what) +
                                  ": times must be finite and >= 0, counts > 0");
    }
    if (i > 0 && !(v[i - 1].time < v[i].time)) {
      throw std::invalid_argument(std::string(what) + ": times must be ascending and distinct");
    }
  }
}

}  // namespace

double RightCensoredLives::failure_count() const {
  return sum_counts(failures);
}
double RightCensoredLives::censored_count() const {
  return sum_counts(censored);
}

std::vector<TimeCount> group_times(std::vector<double> times) {
  std::sort(times.begin(), times.end());
  std::vector<TimeCount> out;  // reserved exactly: a run groups millions of lives
  std::size_t distinct = times.empty() ? 0 : 1;
  for (std::size_t i = 1; i < times.size(); ++i) distinct += times[i] != times[i - 1];
  out.reserve(distinct);
  for (double t : times) {
    if (!(std::isfinite(t) && t >= 0.0)) {
      throw std::invalid_argument("life times must be finite and >= 0");
    }
    if (!out.empty() && out.back().time == t) {
      out.back().count += 1.0;
    } else {
      out.push_back({t, 1.0});
    }
  }
  return out;
}

RightCensoredLives make_lives(std::vector<double> failure_times, std::vector<TimeCount> censored) {
  RightCensoredLives lives;
  lives.failures = group_times(std::move(failure_times));
  std::sort(censored.begin(), censored.end(),
            [](const TimeCount& a, const TimeCount& b) { return a.time < b.time; });
  for (const auto& g : censored) {
    if (!lives.censored.empty() && lives.censored.back().time == g.time) {
      lives.censored.back().count += g.count;
    } else {
      lives.censored.push_back(g);
    }
  }
  check_groups(lives.failures, "failures");
  check_groups(lives.censored, "censored");
  return lives;
}

void set_band(KaplanMeierStep& s, double z) {
  const double R = s.reliability;
  if (R > 0.0 && R < 1.0 && s.greenwood_se > 0.0) {
    // Log-log band: theta = exp(z sigma / ln R), limits R^(1/theta), R^theta.
    const double theta = std::exp(z * std::sqrt(s.greenwood_sum) / std::log(R));
    s.lower = std::pow(R, 1.0 / theta);
    s.upper = std::pow(R, theta);
  } else {
    s.lower = R;
    s.upper = R;
  }
}

namespace {

// Index of the k-th of max_points steps thin_steps keeps out of last + 1 (integer arithmetic:
// exact ends).
std::size_t thinned_index(std::size_t k, std::size_t last, std::size_t max_points) {
  return k * last / (max_points - 1);
}

}  // namespace

KaplanMeier kaplan_meier(const RightCensoredLives& lives, double confidence,
                         std::size_t max_points) {
  check_groups(lives.failures, "failures");
  check_groups(lives.censored, "censored");
  KaplanMeier km;
  km.confidence = confidence;
  const double z = normal_critical_value(confidence);
  const std::size_t m = lives.failures.size();
  const bool thin = max_points >= 2 && m > max_points;
  km.steps.reserve(thin ? max_points : m);
  std::size_t i = 0, k = 0;
  km.last_time = for_each_kaplan_meier_step(lives, [&](const KaplanMeierStep& step) {
    if (!thin || i == thinned_index(k, m - 1, max_points)) {
      km.steps.push_back(step);
      set_band(km.steps.back(), z);
      ++k;
    }
    ++i;
  });
  return km;
}

double KaplanMeier::reliability(double t) const {
  const auto it = std::upper_bound(steps.begin(), steps.end(), t,
                                   [](double x, const KaplanMeierStep& s) { return x < s.time; });
  return it == steps.begin() ? 1.0 : std::prev(it)->reliability;
}

std::vector<KaplanMeierStep> thin_steps(const std::vector<KaplanMeierStep>& steps,
                                        std::size_t max_points) {
  if (steps.size() <= max_points || max_points < 2) return steps;
  std::vector<KaplanMeierStep> out;
  out.reserve(max_points);
  const std::size_t last = steps.size() - 1;
  for (std::size_t k = 0; k < max_points; ++k) {
    // Integer arithmetic: rank k * last / (max_points - 1), exact ends.
    out.push_back(steps[thinned_index(k, last, max_points)]);
  }
  return out;
}

}  // namespace servolife
