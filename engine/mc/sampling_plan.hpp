#pragma once
// Sampling plans over the D uncertain-parameter dimensions: sample i gets a point
// u in (0,1)^D (u_j in [2^-53, 1 - 2^-53], so quantile(dist, u_j) is always finite), a pure
// function of (seed, i, plan settings): which thread or batch computes it never matters.
// monte_carlo: u from the parameters stream of sample i; latin_hypercube: blocks of L samples,
// each a Latin hypercube (strata permuted per block and dimension, jitter from the parameters
// stream); sobol: Joe-Kuo points in Gray-code order with a random digital shift per
// dimension. docs/methods.md "Sampling plans" gives the constructions and their properties.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <boost/random/sobol.hpp>

namespace servolife {

enum class PlanKind : std::uint8_t { monte_carlo = 0, latin_hypercube = 1, sobol = 2 };

std::string_view to_string(PlanKind kind);
// One spelling in config, command line and output: "monte_carlo", "lhs", "sobol".
std::optional<PlanKind> plan_kind_from(std::string_view name);

class PlanCursor;

class SamplingPlan {
 public:
  static constexpr std::uint64_t kDefaultLhsBlock = 4096;
  static constexpr std::uint64_t kMaxLhsBlock = std::uint64_t{1} << 20;
  static constexpr std::size_t kMaxSobolDimensions = 3667;  // BOOST_RANDOM_SOBOL_MAX_DIMENSION

  // Throws std::invalid_argument for lhs_block outside [1, kMaxLhsBlock] (LHS) or too many
  // Sobol dimensions.
  SamplingPlan(PlanKind kind, std::size_t dimensions, std::uint64_t lhs_block = kDefaultLhsBlock);

  PlanKind kind() const { return kind_; }
  std::size_t dimensions() const { return dimensions_; }
  std::uint64_t lhs_block() const { return lhs_block_; }

  // Per-token state (caches, the Sobol engine). Create once per worker slot and reuse.
  PlanCursor cursor() const;

  // Point of one sample (makes a temporary cursor: for tests and tools, not hot loops).
  std::vector<double> point(std::uint64_t seed, std::uint64_t index) const;

  // Strata of one LHS block, dimension-major (strata[j * L + k] = pi_{b,j}(k)). Shared by
  // all cursors of the plan (computed once, in parallel over the dimensions, with every
  // cursor that asks meanwhile joining in; kept while a cursor holds it).
  struct LhsBlock {
    std::uint64_t seed = 0;
    std::uint64_t block = 0;
    std::vector<std::uint32_t> strata;
  };
  std::shared_ptr<const LhsBlock> lhs_strata(std::uint64_t seed, std::uint64_t block) const;

 private:
  struct LhsCache;
  PlanKind kind_;
  std::size_t dimensions_;
  std::uint64_t lhs_block_;
  std::shared_ptr<LhsCache> cache_;
};

class PlanCursor {
 public:
  explicit PlanCursor(const SamplingPlan& plan);

  // Points of samples [first, first + u.size() / D) into u, row-major (u[r * D + j]).
  // u.size() must be a multiple of D. Allocation-free after the first call of a run, except
  // when an LHS batch enters a block no cursor holds yet.
  void fill(std::uint64_t seed, std::uint64_t first, std::span<double> u);

 private:
  void fill_monte_carlo(std::uint64_t seed, std::uint64_t first, std::span<double> u) const;
  void fill_latin_hypercube(std::uint64_t seed, std::uint64_t first, std::span<double> u);
  void fill_sobol(std::uint64_t seed, std::uint64_t first, std::span<double> u);

  const SamplingPlan* plan_;
  std::shared_ptr<const SamplingPlan::LhsBlock> block_;  // LHS: the block last used
  std::optional<boost::random::sobol> sobol_;            // Sobol: engine positioned at next_
  std::uint64_t next_ = 0;                               // Sobol point the engine yields next
  std::optional<std::uint64_t> shift_seed_;              // Sobol: seed of shift_
  std::vector<std::uint64_t> shift_;                     // Sobol: digital shift per dimension
};

}  // namespace servolife
