// libFuzzer target: a fuzzed study document (parse_study) read as each of sobol.json,
// elasticity.json, sweep.json and require.json, rendered into the report of a fixed summary.
// Seed corpus: tests/fuzz/corpus_study/.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace servolife;
  const std::string text(reinterpret_cast<const char*>(data), size);
  return fuzz::guarded("fuzz_study", [&] {
    ReportInputs in = fuzz::inputs_with_summary(fuzz::kSummary);
    const nlohmann::json doc = parse_study(text, "fuzz/study.json");
    in.studies = {doc, doc, doc, doc};
    fuzz::render(in);
  });
}
