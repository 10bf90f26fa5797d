#include "engine/util/signals.hpp"

#include <csignal>
#include <stdexcept>

namespace servolife {

namespace {

// Lock-free atomics and sig_atomic_t: the only state an async-signal handler touches.
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
std::atomic<bool> g_installed{false};
struct sigaction g_previous_int;
struct sigaction g_previous_term;

static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  if (g_signal == 0) g_signal = sig;
  g_stop.store(true, std::memory_order_relaxed);
}

}  // namespace

StopSignalGuard::StopSignalGuard() {
  if (g_installed.exchange(true)) throw std::logic_error("StopSignalGuard: one at a time");
  g_stop.store(false);
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;  // a second signal: default action (dies)
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

StopSignalGuard::~StopSignalGuard() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
  g_installed.store(false);
}

const std::atomic<bool>& StopSignalGuard::flag() const {
  return g_stop;
}

int StopSignalGuard::signal() const {
  return static_cast<int>(g_signal);
}

}  // namespace servolife
