#include "engine/output.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include <unistd.h>

#include <fmt/format.h>

#include "engine/input_error.hpp"

namespace servolife {

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) {
      throw InputError(fmt::format("{}: cannot create directory: {}", path.parent_path().string(),
                                   ec.message()));
    }
  }
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(fmt::format("{}: cannot open for writing", tmp.string()));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      throw InputError(fmt::format("{}: write failed", tmp.string()));
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(fmt::format("{}: cannot rename into place: {}", path.string(), ec.message()));
  }
}

void check_output_dir(const std::filesystem::path& dir, std::string_view option) {
  namespace fs = std::filesystem;
  if (dir.empty()) return;
  std::error_code ec;
  // The directory itself, else its nearest existing ancestor, which the run would create in.
  const fs::path target = fs::absolute(dir, ec);
  fs::path existing = target;
  while (!existing.empty() && !fs::exists(existing, ec)) {
    if (existing == existing.parent_path()) break;
    existing = existing.parent_path();
  }
  const auto refuse = [&](std::string_view why) {
    return InputError(
        fmt::format("{} {}: {}; allowed: a directory that exists or can be created, "
                    "and can be written",
                    option, dir.string(), why));
  };
  if (!fs::is_directory(existing, ec)) {
    throw refuse(existing == target ? "exists and is not a directory"
                                    : fmt::format("{} is not a directory", existing.string()));
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    throw refuse(fmt::format("{} is not writable", existing.string()));
  }
}

void create_output_dir(const std::filesystem::path& dir, std::string_view option) {
  check_output_dir(dir, option);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    throw InputError(
        fmt::format("{} {}: cannot create the directory: {}", option, dir.string(), ec.message()));
  }
}

std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open {}", path.string(), what));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: read failed", path.string()));
  return text.str();
}

}  // namespace servolife
