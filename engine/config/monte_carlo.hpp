#pragma once
// Reading of [monte_carlo] (run settings) and [[uncertainty.parameter]] (uncertain inputs).
#include <cstdint>
#include <string>
#include <vector>

#include "distributions/parameter_distribution.hpp"
#include "engine/stats/accumulator.hpp"

namespace servolife {

class TableReader;

struct StoppingSettings {
  double target_rel_se_mean = 0.0;        // stop when se(mean)/mean <= this (0: off) [-]
  double target_rel_halfwidth_b10 = 0.0;  // stop when the B10 CI half-width / B10 <= this [-]
  std::uint64_t max_samples = 0;          // hard cap with a target (0: = samples)
  double wall_time_limit = 0.0;           // [s], 0: none (a run stopped by it is not reproducible)
};

struct MonteCarloSettings {
  std::uint64_t samples = 10000;  // N (the fixed count, or the minimum with a target)
  std::uint64_t seed = 1;
  std::string plan = "monte_carlo";        // "monte_carlo" | "lhs" | "sobol"
  std::uint64_t batch_size = 1024;         // samples per pipeline token
  std::uint32_t erosion_particles = 64;    // sampled erosion particle sizes per sample
  std::uint32_t clamping_particles = 256;  // sampled clamping particle diameters per sample
  double confidence = 0.90;                // two-sided level of every reported interval [-]
  std::uint64_t exact_storage_cap = kDefaultExactStorageCap;  // lives kept exactly; a sketch beyond
  // The user's questions (run --at, --b-lives, --one-sided override them): R(N) at these
  // flights [flights], B_p at these p [percent], a one-sided level (0: none) [-].
  std::vector<double> at_flights;
  std::vector<double> b_lives_percent;
  double one_sided_confidence = 0.0;
  StoppingSettings stopping;
};

// One uncertain input: a config path (e.g. "clamping.clearance_um") and its distribution,
// in the unit of that config key.
struct UncertainParameter {
  std::string path;
  ParameterDistribution distribution;
  std::string where;  // "file:line" of its table, for messages
};

MonteCarloSettings read_monte_carlo(const TableReader& t);

// The rule for mission times (at_flights, run --at): none beyond the horizon [flights], where
// the samples are censored and R(N) is not estimable by counting. Empty when all are within,
// else what is wrong and what is allowed, for the caller to prefix with the key or option.
std::string mission_flights_violation(const std::vector<double>& flights, double horizon);
std::vector<UncertainParameter> read_uncertainty(const TableReader& t);

}  // namespace servolife
