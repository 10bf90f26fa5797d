#pragma once
// SIGINT/SIGTERM during a run: the first one sets an atomic stop flag (the pipeline stops at
// the next batch boundary and the command writes its partial results); the handler is
// installed with SA_RESETHAND, so a second signal of the same kind kills the process at once
// with the default action. The previous handlers come back when the guard goes out of scope.
#include <atomic>
#include <exception>

namespace servolife {

inline constexpr int kExitInterrupted = 130;  // 128 + SIGINT, for SIGINT and SIGTERM alike

class StopSignalGuard {
 public:
  StopSignalGuard();  // installs the handlers; one guard at a time
  ~StopSignalGuard();
  StopSignalGuard(const StopSignalGuard&) = delete;
  StopSignalGuard& operator=(const StopSignalGuard&) = delete;

  const std::atomic<bool>& flag() const;
  int signal() const;  // the first signal received, 0 if none
};

// Thrown by a command that finished an interrupted run (outputs written): run_cli exits
// with `code` after the message.
class CommandExit : public std::exception {
 public:
  explicit CommandExit(int code) : code_(code) {}
  int code() const { return code_; }
  const char* what() const noexcept override { return "command exit"; }

 private:
  int code_;
};

}  // namespace servolife
