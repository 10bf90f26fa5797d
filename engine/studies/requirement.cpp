#include "engine/studies/requirement.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <boost/math/tools/toms748_solve.hpp>

#include "engine/util/input_error.hpp"

namespace servolife {

namespace {

// Runs and caches the requirement at values of the path.
class Evaluator {
 public:
  Evaluator(const Config& c, const RequirementSettings& s, const RunOverrides& o)
      : c_(c), s_(s), o_(o) {}

  const RequirementPoint& at(double x) {
    if (auto it = cache_.find(x); it != cache_.end()) return it->second;
    const ConfigOverride ov{s_.path, x};
    const LifeRun run = run_life(apply_overrides(c_, {&ov, 1}), o_);
    StatisticsSettings bound_settings;
    bound_settings.confidence = 2.0 * s_.confidence - 1.0;  // one-sided c per tail
    bound_settings.b_levels = {s_.b_level};
    const LifeQuantile q = compute_statistics(run.result.accumulator, bound_settings).b_lives[0];
    RequirementPoint p{x, q.lower.value_or(0.0), q.value, false, run.stats};
    p.meets = p.bound >= s_.target;
    return cache_.emplace(x, std::move(p)).first->second;
  }

  std::vector<RequirementPoint> all() const {
    std::vector<RequirementPoint> v;
    for (const auto& [x, p] : cache_) v.push_back(p);
    return v;
  }

