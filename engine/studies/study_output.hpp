#pragma once
// The output of a study command (sobol, sweep, elasticity, require): its JSON document is
// written atomically to DIR/<file> (by rank 0 alone under mpirun) and printed on stdout, as
// the JSON with --json or as the readable text otherwise.
#include <chrono>
#include <string>

#include <nlohmann/json.hpp>

namespace servolife {

struct StudyOutput {
  std::string dir;   // --out DIR; empty: nothing written
  std::string file;  // e.g. "sweep.json"
  bool json = false;
};

// --out DIR checked (check_output_dir, on the rank that writes) before the study's first run.
void check_study_output_dir(const std::string& dir);

void emit_study_result(const nlohmann::json& document, const StudyOutput& out,
                       const std::string& text);

// {"seconds": wall time since t0}, the `timing` object of a study document.
nlohmann::json timing_since(std::chrono::steady_clock::time_point t0);

}  // namespace servolife
