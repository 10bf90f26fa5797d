#pragma once
// Sampling plans over the D uncertain-parameter dimensions: sample i gets a point
// u in (0,1)^D (strictly inside, u_j in [2^-53, 1 - 2^-53], so quantile(dist, u_j) is always
// finite), and distributions/ maps each u_j to a value. The point is a pure function of
// (seed, i, plan settings): which thread or batch computes it never matters.
//
// - monte_carlo: u_j from the parameters stream of sample i (make_rng(seed, i, parameters)).
// - latin_hypercube: blocks of L consecutive samples (block b = i / L, position k = i % L);
//   in each block and dimension j the strata are a permutation pi_{b,j} of 0..L-1
//   (Fisher-Yates with Boost.Random on make_rng(seed, b, lhs_permutation, j)) and
//   u_ij = (pi_{b,j}(k) + v_ij) / L with the jitter v_ij from the parameters stream of i.
//   Every complete block is a Latin hypercube of size L. For a fixed sample count N <= 2^20
//   use L = N (one design). With a stopping rule the final N is unknown, so use a fixed L
//   (default 4096): each block is stratified, so the additive (main-effect) part of the
//   variance is removed except in the last, partial block, whose points are still uniform
//   (the estimate stays unbiased).
// - sobol: sample i = point i of boost::random::sobol (Joe-Kuo direction numbers, 64-bit,
//   Gray-code order, point 0 = the origin) with a random digital shift: the integer
//   coordinates are XORed with one 64-bit word per dimension hashed from (seed, dimension).
//   The shift keeps the (t,m,s)-net structure (each 1-D projection of the first 2^m points has
//   one point per dyadic interval of width 2^-m) and makes every point uniform on (0,1)^D,
//   so estimates are unbiased and independent seeds give an error estimate. For best
//   balance stop at N = 2^m. Up to 3667 dimensions.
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
