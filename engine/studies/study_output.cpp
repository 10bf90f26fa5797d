#include "engine/studies/study_output.hpp"

#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "engine/util/json.hpp"
#include "engine/util/mpi_rank.hpp"
#include "engine/util/output.hpp"

namespace servolife {

void check_study_output_dir(const std::string& dir) {
  if (is_output_rank()) check_output_dir(dir);
}

void emit_study_result(const nlohmann::json& document, const StudyOutput& out,
                       const std::string& text) {
  const std::filesystem::path path = std::filesystem::path(out.dir) / out.file;
  // The output guard of every document (json_util): a NaN or Inf is an internal error.
  const std::string text_json = checked_dump(document, out.file);
  if (!out.dir.empty() && is_output_rank()) write_file_atomic(path, text_json + "\n");
  if (out.json) {
    std::cout << text_json << '\n';
  } else {
    std::cout << text;
    if (!out.dir.empty()) std::cout << fmt::format("wrote {}\n", path.string());
  }
}

nlohmann::json timing_since(std::chrono::steady_clock::time_point t0) {
  return {
      {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
}

}  // namespace servolife
