// libFuzzer target: checkpoint reading (decode_checkpoint). The input is decoded twice: as
// a whole checkpoint file (magic, version, size and checksum checks) and as the payload of a
// well-formed file (so that mutations reach the identity and state readers instead of
// failing the checksum). A DecodeError is a proper rejection; anything else is a bug.
// Seed corpus: tests/fuzz/corpus_checkpoint/ (payloads of real checkpoints).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "engine/mc/checkpoint.hpp"
#include "engine/util/byte_io.hpp"
#include "engine/util/sha256.hpp"

namespace {

void decode(std::string_view bytes) {
  try {
    (void)servolife::decode_checkpoint(bytes);
  } catch (const servolife::DecodeError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_checkpoint: not a DecodeError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  decode(input);
  servolife::ByteWriter head;
  for (char c : std::string_view("SVLCHKPT")) head.put(c);
  head.put(servolife::kCheckpointVersion);
  head.put<std::uint64_t>(size);
  decode(head.take() + std::string(input) + servolife::sha256_hex(input));
  return 0;
}
