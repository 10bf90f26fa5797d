// Sampling plans: points inside (0,1)^D, exact LHS stratification, Sobol net structure and
// ordering, pure-function points, and integration error MC > LHS > Sobol on a smooth integrand.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <boost/random/sobol.hpp>
#include <catch2/catch.hpp>

#include "engine/mc/random_streams.hpp"
#include "engine/mc/sampling_plan.hpp"

using namespace servolife;

namespace {

std::vector<double> fill(const SamplingPlan& plan, std::uint64_t seed, std::uint64_t first,
                         std::size_t n) {
  std::vector<double> u(n * plan.dimensions());
  PlanCursor c = plan.cursor();
  c.fill(seed, first, u);
  return u;
}

// Each of the n values of coordinate j (of points [0, n)) in its own stratum of width 1/m,
// m = n: floor(u * m) is a permutation of 0..m-1.
bool stratified(const std::vector<double>& u, std::size_t D, std::size_t j, std::size_t begin,
                std::size_t n) {
  std::vector<int> hits(n, 0);
  for (std::size_t r = begin; r < begin + n; ++r) {
    const auto s = static_cast<std::size_t>(std::floor(u[r * D + j] * static_cast<double>(n)));
    if (s >= n) return false;
    ++hits[s];
  }
  return std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; });
}

// Integrand f(u) = prod_j (1 + (u_j - 1/2)), exact integral 1 over (0,1)^D.
double estimate(const std::vector<double>& u, std::size_t D) {
  const std::size_t n = u.size() / D;
  double sum = 0;
  for (std::size_t r = 0; r < n; ++r) {
    double f = 1;
    for (std::size_t j = 0; j < D; ++j) f *= 0.5 + u[r * D + j];
    sum += f;
  }
  return sum / static_cast<double>(n);
}

}  // namespace

TEST_CASE("every plan's points lie strictly inside (0,1)", "[plan]") {
  for (PlanKind kind : {PlanKind::monte_carlo, PlanKind::latin_hypercube, PlanKind::sobol}) {
    const SamplingPlan plan(kind, 7, 512);
    const auto u = fill(plan, 3, 0, 4096);
    const auto [lo, hi] = std::minmax_element(u.begin(), u.end());
    CHECK(*lo >= 0x1p-53);
    CHECK(*hi <= 1.0 - 0x1p-53);
  }
}

TEST_CASE("LHS marginals are exactly stratified in every block", "[plan][lhs]") {
  constexpr std::size_t D = 6, L = 1000;
  const SamplingPlan plan(PlanKind::latin_hypercube, D, L);
  const auto u = fill(plan, 11, 0, 3 * L);
  for (std::size_t b = 0; b < 3; ++b) {
    for (std::size_t j = 0; j < D; ++j) CHECK(stratified(u, D, j, b * L, L));
  }
  // Independent permutations per dimension: the strata of dims 0 and 1 are not identical.
  int same = 0;
  for (std::size_t r = 0; r < L; ++r) {
    same += std::floor(u[r * D] * L) == std::floor(u[r * D + 1] * L);
  }
  CHECK(same < 10);  // a random pair of permutations shares ~1 fixed point (Poisson(1))
  // Different seeds give different designs.
  const auto v = fill(plan, 12, 0, L);
  CHECK(v[0] != u[0]);
}

TEST_CASE("plan points are pure functions of (seed, index): chunking never matters", "[plan]") {
  for (PlanKind kind : {PlanKind::monte_carlo, PlanKind::latin_hypercube, PlanKind::sobol}) {
    const SamplingPlan plan(kind, 4, 300);
    const auto whole = fill(plan, 5, 0, 2000);
    // Out-of-order chunks through one cursor (exercises Sobol seeks and the LHS block cache).
    PlanCursor c = plan.cursor();
    for (auto [first, n] :
         {std::pair<std::size_t, std::size_t>{1234, 500}, {0, 1}, {777, 457}, {1, 776}}) {
      std::vector<double> part(n * 4);
      c.fill(5, first, part);
      for (std::size_t k = 0; k < part.size(); ++k) REQUIRE(part[k] == whole[first * 4 + k]);
    }
    const auto single = plan.point(5, 1999);
    for (std::size_t j = 0; j < 4; ++j) CHECK(single[j] == whole[1999 * 4 + j]);
  }
}