 private:
  const Config& c_;
  const RequirementSettings& s_;
  const RunOverrides& o_;
  std::map<double, RequirementPoint> cache_;
};

void check(const Config& c, RequirementSettings& s, bool& integer) {
  if (!(s.b_level > 0.0 && s.b_level < 1.0)) {
    throw InputError(fmt::format("--b-level {} is out of range; allowed: 0 < p < 1", s.b_level));
  }
  if (!(s.confidence > 0.5 && s.confidence < 1.0)) {
    throw InputError(
        fmt::format("--confidence {} is out of range; allowed: 0.5 < c < 1 (a "
                    "one-sided lower bound)",
                    s.confidence));
  }
  if (!(s.target >= 0.0) || !std::isfinite(s.target)) {
    throw InputError(fmt::format("the B-life target {} must be a finite number >= 0", s.target));
  }
  if (!(s.lo < s.hi)) {
    throw InputError(fmt::format("--range {},{}: need lo < hi", s.lo, s.hi));
  }
  integer = s.integer.value_or(config_value_is_integer(c, s.path));
  if (integer && (s.lo != std::round(s.lo) || s.hi != std::round(s.hi))) {
    throw InputError(fmt::format("--range {},{}: {} is an integer path; give whole numbers", s.lo,
                                 s.hi, s.path));
  }
  if (!integer && s.tolerance <= 0.0) s.tolerance = (s.hi - s.lo) / 1000.0;
}

// Bisection on the integers between a meeting value m and a failing value f.
void integer_search(Evaluator& ev, double m, double f) {
  while (std::abs(f - m) > 1.0) {
    const double mid = std::floor((m + f) / 2.0);
    (ev.at(mid).meets ? m : f) = mid;
  }
}

void continuous_search(Evaluator& ev, const RequirementSettings& s) {
  // bound - target, shifted by +1 flight where it meets so that g is never exactly 0: a bound
  // equal to the target (lives are whole flights) must not end the search as a "root".
  const auto g = [&](double x) {
    const RequirementPoint& p = ev.at(x);
    return p.meets ? p.bound - s.target + 1.0 : p.bound - s.target;
  };
  const auto tol = [w = s.tolerance](double a, double b) { return std::abs(b - a) <= w; };
  std::uintmax_t iterations = 200;
  boost::math::tools::toms748_solve(g, s.lo, s.hi, g(s.lo), g(s.hi), tol, iterations);
}

// The evaluated meeting and failing values nearest to each other across the boundary.
void pick_boundary(RequirementResult& r, double dir) {
  const auto& ev = r.evaluations;
  for (std::size_t k = 0; k + 1 < ev.size(); ++k) {
    const RequirementPoint& a = ev[k];
    const RequirementPoint& b = ev[k + 1];
    if (a.meets == b.meets) continue;
    const RequirementPoint& m = a.meets ? a : b;
    const RequirementPoint& f = a.meets ? b : a;
    if ((f.value - m.value) * dir > 0.0 && !r.meets_at) {
      r.meets_at = m;
      r.fails_at = f;
    }
  }
  // Monotone: every value on the meeting side of the boundary meets, every other fails.
  if (!r.meets_at) return;
  for (const auto& p : ev) {
    const bool meet_side = (p.value - r.meets_at->value) * dir <= 0.0;
    if (p.meets != meet_side) {
      r.monotone = false;
      r.violations.push_back(p.value);
    }
  }
}

}  // namespace

RequirementResult invert_requirement(const Config& c, const RequirementSettings& settings,
                                     const RunOverrides& o) {
  RequirementResult r;
  r.settings = settings;
  check(c, r.settings, r.integer);
  const RequirementSettings& s = r.settings;
  for (double x : {s.lo, s.hi}) {  // both ends valid before any run
    const ConfigOverride ov{s.path, x};
    apply_overrides(c, {&ov, 1});
  }
  if (o.progress) {
    // Both ends, the bisection, and (integer) the two monotonicity checks: an upper bound.
    const double width = r.integer ? s.hi - s.lo : (s.hi - s.lo) / s.tolerance;
    const auto steps = static_cast<std::uint64_t>(std::ceil(std::log2(std::max(width, 1.0))));
    o.progress->set_runs(2 + steps + (r.integer ? 2 : 0), false);
  }
  Evaluator ev(c, s, o);
  const bool lo_meets = ev.at(s.lo).meets;
  const bool hi_meets = ev.at(s.hi).meets;
  if (lo_meets == hi_meets) {
    r.status = lo_meets ? RequirementStatus::met_everywhere : RequirementStatus::never_met;
    r.evaluations = ev.all();
    return r;
  }
  const double dir = lo_meets ? 1.0 : -1.0;  // from the meeting side towards the failing one
  if (r.integer) {
    integer_search(ev, lo_meets ? s.lo : s.hi, lo_meets ? s.hi : s.lo);
  } else {
    continuous_search(ev, s);
  }
  r.evaluations = ev.all();
  pick_boundary(r, dir);
  if (r.integer && r.meets_at) {
    // The monotonicity check: one more value beyond each side of the boundary.
    for (double x : {r.meets_at->value - dir, r.fails_at->value + dir}) {
      if (x >= s.lo && x <= s.hi) ev.at(x);
    }
    const RequirementPoint m = *r.meets_at;
    r.evaluations = ev.all();
    r.meets_at.reset();
    r.fails_at.reset();
    pick_boundary(r, dir);
    if (!r.meets_at) r.meets_at = m;
  }
  return r;
}

nlohmann::json requirement_json(const RequirementResult& r) {
  const auto point = [](const std::optional<RequirementPoint>& p) -> nlohmann::json {
    if (!p) return nullptr;
    return {{"value", p->value},
            {"bound", p->bound},
            {"b_life", p->b_life ? nlohmann::json(*p->b_life) : nlohmann::json(nullptr)},
            {"meets", p->meets},
            {"stats", life_stats_json(p->stats)}};
  };
  nlohmann::json evals = nlohmann::json::array();
  for (const auto& p : r.evaluations) {
    evals.push_back({{"value", p.value},
                     {"bound", p.bound},
                     {"b_life", p.b_life ? nlohmann::json(*p.b_life) : nlohmann::json(nullptr)},
                     {"meets", p.meets}});
  }
  const char* status = r.status == RequirementStatus::found            ? "found"
                       : r.status == RequirementStatus::met_everywhere ? "met_everywhere"
                                                                       : "never_met";
  const RequirementSettings& s = r.settings;
  return {{"param", s.path},
          {"unit", unit_of(s.path)},
          {"search", r.integer ? "integer" : "continuous"},
          {"range", {s.lo, s.hi}},
          {"tolerance", r.integer ? nlohmann::json(1.0) : nlohmann::json(s.tolerance)},
          {"b_level", s.b_level},
          {"target_flights", s.target},
          {"requirement_confidence", s.confidence},
          {"status", status},
          {"value", r.meets_at ? nlohmann::json(r.meets_at->value) : nlohmann::json(nullptr)},
          {"at_value", point(r.meets_at)},
          {"failing_neighbour", point(r.fails_at)},
          {"monotone", r.monotone},
          {"violations", r.violations},
          {"evaluations", evals}};
}

}  // namespace servolife
