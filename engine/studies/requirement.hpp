#pragma once
// Requirement inversion: the boundary value of one config path at which a B-life target stops
// being met, e.g. the dirtiest contamination class or the longest class-step interval with
// B10 >= 10,000 flights at 90 % confidence.
//
// "Met at confidence c": the lower confidence bound of B_p, the order statistic X_(l) whose
// rank l is the lower rank of the two-sided distribution-free interval at level 2c - 1
// (life_statistics.hpp: each tail <= (1 - c)), so P(X_(l) <= B_p) >= c, is >= the target.
// No lower bound (too few samples) counts as 0.
//
// Search over [lo, hi], which must straddle the boundary (one end meets, the other fails):
// - integer paths (the value in the config is a TOML integer: classes, counts) by bisection
//   on the integers, assuming the met/failed answer is monotone in the value. The assumption
//   is checked: after the search, one more value beyond each side of the boundary is run
//   (when in range), and any evaluated value whose answer contradicts its side is reported.
// - continuous paths by Boost.Math's TOMS 748 on g(x) = bound(x) - target to a bracket of
//   width <= tolerance (g is piecewise constant in x: TOMS 748 then brackets its jump; g is
//   shifted by +1 flight where the target is met, so that it is never exactly 0).
// Every run uses the same seed, plan and streams (common random numbers; sweep.hpp).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/studies/sweep.hpp"

namespace servolife {

struct RequirementSettings {
  std::string path;
  double target = 0.0;       // flights
  double b_level = 0.10;     // p of B_p
  double confidence = 0.90;  // one-sided, in (0.5, 1)
  double lo = 0.0;
  double hi = 0.0;
  std::optional<bool> integer;  // nullopt: from the config's value type
  double tolerance = 0.0;       // continuous: bracket width (0: (hi - lo) / 1000)
};

struct RequirementPoint {
  double value = 0.0;
  double bound = 0.0;            // lower confidence bound of B_p [flights]
  std::optional<double> b_life;  // the point estimate (nullopt: censored)
  bool meets = false;
  LifeStatistics stats;
};

enum class RequirementStatus : std::uint8_t { found, met_everywhere, never_met };

struct RequirementResult {
  RequirementSettings settings;
  bool integer = false;
  RequirementStatus status = RequirementStatus::found;
  std::optional<RequirementPoint> meets_at;  // the boundary value that still meets
  std::optional<RequirementPoint> fails_at;  // its neighbour (integer) / bracket end that fails
  bool monotone = true;
  std::vector<double> violations;             // evaluated values contradicting monotonicity
  std::vector<RequirementPoint> evaluations;  // every run, by value
};

// Throws InputError (bad settings or values).
RequirementResult invert_requirement(const Config& c, const RequirementSettings& s,
                                     const RunOverrides& o);

nlohmann::json requirement_json(const RequirementResult& r);

}  // namespace servolife