TEST_CASE("Sobol plan: point i is boost's Sobol point i, digitally shifted", "[plan][sobol]") {
  constexpr std::size_t D = 5;
  const SamplingPlan plan(PlanKind::sobol, D);
  const auto u = fill(plan, 21, 0, 101);
  // Recover the shifted top-52-bit integers k = floor(u 2^52) and undo the shift: point 0 is
  // the origin, points 1.. are boost::random::sobol's vectors in its (Gray-code) order.
  std::vector<std::uint64_t> shift(D);
  for (std::size_t j = 0; j < D; ++j) {
    shift[j] = static_cast<std::uint64_t>(std::floor(u[j] * 0x1p52));
    CHECK(shift[j] == stream_key(21, j, Stream::sobol_shift) >> 12);
  }
  boost::random::sobol reference(D);
  for (std::size_t i = 1; i <= 100; ++i) {
    for (std::size_t j = 0; j < D; ++j) {
      const auto k = static_cast<std::uint64_t>(std::floor(u[i * D + j] * 0x1p52));
      REQUIRE((k ^ shift[j]) == reference() >> 12);
    }
  }
}

TEST_CASE("shifted Sobol keeps the net structure of the first 2^m points", "[plan][sobol]") {
  // Each 1-D projection of Sobol points [0, 2^m) is a (0, m, 1)-net (one point per dyadic
  // interval of width 2^-m); a digital shift permutes those intervals. Dims 1-2 of Sobol form
  // a (0, 2)-sequence: 4096 points put exactly one point in each 64 x 64 box.
  constexpr std::size_t D = 8, N = 4096;
  const SamplingPlan plan(PlanKind::sobol, D);
  const auto u = fill(plan, 99, 0, N);
  for (std::size_t j = 0; j < D; ++j) CHECK(stratified(u, D, j, 0, N));
  std::vector<int> box(64 * 64, 0);
  for (std::size_t r = 0; r < N; ++r) {
    const auto x = static_cast<std::size_t>(u[r * D] * 64);
    const auto y = static_cast<std::size_t>(u[r * D + 1] * 64);
    ++box[x * 64 + y];
  }
  CHECK(std::count(box.begin(), box.end(), 1) == 4096);
}

TEST_CASE("integration error: Sobol << LHS < MC on a smooth product integrand", "[plan]") {
  // f = prod (1 + (u_j - 1/2)), D = 5, N = 4096, 8 seeds. Analytic: Var f = (13/12)^5 - 1 =
  // 0.4913 -> MC se = sqrt(0.4913 / 4096) = 0.01095. LHS removes the additive part
  // (variance 5/12): se ~ sqrt((0.4913 - 0.4167) / 4096) = 0.00427. Sobol with a shift is
  // O(N^-1 log^D N)-accurate; we require 10x below the MC se.
  constexpr std::size_t D = 5, N = 4096;
  const double mc_se = std::sqrt((std::pow(13.0 / 12.0, 5) - 1.0) / N);
  const double lhs_se = std::sqrt((std::pow(13.0 / 12.0, 5) - 1.0 - 5.0 / 12.0) / N);
  const SamplingPlan mc(PlanKind::monte_carlo, D), lhs(PlanKind::latin_hypercube, D, N),
      sobol(PlanKind::sobol, D);
  double mc_ms = 0, lhs_ms = 0, sobol_max = 0;
  constexpr int kSeeds = 8;
  for (int s = 1; s <= kSeeds; ++s) {
    const double e_mc = estimate(fill(mc, s, 0, N), D) - 1.0;
    const double e_lhs = estimate(fill(lhs, s, 0, N), D) - 1.0;
    const double e_sobol = estimate(fill(sobol, s, 0, N), D) - 1.0;
    mc_ms += e_mc * e_mc / kSeeds;
    lhs_ms += e_lhs * e_lhs / kSeeds;
    sobol_max = std::max(sobol_max, std::abs(e_sobol));
  }
  // RMS over 8 seeds / true se ~ sqrt(chi2_8 / 8): within [0.35, 1.75] with prob > 0.999.
  CHECK(std::sqrt(mc_ms) / mc_se > 0.35);
  CHECK(std::sqrt(mc_ms) / mc_se < 1.75);
  CHECK(std::sqrt(lhs_ms) / lhs_se < 1.75);
  CHECK(sobol_max < 0.1 * mc_se);
}

TEST_CASE("plan settings are validated", "[plan]") {
  CHECK_THROWS_AS(SamplingPlan(PlanKind::latin_hypercube, 3, 0), std::invalid_argument);
  CHECK_THROWS_AS(SamplingPlan(PlanKind::sobol, 4000), std::invalid_argument);
  CHECK(plan_kind_from("lhs") == PlanKind::latin_hypercube);
  CHECK(!plan_kind_from("halton"));
  const SamplingPlan empty(PlanKind::sobol, 0);  // no uncertain parameters: nothing to fill
  CHECK(empty.point(1, 5).empty());
}
