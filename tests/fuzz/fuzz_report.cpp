// libFuzzer target: the report of a fuzzed summary.json (parse_summary, every figure and
// table, report.html and report.md). Seed corpus: tests/fuzz/corpus_report/.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return servolife::fuzz::guarded(
      "fuzz_report", [&] { servolife::fuzz::render(servolife::fuzz::inputs_with_summary(text)); });
}
