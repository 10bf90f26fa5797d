#include "engine/mc/random_streams.hpp"

#include <array>

namespace servolife {

namespace {

// Two independent key chains (different initial constants) give 128 key bits, of which taus88
// keeps 88; each chain is a composition of bijections, so it is injective in each argument
// with the others fixed.
constexpr std::uint64_t kChainA = 0x9e3779b97f4a7c15ULL;  // 2^64 / golden ratio
constexpr std::uint64_t kChainB = 0xd1b54a32d192ed03ULL;  // an odd constant (Steele & Vigna)

constexpr std::uint64_t chain(std::uint64_t c, std::uint64_t seed, std::uint64_t index,
                              std::uint64_t tag) {
  return splitmix64_mix(splitmix64_mix(splitmix64_mix(seed ^ c) ^ index) ^ tag);
}

constexpr std::uint64_t tag_of(Stream s, std::uint32_t substream) {
  return (static_cast<std::uint64_t>(s) << 32) | substream;
}

}  // namespace

std::string_view to_string(Stream s) {
  switch (s) {
    case Stream::parameters:
      return "parameters";
    case Stream::erosion_particles:
      return "erosion_particles";
    case Stream::clamping_particles:
      return "clamping_particles";
    case Stream::trajectory:
      return "trajectory";
    case Stream::first_sticking_flight:
      return "first_sticking_flight";
    case Stream::sobol_bootstrap:
      return "sobol_bootstrap";
    case Stream::analytic_noise:
      return "analytic_noise";
    case Stream::lhs_permutation:
      return "lhs_permutation";
    case Stream::sobol_shift:
      return "sobol_shift";
  }
  return "unknown";
}

std::uint64_t stream_key(std::uint64_t seed, std::uint64_t index, Stream s,
                         std::uint32_t substream) {
  return chain(kChainA, seed, index, tag_of(s, substream));
}

SampleRng make_rng(std::uint64_t seed, std::uint64_t sample_index, Stream s,
                   std::uint32_t substream) {
  const std::uint64_t tag = tag_of(s, substream);
  const std::uint64_t a = chain(kChainA, seed, sample_index, tag);
  const std::uint64_t b = chain(kChainB, seed, sample_index, tag);
  // taus88 takes one 32-bit word per component (it keeps the top 31/29/28 bits and lifts a
  // would-be all-zero component, so every key gives a valid state).
  std::array<std::uint32_t, 3> words{static_cast<std::uint32_t>(a),
                                     static_cast<std::uint32_t>(a >> 32),
                                     static_cast<std::uint32_t>(b >> 32)};
  auto first = words.begin();
  return SampleRng(first, words.end());
}

}  // namespace servolife
