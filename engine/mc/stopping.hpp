#pragma once
// When a run stops. Batches are evaluated in parallel, but the decision is taken in the
// serial stage from the accumulated prefix of batches only (in index order); batches already
// evaluated beyond the stop point are discarded, not accumulated. So a rule on the sample
// count or on a precision target gives the same result for any thread count. The wall-time
// limit and the external stop flag cut the run at whatever prefix is done at that moment:
// the result is then flagged as not reproducible.
#include <cstdint>
#include <optional>
#include <string_view>

#include "engine/stats/accumulator.hpp"

namespace servolife {

enum class StopCriterion : std::uint8_t {
  fixed_samples = 0,           // exactly `samples`
  mean_relative_se = 1,        // se(mean) / mean <= target
  b10_relative_half_width = 2  // (upper - lower) / 2 / B10 <= target (B10 interval at confidence)
};

enum class StopReason : std::uint8_t {
  samples_reached = 0,  // fixed count done
  target_met = 1,
  max_samples = 2,  // target not met within `samples`
  wall_time = 3,    // not reproducible
  interrupted = 4,  // stop flag (SIGINT); not reproducible
};

std::string_view to_string(StopCriterion c);
std::string_view to_string(StopReason r);
bool reproducible(StopReason r);  // false for wall_time and interrupted

struct StoppingRule {
  StopCriterion criterion = StopCriterion::fixed_samples;
  std::uint64_t samples = 10'000;     // the count (fixed) or the maximum (targets)
  std::uint64_t min_samples = 4'096;  // targets are not checked before this many samples
  double target = 0.01;               // relative se of the mean / relative half-width of B10
  double confidence = 0.90;           // level of the B10 interval
  // The B10 check is a Boost.Math binomial rank search, so after min_samples it runs at the
  // batch boundaries where n has grown by this factor since the last check (an overshoot of
  // at most this factor); the mean check is O(1) and runs at every batch boundary.
  double check_growth = 1.01;

  static StoppingRule fixed(std::uint64_t n);
  static StoppingRule mean_se(double target, std::uint64_t max_samples);
  static StoppingRule b10_half_width(double target, std::uint64_t max_samples,
                                     double confidence = 0.90);
  bool operator==(const StoppingRule&) const = default;
};

// Throws std::invalid_argument for a rule that cannot work (0 samples, target <= 0, ...).
void check_rule(const StoppingRule& rule);

// The precision the rule's criterion measures now (+inf when not yet defined: too few
// samples, B10 or its upper bound beyond the horizon, mean 0); NaN for fixed_samples.
double achieved_precision(const StoppingRule& rule, const Accumulator& acc);

// Decision from the accumulated samples; nullopt = go on. Deterministic, stateless: evaluates
// the target now.
std::optional<StopReason> check_stopping(const StoppingRule& rule, const Accumulator& acc);

// The decision at each batch boundary of a run, with the rule's check schedule. The sequence
// of decisions is a function of the sequence of accumulated counts only (deterministic).
class StoppingMonitor {
 public:
  // next_check: the schedule's state, from next_check() of an earlier monitor (resume).
  explicit StoppingMonitor(StoppingRule rule, std::uint64_t next_check = 0);
  std::optional<StopReason> after_batch(const Accumulator& acc);
  std::uint64_t next_check() const { return next_check_; }

 private:
  StoppingRule rule_;
  std::uint64_t next_check_ = 0;
};

}  // namespace servolife
