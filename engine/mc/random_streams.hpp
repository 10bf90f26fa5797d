#pragma once
// Counter-based random streams: every random number of a run is a pure function of
// (seed, sample index, stream[, substream]), so a sample's draws do not depend on the thread,
// the batch schedule or what other streams consumed. Engine: boost::random::taus88, its state
// set directly from the hashed key (cheap to seed: one engine per sample and stream).
// docs/methods.md "Random streams" gives the key and the choice; docs/performance.md
// "Random-number costs" the seeding costs measured.
#include <cstdint>
#include <string_view>

#include <boost/random/taus88.hpp>

namespace servolife {

// Named streams. Values are part of the reproducibility contract: never renumber.
enum class Stream : std::uint32_t {
  parameters = 1,             // consumed by the sampling plan (MC draws, LHS jitter); evaluators
                              // get parameter values from the plan's u, not from this stream
  erosion_particles = 2,      // sampled erosion particle sizes (Rosin-Rammler)
  clamping_particles = 3,     // sampled clamping particle sizes / angles (modified lognormal)
  trajectory = 4,             // contamination-class trajectory (Markov chain, intervals)
  first_sticking_flight = 5,  // the first sticking flight of each interval (geometric)
  sobol_bootstrap = 6,        // Sobol-index bootstrap: index = replicate, resampled base rows
  analytic_noise = 7,  // the intrinsic noise Z of an analytic test model (engine/studies/sobol.hpp)
  // Plan internals: index = LHS block (sub = dimension) / Sobol dimension.
  lhs_permutation = 64,
  sobol_shift = 65,
};

std::string_view to_string(Stream s);

using SampleRng = boost::random::taus88;

// splitmix64's output finaliser (Steele, Lea & Flood 2014; Vigna's splitmix64.c): a
// bijection of 64-bit words with full avalanche.
constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// 64-bit key of (seed, index, stream, substream). For fixed (seed, stream, substream) it is a
// bijection of index (distinct samples never share a key).
std::uint64_t stream_key(std::uint64_t seed, std::uint64_t index, Stream s,
                         std::uint32_t substream = 0);

// The engine of one (seed, sample index, stream[, substream]). Cheap: make one per sample
// and stream, never share between samples.
SampleRng make_rng(std::uint64_t seed, std::uint64_t sample_index, Stream s,
                   std::uint32_t substream = 0);

// A 64-bit word as a double strictly inside (0, 1): the top 52 bits k give u = (k + 1/2) 2^-52,
// an odd multiple of 2^-53, exactly representable, so u lies in [2^-53, 1 - 2^-53] and
// quantile(dist, u) is always finite (u = 2^-53 is a standard-normal z of -8.2).
inline double word_to_open01(std::uint64_t w) {
  return (static_cast<double>(w >> 12) + 0.5) * 0x1p-52;
}

// A uniform double strictly inside (0, 1) from two 32-bit outputs (52 random bits).
inline double uniform_open(SampleRng& rng) {
  const std::uint64_t hi = rng();
  const std::uint64_t lo = rng();
  return word_to_open01((hi << 32) | lo);
}

// A 32-bit word as a double strictly inside (0, 1): (w + 1/2) 2^-32, in [2^-33, 1 - 2^-33].
inline double word32_to_open01(std::uint32_t w) {
  return (static_cast<double>(w) + 0.5) * 0x1p-32;
}

// A stratum's jitter U from one 32-bit output (the erosion strata): with N strata,
// u = (k + U)/N resolves 2^-32/N, far below any size the samples can tell apart.
inline double stratum_jitter(SampleRng& rng) {
  static_assert(sizeof(SampleRng::result_type) == 4);
  return word32_to_open01(rng());
}

// The jitter U_k of clamping stratum k, u_k = (k + U_k)/N, of a grid sum: from its own
// substream k + 1 of the clamping stream, so that the strata lying inside one grid bin, which
// need no uniform, draw nothing (a sample draws ~10 of its ~250). The continuous sum, where
// every stratum needs one, draws them in sequence from substream 0.
inline double clamping_stratum_jitter(std::uint64_t seed, std::uint64_t sample_index,
                                      std::uint32_t k) {
  SampleRng rng = make_rng(seed, sample_index, Stream::clamping_particles, k + 1);
  return uniform_open(rng);
}

}  // namespace servolife
