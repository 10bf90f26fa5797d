#pragma once
// The binary run under a wall-clock limit, for inputs that once hung it (a FIFO as a config,
// values a solver could not meet).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

#include "cli_support.hpp"

namespace servolife::test {

// `servolife args` (shell syntax) killed after `seconds` by timeout(1); a signal or the kill
// gives exit code 128 + signal (137 for the timeout). stdout and stderr captured.
inline Result run_limited(const std::string& args, int seconds = 30) {
  const auto err_file = temp_path("limited_stderr.txt");
  const std::string cmd = "timeout -s KILL " + std::to_string(seconds) + " " + kBinary + " " +
                          args + " 2>" + err_file.string();
  FILE* pipe = ::popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  std::string err = read_file(err_file);
  std::filesystem::remove(err_file);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out, err};
}

}  // namespace servolife::test
