#pragma once
// The built servolife binary run as a child process whose peak resident memory is read from
// wait4's rusage (ru_maxrss), for the memory-bound tests (tests/process_support.cpp).
#include <filesystem>
#include <string>
#include <vector>

namespace servolife::test {

struct ChildUsage {
  int exit_code = -1;    // -1: ended by a signal; 127: could not be started
  long max_rss_kib = 0;  // peak resident set size [KiB]
};

// Runs `binary args...` and waits for it: stdout to `out_file` (inherited when empty), stderr
// inherited. Throws std::runtime_error when the child cannot be forked or waited for.
ChildUsage run_measured(const std::string& binary, const std::vector<std::string>& args,
                        const std::filesystem::path& out_file = {});

}  // namespace servolife::test
