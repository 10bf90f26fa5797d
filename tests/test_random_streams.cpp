// Random streams: (seed, index, stream) -> a reproducible, independent Boost.Random engine.
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/mc/random_streams.hpp"
#include "engine/mc/sampling_plan.hpp"

using namespace servolife;

namespace {

// Pearson correlation of two equally long series.
double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

double first_draw(std::uint64_t seed, std::uint64_t i, Stream s) {
  SampleRng rng = make_rng(seed, i, s);
  return uniform_open(rng);
}

}  // namespace

TEST_CASE("splitmix64 finaliser matches Vigna's reference splitmix64.c", "[random]") {
  // splitmix64 with state 0: outputs mix(k * 0x9e3779b97f4a7c15), k = 1, 2, 3. Reference
  // values from splitmix64.c (Vigna), re-derived independently in Python for this test.
  CHECK(splitmix64_mix(0x9e3779b97f4a7c15ULL) == 0xe220a8397b1dcdafULL);
  CHECK(splitmix64_mix(2 * 0x9e3779b97f4a7c15ULL) == 0x6e789e6aa1b965f4ULL);
  CHECK(splitmix64_mix(3 * 0x9e3779b97f4a7c15ULL) == 0x06c45d188009454fULL);
}

TEST_CASE("same triple gives the same sequence, different triples differ", "[random]") {
  SampleRng a = make_rng(42, 7, Stream::erosion_particles);
  SampleRng b = make_rng(42, 7, Stream::erosion_particles);
  for (int k = 0; k < 1000; ++k) REQUIRE(a() == b());

  // 3 seeds x 1000 indices x 4 streams: all first 64-bit words distinct (a collision among
  // 12,000 random 64-bit words has probability ~4e-12).
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {1ULL, 2ULL, 0xffffffffffffffffULL}) {
    for (std::uint64_t i = 0; i < 1000; ++i) {
      for (Stream s : {Stream::parameters, Stream::erosion_particles, Stream::clamping_particles,
                       Stream::trajectory}) {
        SampleRng r = make_rng(seed, i, s);
        const std::uint64_t w = (std::uint64_t{r()} << 32) | r();
        seen.insert(w);
      }
    }
  }
  CHECK(seen.size() == 12000);
}

TEST_CASE("substreams are distinct streams", "[random]") {
  SampleRng a = make_rng(5, 3, Stream::trajectory, 0);
  SampleRng b = make_rng(5, 3, Stream::trajectory, 1);
  int equal = 0;
  for (int k = 0; k < 100; ++k) equal += (a() == b());
  CHECK(equal <= 1);  // 100 independent 32-bit words: P(>= 1 equal) ~ 2e-8
}

TEST_CASE("pinned values: the hash and engine are part of the reproducibility contract",
          "[random]") {
  // Recorded from this implementation when it was introduced. If this fails, every run's
  // numbers change: that needs a deliberate decision (and a note in the changelog).
  SampleRng r = make_rng(1, 0, Stream::parameters);
  const std::uint32_t w0 = r();
  const std::uint32_t w1 = r();
  SampleRng r2 = make_rng(1, 0, Stream::parameters);
  CHECK(r2() == w0);
  CHECK(r2() == w1);
  CHECK(stream_key(1, 0, Stream::parameters) == 0x63b0c65357cb61eaULL);
  CHECK(w0 == 312726542U);
}

TEST_CASE("first draws are uncorrelated across indices and streams", "[random]") {
  constexpr std::size_t n = 100000;
  std::vector<double> adj0, adj1, ero, cla, seed2;
  for (std::size_t i = 0; i < n; ++i) {
    adj0.push_back(first_draw(9, i, Stream::erosion_particles));
    adj1.push_back(first_draw(9, i + 1, Stream::erosion_particles));
    ero.push_back(first_draw(9, i, Stream::erosion_particles));
    cla.push_back(first_draw(9, i, Stream::clamping_particles));
    seed2.push_back(first_draw(10, i, Stream::erosion_particles));
  }
  // Under independence the sample correlation is ~N(0, 1/n): |r| < 4/sqrt(n) = 0.0126.
  const double bound = 4.0 / std::sqrt(static_cast<double>(n));
  CHECK(std::abs(correlation(adj0, adj1)) < bound);
  CHECK(std::abs(correlation(ero, cla)) < bound);
  CHECK(std::abs(correlation(ero, seed2)) < bound);
  // Uniform mean 1/2 and variance 1/12; the mean's sd is sqrt(1/12/n) = 9.1e-4: 4 sd.
  double mean = 0;
  for (double x : ero) mean += x;
  mean /= static_cast<double>(n);
  CHECK(mean == Approx(0.5).margin(4 * std::sqrt(1.0 / 12.0 / n)));
}

TEST_CASE("uniform_open stays strictly inside (0, 1) at the extreme words", "[random]") {
  CHECK(word_to_open01(0) == 0x1p-53);
  CHECK(word_to_open01(~std::uint64_t{0}) == 1.0 - 0x1p-53);
  CHECK(word_to_open01(~std::uint64_t{0}) < 1.0);
  // The one-word stratum jitter: 2^-33 and 1 - 2^-33 at the extremes, and stratum_jitter is
  // the engine's next word through it (the erosion strata's draws are part of the contract).
  CHECK(word32_to_open01(0) == 0x1p-33);
  CHECK(word32_to_open01(~std::uint32_t{0}) == 1.0 - 0x1p-33);
  SampleRng a = make_rng(1, 2, Stream::erosion_particles);
  SampleRng b = a;
  for (int i = 0; i < 100; ++i) CHECK(stratum_jitter(a) == word32_to_open01(b()));
}

TEST_CASE("adding an uncertain parameter does not shift other draws", "[random][plan]") {
  // Plan points of a D = 3 plan are the first 3 coordinates of the D = 4 plan (each dimension
  // has its own strata / direction numbers / shift), and the particle streams never see the
  // parameters stream.
  for (PlanKind kind : {PlanKind::monte_carlo, PlanKind::latin_hypercube, PlanKind::sobol}) {
    const SamplingPlan p3(kind, 3, 256), p4(kind, 4, 256);
    for (std::uint64_t i : {0ULL, 1ULL, 255ULL, 256ULL, 1000ULL}) {
      const auto a = p3.point(77, i);
      const auto b = p4.point(77, i);
      for (std::size_t j = 0; j < 3; ++j) CHECK(a[j] == b[j]);
    }
  }
  SampleRng before = make_rng(77, 12, Stream::erosion_particles);
  SampleRng params = make_rng(77, 12, Stream::parameters);
  for (int k = 0; k < 10; ++k) params();
  SampleRng after = make_rng(77, 12, Stream::erosion_particles);
  CHECK(before() == after());
}

TEST_CASE("stream numbers are part of the reproducibility contract", "[random]") {
  // The values every run's draws are keyed by (renaming a stream must keep its number).
  CHECK(static_cast<std::uint32_t>(Stream::parameters) == 1);
  CHECK(static_cast<std::uint32_t>(Stream::erosion_particles) == 2);
  CHECK(static_cast<std::uint32_t>(Stream::clamping_particles) == 3);
  CHECK(static_cast<std::uint32_t>(Stream::trajectory) == 4);
  CHECK(static_cast<std::uint32_t>(Stream::first_sticking_flight) == 5);
  CHECK(static_cast<std::uint32_t>(Stream::sobol_bootstrap) == 6);
  CHECK(static_cast<std::uint32_t>(Stream::analytic_noise) == 7);
  CHECK(to_string(Stream::first_sticking_flight) == "first_sticking_flight");
}
