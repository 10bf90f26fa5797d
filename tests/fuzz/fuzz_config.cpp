// libFuzzer target: config loading and validation (load_config_string). Any input must either
// load or be rejected with an InputError; every other exception, a crash, a sanitizer report
// or a hang is a bug. Seed corpus: tests/fuzz/corpus/ (the shipped configs, the bad-config
// corpus, minimised finds). Run: build-fuzz/tests/fuzz/fuzz_config tests/fuzz/corpus
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "engine/config/config.hpp"
#include "engine/util/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)servolife::load_config_string(text, "fuzz.toml");
  } catch (const servolife::InputError&) {
    // Bad input, reported properly: fine.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_config: not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
