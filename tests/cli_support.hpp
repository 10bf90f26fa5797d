#pragma once
// Running the built servolife binary from tests: exit code, stdout and stderr separately,
// and configs made from a shipped one with a value replaced.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

namespace servolife::test {

inline const std::string kBinary = SERVOLIFE_BINARY;
inline const std::string kSource = SERVOLIFE_SOURCE_DIR;
// Namespace-scope paths are built from the macro, never from kSource: the order in which
// an inline variable and a test file's own constants are initialised is not one that every
// compiler keeps (clang -O0 initialised a file's `kSource + "..."` first, from an empty
// kSource).
inline const std::string kBaseline = SERVOLIFE_SOURCE_DIR "/configs/baseline.toml";

struct Result {
  int exit_code;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("servolife_test_" + std::to_string(::getpid()) + "_" + name);
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Run `prefix servolife args` (shell syntax); stdout and stderr captured separately. A process
// ended by a signal gives 128 + the signal, as a shell reports it.
inline Result run_with_prefix(const std::string& prefix, const std::string& args) {
  const auto err_file = temp_path("stderr.txt");
  const std::string cmd = prefix + kBinary + " " + args + " 2>" + err_file.string();
  FILE* pipe = ::popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  std::array<char, 65536> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  std::string err = read_file(err_file);
  std::filesystem::remove(err_file);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out, err};
}

inline Result run(const std::string& args) {
  return run_with_prefix("", args);
}

// `servolife args` killed after `seconds` by timeout(1) (exit 137), for inputs that once hung
// it (a FIFO as a config, values a solver could not meet).
inline Result run_limited(const std::string& args, int seconds = 60) {
  std::string prefix = "timeout -s KILL ";  // appended, not `+`: a GCC 12 -Warray-bounds false
  prefix += std::to_string(seconds);        // positive fires on the concatenation
  prefix += ' ';
  return run_with_prefix(prefix, args);
}

// A copy of `base` (default: the baseline) with `from` replaced by `to`, in the temp directory.
inline std::string bad_config(const std::string& from, const std::string& to,
                              const std::string& base = kBaseline) {
  std::string text = read_file(base);
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  text.replace(pos, from.size(), to);
  const auto path = temp_path("bad.toml");
  std::ofstream(path) << text;
  return path.string();
}

// The whole of s is one finite number (as a report's cell or an SVG attribute must be).
inline bool finite_number(const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() && std::isfinite(v);
  } catch (...) {
    return false;
  }
}

}  // namespace servolife::test
