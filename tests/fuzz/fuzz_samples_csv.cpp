// libFuzzer target: a fuzzed samples.csv streamed by read_samples_csv (with small thinning
// caps, so that the stride doubling runs too) and drawn into the report of a fixed summary.
// Seed corpus: tests/fuzz/corpus_samples_csv/.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace servolife;
  const std::string text(reinterpret_cast<const char*>(data), size);
  return fuzz::guarded("fuzz_samples_csv", [&] {
    ReportInputs in = fuzz::inputs_with_summary(fuzz::kSummary);
    std::istringstream csv(text);
    SamplesRead r = read_samples_csv(csv, "fuzz/samples.csv", 3, true, 8, 4);
    if (!r.lives && r.note.empty()) std::abort();  // every refusal says why
    in.samples = std::move(r.lives);
    in.samples_note = r.note;
    fuzz::render(in);
  });
}
