#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as lowercase hex: the identity of a run's config
// and the checksums of a run directory's files (engine/run/run_dir.hpp); none of the project's
// fixed dependencies provides it.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace servolife {

std::string sha256_hex(std::string_view bytes);

// Incremental: the hash of a stream of bytes, without keeping them (samples.csv as it is
// written). hex() is the digest of everything so far and leaves the state unchanged.
class Sha256 {
 public:
  void update(std::string_view bytes);
  std::string hex() const;
  std::uint64_t size() const { return total_; }

 private:
  std::array<std::uint32_t, 8> h_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                     0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::array<unsigned char, 64> block_{};
  std::size_t used_ = 0;  // bytes in block_
  std::uint64_t total_ = 0;
};

}  // namespace servolife
